#include "scenarios/lab_bed.h"

#include "dem/time_step.h"
#include "scenarios/config_reader.h"
#include "scenarios/material_set.h"
#include "scenarios/settle_scene.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

namespace furrow::scenarios {

namespace {

double levelled_volume(const BoxBedSpec& b) {
  return (b.hi[0] - b.lo[0]) * (b.hi[1] - b.lo[1]) * (b.hi[2] - b.lo[2]);
}

// Random sequential insertion reaches a solid fraction of about 0.3; 0.25 leaves room.
constexpr double kInsertionFraction = 0.25;

}  // namespace

std::size_t box_bed_count(const LabSoilSpec& soil, const BoxBedSpec& box) {
  const double solid = levelled_volume(box) * box.overfill * box.packing;
  return static_cast<std::size_t>(
      std::ceil(solid / mean_particle_volume(soil.size_classes, soil.particle_scale)));
}

dem::ParticleState level_bed(const dem::ParticleState& s, double level, std::size_t& removed) {
  std::vector<std::uint32_t> keep;
  for (std::uint32_t i = 0; i < s.size(); ++i)
    if (s.position[i].z() + s.radius[i] <= level) keep.push_back(i);
  dem::ParticleState out = s;
  out.permute(keep);
  removed = s.size() - out.size();
  return out;
}

LabBed prepare_box_bed(const LabSoilSpec& soil, const BoxBedSpec& box,
                       const std::string& source_path, const std::string& key, bool quiet) {
  const auto t0 = std::chrono::steady_clock::now();
  LabBed bed;
  const std::size_t count = box_bed_count(soil, box);
  const double depth = box.hi[2] - box.lo[2];
  const double fill_height = depth * box.overfill * box.packing / kInsertionFraction;

  SettleConfig c = lab_settle_base(soil, source_path);
  c.normal_model = dem::NormalModel::kHertz;  // cohesionless: the bed packs under gravity
  c.bonds.reset();
  c.duration = box.settle_time;
  c.gravity = box.gravity;
  c.domain_min = box.lo;
  c.domain_max = {box.hi[0], box.hi[1], box.lo[2] + fill_height};
  c.periodic = {false, false, false};
  c.plane_walls = true;
  c.walls_material = box.walls_material;
  c.open_top = true;
  c.count = static_cast<std::int64_t>(count);
  c.insert_min = c.domain_min;
  c.insert_max = c.domain_max;
  if (!quiet)
    std::fprintf(
        stderr,
        "lab bed: %zu particles in %.0f x %.0f mm, levelled %.0f mm deep, settling %.3g s\n", count,
        (box.hi[0] - box.lo[0]) * 1e3, (box.hi[1] - box.lo[1]) * 1e3, depth * 1e3, box.settle_time);
  SettleScene scene = [&] {
    try {
      return build_settle_scene(c);
    } catch (const ConfigError& e) {
      throw ConfigError(source_path + ": " + key + ": the container cannot be filled (" + e.what() +
                            "); lower its packing or overfill, or raise "
                            "particles.particle_scale",
                        source_path, 0, 0, key);
    }
  }();
  bed.inserted = count;
  bed.dt = scene.solver.settings().dt;
  {
    Progress progress(box.settle_time, quiet);
    run_solver_until(scene.solver, box.settle_time, &progress);
    progress.finish();
  }
  dem::ParticleState levelled = level_bed(scene.solver.state(), box.hi[2], bed.removed);
  double solids = 0.0;
  for (double r : levelled.radius) solids += 4.0 / 3.0 * std::numbers::pi * r * r * r;
  bed.solid_fraction = solids / levelled_volume(box);
  if (bed.removed == 0)
    throw ConfigError(source_path + ": " + key +
                          ": the settled bed does not reach the levelling height (solid "
                          "fraction " +
                          format_number(bed.solid_fraction) + "); raise the overfill",
                      source_path, 0, 0, key);
  if (box.relax_time > 0.0) {
    // The same settings (walls, step, gravity) with the levelled particles.
    dem::Solver solver(scene.solver.settings(), scene.solver.materials(), std::move(levelled));
    run_solver_until(solver, box.relax_time);
    levelled = solver.state();
    bed.kinetic_energy = solver.kinetic_energy();
  } else {
    bed.kinetic_energy = scene.solver.kinetic_energy();
  }
  bed.state = std::move(levelled);
  bed.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!quiet)
    std::fprintf(stderr,
                 "lab bed: %zu particles after levelling (%zu removed), solid fraction %.3f, "
                 "prepared in %.0f s\n",
                 bed.state.size(), bed.removed, bed.solid_fraction, bed.wall_seconds);
  return bed;
}

dem::SolverSettings lab_bed_solver_settings(const LabSoilSpec& soil, const BoxBedSpec& box,
                                            const dem::MaterialTable& materials,
                                            const dem::ParticleState& bed, double top,
                                            std::vector<dem::MeshBodySettings> meshes,
                                            std::vector<std::string>& wall_names) {
  dem::SolverSettings st;
  st.domain.lo = {box.lo[0], box.lo[1], box.lo[2]};
  st.domain.hi = {box.hi[0], box.hi[1], top};
  st.domain.periodic = {false, false, false};
  wall_names.clear();
  st.walls = dem::box_walls(st.domain, materials.index_of(box.walls_material), true, &wall_names);
  st.gravity = {box.gravity[0], box.gravity[1], box.gravity[2]};
  st.meshes = std::move(meshes);
  st.rolling = soil.contact.rolling_model;
  st.normal = soil.contact.normal_model;
  st.jkr_friction_load = soil.contact.jkr_friction_load;
  double bond_step = std::numeric_limits<double>::infinity();
  if (soil.bonds) {
    st.bonds = make_bond_settings(soil.material_set, soil.bonds->disk_radius_ratio,
                                  soil.bonds->contact_radius_ratio);
    st.bond_formation_time = 0.0;  // at construction: between the particles that touch now
    st.base_contact_while_bonded = soil.bonds->base_contact_while_bonded;
    bond_step = dem::bond_time_step(bed, *st.bonds);
  }
  st.dt = dem::choose_time_step(0.0, soil.rayleigh_fraction,
                                dem::rayleigh_time_step(bed, materials), bond_step);
  const double rmin = *std::min_element(bed.radius.begin(), bed.radius.end());
  st.skin = soil.skin_fraction * rmin;
  return st;
}

void run_solver_until(dem::Solver& solver, double until, Progress* progress) {
  while (solver.time() < until - 0.5 * solver.settings().dt) {
    solver.step();
    if (solver.step_count() % 200 == 0) {
      (void)solver.check_health();  // throws InstabilityError with a diagnosis
      if (progress) progress->update(solver.time(), solver.step_count());
    }
  }
}

}  // namespace furrow::scenarios
