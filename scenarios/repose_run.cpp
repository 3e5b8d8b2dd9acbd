#include "scenarios/repose_run.h"

#include "scenarios/lab_bed.h"

#include "dem/particle_generation.h"
#include "dem/time_step.h"
#include "furrow_version.h"
#include "io/csv_series.h"
#include "io/plot_files.h"
#include "scenarios/material_set.h"
#include "scenarios/progress.h"
#include "scenarios/run_recorder.h"

#include <omp.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <sstream>

namespace furrow::scenarios {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kCatchDepth = 0.04;  // m: catch floor below the plate

[[noreturn]] void fail(const ReposeConfig& cfg, const std::string& key, const std::string& what) {
  throw ConfigError(cfg.source_path + ": " + key + ": " + what, cfg.source_path, 0, 0, key);
}

nlohmann::json flank_json(const FlankFit& f) {
  return {{"angle_deg", f.valid ? nlohmann::json(f.angle_deg) : nlohmann::json(nullptr)},
          {"slope", f.slope},
          {"intercept_m", f.intercept},
          {"r2", f.valid ? nlohmann::json(f.r2) : nlohmann::json(nullptr)},
          {"bins", f.points},
          {"x_from_mm", f.x_from * 1e3},
          {"x_to_mm", f.x_to * 1e3}};
}

// The fitted line over the profile, from the plate up to the pile height, in mm.
io::SvgSeries line_series(const FlankFit& f, double height, const std::string& label,
                          const std::string& color) {
  io::SvgSeries s{label, {}, color, {}};
  if (!f.valid || f.slope == 0.0) return s;
  for (const double z : {0.0, height}) {
    s.x.push_back((z - f.intercept) / f.slope * 1e3);
    s.y.push_back(z * 1e3);
  }
  return s;
}

}  // namespace

std::string ReposeSummary::to_text() const {
  std::ostringstream os;
  os << "repose: angle of repose " << profile.angle_deg << " deg (left " << profile.left.angle_deg
     << ", right " << profile.right.angle_deg << ", R^2 " << profile.left.r2 << " / "
     << profile.right.r2 << "; orthogonal slab " << profile_y.angle_deg << " deg)\n"
     << "  " << (standing_column ? "standing column" : "pile") << ", height "
     << profile.height * 1e3 << " mm, radius " << spread * 1e3 << " mm, " << status << " after "
     << time << " s; particles " << inserted << ": " << on_plate << " on the plate, " << fallen
     << " fallen off, " << carried << " carried by the tube\n"
     << "  dt " << dt << " s, " << wall_seconds << " s wall\n";
  return os.str();
}

ReposeSummary run_repose(const ReposeConfig& cfg, const std::filesystem::path& out_dir,
                         bool quiet) {
  const LabSoilSpec& soil = cfg.soil;
  dem::MaterialTable materials =
      make_material_table(soil.material_set, soil.contact.epsd_viscous_damping);
  const std::uint16_t clay = materials.index_of(soil.particle_material);
  const std::uint16_t tube_mat = materials.index_of(cfg.tube_material);
  const std::uint16_t plate_mat = materials.index_of(cfg.plate_material);
  const double rmax = soil.max_radius();

  // --- fill: random insertion into the tube's circumscribed box, kept inside the tube's
  // inner flats (make_tube: r cos(π/segments)), over a height that leaves the raining grains
  // a solid fraction of 0.3 so that the random insertion always succeeds.
  const double r_in = 0.5 * cfg.tube.inner_diameter * std::cos(kPi / cfg.tube.segments);
  std::vector<dem::SizeClass> classes;
  double per_volume = 0.0;  // Σ w_k / V_k: particles per unit solid volume
  for (std::size_t k = 0; k < soil.size_classes.size(); ++k) {
    const double r = soil.radius(k);
    classes.push_back({r, soil.size_classes[k].mass_fraction});
    per_volume += soil.size_classes[k].mass_fraction / (4.0 / 3.0 * kPi * r * r * r);
  }
  const double solid = kPi * r_in * r_in * cfg.fill_height * cfg.fill_packing;  // m³
  const double box_solid = solid * 4.0 / kPi;  // the box is (2 r_in)², the tube π r_in²
  const auto box_count = static_cast<std::size_t>(std::llround(box_solid * per_volume));
  const double box_height = box_solid / (0.3 * 4.0 * r_in * r_in);
  if (!(box_height + 2.0 * rmax < cfg.tube.height))
    fail(cfg, "fill.height_mm",
         "the loose fill (" + format_number(box_height * 1e3) +
             " mm at a solid fraction 0.3) does not fit in the tube; lower fill.height_mm or "
             "raise tube.height_mm");
  dem::ParticleState state;
  dem::InsertionSettings ins;
  ins.region_lo = dem::Vec3(-r_in, -r_in, 0.0);
  ins.region_hi = dem::Vec3(r_in, r_in, box_height + 2.0 * rmax);
  ins.density = materials.material(clay).density;
  ins.material = clay;
  ins.seed = soil.seed;
  try {
    dem::insert_random(state, classes, box_count, ins);
  } catch (const std::runtime_error& e) {
    fail(cfg, "fill.height_mm", e.what());
  }
  std::vector<std::uint32_t> keep;
  for (std::uint32_t i = 0; i < state.size(); ++i) {
    const double rho = std::hypot(state.position[i].x(), state.position[i].y());
    if (rho + state.radius[i] < r_in - 1e-4) keep.push_back(i);
  }
  state.permute(keep);

  // --- scene
  dem::SolverSettings st;
  const double half = 0.5 * cfg.plate_side + 0.05;
  double lift_distance = cfg.lift_distance.value_or(0.0);
  const double lift_reserve = cfg.lift_distance ? *cfg.lift_distance : box_height + 6.0 * rmax;
  st.domain.lo = dem::Vec3(-half, -half, -kCatchDepth);
  st.domain.hi = dem::Vec3(half, half, cfg.tube.height + lift_reserve + 0.02);
  std::vector<std::string> wall_names;
  st.walls = dem::box_walls(st.domain, plate_mat, true, &wall_names);
  for (std::string& n : wall_names) n = "catch_" + n;
  st.gravity = dem::Vec3(0, 0, -9.81);
  const double rayleigh = dem::rayleigh_time_step(state, materials);
  try {
    st.dt = dem::choose_time_step(0.0, soil.rayleigh_fraction, rayleigh);
  } catch (const std::invalid_argument& e) {
    fail(cfg, "time.rayleigh_fraction", e.what());
  }
  const double rmin = *std::min_element(state.radius.begin(), state.radius.end());
  st.skin = soil.skin_fraction * rmin;
  st.rolling = soil.contact.rolling_model;
  st.normal = soil.contact.normal_model;
  st.jkr_friction_load = soil.contact.jkr_friction_load;
  dem::MeshBodySettings plate;
  plate.name = "plate";
  const int cells = std::max(1, static_cast<int>(std::ceil(cfg.plate_side / cfg.plate_cell)));
  plate.mesh = std::make_shared<const dem::TriangleMesh>(
      make_grid_plate({cfg.plate_side, cfg.plate_side, cells, cells}));
  plate.material = plate_mat;
  dem::MeshBodySettings tube;
  tube.name = "tube";
  tube.mesh = std::make_shared<const dem::TriangleMesh>(make_tube(cfg.tube));
  tube.material = tube_mat;
  st.meshes = {plate, tube};
  const std::size_t tube_body = 1;
  // The fill without cohesion (fill.cohesion: false): rained in and settled by a Hertz–Mindlin
  // solver of its own, whose state the run's solver then takes over (contact histories start
  // afresh; the run's time, and its time series, start at the lift).
  const auto clock_start = std::chrono::steady_clock::now();
  const bool split = !cfg.fill_cohesion && st.normal == dem::NormalModel::kJkr;
  if (split) {
    dem::SolverSettings fs = st;
    fs.normal = dem::NormalModel::kHertz;
    dem::Solver fill(fs, materials, state);
    Progress fp(cfg.fill_settle, quiet);
    run_solver_until(fill, cfg.fill_settle, &fp);
    fp.finish();
    state = fill.state();
  }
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
  rs.wall_names = wall_names;
  rs.meshes = {{"plate", false}, {"tube", false}};
  rs.extra_columns = {{"tube_z", "m"}, {"rms_speed_on_plate", "m/s"}};
  RunRecorder recorder(rs);

  ReposeSummary sum;
  sum.inserted = solver.state().size();
  sum.dt = dt;
  const auto tube_z = [&] { return solver.meshes().pose(tube_body).position.z(); };
  // Where a grain is: on the plate (0), fallen over its edge to below its surface (1), or held
  // by the lifted tube (2: within 3 largest radii below its bottom rim or above it — a grain
  // stuck to the tube, or one hanging from such a grain; the lift leaves the rim at least 6
  // largest radii above the fill, so the pile itself is never counted here).
  const auto where = [&](std::size_t i) {
    const auto& s = solver.state();
    const double z = s.position[i].z();
    if (z > tube_z() - 3.0 * rmax && tube_z() > 0.0) return 2;
    if (z < -0.5 * s.radius[i]) return 1;
    return 0;
  };
  const auto rms_on_plate = [&] {
    const auto& s = solver.state();
    double v2 = 0.0;
    std::size_t n = 0;
    for (std::size_t i = 0; i < s.size(); ++i) {
      if (where(i) != 0) continue;
      v2 += s.velocity[i].squaredNorm();
      ++n;
    }
    return n ? std::sqrt(v2 / static_cast<double>(n)) : 0.0;
  };
  double rms = 0.0;
  const auto advance = [&](double until, Progress& progress) {
    while (solver.time() < until - 0.5 * dt) {
      solver.step();
      const std::array<double, 2> extra{tube_z(), rms};
      recorder.record(solver, extra);
      progress.update(solver.time(), solver.step_count());
    }
  };

  // Progress over the expected total (the lift distance is known only after the fill).
  const double expected =
      (split ? 0.0 : cfg.fill_settle) + lift_reserve / cfg.lift_speed + cfg.max_settle;
  Progress progress(expected, quiet);
  {
    const std::array<double, 2> extra{0.0, 0.0};
    recorder.record(solver, extra);
  }
  if (!split) advance(cfg.fill_settle, progress);
  {
    std::vector<double> tops;
    const auto& s = solver.state();
    for (std::size_t i = 0; i < s.size(); ++i) tops.push_back(s.position[i].z() + s.radius[i]);
    const auto k = static_cast<std::size_t>(0.99 * static_cast<double>(tops.size() - 1));
    std::nth_element(tops.begin(), tops.begin() + static_cast<std::ptrdiff_t>(k), tops.end());
    sum.fill_top = tops[k];
  }
  if (!cfg.lift_distance) lift_distance = sum.fill_top + 6.0 * rmax;
  sum.lift_distance = lift_distance;
  // Lift: the tube moves up at constant speed (its pose integrates the twist), then stops.
  {
    dem::Twist up;
    up.linear = dem::Vec3(0, 0, cfg.lift_speed);
    solver.set_mesh_state(tube_body, solver.meshes().pose(tube_body), up);
  }
  const double lift_end = solver.time() + lift_distance / cfg.lift_speed;
  advance(lift_end, progress);
  solver.set_mesh_state(tube_body, solver.meshes().pose(tube_body), dem::Twist{});
  // Rest: the rms speed of the grains on the plate below stop.rest_speed_mmps, checked every
  // 10 ms, at least 50 ms after the lift; or the time limit.
  sum.status = "time_limit";
  const double limit = lift_end + cfg.max_settle;
  double check = lift_end;
  while (solver.time() < limit - 0.5 * dt) {
    check = std::min(check + 0.01, limit);
    advance(check, progress);
    rms = rms_on_plate();
    if (solver.time() >= lift_end + 0.05 && rms < cfg.rest_speed) {
      sum.status = "rest";
      sum.rest_time = solver.time() - lift_end;
      break;
    }
  }
  progress.finish();
  sum.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - clock_start).count();
  sum.time = solver.time();
  sum.final_rms_speed = rms_on_plate();

  // --- classification and the profile
  const auto& s = solver.state();
  std::vector<double> px, py, pz, pr;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const dem::Vec3& x = s.position[i];
    sum.mass_inserted += s.mass[i];
    const int w = where(i);
    if (w == 2) {
      ++sum.carried;
      sum.mass_carried += s.mass[i];
    } else if (w == 1) {
      ++sum.fallen;
      sum.mass_fallen += s.mass[i];
      if (std::abs(x.x()) < 0.5 * cfg.plate_side && std::abs(x.y()) < 0.5 * cfg.plate_side)
        ++sum.fallen_inside_footprint;
    } else {
      ++sum.on_plate;
      sum.mass_on_plate += s.mass[i];
      px.push_back(x.x());
      py.push_back(x.y());
      pz.push_back(x.z());
      pr.push_back(s.radius[i]);
    }
  }
  PileProfileSettings ps;
  ps.slab_half_width = cfg.slab_half_width.value_or(2.0 * rmax);
  ps.bin_width = cfg.bin_width.value_or(0.5 * rmax);
  ps.fit_from = cfg.fit_from;
  ps.fit_to = cfg.fit_to;
  ps.toe_height = cfg.toe_height.value_or(3.0 * rmax);
  ps.below_plate_tolerance = rmax;
  if (!px.empty()) {
    sum.profile = extract_pile_profile(px, py, pz, pr, ps);
    sum.profile_y = extract_pile_profile(py, px, pz, pr, ps);
  } else {
    sum.profile.angle_deg = sum.profile_y.angle_deg = std::nan("");
  }
  // A fill that did not spread beyond the tube's footprint by more than one grain diameter is
  // a standing column, not a pile: its flank fit has no meaning, and the angle is reported null.
  double spread = 0.0;
  for (std::size_t i = 0; i < px.size(); ++i)
    spread = std::max(spread, std::hypot(px[i], py[i]) + pr[i]);
  sum.spread = spread;
  sum.standing_column = !px.empty() && spread <= r_in + 2.0 * rmax;
  if (sum.standing_column) sum.profile.angle_deg = std::nan("");
  const PileProfile& p = sum.profile;

  io::CsvSeries prof(out_dir / "profile.csv");
  prof.add_series("top_z", "m");
  for (std::size_t b = 0; b < p.bin_x.size(); ++b) {
    const std::array<double, 1> row{p.top_z[b]};
    prof.append_row(p.bin_x[b], row);  // first column: bin x (m), named time_s by CsvSeries
  }
  prof.close();

  const auto num = [](double v) {
    return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
  };
  nlohmann::json j;
  j["scenario"] = "repose";
  j["furrowsim_version"] = std::string(kVersionText);
  j["angle_of_repose_deg"] = num(p.angle_deg);
  j["left"] = flank_json(p.left);
  j["right"] = flank_json(p.right);
  j["angle_orthogonal_slab_deg"] = num(sum.profile_y.angle_deg);
  j["pile_height_mm"] = p.height * 1e3;
  j["pile_shape"] = px.empty() ? "none" : sum.standing_column ? "standing_column" : "pile";
  j["pile_radius_mm"] = sum.spread * 1e3;
  j["crest_x_mm"] = p.crest_x * 1e3;
  j["slab_particles"] = p.slab_particles;
  j["profile_settings"] = {{"slab_half_width_mm", ps.slab_half_width * 1e3},
                           {"bin_mm", ps.bin_width * 1e3},
                           {"fit_from", ps.fit_from},
                           {"fit_to", ps.fit_to},
                           {"toe_mm", ps.toe_height * 1e3}};
  j["status"] = sum.status;
  j["rest_time_after_lift_s"] = sum.rest_time;
  j["final_rms_speed_mps"] = sum.final_rms_speed;
  j["particles"] = sum.inserted;
  j["particles_on_plate"] = sum.on_plate;
  j["particles_fallen"] = sum.fallen;
  j["particles_carried_by_tube"] = sum.carried;
  j["mass_inserted_kg"] = sum.mass_inserted;
  j["mass_on_plate_kg"] = sum.mass_on_plate;
  j["mass_fallen_kg"] = sum.mass_fallen;
  j["mass_carried_kg"] = sum.mass_carried;
  j["particle_scale"] = soil.particle_scale;
  nlohmann::json sizes = nlohmann::json::array();
  for (std::size_t k = 0; k < soil.size_classes.size(); ++k)
    sizes.push_back({{"radius_mm", soil.radius(k) * 1e3},
                     {"mass_fraction", soil.size_classes[k].mass_fraction}});
  j["size_classes"] = sizes;
  j["shear_modulus_pa"] = solver.materials().material(clay).shear_modulus;
  j["dt_s"] = dt;
  j["rayleigh_step_s"] = rayleigh;
  j["wall_time_s"] = sum.wall_seconds;
  j["threads"] = omp_get_max_threads();
  j["time_s"] = sum.time;
  j["fill_height_mm"] = cfg.fill_height * 1e3;
  j["fill_top_mm"] = sum.fill_top * 1e3;
  j["fill_cohesion"] = cfg.fill_cohesion;
  j["lift_speed_mmps"] = cfg.lift_speed * 1e3;
  j["lift_distance_mm"] = sum.lift_distance * 1e3;
  j["cohesion"] = soil.contact.normal_model == dem::NormalModel::kJkr ? "jkr" : "none";
  j["jkr_friction_load"] =
      soil.contact.jkr_friction_load == dem::JkrFrictionLoad::kNet ? "net" : "repulsive";
  const dem::PairParams& cc = solver.materials().pair(clay, clay);
  j["clay_clay"] = {{"surface_energy_jm2", cc.surface_energy},
                    {"static_friction", cc.static_friction},
                    {"rolling_friction", cc.rolling_friction},
                    {"restitution", cc.restitution}};
  if (std::isfinite(p.angle_deg)) add_measurement(j, cfg.measured, p.angle_deg);
  sum.json = j.dump(2);

  if (cfg.plots && !px.empty()) {
    io::SvgSeries dots{
        "particles in the slab |y| < " + format_number(ps.slab_half_width * 1e3) + " mm",
        {},
        "#8c564b",
        {}};
    dots.line = false;
    dots.markers = true;
    for (std::size_t i = 0; i < px.size(); ++i)
      if (std::abs(py[i]) < ps.slab_half_width) {
        dots.x.push_back(px[i] * 1e3);
        dots.y.push_back(pz[i] * 1e3);
      }
    io::SvgSeries top{"profile (highest top per bin)", {}, "#7f7f7f", {}};
    for (std::size_t b = 0; b < p.bin_x.size(); ++b) {
      top.x.push_back(p.bin_x[b] * 1e3);
      top.y.push_back(p.top_z[b] * 1e3);
    }
    char buf[160];
    std::snprintf(buf, sizeof buf, "left fit %.1f deg (R2 %.3f)", p.left.angle_deg, p.left.r2);
    io::SvgSeries lf = line_series(p.left, p.height, buf, "#1f77b4");
    std::snprintf(buf, sizeof buf, "right fit %.1f deg (R2 %.3f)", p.right.angle_deg, p.right.r2);
    io::SvgSeries rf = line_series(p.right, p.height, buf, "#d62728");
    io::SvgPlot plot;
    std::snprintf(buf, sizeof buf, "Angle of repose %.2f deg (side view of the central slab)",
                  p.angle_deg);
    plot.title = buf;
    plot.x_label = "x (mm)";
    plot.width = 900;
    plot.panel_height = 420;
    io::SvgPanel panel{"z (mm)", {dots, top}};
    if (!lf.x.empty()) panel.series.push_back(lf);
    if (!rf.x.empty()) panel.series.push_back(rf);
    panel.reference_lines = {0.0};
    plot.panels = {panel};
    io::write_plot(plot, out_dir / "pile");
  }
  recorder.finish(solver, sum.json);
  return sum;
}

}  // namespace furrow::scenarios
