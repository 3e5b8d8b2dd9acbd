#include "scenarios/settle_scene.h"

#include "dem/particle_generation.h"
#include "dem/time_step.h"
#include "furrow_version.h"
#include "scenarios/material_set.h"
#include "scenarios/progress.h"
#include "scenarios/run_recorder.h"

#include <omp.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <limits>
#include <sstream>

namespace furrow::scenarios {

namespace {

dem::Vec3 vec(const std::array<double, 3>& a) { return {a[0], a[1], a[2]}; }

[[noreturn]] void fail(const SettleConfig& cfg, const std::string& key, const std::string& what) {
  throw ConfigError(cfg.source_path + ": " + key + ": " + what, cfg.source_path, 0, 0, key);
}

}  // namespace

SettleScene build_settle_scene(const SettleConfig& cfg,
                               std::vector<dem::MeshBodySettings> extra_meshes) {
  dem::MaterialTable materials = make_material_table(cfg.material_set, cfg.epsd_viscous_damping);
  const auto particle_mat = materials.index_of(cfg.particle_material);

  dem::Domain domain;
  domain.lo = vec(cfg.domain_min);
  domain.hi = vec(cfg.domain_max);
  domain.periodic = cfg.periodic;

  std::vector<dem::SizeClass> classes;
  for (std::size_t k = 0; k < cfg.size_classes.size(); ++k)
    classes.push_back({cfg.particle_radius(k), cfg.size_classes[k].mass_fraction});

  dem::ParticleState state;
  dem::InsertionSettings ins;
  ins.region_lo = vec(cfg.insert_min);
  ins.region_hi = vec(cfg.insert_max);
  ins.density = materials.material(particle_mat).density;
  ins.material = particle_mat;
  ins.velocity = vec(cfg.initial_velocity);
  ins.seed = cfg.seed;
  try {
    dem::insert_random(state, classes, static_cast<std::size_t>(cfg.count), ins);
  } catch (const std::runtime_error& e) {
    fail(cfg, "particles.count", std::to_string(cfg.count) + ": " + e.what());
  }

  const double rayleigh = dem::rayleigh_time_step(state, materials);
  dem::SolverSettings st;
  st.domain = domain;
  std::vector<std::string> names;
  if (cfg.plane_walls) {
    st.walls = dem::box_walls(domain, materials.index_of(cfg.walls_material), cfg.open_top, &names);
  }
  std::vector<std::string> warnings;
  st.meshes = build_mesh_bodies(cfg.meshes, materials, cfg.source_path, warnings);
  for (dem::MeshBodySettings& m : extra_meshes) st.meshes.push_back(std::move(m));
  st.gravity = vec(cfg.gravity);
  double bond_step = std::numeric_limits<double>::infinity();
  if (cfg.bonds) {
    st.bonds = make_bond_settings(cfg.material_set, cfg.bonds->disk_radius_ratio,
                                  cfg.bonds->contact_radius_ratio);
    st.bond_formation_time = cfg.bonds->form_at;
    st.base_contact_while_bonded = cfg.bonds->base_contact_while_bonded;
    bond_step = dem::bond_time_step(state, *st.bonds);
  }
  try {
    st.dt = dem::choose_time_step(cfg.dt.value_or(0.0), cfg.rayleigh_fraction, rayleigh, bond_step);
  } catch (const std::invalid_argument& e) {
    fail(cfg, cfg.dt ? "time.dt_s" : "time.rayleigh_fraction", e.what());
  }
  const double rmin = *std::min_element(state.radius.begin(), state.radius.end());
  st.skin = cfg.skin_fraction * rmin;
  st.rolling = cfg.rolling_model;
  st.normal = cfg.normal_model;
  st.jkr_friction_load = cfg.jkr_friction_load;
  return SettleScene{dem::Solver(std::move(st), std::move(materials), std::move(state)), rayleigh,
                     std::move(names), std::move(warnings)};
}

std::string SettleSummary::to_json() const {
  nlohmann::ordered_json j;
  j["scenario"] = "settle";
  j["furrowsim_version"] = std::string(kVersionText);
  j["particles"] = particles;
  j["dt_s"] = dt;
  j["rayleigh_step_s"] = rayleigh_step;
  j["steps"] = steps;
  j["wall_time_s"] = wall_seconds;
  j["particle_steps_per_s"] = particle_steps_per_second;
  j["threads"] = threads;
  j["neighbor_builds"] = neighbor_builds;
  j["kinetic_energy_J"] = kinetic_energy;
  j["mean_coordination"] = mean_coordination;
  j["floor_force_over_weight"] = floor_force_over_weight;
  j["bed_height_m"] = bed_height;
  nlohmann::ordered_json meshes = nlohmann::ordered_json::object();
  for (const auto& [name, share] : mesh_force_over_weight) meshes[name] = share;
  j["mesh_force_over_weight"] = meshes;
  j["mesh_candidate_builds"] = mesh_candidate_builds;
  j["cohesion"] = cohesion;
  j["bonds"] = {{"formed", bonds_formed}, {"intact", bonds_intact}, {"broken", bonds_broken}};
  j["warnings"] = warnings;
  return j.dump(2);
}

std::string SettleSummary::to_text() const {
  std::ostringstream os;
  os.precision(4);
  os << "settle: " << particles << " particles, dt " << dt << " s (" << dt / rayleigh_step * 100
     << " % of the Rayleigh step " << rayleigh_step << " s)\n"
     << "  steps " << steps << ", wall time " << format_duration(wall_seconds) << " ("
     << wall_seconds << " s), " << particle_steps_per_second << " particle-steps/s on " << threads
     << " thread(s), " << neighbor_builds << " neighbour builds\n"
     << "  final kinetic energy " << kinetic_energy << " J, mean coordination " << mean_coordination
     << ", bed height " << bed_height * 1000 << " mm, floor force / weight "
     << floor_force_over_weight << "\n";
  for (const auto& [name, share] : mesh_force_over_weight)
    os << "  mesh '" << name << "' carries " << share << " of the weight\n";
  if (bonds_formed > 0)
    os << "  bonds: " << bonds_formed << " formed, " << bonds_intact << " intact, " << bonds_broken
       << " broken\n";
  return os.str();
}

SettleSummary run_settle(const SettleConfig& cfg, const std::filesystem::path& out_dir,
                         bool quiet) {
  SettleScene scene = build_settle_scene(cfg);
  dem::Solver& solver = scene.solver;

  RecorderSettings rs;
  rs.directory = out_dir;
  rs.resolved_yaml = cfg.resolved_yaml;
  rs.seed = cfg.seed;
  rs.snapshot_interval = cfg.output.snapshot_interval;
  rs.series_interval = cfg.output.series_interval;
  rs.hdf5 = cfg.output.hdf5;
  rs.vtk = cfg.output.vtk;
  rs.csv = cfg.output.csv;
  rs.wall_names = scene.wall_names;
  for (std::size_t b = 0; b < cfg.meshes.size(); ++b)
    rs.meshes.push_back({cfg.meshes[b].name, cfg.meshes[b].triangle_forces});
  rs.bonds = solver.bonds() != nullptr;
  for (const std::string& w : scene.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
  RunRecorder recorder(rs);

  const auto steps =
      static_cast<std::uint64_t>(std::ceil(cfg.duration / solver.settings().dt - 1e-9));
  Progress progress(cfg.duration, quiet);
  recorder.record(solver);
  for (std::uint64_t k = 0; k < steps; ++k) {
    solver.step();
    recorder.record(solver);
    progress.update(solver.time(), solver.step_count());
  }
  progress.finish();
  const double wall = progress.elapsed();

  SettleSummary sum;
  const auto& s = solver.state();
  sum.particles = s.size();
  sum.dt = solver.settings().dt;
  sum.rayleigh_step = scene.rayleigh_step;
  sum.steps = solver.step_count();
  sum.wall_seconds = wall;
  sum.particle_steps_per_second =
      wall > 0 ? static_cast<double>(sum.particles * sum.steps) / wall : 0;
  sum.threads = omp_get_max_threads();
  sum.neighbor_builds = solver.neighbor_builds();
  sum.kinetic_energy = solver.kinetic_energy();
  sum.mean_coordination =
      s.size() ? 2.0 * static_cast<double>(solver.contact_count()) / static_cast<double>(s.size())
               : 0;
  // Floor: the wall whose normal is along −gravity.
  const dem::Vec3 g = solver.settings().gravity;
  double weight = 0.0;
  for (double m : s.mass) weight += m * g.norm();
  for (std::size_t w = 0; w < solver.settings().walls.size(); ++w) {
    const auto& wall_plane = solver.settings().walls[w];
    if (g.norm() > 0 && wall_plane.normal.dot(-g.normalized()) > 0.999)
      sum.floor_force_over_weight = solver.wall_force(w).dot(g.normalized()) / weight;
  }
  for (std::size_t b = 0; b < solver.meshes().body_count(); ++b)
    sum.mesh_force_over_weight.emplace_back(
        solver.meshes().body(b).name,
        g.norm() > 0 ? solver.mesh_wrench(b).force.dot(g.normalized()) / weight : 0.0);
  sum.mesh_candidate_builds = solver.mesh_candidate_builds();
  sum.cohesion = cfg.normal_model == dem::NormalModel::kJkr ? "jkr" : "none";
  if (const dem::BondSet* b = solver.bonds()) {
    sum.bonds_formed = b->size();
    sum.bonds_intact = b->intact_count();
    sum.bonds_broken = b->broken_count();
  }
  sum.warnings = scene.warnings;
  std::vector<double> tops;
  tops.reserve(s.size());
  const double floor_z = cfg.domain_min[2];
  for (std::size_t i = 0; i < s.size(); ++i)
    tops.push_back(s.position[i].z() + s.radius[i] - floor_z);
  if (!tops.empty()) {
    const std::size_t k = static_cast<std::size_t>(0.99 * static_cast<double>(tops.size() - 1));
    std::nth_element(tops.begin(), tops.begin() + static_cast<std::ptrdiff_t>(k), tops.end());
    sum.bed_height = tops[k];
  }
  recorder.finish(solver, sum.to_json());
  return sum;
}

}  // namespace furrow::scenarios
