#include "scenarios/furrow_run.h"

#include "coupling/co_simulator.h"
#include "coupling/dem_soil.h"
#include "coupling/depth_statistics.h"
#include "coupling/furrow_profile.h"
#include "dem/mesh_mass_properties.h"
#include "dem/time_step.h"
#include "furrow_version.h"
#include "io/checkpoint_file.h"
#include "mbd/planter_row_unit.h"
#include "mbd/slope_gravity.h"
#include "scenarios/config_reader.h"
#include "scenarios/furrow_plots.h"
#include "scenarios/material_set.h"
#include "scenarios/progress.h"
#include "scenarios/run_recorder.h"
#include "scenarios/soil_bin.h"

#include <omp.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <numbers>
#include <optional>
#include <sstream>
#include <stdexcept>

namespace furrow::scenarios {

namespace fs = std::filesystem;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// The profile grid: y across the whole bin, z from the floor to 60 mm above the surface
// (ridges), both snapped to whole cells; x the steady region.
coupling::FurrowProfileSettings profile_settings(const FurrowConfig& cfg) {
  coupling::FurrowProfileSettings p;
  const double c = cfg.profile_cell;
  p.cell_size = c;
  p.x_min = cfg.steady_start;
  p.x_max = cfg.steady_end;
  const double half = c * std::floor(0.5 * cfg.bin.width / c);
  p.y_min = -half;
  p.y_max = half;
  p.z_min = -c * std::floor(cfg.bin.depth / c);
  p.z_max = c * std::ceil(0.06 / c);
  p.surface_z = 0.0;
  p.furrow_centre_y = 0.0;
  return p;
}

struct Track {  // in-memory series for statistics and plots, one row per series interval
  std::vector<double> time, travel, depth, draft, vertical, spring;

  template <class Self, class V>
  static void state_fields(Self& t, V& v) {
    v("time", t.time);
    v("travel", t.travel);
    v("depth", t.depth);
    v("draft", t.draft);
    v("vertical", t.vertical);
    v("spring", t.spring);
  }
};

constexpr const char* kCheckpointDir = "checkpoints";

// The first line where two configurations differ, for the refusal message.
std::string first_difference(const std::string& a, const std::string& b) {
  std::istringstream sa(a), sb(b);
  std::string la, lb;
  for (int line = 1;; ++line) {
    const bool ga = static_cast<bool>(std::getline(sa, la));
    const bool gb = static_cast<bool>(std::getline(sb, lb));
    if (!ga && !gb) return "";
    if (!ga || !gb || la != lb)
      return "line " + std::to_string(line) + ": checkpoint '" + (ga ? la : "") + "', this run '" +
             (gb ? lb : "") + "'";
  }
}

// The newest checkpoint in dir that reads back whole and belongs to this configuration;
// unreadable ones (a crash while writing leaves only a .tmp, but a damaged disk may not) are
// skipped with a note.
std::optional<io::Checkpoint> newest_checkpoint(const fs::path& dir, const FurrowConfig& cfg) {
  for (const fs::path& p : io::list_checkpoints(dir)) {
    io::Checkpoint cp;
    try {
      cp = io::read_checkpoint(p);
    } catch (const io::CheckpointError& e) {
      std::fprintf(stderr, "furrow: skipping %s\n", e.what());  // a warning, even when quiet
      continue;
    }
    if (cp.header.kind != "furrow" || cp.header.resolved_config != cfg.resolved_yaml)
      throw std::runtime_error(
          "checkpoint '" + p.string() + "' was written by another configuration (" +
          first_difference(cp.header.resolved_config, cfg.resolved_yaml) +
          "): resume with the scenario and --set options it was started with, or start anew");
    return cp;
  }
  return std::nullopt;
}

}  // namespace

std::string FurrowSummary::to_json() const {
  nlohmann::ordered_json j;
  j["scenario"] = "furrow";
  j["furrowsim_version"] = std::string(kVersionText);
  j["slope_deg"] = slope_deg;
  j["speed_kmh"] = speed_kmh;
  j["spring_precompression_mm"] = spring_precompression_mm;
  j["depth_samples"] = depth_samples;
  j["depth_mean_mm"] = depth_mean_mm;
  j["qualified_rate_pct"] = qualified_rate_pct;
  j["cv_pct"] = cv_pct;
  j["depth_min_mm"] = depth_min_mm;
  j["depth_max_mm"] = depth_max_mm;
  j["draft_mean_N"] = draft_mean_N;
  j["draft_std_N"] = draft_std_N;
  j["vertical_mean_N"] = vertical_mean_N;
  j["vertical_std_N"] = vertical_std_N;
  j["spring_force_mean_N"] = spring_force_mean_N;
  j["furrow_width_mm"] = furrow_width_mm;
  j["furrow_depth_mm"] = furrow_depth_mm;
  j["ridge_height_mm"] = ridge_height_mm;
  j["ridge_left_mm"] = ridge_left_mm;
  j["ridge_right_mm"] = ridge_right_mm;
  j["profile_note"] = profile_note;  // why there is no profile (NaN above), else ""
  j["interface_work_soil_J"] = interface_work_soil_J;
  j["interface_work_machine_J"] = interface_work_machine_J;
  j["interface_energy_error_J"] = interface_work_machine_J - interface_work_soil_J;
  j["particles"] = particles;
  j["undulation_removed"] = undulation_removed;
  j["pan_bonds"] = pan_bonds;
  j["bonds_formed"] = bonds_formed;
  j["bonds_broken"] = bonds_broken;
  j["dem_dt_s"] = dem_dt_s;
  j["dem_substeps"] = substeps;
  j["coupling_step_s"] = coupling_step_s;
  j["simulated_s"] = simulated_s;
  j["wall_time_s"] = wall_s;
  j["bed_wall_time_s"] = bed_wall_s;
  j["bed_from_cache"] = bed_from_cache;
  j["bed_file"] = bed_file;
  j["threads"] = threads;
  return j.dump(2);
}

std::string FurrowSummary::to_text() const {
  std::ostringstream os;
  os.precision(4);
  os << "furrow: slope " << slope_deg << " deg, " << speed_kmh << " km/h, pre-compression "
     << spring_precompression_mm << " mm; " << particles << " particles, DEM dt " << dem_dt_s
     << " s (" << substeps << " per coupling step of " << coupling_step_s << " s)\n"
     << "  depth over " << depth_samples << " samples: mean " << depth_mean_mm << " mm, qualified "
     << qualified_rate_pct << " %, CV " << cv_pct << " % (min " << depth_min_mm << ", max "
     << depth_max_mm << " mm)\n"
     << "  draft " << draft_mean_N << " ± " << draft_std_N << " N, vertical " << vertical_mean_N
     << " ± " << vertical_std_N << " N, spring " << spring_force_mean_N << " N\n"
     << "  furrow width " << furrow_width_mm << " mm, depth " << furrow_depth_mm << " mm, ridges "
     << ridge_left_mm << " / " << ridge_right_mm << " mm; bonds " << bonds_formed << " formed, "
     << bonds_broken << " broken\n"
     << "  interface work: soil " << interface_work_soil_J << " J, machine "
     << interface_work_machine_J << " J\n"
     << "  wall time " << format_duration(wall_s) << " (bed "
     << (bed_from_cache ? "read" : "prepared") << " in " << format_duration(bed_wall_s) << ") on "
     << threads << " thread(s)\n";
  return os.str();
}

FurrowSummary run_furrow(const FurrowConfig& cfg, const fs::path& out_dir, bool quiet,
                         bool resume) {
  FurrowSummary sum;
  sum.slope_deg = cfg.slope / kDeg;
  sum.speed_kmh = cfg.towing.speed * 3.6;
  sum.spring_precompression_mm = cfg.model.spring.precompression * 1e3;
  sum.coupling_step_s = cfg.coupling_step;
  sum.threads = omp_get_max_threads();

  PreparedBed bed = prepare_soil_bin(cfg, quiet);
  sum.bed_wall_s = bed.wall_seconds;
  sum.bed_from_cache = bed.from_cache;
  sum.bed_file = bed.file.string();
  // The field's undulation is cut into the (cached, flat) bed here, before anything reads
  // it; bonds form later, at the run's start, among the particles that remain.
  sum.undulation_removed = cut_undulation(bed.state, cfg.undulation);
  if (!quiet && sum.undulation_removed > 0)
    std::fprintf(stderr, "furrow: surface undulation removed %zu particles\n",
                 sum.undulation_removed);
  const auto t0 = std::chrono::steady_clock::now();

  // --- DEM side: the bin with the opener mesh, JKR and bonds as configured
  dem::MaterialTable materials = make_material_table(cfg.material_set, cfg.epsd_viscous_damping);
  std::vector<std::string> warnings;
  std::vector<dem::MeshBodySettings> meshes =
      build_mesh_bodies({cfg.opener}, materials, cfg.source_path, warnings);
  dem::MeshBodySettings& opener = meshes.at(0);
  {
    // The whole opener must start inside the bin: behind its tip it reaches back to min x.
    double rear = 0.0;
    for (const dem::Vec3& v : opener.mesh->vertices) rear = std::min(rear, v.x());
    if (cfg.start_x + rear < 0.0)
      throw ConfigError(cfg.source_path +
                            ": travel.start_mm = " + format_number(cfg.start_x * 1e3) +
                            ": the opener reaches " + format_number(-rear * 1e3) +
                            " mm behind its tip, so it would start through the bin's end wall; "
                            "allowed: start_mm >= " +
                            format_number(-rear * 1e3),
                        cfg.source_path, 0, 0, "travel.start_mm");
  }

  // --- machine: the opener's mass properties from its mesh, the tip on the mesh origin
  mbd::PlanterModel model = cfg.model;
  {
    const dem::MassProperties mp =
        dem::mesh_mass_properties(*opener.mesh, materials.material(opener.material).density);
    model.opener.mass = mp.mass;
    model.opener.com = model.tip + mp.centre_of_mass;
    model.opener.inertia = mp.inertia;
  }
  model.initial_angle = start_angle_for_clearance(model, cfg.start_clearance, cfg.source_path);
  mbd::PlanterSimSettings ms;
  ms.time_step = cfg.coupling_step;
  ms.gravity = mbd::bin_gravity(cfg.slope, cfg.gravity);
  ms.towing = cfg.towing;
  const double tip_x_in_frame = model.lower_frame_pin.x() -
                                model.lower_link.length * std::cos(model.initial_angle) +
                                model.tip.x();
  ms.start_x = cfg.start_x - tip_x_in_frame;
  mbd::PlanterRowUnit machine(model, ms);

  dem::Pose mount;  // mesh frame in the opener (shank) frame: same axes, origin on the tip
  mount.position = model.tip;
  opener.reference_point_body = -model.tip;  // torque about pin D, the opener frame origin
  {
    const mbd::Pose p = machine.opener_pose();
    opener.pose.position = p.position + p.orientation * mount.position;
    opener.pose.orientation = p.orientation;
  }

  dem::SolverSettings st;
  st.domain.lo = {0.0, -0.5 * cfg.bin.width, -cfg.bin.depth};
  st.domain.hi = {cfg.bin.length, 0.5 * cfg.bin.width, 0.15};
  st.domain.periodic = {false, cfg.bin.periodic_y, false};
  std::vector<std::string> wall_names;
  st.walls =
      dem::box_walls(st.domain, materials.index_of(cfg.bin.walls_material), true, &wall_names);
  st.gravity = ms.gravity;
  st.meshes = meshes;
  st.rolling = cfg.rolling_model;
  st.normal = cfg.normal_model;
  st.jkr_friction_load = cfg.jkr_friction_load;
  const double rayleigh = dem::rayleigh_time_step(bed.state, materials);
  double bond_step = std::numeric_limits<double>::infinity();
  if (cfg.bonds) {
    st.bonds = make_bond_settings(cfg.material_set, cfg.bonds->disk_radius_ratio,
                                  cfg.bonds->contact_radius_ratio);
    st.bond_formation_time = 0.0;
    st.base_contact_while_bonded = cfg.bonds->base_contact_while_bonded;
    bond_step = dem::bond_time_step(bed.state, *st.bonds);
  }
  double dt_stable = dem::choose_time_step(0.0, cfg.bin.rayleigh_fraction, rayleigh, bond_step);
  if (cfg.dem_dt > 0.0) {
    const double limit = dem::kMaxRayleighFraction * std::min(rayleigh, bond_step);
    if (cfg.dem_dt > limit) {
      const std::string what = "coupling.dem_dt_s = " + format_number(cfg.dem_dt) +
                               " s is above the stable limit " + format_number(limit) + " s (" +
                               format_number(dem::kMaxRayleighFraction * 100) + " % of the " +
                               (bond_step < rayleigh ? "bond" : "Rayleigh") + " step " +
                               format_number(std::min(rayleigh, bond_step)) + " s)";
      if (!cfg.allow_unstable_dem_dt)
        throw ConfigError(cfg.source_path + ": " + what +
                              "; allowed: dem_dt_s <= the limit, or 0 (automatic); "
                              "coupling.allow_unstable_dem_dt: true runs it anyway",
                          cfg.source_path, 0, 0, "coupling.dem_dt_s");
      std::fprintf(stderr,
                   "furrow: warning: %s; running it as coupling.allow_unstable_dem_dt "
                   "asks\n",
                   what.c_str());
    }
    dt_stable = cfg.dem_dt;
  }
  sum.substeps = static_cast<int>(std::ceil(cfg.coupling_step / dt_stable - 1e-9));
  st.dt = cfg.coupling_step / sum.substeps;
  sum.dem_dt_s = st.dt;
  const double rmin = *std::min_element(bed.state.radius.begin(), bed.state.radius.end());
  st.skin = cfg.skin_fraction * rmin;
  sum.particles = bed.state.size();

  // The undisturbed bed's cross-section: the reference count of a filled cell.
  coupling::FurrowProfileSettings ps = profile_settings(cfg);
  {
    coupling::FurrowProfileSettings p0 = ps;
    p0.reference_offset = 0.0;  // no furrow yet: every deep cell is a reference
    p0.reference_depth = std::min(p0.reference_depth, 0.5 * cfg.bin.depth);
    try {
      ps.reference_count = coupling::furrow_profile(bed.state.position, p0).reference_count;
    } catch (const std::exception&) {
      // A bed too coarse for the grid: the final profile reports why (profile_note).
    }
  }

  dem::Solver solver(std::move(st), std::move(materials), std::move(bed.state));
  // The plough pan strengthens the bonds just formed (at t = 0, in the constructor) below
  // its depth, before the first step can break any.
  if (dem::BondSet* bonds = solver.bonds()) {
    sum.pan_bonds = apply_plough_pan(*bonds, solver.state(), cfg.pan);
    if (!quiet && sum.pan_bonds > 0)
      std::fprintf(stderr, "furrow: plough pan: %zu bonds below %.0f mm strengthened x%g\n",
                   sum.pan_bonds, cfg.pan.depth * 1e3, cfg.pan.strength_factor);
  }
  coupling::DemSoil soil(solver, 0, mount);
  coupling::CoSimulator cosim(machine, soil);

  // --- outputs
  RecorderSettings rs;
  rs.directory = out_dir;
  rs.resolved_yaml = cfg.resolved_yaml;
  rs.seed = cfg.bin.seed;
  rs.snapshot_interval = cfg.output.snapshot_interval;
  rs.series_interval = cfg.output.series_interval;
  rs.hdf5 = cfg.output.hdf5;
  rs.vtk = cfg.output.vtk;
  rs.csv = cfg.output.csv;
  rs.wall_names = wall_names;
  rs.meshes.push_back({"opener", cfg.opener.triangle_forces});
  rs.bonds = solver.bonds() != nullptr;
  rs.extra_columns = {{"tip_x", "m"},
                      {"tip_z", "m"},
                      {"depth", "m"},
                      {"opener_x", "m"},
                      {"opener_y", "m"},
                      {"opener_z", "m"},
                      {"opener_qw", "1"},
                      {"opener_qx", "1"},
                      {"opener_qy", "1"},
                      {"opener_qz", "1"},
                      {"opener_vx", "m/s"},
                      {"opener_vy", "m/s"},
                      {"opener_vz", "m/s"},
                      {"opener_wx", "rad/s"},
                      {"opener_wy", "rad/s"},
                      {"opener_wz", "rad/s"},
                      {"soil_fx", "N"},
                      {"soil_fy", "N"},
                      {"soil_fz", "N"},
                      {"soil_tx", "N*m"},
                      {"soil_ty", "N*m"},
                      {"soil_tz", "N*m"},
                      {"draft", "N"},
                      {"vertical", "N"},
                      {"spring_force", "N"},
                      {"spring_compression", "m"},
                      {"towing_force", "N"},
                      {"linkage_angle", "rad"},
                      {"interface_work_soil", "J"},
                      {"interface_work_machine", "J"}};
  std::optional<io::Checkpoint> restart;
  if (resume) {
    if (fs::exists(out_dir / "summary.json"))
      throw std::runtime_error(out_dir.string() +
                               " holds a finished run (summary.json): nothing to resume");
    restart = newest_checkpoint(out_dir / kCheckpointDir, cfg);
    if (!quiet && !restart)
      std::fprintf(stderr, "furrow: no checkpoint in %s: starting from the beginning\n",
                   (out_dir / kCheckpointDir).string().c_str());
  }
  std::optional<RunRecorder> recorder_slot;
  if (restart)
    recorder_slot.emplace(rs, restart->state);
  else
    recorder_slot.emplace(rs);
  RunRecorder& recorder = *recorder_slot;

  Track track;
  std::vector<double> extra(rs.extra_columns.size());
  auto fill_extra = [&] {
    const mbd::Pose p = machine.opener_pose();
    const mbd::Twist v = machine.opener_twist();
    const Eigen::Vector3d tip = machine.tip_position();
    const mbd::Wrench& w = cosim.last_interval().mean;
    extra = {tip.x(),
             tip.z(),
             cfg.undulation.recorded_depth(tip.x(), tip.z()),
             p.position.x(),
             p.position.y(),
             p.position.z(),
             p.orientation.w(),
             p.orientation.x(),
             p.orientation.y(),
             p.orientation.z(),
             v.linear.x(),
             v.linear.y(),
             v.linear.z(),
             v.angular.x(),
             v.angular.y(),
             v.angular.z(),
             w.force.x(),
             w.force.y(),
             w.force.z(),
             w.torque.x(),
             w.torque.y(),
             w.torque.z(),
             -w.force.x(),
             w.force.z(),
             machine.spring_force(),
             machine.spring_compression(),
             machine.towing_force(),
             machine.linkage_angle(),
             cosim.energy().soil_side,
             cosim.energy().machine_side};
  };
  double next_row = 0.0;
  const double travel = cfg.steady_end - cfg.start_x;
  const double t_max = 1.5 * travel / cfg.towing.speed + cfg.towing.ramp_time + 0.2;
  Progress progress(travel / cfg.towing.speed + 0.5 * cfg.towing.ramp_time, quiet);

  // --- checkpoints: the coupled state (DEM, machine, coupling), the outputs' cursors and
  // this loop's own series, so a resumed run goes on bit for bit.
  const fs::path checkpoint_dir = out_dir / kCheckpointDir;
  double next_checkpoint = cfg.checkpoint.interval;
  auto wall_checkpoint = std::chrono::steady_clock::now();
  auto loop_fields = [&](auto& v) {
    v("next_row", next_row);
    v("next_checkpoint", next_checkpoint);
    auto t = v.nested("track");
    Track::state_fields(track, t);
  };
  auto write_checkpoint_to = [&](const fs::path& path) {
    io::Checkpoint cp;
    cp.header.code_version = std::string(kVersionText);
    cp.header.kind = "furrow";
    cp.header.resolved_config = cfg.resolved_yaml;
    cp.header.time = cosim.time();
    cp.header.step = cosim.steps();
    cosim.save_state(cp.state);
    recorder.save_state(cp.state);
    dem::ArchiveWriter w(cp.state, "run/");
    loop_fields(w);
    io::write_checkpoint(path, cp);
  };
  auto checkpoint_now = [&] {
    write_checkpoint_to(io::checkpoint_path(checkpoint_dir, cosim.steps()));
    const auto all = io::list_checkpoints(checkpoint_dir);  // newest first
    for (std::size_t k = static_cast<std::size_t>(cfg.checkpoint.keep); k < all.size(); ++k)
      fs::remove(all[k]);
  };

  if (restart) {
    cosim.restore_state(restart->state);
    const dem::ArchiveReader r(restart->state, "run/");
    loop_fields(r);
    fill_extra();
    if (!quiet)
      std::fprintf(stderr, "furrow: resumed at t = %.6g s (step %llu) from %s\n", cosim.time(),
                   static_cast<unsigned long long>(cosim.steps()),
                   io::list_checkpoints(checkpoint_dir).front().string().c_str());
  } else {
    fs::remove_all(checkpoint_dir);  // a fresh run: checkpoints of an earlier one are stale
    fill_extra();
    recorder.record(solver, extra);
  }
  // The hitch lowers the opener: the lower stop follows a tip height falling at
  // lowering_speed from the start clearance, until it reaches the model's own stop.
  const double phi_start = model.initial_angle;
  auto lower_stop_at = [&](double t) {
    const double clearance = cfg.start_clearance - cfg.lowering_speed * t;
    const double sn =
        (model.lower_frame_pin.z() + model.tip.z() - clearance) / model.lower_link.length;
    return sn >= 1.0 ? model.max_angle : std::max(phi_start, std::asin(std::max(-1.0, sn)));
  };
  machine.set_lower_stop(phi_start);
  // Until a recorded row lies past the steady region's end (rows are series_interval apart).
  while (track.travel.empty() || track.travel.back() < cfg.steady_end) {
    machine.set_lower_stop(lower_stop_at(cosim.time() + cosim.time_step()));
    if (cosim.time() > t_max) {
      std::ostringstream os;
      os << cfg.source_path << ": the opener tip reached x = " << machine.tip_position().x() * 1e3
         << " mm by t = " << cosim.time() << " s, short of the steady region's end "
         << cfg.steady_end * 1e3 << " mm (stuck in the soil, or a towing speed too low)";
      throw std::runtime_error(os.str());
    }
    Eigen::Vector3d tip;
    try {
      cosim.step();
      tip = machine.tip_position();
      if (!tip.allFinite() || machine.loop_closure_error() > 1e-3) {
        std::ostringstream os;
        os << "the planter model went unstable at t = " << cosim.time() << " s (tip "
           << tip.transpose() << " m, loop closure error " << machine.loop_closure_error()
           << " m); soil wrench " << cosim.last_interval().mean.force.transpose()
           << " N. Likely cause: a soil wrench the machine's step cannot carry (a DEM step or "
              "particle scale too coarse for the stiffness); remedy: a smaller "
              "bin.rayleigh_fraction or a finer bin.particle_scale";
        throw dem::InstabilityError(os.str());
      }
      fill_extra();
      recorder.record(solver, extra);
    } catch (const dem::InstabilityError&) {
      // The diagnosis goes up; the unstable state stays for inspection (never resumed).
      try {
        write_checkpoint_to(checkpoint_dir / "unstable.fck");
      } catch (const std::exception& e) {
        std::fprintf(stderr, "furrow: could not write the final checkpoint: %s\n", e.what());
      }
      throw;
    }
    if (cosim.time() + 1e-12 >= next_row) {
      next_row += cfg.output.series_interval;
      track.time.push_back(cosim.time());
      track.travel.push_back(tip.x());
      // Below the local surface: on an undulating field the ground beside the furrow.
      track.depth.push_back(cfg.undulation.recorded_depth(tip.x(), tip.z()));
      track.draft.push_back(-cosim.last_interval().mean.force.x());
      track.vertical.push_back(cosim.last_interval().mean.force.z());
      track.spring.push_back(machine.spring_force());
    }
    if (cosim.steps() % 50 == 0) progress.update(cosim.time(), cosim.steps());
    const bool by_time = cfg.checkpoint.interval > 0.0 && cosim.time() + 1e-12 >= next_checkpoint;
    const bool by_wall =
        cfg.checkpoint.wall_interval > 0.0 &&
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_checkpoint).count() >=
            cfg.checkpoint.wall_interval;
    if (by_time || by_wall) {
      while (cfg.checkpoint.interval > 0.0 && next_checkpoint <= cosim.time() + 1e-12)
        next_checkpoint += cfg.checkpoint.interval;
      checkpoint_now();
      wall_checkpoint = std::chrono::steady_clock::now();
    }
  }
  progress.finish();
  sum.simulated_s = cosim.time();

  // --- statistics over the steady region
  const coupling::DepthStatsSettings ds{cfg.target_depth, cfg.depth_tolerance};
  const std::vector<double> samples = coupling::sample_at_travel(
      track.travel, track.depth, cfg.steady_start, cfg.steady_end, cfg.sample_spacing);
  std::vector<double> sample_x(samples.size());  // where sample_at_travel took them
  for (std::size_t k = 0; k < samples.size(); ++k)
    sample_x[k] = cfg.steady_start + static_cast<double>(k) * cfg.sample_spacing;
  const coupling::DepthStats d = coupling::depth_statistics(samples, ds);
  sum.depth_samples = d.samples;
  sum.depth_mean_mm = d.mean * 1e3;
  sum.qualified_rate_pct = d.qualified_rate * 100;
  sum.cv_pct = d.cv * 100;
  sum.depth_min_mm = d.min * 1e3;
  sum.depth_max_mm = d.max * 1e3;
  const auto draft =
      coupling::series_statistics(track.travel, track.draft, cfg.steady_start, cfg.steady_end);
  const auto vertical =
      coupling::series_statistics(track.travel, track.vertical, cfg.steady_start, cfg.steady_end);
  const auto spring =
      coupling::series_statistics(track.travel, track.spring, cfg.steady_start, cfg.steady_end);
  sum.draft_mean_N = draft.mean;
  sum.draft_std_N = draft.std;
  sum.vertical_mean_N = vertical.mean;
  sum.vertical_std_N = vertical.std;
  sum.spring_force_mean_N = spring.mean;
  sum.interface_work_soil_J = cosim.energy().soil_side;
  sum.interface_work_machine_J = cosim.energy().machine_side;
  if (const dem::BondSet* b = solver.bonds()) {
    sum.bonds_formed = b->intact_count() + b->broken_count();
    sum.bonds_broken = b->broken_count();
  }

  // The cross-section once the opener has passed the whole steady region. A bed too coarse
  // for the grid (no undisturbed columns beside the furrow) gives no profile, not a failure.
  std::optional<coupling::FurrowProfile> profile;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  sum.furrow_width_mm = sum.furrow_depth_mm = sum.ridge_left_mm = sum.ridge_right_mm =
      sum.ridge_height_mm = nan;
  try {
    profile = coupling::furrow_profile(solver.state().position, ps);
    sum.furrow_width_mm = profile->width * 1e3;
    sum.furrow_depth_mm = profile->depth * 1e3;
    sum.ridge_left_mm = profile->left_ridge * 1e3;
    sum.ridge_right_mm = profile->right_ridge * 1e3;
    sum.ridge_height_mm = profile->mean_ridge * 1e3;
  } catch (const std::exception& e) {  // furrow_profile's invalid_argument / runtime_error
    sum.profile_note = e.what();
    if (!quiet) std::fprintf(stderr, "furrow: no cross-section profile: %s\n", e.what());
  }
  sum.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  {
    std::ofstream f(out_dir / "profile.csv");
    f << "# furrow cross-section over x in [" << ps.x_min << ", " << ps.x_max
      << "] m; surface height of the loose-particle boundary per column\ny_mm,surface_mm\n";
    if (profile)
      for (std::size_t k = 0; k < profile->y.size(); ++k)
        f << profile->y[k] * 1e3 << ',' << profile->surface[k] * 1e3 << '\n';
    std::ofstream g(out_dir / "depth_samples.csv");
    g << "travel_mm,depth_mm\n";
    for (std::size_t k = 0; k < samples.size(); ++k)
      g << sample_x[k] * 1e3 << ',' << samples[k] * 1e3 << '\n';
  }
  if (cfg.output.plots) {
    write_depth_plot(
        track.travel, track.depth, ds, out_dir / "depth.svg", sample_x, samples,
        "Opener tip depth along travel, slope " + format_number(sum.slope_deg) + " deg");
    write_force_plot(track.time, track.draft, track.vertical, track.spring, out_dir / "forces.svg");
    if (profile) {
      const ProfileCurve curve{"slope " + format_number(sum.slope_deg) + " deg", &*profile, ""};
      write_profile_plot(std::span<const ProfileCurve>(&curve, 1), out_dir / "profile.svg");
    }
  }
  recorder.finish(solver, sum.to_json());
  return sum;
}

}  // namespace furrow::scenarios
