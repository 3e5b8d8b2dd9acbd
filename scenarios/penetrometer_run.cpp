#include "scenarios/penetrometer_run.h"

#include "dem/mesh_body.h"
#include "furrow_version.h"
#include "io/plot_files.h"
#include "scenarios/lab_bed.h"
#include "scenarios/material_set.h"
#include "scenarios/progress.h"
#include "scenarios/run_recorder.h"

#include <omp.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <memory>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace furrow::scenarios {

namespace fs = std::filesystem;

double cone_section_area(const ConePenetrometerSettings& cone, double tip_depth) {
  if (tip_depth <= 0.0) return 0.0;
  if (tip_depth >= cone.cone_height) {
    const double rs = 0.5 * cone.shaft_diameter;
    return std::numbers::pi * rs * rs;
  }
  const double r = 0.5 * cone.base_diameter * tip_depth / cone.cone_height;
  return std::numbers::pi * r * r;
}

double force_at_depth(const std::vector<double>& depth, const std::vector<double>& force, double d,
                      double window) {
  if (depth.size() != force.size())
    throw std::invalid_argument("force_at_depth: depth and force differ in length");
  if (!(window > 0.0)) throw std::invalid_argument("force_at_depth: window must be > 0");
  double sum = 0.0;
  std::size_t n = 0;
  for (std::size_t k = 0; k < depth.size(); ++k)
    if (depth[k] >= d - window && depth[k] <= d) {
      sum += force[k];
      ++n;
    }
  if (n == 0) {
    std::ostringstream os;
    os << "force_at_depth: no sample with a tip depth in [" << (d - window) * 1e3 << ", " << d * 1e3
       << "] mm";
    throw std::invalid_argument(os.str());
  }
  return sum / static_cast<double>(n);
}

std::vector<double> bin_by_depth(const std::vector<double>& depth, const std::vector<double>& force,
                                 double bin, double max_depth, std::vector<double>& centres) {
  if (depth.size() != force.size() || !(bin > 0.0))
    throw std::invalid_argument("bin_by_depth: lengths differ or bin <= 0");
  const auto bins = static_cast<std::size_t>(std::ceil(max_depth / bin - 1e-9));
  std::vector<double> sum(bins, 0.0);
  std::vector<std::size_t> n(bins, 0);
  for (std::size_t k = 0; k < depth.size(); ++k) {
    if (depth[k] < 0.0) continue;
    auto b = static_cast<std::size_t>(depth[k] / bin);
    if (b == bins && depth[k] <= max_depth) b = bins - 1;  // the final depth itself
    if (b >= bins) continue;
    sum[b] += force[k];
    ++n[b];
  }
  centres.resize(bins);
  std::vector<double> mean(bins);
  for (std::size_t b = 0; b < bins; ++b) {
    centres[b] = (static_cast<double>(b) + 0.5) * bin;
    mean[b] = n[b] ? sum[b] / static_cast<double>(n[b]) : std::numeric_limits<double>::quiet_NaN();
  }
  return mean;
}

double BondBreakZones::near_fraction() const {
  return near_bonds ? static_cast<double>(near_broken) / static_cast<double>(near_bonds) : 0.0;
}
double BondBreakZones::far_fraction() const {
  return far_bonds ? static_cast<double>(far_broken) / static_cast<double>(far_bonds) : 0.0;
}

BondBreakZones bond_break_zones(const dem::BondSet& bonds, const dem::ParticleState& s,
                                double axis_x, double axis_y, double split_radius) {
  BondBreakZones z;
  z.split_radius = split_radius;
  for (std::size_t k = 0; k < bonds.size(); ++k) {
    const dem::Vec3 c = 0.5 * (s.position[bonds.index_i(k)] + s.position[bonds.index_j(k)]);
    const bool near = std::hypot(c.x() - axis_x, c.y() - axis_y) < split_radius;
    const bool broken = !bonds.intact(k);
    (near ? z.near_bonds : z.far_bonds) += 1;
    if (broken) (near ? z.near_broken : z.far_broken) += 1;
  }
  return z;
}

std::string PenetrometerSummary::to_json() const {
  nlohmann::json j;
  j["scenario"] = "penetrometer";
  j["furrowsim_version"] = std::string(kVersionText);
  j["cone_pressure_kPa"] = cone_pressure_kPa;
  j["final_depth_mm"] = final_depth_mm;
  j["final_force_N"] = final_force_N;
  j["final_area_mm2"] = final_area_mm2;
  j["pressure_at_report_depth_kPa"] = report_pressure_kPa;
  j["report_depth_mm"] = report_depth_mm;
  j["report_force_N"] = report_force_N;
  j["report_area_mm2"] = report_area_mm2;
  j["peak_force_N"] = peak_force_N;
  j["force_window_mm"] = force_window_mm;
  j["particles"] = particles;
  j["particles_end"] = particles_end;
  j["particle_scale"] = particle_scale;
  j["min_radius_mm"] = min_radius_mm;
  j["max_radius_mm"] = max_radius_mm;
  j["shear_modulus_pa"] = shear_modulus_pa;
  j["solid_fraction"] = solid_fraction;
  j["tank_width_mm"] = tank_width_mm;
  j["tank_depth_mm"] = tank_depth_mm;
  j["bonds_formed"] = bonds_formed;
  j["bonds_broken"] = bonds_broken;
  j["bond_break_zones"] = {{"split_radius_mm", zones.split_radius * 1e3},
                           {"near_bonds", zones.near_bonds},
                           {"near_broken", zones.near_broken},
                           {"far_bonds", zones.far_bonds},
                           {"far_broken", zones.far_broken}};
  j["dt_s"] = dt_s;
  j["simulated_s"] = simulated_s;
  j["bed_wall_time_s"] = bed_wall_time_s;
  j["wall_time_s"] = wall_time_s;
  j["threads"] = threads;
  add_measurement(j, measured, cone_pressure_kPa);
  return j.dump(2);
}

std::string PenetrometerSummary::to_text() const {
  std::ostringstream os;
  os.precision(4);
  os << "penetrometer: " << particles << " particles (scale " << particle_scale << ", radii "
     << min_radius_mm << "-" << max_radius_mm << " mm, G " << shear_modulus_pa << " Pa), tank "
     << tank_width_mm << " x " << tank_width_mm << " x " << tank_depth_mm << " mm, dt " << dt_s
     << " s\n"
     << "  cone at " << final_depth_mm << " mm: F " << final_force_N << " N over A "
     << final_area_mm2 << " mm2 -> P " << cone_pressure_kPa << " kPa\n"
     << "  tip at " << report_depth_mm << " mm: F " << report_force_N << " N over A "
     << report_area_mm2 << " mm2 -> P " << report_pressure_kPa << " kPa\n"
     << "  bonds " << bonds_formed << " formed, " << bonds_broken << " broken (within "
     << zones.split_radius * 1e3 << " mm of the axis " << zones.near_broken << " of "
     << zones.near_bonds << ", beyond " << zones.far_broken << " of " << zones.far_bonds << ")\n"
     << "  " << measurement_line(measured, "cone_pressure_kPa", "kPa", cone_pressure_kPa) << "\n"
     << "  wall time " << format_duration(wall_time_s) << " (bed "
     << format_duration(bed_wall_time_s) << ") on " << threads << " thread(s)\n";
  return os.str();
}

PenetrometerSummary run_penetrometer(const PenetrometerConfig& cfg, const fs::path& out_dir,
                                     bool quiet) {
  const auto t0 = std::chrono::steady_clock::now();
  PenetrometerSummary sum;
  sum.threads = omp_get_max_threads();
  sum.measured = cfg.measured;
  const PenetrometerCone& cone = cfg.cone;
  const BoxBedSpec box = cfg.box();

  LabBed bed = prepare_box_bed(cfg.soil, box, cfg.source_path, "tank", quiet);
  sum.bed_wall_time_s = bed.wall_seconds;
  sum.solid_fraction = bed.solid_fraction;

  dem::MaterialTable materials =
      make_material_table(cfg.soil.material_set, cfg.soil.contact.epsd_viscous_damping);
  dem::MeshBodySettings m;
  m.name = "cone";
  m.mesh = std::make_shared<const dem::TriangleMesh>(make_cone_penetrometer(cone.geometry));
  m.material = materials.index_of(cone.material);
  m.pose.position = {0.0, 0.0, cone.start_gap};  // apex on the tank's axis, above the surface
  const double travel = cone.start_gap + cone.final_depth;
  m.has_motion = true;
  m.motion.segments = {dem::MotionSegment{travel / cone.speed, dem::Vec3(0.0, 0.0, -cone.speed),
                                          dem::Vec3::Zero(), dem::Vec3::Zero()}};
  // The domain reaches above the shaft's top at the start, so the cone stays inside it.
  const double top = cone.start_gap + cone.geometry.cone_height + cone.geometry.shaft_length +
                     2.0 * cfg.soil.max_radius();
  std::vector<std::string> wall_names;
  dem::SolverSettings st =
      lab_bed_solver_settings(cfg.soil, box, materials, bed.state, top, {m}, wall_names);
  sum.dt_s = st.dt;
  sum.particles = bed.state.size();
  dem::Solver solver(std::move(st), std::move(materials), std::move(bed.state));
  const std::uint16_t clay = solver.materials().index_of(cfg.soil.particle_material);
  sum.shear_modulus_pa = solver.materials().material(clay).shear_modulus;
  if (const dem::BondSet* b = solver.bonds()) sum.bonds_formed = b->size();

  RecorderSettings rs;
  rs.directory = out_dir;
  rs.resolved_yaml = cfg.resolved_yaml;
  rs.seed = cfg.soil.seed;
  rs.snapshot_interval = cfg.output.snapshot_interval;
  rs.series_interval = cfg.output.series_interval;
  rs.hdf5 = cfg.output.hdf5;
  rs.vtk = cfg.output.vtk;
  rs.csv = cfg.output.csv;
  rs.wall_names = wall_names;
  rs.meshes.push_back({"cone", false});
  rs.bonds = solver.bonds() != nullptr;
  rs.extra_columns = {
      {"tip_depth", "m"}, {"cone_force_z", "N"}, {"section_area", "m^2"}, {"pressure", "Pa"}};
  RunRecorder recorder(rs);

  // Every step's tip depth and vertical force (the particles push the cone up: + resists).
  std::vector<double> depth, force;
  const auto steps = static_cast<std::size_t>(travel / solver.settings().dt) + 2;
  depth.reserve(steps);
  force.reserve(steps);
  std::vector<double> extra(4);
  auto sample = [&] {
    const double d = -solver.meshes().pose(0).position.z();
    const double f = solver.mesh_wrench(0).force.z();
    const double a = cone_section_area(cone.geometry, d);
    extra = {d, f, a, a > 0.0 ? f / a : 0.0};
    depth.push_back(d);
    force.push_back(f);
  };
  sample();
  recorder.record(solver, extra);
  const double t_end = travel / cone.speed;
  Progress progress(t_end, quiet);
  while (solver.time() < t_end - 0.5 * solver.settings().dt) {
    solver.step();
    sample();
    recorder.record(solver, extra);  // checks the solver's health at every series row
    if (solver.step_count() % 200 == 0) progress.update(solver.time(), solver.step_count());
  }
  progress.finish();
  sum.simulated_s = solver.time();

  // --- the readings
  const double final_depth = depth.back();  // the cone stops here (= final_depth to a step)
  sum.final_depth_mm = final_depth * 1e3;
  sum.force_window_mm = cone.force_window * 1e3;
  sum.final_force_N = force_at_depth(depth, force, final_depth, cone.force_window);
  const double a_final = cone_section_area(cone.geometry, final_depth);
  sum.final_area_mm2 = a_final * 1e6;
  sum.cone_pressure_kPa = sum.final_force_N / a_final * 1e-3;
  sum.report_depth_mm = cone.report_depth * 1e3;
  sum.report_force_N = force_at_depth(depth, force, cone.report_depth, cone.force_window);
  const double a_report = cone_section_area(cone.geometry, cone.report_depth);
  sum.report_area_mm2 = a_report * 1e6;
  sum.report_pressure_kPa = sum.report_force_N / a_report * 1e-3;

  std::vector<double> centres;
  const std::vector<double> binned =
      bin_by_depth(depth, force, cfg.output.depth_bin, final_depth, centres);
  sum.peak_force_N = 0.0;
  for (double f : binned)
    if (std::isfinite(f)) sum.peak_force_N = std::max(sum.peak_force_N, f);

  const dem::ParticleState& s = solver.state();
  sum.particle_scale = cfg.soil.particle_scale;
  sum.min_radius_mm = cfg.soil.min_radius() * 1e3;
  sum.max_radius_mm = cfg.soil.max_radius() * 1e3;
  sum.tank_width_mm = cfg.tank.width * 1e3;
  sum.tank_depth_mm = cfg.tank.depth * 1e3;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const dem::Vec3& x = s.position[i];
    if (x.allFinite() && x.x() >= box.lo[0] && x.x() <= box.hi[0] && x.y() >= box.lo[1] &&
        x.y() <= box.hi[1] && x.z() >= box.lo[2])
      ++sum.particles_end;
  }
  if (const dem::BondSet* b = solver.bonds()) {
    sum.bonds_broken = b->broken_count();
    // Near: within one largest particle diameter of the cone's base radius.
    sum.zones = bond_break_zones(*b, s, 0.0, 0.0,
                                 0.5 * cone.geometry.base_diameter + 2.0 * cfg.soil.max_radius());
  }

  {
    std::ofstream f(out_dir / "force_depth.csv");
    f << "# cone penetrometer: vertical force on the cone, mean over tip-depth bins of "
      << cfg.output.depth_bin * 1e3
      << " mm; area = the cone's cross-section level with the surface\n"
         "tip_depth_mm,force_N,area_mm2,pressure_kPa\n";
    for (std::size_t k = 0; k < centres.size(); ++k) {
      const double a = cone_section_area(cone.geometry, centres[k]);
      f << centres[k] * 1e3 << ',' << binned[k] << ',' << a * 1e6 << ',' << binned[k] / a * 1e-3
        << '\n';
    }
  }
  if (cfg.output.plots) {
    std::vector<double> x_mm(centres.size()), pressure(centres.size());
    for (std::size_t k = 0; k < centres.size(); ++k) {
      x_mm[k] = centres[k] * 1e3;
      // Near the tip the section tends to zero and F/A to noise over nothing: from 5 mm on.
      pressure[k] = centres[k] >= 0.005
                        ? binned[k] / cone_section_area(cone.geometry, centres[k]) * 1e-3
                        : std::numeric_limits<double>::quiet_NaN();
    }
    io::SvgPlot fp;
    fp.title = "Cone penetrometer: vertical force on the cone";
    fp.x_label = "tip depth (mm)";
    fp.x = x_mm;
    fp.panels.push_back({"force (N)", {{"F", binned}}});
    io::write_plot(fp, out_dir / "force_depth");
    io::SvgPlot pp;
    pp.title = "Cone penetrometer: pressure F / A (A at the surface)";
    pp.x_label = "tip depth (mm)";
    pp.x = x_mm;
    io::SvgPanel panel{"pressure (kPa)", {{"P", pressure}}};
    if (cfg.measured) panel.reference_lines.push_back(cfg.measured->value);
    pp.panels.push_back(panel);
    io::write_plot(pp, out_dir / "pressure_depth");
  }
  sum.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  recorder.finish(solver, sum.to_json());
  return sum;
}

}  // namespace furrow::scenarios
