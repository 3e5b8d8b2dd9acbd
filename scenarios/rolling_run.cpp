#include "scenarios/rolling_run.h"

#include "dem/time_step.h"
#include "furrow_version.h"
#include "io/csv_series.h"
#include "io/plot_files.h"
#include "scenarios/material_set.h"
#include "scenarios/progress.h"
#include "scenarios/run_recorder.h"

#include <omp.h>
#include <nlohmann/json.hpp>

#include <array>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <sstream>

namespace furrow::scenarios {

double rolling_energy_distance(double drop, double incline_path, double theta, double mu_r) {
  return drop / mu_r - incline_path * std::cos(theta);
}

double kink_energy_ratio(double theta) {
  const double k = (std::cos(theta) + 0.4) / 1.4;
  return k * k;
}

double rolling_distance_with_kink(double drop, double incline_path, double theta, double mu_r,
                                  double impulse_factor) {
  const double k = (std::cos(theta) + 0.4 - mu_r * impulse_factor * std::sin(theta)) / 1.4;
  return (drop - mu_r * incline_path * std::cos(theta)) * k * k / mu_r;
}

double flat_roll_distance(double speed, double mu_r, double g) {
  return 0.7 * speed * speed / (mu_r * g);
}

std::string RollingSummary::to_text() const {
  std::ostringstream os;
  os << "rolling: " << status;
  if (distance) os << ", distance on the flat " << *distance * 1e3 << " mm";
  os << " after " << time << " s (dt " << dt << " s, " << wall_seconds << " s wall)\n"
     << "  energy balance H/mu_r - S1 cos(theta) = " << analytic_distance * 1e3
     << " mm; with the kink loss " << analytic_with_kink * 1e3 << " mm (mu_r " << mu_r << ")\n";
  return os.str();
}

RollingSummary run_rolling(const RollingConfig& cfg, const std::filesystem::path& out_dir,
                           bool quiet) {
  const LabSoilSpec& soil = cfg.soil;
  dem::MaterialTable materials =
      make_material_table(soil.material_set, soil.contact.epsd_viscous_damping);
  const std::uint16_t ball_mat = materials.index_of(soil.particle_material);
  const std::uint16_t rig_mat = materials.index_of(cfg.rig_material);
  const dem::PairParams pair = materials.pair(ball_mat, rig_mat);
  const double r = cfg.ball_radius;
  const double rho = materials.material(ball_mat).density;
  const double mass = 4.0 / 3.0 * std::numbers::pi * r * r * r * rho;
  const double g = 9.81;

  // Geometry (make_ramp's frame): foot of the incline at the origin, flat x ≥ 0, the incline
  // rising toward −x; its outward normal (sin θ, 0, cos θ).
  const double theta = cfg.incline_angle();
  const dem::Vec3 n_incline(std::sin(theta), 0.0, std::cos(theta));
  const double s_release = cfg.ramp.incline_length - cfg.release_from_top;
  const dem::Vec3 contact0(-s_release * std::cos(theta), 0.0, s_release * std::sin(theta));
  // Released at the Hertz equilibrium overlap under m g cos θ, so it starts without a bounce
  // (with JKR the contact then settles onto its own equilibrium within a few contact times).
  const double overlap0 =
      std::pow(3.0 * mass * g * std::cos(theta) / (4.0 * pair.e_star * std::sqrt(r)), 2.0 / 3.0);
  const dem::Vec3 centre0 = contact0 + (r - overlap0) * n_incline;

  dem::ParticleState state;
  state.add_sphere(centre0, r, rho, ball_mat);

  dem::SolverSettings st;
  const double run = std::sqrt(cfg.ramp.incline_length * cfg.ramp.incline_length -
                               cfg.ramp.top_height * cfg.ramp.top_height);
  st.domain.lo =
      dem::Vec3(-run - 4 * r, -0.5 * cfg.ramp.width - 4 * r, -cfg.ramp.thickness - 4 * r);
  st.domain.hi = dem::Vec3(cfg.ramp.flat_length + 4 * r, 0.5 * cfg.ramp.width + 4 * r,
                           cfg.ramp.top_height + 6 * r);
  st.gravity = dem::Vec3(0, 0, -g);
  const double rayleigh = dem::rayleigh_time_step(state, materials);
  try {
    st.dt = dem::choose_time_step(0.0, soil.rayleigh_fraction, rayleigh);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(cfg.source_path + ": time.rayleigh_fraction: " + e.what(), cfg.source_path, 0,
                      0, "time.rayleigh_fraction");
  }
  st.skin = soil.skin_fraction * r;
  st.rolling = soil.contact.rolling_model;
  st.normal = soil.contact.normal_model;
  st.jkr_friction_load = soil.contact.jkr_friction_load;
  dem::MeshBodySettings ramp;
  ramp.name = "ramp";
  ramp.mesh = std::make_shared<const dem::TriangleMesh>(make_ramp(cfg.ramp));
  ramp.material = rig_mat;
  st.meshes.push_back(ramp);
  dem::Solver solver(std::move(st), std::move(materials), std::move(state));
  const double dt = solver.settings().dt;

  RecorderSettings rs;
  rs.directory = out_dir;
  rs.resolved_yaml = cfg.resolved_yaml;
  rs.seed = soil.seed;
  rs.snapshot_interval = cfg.snapshot_interval;
  rs.series_interval = cfg.series_interval;
  rs.hdf5 = cfg.hdf5;
  rs.vtk = cfg.vtk;
  rs.csv = true;
  rs.meshes.push_back({"ramp", false});
  RunRecorder recorder(rs);

  io::CsvSeries traj(out_dir / "trajectory.csv");
  for (const auto& [name, unit] :
       std::vector<std::pair<std::string, std::string>>{{"x", "m"},
                                                        {"y", "m"},
                                                        {"z", "m"},
                                                        {"speed", "m/s"},
                                                        {"vx", "m/s"},
                                                        {"vz", "m/s"},
                                                        {"omega_y", "rad/s"},
                                                        {"omega", "rad/s"},
                                                        {"slip", "m/s"},
                                                        {"normal_force", "N"},
                                                        {"tangential_force", "N"},
                                                        {"kinetic_energy", "J"}})
    traj.add_series(name, unit);
  std::vector<double> px, pz, pv;  // for the plot

  RollingSummary sum;
  sum.theta = theta;
  sum.drop = contact0.z();
  sum.incline_path = s_release;
  sum.mu_r = pair.rolling_friction;
  sum.dt = dt;
  if (sum.mu_r > 0.0) {
    sum.analytic_distance = rolling_energy_distance(sum.drop, s_release, theta, sum.mu_r);
    sum.analytic_with_kink =
        rolling_distance_with_kink(sum.drop, s_release, theta, sum.mu_r, 1.0 + pair.restitution);
  }

  Progress progress(cfg.max_duration, quiet);
  recorder.record(solver);
  double next_row = 0.0, rest_time = 0.0;
  bool passed_foot = false;
  const double half_width = 0.5 * cfg.ramp.width;
  while (true) {
    const auto& s = solver.state();
    const dem::Vec3 x = s.position[0], v = s.velocity[0], w = s.angular_velocity[0];
    const double speed = v.norm();
    sum.max_speed = std::max(sum.max_speed, speed);
    if (!passed_foot && x.x() >= 0.0) {
      passed_foot = true;
      sum.speed_at_foot = speed;
    }
    if (sum.probe_speed == 0.0 && x.x() >= kFlatProbeRadii * r) {
      sum.probe_x = x.x();
      sum.probe_speed = speed;
    }
    if (solver.time() >= next_row - 1e-12) {
      next_row += cfg.series_interval;
      const dem::Vec3 n = x.x() < 0.0 ? n_incline : dem::Vec3::UnitZ();
      const dem::Vec3 f = -solver.mesh_wrench(0).force;  // on the ball
      const double fn = f.dot(n);
      // Slip: velocity of the ball's contact point along the surface (0 when rolling).
      const double slip = (v + w.cross(-r * n)).norm();
      const double ke = 0.5 * mass * v.squaredNorm() + 0.2 * mass * r * r * w.squaredNorm();
      const std::array<double, 12> row{
          x.x(), x.y(), x.z(), speed, v.x(), v.z(), w.y(), w.norm(), slip, fn, (f - fn * n).norm(),
          ke};
      traj.append_row(solver.time(), row);
      px.push_back(x.x() * 1e3);
      pz.push_back(x.z() * 1e3);
      pv.push_back(speed * 1e3);
    }
    if (x.x() > cfg.ramp.flat_length || std::abs(x.y()) > half_width || x.z() < -r) {
      sum.status = "left_flat";
      break;
    }
    rest_time = (speed < cfg.rest_speed && w.norm() * r < cfg.rest_speed) ? rest_time + dt : 0.0;
    if (rest_time >= cfg.rest_hold) {
      sum.status = x.x() >= 0.0 ? "rest_on_flat" : "rest_on_incline";
      sum.distance = std::max(x.x(), 0.0);
      break;
    }
    if (solver.time() >= cfg.max_duration) {
      sum.status = "time_limit";
      break;
    }
    solver.step();
    recorder.record(solver);
    progress.update(solver.time(), solver.step_count());
  }
  progress.finish();
  traj.close();
  sum.wall_seconds = progress.elapsed();
  sum.time = solver.time();
  sum.final_x = solver.state().position[0].x();

  nlohmann::json j;
  j["scenario"] = "rolling";
  j["furrowsim_version"] = std::string(kVersionText);
  j["rolling_distance_mm"] = sum.distance ? nlohmann::json(*sum.distance * 1e3) : nullptr;
  j["status"] = sum.status;
  j["final_x_mm"] = sum.final_x * 1e3;
  j["time_s"] = sum.time;
  j["max_speed_mps"] = sum.max_speed;
  j["speed_at_foot_mps"] = sum.speed_at_foot;
  j["particles"] = 1;
  j["particle_scale"] = 1.0;
  j["ball_radius_mm"] = r * 1e3;
  j["shear_modulus_pa"] = solver.materials().material(ball_mat).shear_modulus;
  j["dt_s"] = dt;
  j["rayleigh_step_s"] = rayleigh;
  j["wall_time_s"] = sum.wall_seconds;
  j["threads"] = omp_get_max_threads();
  j["incline_angle_deg"] = theta * 180.0 / std::numbers::pi;
  j["drop_mm"] = sum.drop * 1e3;
  j["incline_path_mm"] = s_release * 1e3;
  j["rolling_friction"] = pair.rolling_friction;
  j["static_friction"] = pair.static_friction;
  j["restitution"] = pair.restitution;
  j["surface_energy_jm2"] =
      soil.contact.normal_model == dem::NormalModel::kJkr ? pair.surface_energy : 0.0;
  j["cohesion"] = soil.contact.normal_model == dem::NormalModel::kJkr ? "jkr" : "none";
  j["jkr_friction_load"] =
      soil.contact.jkr_friction_load == dem::JkrFrictionLoad::kNet ? "net" : "repulsive";
  j["rolling_model"] = std::string(to_string(soil.contact.rolling_model));
  j["analytic_distance_mm"] = sum.analytic_distance * 1e3;
  j["analytic_with_kink_mm"] = sum.analytic_with_kink * 1e3;
  j["probe_x_mm"] = sum.probe_x * 1e3;
  j["probe_speed_mps"] = sum.probe_speed;
  if (sum.distance) add_measurement(j, cfg.measured, *sum.distance * 1e3);
  sum.json = j.dump(2);

  if (cfg.plots && px.size() >= 2) {
    io::SvgPlot plot;
    plot.title = "Rolling on 65Mn: " + sum.status +
                 (sum.distance ? ", " + format_number(std::round(*sum.distance * 1e4) / 10) +
                                     " mm on the flat"
                               : std::string());
    plot.x_label = "x, from the foot of the incline (mm)";
    io::SvgSeries path{"ball centre", pz, "#1f77b4", px};
    io::SvgSeries surf{"rig surface (+R)", {}, "#7f7f7f", {}};
    surf.x = {-run * 1e3, 0.0, cfg.ramp.flat_length * 1e3};
    surf.y = {cfg.ramp.top_height * 1e3 + r * 1e3 / std::cos(theta), r * 1e3 / std::cos(theta),
              r * 1e3};
    io::SvgPanel p1{"height of the centre (mm)", {surf, path}};
    io::SvgPanel p2{"speed (mm/s)", {io::SvgSeries{"speed", pv, "#d62728", px}}};
    plot.panels = {p1, p2};
    io::write_plot(plot, out_dir / "path");
  }
  recorder.finish(solver, sum.json);
  return sum;
}

}  // namespace furrow::scenarios
