#include "scenarios/soil_bin.h"

#include "dem/particle_generation.h"
#include "dem/time_step.h"
#include "furrow_version.h"
#include "io/hdf5_output.h"
#include "io/hdf5_snapshot_reader.h"
#include "mbd/slope_gravity.h"
#include "scenarios/config_reader.h"
#include "scenarios/material_set.h"
#include "scenarios/progress.h"
#include "scenarios/settle_scene.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <numbers>
#include <sstream>

namespace furrow::scenarios {

namespace fs = std::filesystem;

namespace {

constexpr int kBedFormat = 3;  // 2: levelled by particle tops; 3: looser insertion

std::uint64_t fnv1a(const std::string& s) {
  std::uint64_t h = 1469598103934665603ull;
  for (const unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

// Mean particle volume of the distribution (m³): mass fractions over equal densities.
// A copy of the particles that lie wholly below z = 0 (top z + r <= 0): nothing sticks out
// of the levelled surface, so an opener placed just above it touches nothing.
dem::ParticleState level(const dem::ParticleState& s, std::size_t& removed) {
  std::vector<std::uint32_t> keep;
  for (std::uint32_t i = 0; i < s.size(); ++i)
    if (s.position[i].z() + s.radius[i] <= 0.0) keep.push_back(i);
  dem::ParticleState out = s;
  out.permute(keep);
  removed = s.size() - out.size();
  return out;
}

SettleConfig preparation_config(const FurrowConfig& cfg, std::int64_t count, double top) {
  const SoilBinSpec& b = cfg.bin;
  SettleConfig s;
  s.seed = b.seed;
  s.material_set = cfg.material_set;
  s.duration = b.settle_time;
  s.rayleigh_fraction = b.rayleigh_fraction;
  const Eigen::Vector3d g = mbd::bin_gravity(cfg.slope, cfg.gravity);
  s.gravity = {g.x(), g.y(), g.z()};
  s.domain_min = {0.0, -0.5 * b.width, -b.depth};
  s.domain_max = {b.length, 0.5 * b.width, top};
  s.periodic = {false, b.periodic_y, false};
  s.plane_walls = true;
  s.walls_material = b.walls_material;
  s.open_top = true;
  s.particle_material = b.particle_material;
  s.count = count;
  s.radius_scale = b.particle_scale;
  s.size_classes = b.size_classes;
  s.insert_min = s.domain_min;
  s.insert_max = s.domain_max;
  s.rolling_model = cfg.rolling_model;
  s.epsd_viscous_damping = cfg.epsd_viscous_damping;
  s.normal_model = dem::NormalModel::kHertz;  // cohesionless: the bed packs under gravity
  s.skin_fraction = cfg.skin_fraction;
  s.source_path = cfg.source_path;
  return s;
}

void run_for(dem::Solver& solver, double until, Progress& progress) {
  while (solver.time() < until - 0.5 * solver.settings().dt) {
    solver.step();
    if (solver.step_count() % 200 == 0) {
      (void)solver.check_health();  // throws InstabilityError with a diagnosis
      progress.update(solver.time(), solver.step_count());
    }
  }
}

}  // namespace

std::string soil_bin_key(const FurrowConfig& cfg) {
  const SoilBinSpec& b = cfg.bin;
  YAML::Emitter e;
  e.SetDoublePrecision(17);
  e << YAML::BeginMap;
  e << YAML::Key << "bed_format" << YAML::Value << kBedFormat;
  e << YAML::Key << "slope_rad" << YAML::Value << cfg.slope;
  e << YAML::Key << "gravity_mps2" << YAML::Value << cfg.gravity;
  e << YAML::Key << "rolling_model" << YAML::Value << std::string(to_string(cfg.rolling_model));
  e << YAML::Key << "epsd_viscous_damping" << YAML::Value << cfg.epsd_viscous_damping;
  e << YAML::Key << "skin_fraction" << YAML::Value << cfg.skin_fraction;
  e << YAML::Key << "bin" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "length_m" << YAML::Value << b.length << YAML::Key << "width_m" << YAML::Value
    << b.width << YAML::Key << "depth_m" << YAML::Value << b.depth << YAML::Key << "periodic_y"
    << YAML::Value << b.periodic_y << YAML::Key << "particle_material" << YAML::Value
    << b.particle_material << YAML::Key << "walls_material" << YAML::Value << b.walls_material
    << YAML::Key << "particle_scale" << YAML::Value << b.particle_scale << YAML::Key << "settle_s"
    << YAML::Value << b.settle_time << YAML::Key << "relax_s" << YAML::Value << b.relax_time
    << YAML::Key << "packing" << YAML::Value << b.packing << YAML::Key << "overfill" << YAML::Value
    << b.overfill << YAML::Key << "rayleigh_fraction" << YAML::Value << b.rayleigh_fraction
    << YAML::Key << "seed" << YAML::Value << b.seed;
  e << YAML::Key << "size_classes" << YAML::Value << YAML::BeginSeq;
  for (const SizeClass& c : b.size_classes)
    e << YAML::Flow << YAML::BeginSeq << c.radius << c.mass_fraction << YAML::EndSeq;
  e << YAML::EndSeq << YAML::EndMap;
  // The parameters the cohesionless preparation uses: both materials and their pairs.
  e << YAML::Key << "materials" << YAML::Value << YAML::BeginSeq;
  for (const std::string& name : {b.particle_material, b.walls_material}) {
    const int k = cfg.material_set.index_of(name);
    const MaterialSpec& m = cfg.material_set.materials.at(static_cast<std::size_t>(k));
    e << YAML::Flow << YAML::BeginSeq << m.name << m.density << m.poisson << m.youngs_modulus
      << m.shear_modulus << YAML::EndSeq;
  }
  e << YAML::EndSeq << YAML::Key << "interactions" << YAML::Value << YAML::BeginSeq;
  for (const std::string& other : {b.particle_material, b.walls_material}) {
    const InteractionSpec* in = cfg.material_set.interaction(b.particle_material, other);
    e << YAML::Flow << YAML::BeginSeq << b.particle_material << other << in->static_friction
      << in->rolling_friction << in->restitution << YAML::EndSeq;
  }
  e << YAML::EndSeq << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

std::size_t cut_undulation(dem::ParticleState& state, const SurfaceUndulationSpec& u) {
  if (u.amplitude == 0.0) return 0;
  std::vector<std::uint32_t> keep;
  keep.reserve(state.size());
  for (std::uint32_t i = 0; i < state.size(); ++i)
    if (state.position[i].z() <= u.surface(state.position[i].x())) keep.push_back(i);
  const std::size_t removed = state.size() - keep.size();
  if (removed > 0) state.permute(keep);
  return removed;
}

std::size_t apply_plough_pan(dem::BondSet& bonds, const dem::ParticleState& state,
                             const PloughPanSpec& pan) {
  if (pan.strength_factor == 1.0) return 0;
  bonds.check_state_size(state, "apply_plough_pan");
  std::size_t n = 0;
  for (std::size_t k = 0; k < bonds.size(); ++k) {
    if (!bonds.intact(k)) continue;
    // z is never periodic, so the plain mean is the bond's midpoint height.
    const double z =
        0.5 * (state.position[bonds.index_i(k)].z() + state.position[bonds.index_j(k)].z());
    if (z < -pan.depth) {
      bonds.scale_strength(k, pan.strength_factor);
      ++n;
    }
  }
  return n;
}

PreparedBed prepare_soil_bin(const FurrowConfig& cfg, bool quiet) {
  const auto t0 = std::chrono::steady_clock::now();
  auto seconds = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  PreparedBed bed;
  bed.key = soil_bin_key(cfg);
  if (!cfg.bin.cache_dir.empty()) {
    char name[32];
    std::snprintf(name, sizeof name, "bed_%016llx.h5",
                  static_cast<unsigned long long>(fnv1a(bed.key)));
    bed.file = fs::path(cfg.bin.cache_dir) / name;
    std::error_code ec;
    if (fs::is_regular_file(bed.file, ec)) {
      try {
        if (io::read_hdf5_config(bed.file) == bed.key) {
          bed.state = io::read_hdf5_snapshot(bed.file, 0);
          bed.from_cache = true;
          bed.wall_seconds = seconds();
          if (!quiet)
            std::fprintf(stderr, "soil bin: %zu particles from the cache %s\n", bed.state.size(),
                         bed.file.c_str());
          return bed;
        }
        if (!quiet)
          std::fprintf(stderr, "soil bin: %s holds a different bed (hash collision); preparing\n",
                       bed.file.c_str());
      } catch (const std::runtime_error& e) {
        if (!quiet)
          std::fprintf(stderr, "soil bin: cached bed unreadable (%s); preparing it again\n",
                       e.what());
      }
    }
  }

  // Fill: enough particles for overfill × depth at the expected packing, inserted loosely
  // (random sequential insertion reaches ~0.3) into a box tall enough to hold them.
  const SoilBinSpec& b = cfg.bin;
  const double v_mean = mean_particle_volume(b.size_classes, b.particle_scale);
  const double solid = b.length * b.width * b.depth * b.overfill * b.packing;
  const auto count = static_cast<std::int64_t>(std::ceil(solid / v_mean));
  const double fill_height = b.depth * b.overfill * b.packing / 0.25;
  SettleConfig pc = preparation_config(cfg, count, -b.depth + fill_height);
  if (!quiet)
    std::fprintf(stderr,
                 "soil bin: preparing %lld particles in %.0f x %.0f x %.0f mm (slope %.1f deg), "
                 "settling %.3g s\n",
                 static_cast<long long>(count), b.length * 1e3, b.width * 1e3, b.depth * 1e3,
                 cfg.slope * 180.0 / std::numbers::pi, b.settle_time);
  SettleScene scene = [&] {
    try {
      return build_settle_scene(pc);
    } catch (const ConfigError& e) {
      throw ConfigError(cfg.source_path + ": bin: the bin cannot be filled (" + e.what() +
                            "); lower bin.overfill or bin.packing, or raise particle_scale",
                        cfg.source_path, 0, 0, "bin");
    }
  }();
  {
    Progress progress(b.settle_time, quiet);
    run_for(scene.solver, b.settle_time, progress);
    progress.finish();
  }
  dem::ParticleState levelled = level(scene.solver.state(), bed.removed);
  const double below = b.length * b.width * b.depth;
  double solids = 0.0;
  for (double r : levelled.radius) solids += 4.0 / 3.0 * std::numbers::pi * r * r * r;
  if (bed.removed == 0)
    throw ConfigError(cfg.source_path +
                          ": bin: the settled bed does not reach the levelling plane (solid "
                          "fraction " +
                          format_number(solids / below) + "); raise bin.overfill",
                      cfg.source_path, 0, 0, "bin.overfill");
  if (b.relax_time > 0.0) {
    // The same settings (walls, step, gravity) with the levelled particles.
    dem::Solver solver(scene.solver.settings(), scene.solver.materials(), std::move(levelled));
    Progress progress(b.relax_time, true);
    run_for(solver, b.relax_time, progress);
    levelled = solver.state();
    bed.kinetic_energy = solver.kinetic_energy();
  } else {
    bed.kinetic_energy = scene.solver.kinetic_energy();
  }
  bed.state = std::move(levelled);
  bed.wall_seconds = seconds();
  if (!quiet)
    std::fprintf(stderr,
                 "soil bin: %zu particles after levelling (%zu removed), solid fraction %.3f, "
                 "prepared in %.0f s\n",
                 bed.state.size(), bed.removed, solids / below, bed.wall_seconds);

  if (!bed.file.empty()) {
    fs::create_directories(bed.file.parent_path());
    const fs::path tmp = bed.file.string() + ".tmp";
    {
      io::Hdf5Output out(tmp, bed.key, std::string(kVersionText), b.seed);
      out.write_snapshot(0.0, bed.state);
      out.close();
    }
    fs::rename(tmp, bed.file);
  }
  return bed;
}

}  // namespace furrow::scenarios
