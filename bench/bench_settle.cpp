// furrowsim_bench: throughput of the DEM core on the peers' "settle" workload
// (shared/peers/RESULTS.md), so that furrowsim can be compared with LAMMPS and LIGGGHTS
// on the same machine. See docs/benchmarks.md.
//
//   1. bed: read --lammps-data (the peers' settled_N.data), or the settle cache, or build
//      the gen_lattice.py lattice and settle it (v_z = −2 m/s for t_fall + 0.2 s) and cache it;
//   2. bench: the bed at rest, --relax untimed steps (rebuild the contact history), then
//      --steps timed steps of Solver::step() (steady_clock around the loop only);
//   3. report one human line and one JSON line; optionally (--breakdown) the time per stage
//      of a step, from a replica of Solver::step built from the public dem/ API.
#include "scenarios/peer_settle_bed.h"

#include "dem/contact_law.h"
#include "dem/contact_register.h"
#include "dem/forces.h"
#include "dem/integrator.h"
#include "dem/solver.h"
#include "dem/time_step.h"
#include "furrow_version.h"

#include <omp.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <numbers>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace {

using furrow::dem::Vec3;
using furrow::scenarios::peers::Bed;
using furrow::scenarios::peers::Workload;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

struct Options {
  std::size_t n = 20000;
  int threads = 1;
  int settle_threads = 0;  // 0: all processors
  std::uint64_t steps = 2000;
  std::optional<std::uint64_t>
      relax;  // default: as the peers (500 at 20k, 200 at 100k, 100 at 300k)
  std::string settle_cache = "/tmp";
  bool use_cache = true;
  std::string lammps_data;
  std::string write_lammps_data;
  std::string write_lattice;
  std::uint64_t seed = 12345;
  furrow::dem::RollingModel rolling = furrow::dem::RollingModel::kStandard;
  bool jkr = false;    // --cohesion jkr: the study's surface energies on the settled bed
  bool bonds = false;  // --bonds: the study's bonds formed on the settled bed (Table 16)
  std::uint64_t compare_cohesion = 0;  // --compare-cohesion R: four compositions, R chunks
  std::uint64_t breakdown = 0;
  bool settle_only = false;
  std::uint64_t settle_steps = 0;  // > 0: stop the settle there (profiling; nothing cached)
};

const char* rolling_name(furrow::dem::RollingModel m) {
  switch (m) {
    case furrow::dem::RollingModel::kNone:
      return "none";
    case furrow::dem::RollingModel::kStandard:
      return "standard";
    case furrow::dem::RollingModel::kEpsd:
      return "epsd";
  }
  return "?";
}

void usage(std::ostream& os) {
  os << "usage: furrowsim_bench [options]\n"
        "  --n N                 particles (lattice of gen_lattice.py)           [20000]\n"
        "  --threads T           OpenMP threads of the timed run                  [1]\n"
        "  --steps S             timed steps                                      [2000]\n"
        "  --relax R             untimed steps before timing  [500 if N<=20000, 100 if N>=300000, "
        "else 200]\n"
        "  --settle-cache PATH   cache directory (file furrowsim_settled_N.bin) or file [/tmp]\n"
        "  --no-cache            settle afresh (the cache is still written)\n"
        "  --settle-threads T    OpenMP threads of the (untimed) settle  [all processors]\n"
        "  --lammps-data FILE    bench from a LAMMPS data file instead (the peers' "
        "settled_N.data)\n"
        "  --write-lammps-data F write the bed used as a LAMMPS data file (for the peers)\n"
        "  --write-lattice FILE  write the initial lattice as a LAMMPS data file and exit\n"
        "  --seed S              radius shuffle seed of the lattice                [12345]\n"
        "  --rolling M           none | standard | epsd                            [standard]\n"
        "  --cohesion C          none | jkr: JKR with the study's surface energies (6.52 J/m2 "
        "clay-clay, 2.798 clay-steel) on the settled bed                   [none]\n"
        "  --bonds               form the study's clay bonds (Table 16, lambda 1.1) between "
        "touching particles of the settled bed before the timed run\n"
        "  --compare-cohesion R  time base, jkr, bonds and jkr+bonds on the same bed in R "
        "interleaved chunks of 100 steps each, print the table and exit\n"
        "  --breakdown S         after the timed run, time the stages of S more steps [0]\n"
        "  --settle-only         stop after the settle (fills the cache)\n"
        "  --settle-steps K      profile the settle: stop after K of its steps, cache nothing, "
        "exit\n";
}

Options parse(int argc, char** argv) {
  Options o;
  auto need = [&](int& i) -> std::string {
    if (i + 1 >= argc) {
      std::cerr << "furrowsim_bench: " << argv[i] << " needs a value\n";
      std::exit(2);
    }
    return argv[++i];
  };
  auto to_u = [](const std::string& flag, const std::string& v) -> std::uint64_t {
    try {
      std::size_t pos = 0;
      const unsigned long long x = std::stoull(v, &pos);
      if (pos != v.size() || v.front() == '-') throw std::invalid_argument(v);
      return x;
    } catch (const std::exception&) {
      std::cerr << "furrowsim_bench: " << flag << " expects a non-negative integer, got '" << v
                << "'\n";
      std::exit(2);
    }
  };
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--n")
      o.n = to_u(a, need(i));
    else if (a == "--threads")
      o.threads = static_cast<int>(to_u(a, need(i)));
    else if (a == "--settle-threads")
      o.settle_threads = static_cast<int>(to_u(a, need(i)));
    else if (a == "--steps")
      o.steps = to_u(a, need(i));
    else if (a == "--relax")
      o.relax = to_u(a, need(i));
    else if (a == "--settle-cache")
      o.settle_cache = need(i);
    else if (a == "--no-cache")
      o.use_cache = false;
    else if (a == "--lammps-data")
      o.lammps_data = need(i);
    else if (a == "--write-lammps-data")
      o.write_lammps_data = need(i);
    else if (a == "--write-lattice")
      o.write_lattice = need(i);
    else if (a == "--seed")
      o.seed = to_u(a, need(i));
    else if (a == "--breakdown")
      o.breakdown = to_u(a, need(i));
    else if (a == "--settle-only")
      o.settle_only = true;
    else if (a == "--settle-steps")
      o.settle_steps = to_u(a, need(i));
    else if (a == "--rolling") {
      const std::string m = need(i);
      if (m == "none")
        o.rolling = furrow::dem::RollingModel::kNone;
      else if (m == "standard")
        o.rolling = furrow::dem::RollingModel::kStandard;
      else if (m == "epsd")
        o.rolling = furrow::dem::RollingModel::kEpsd;
      else {
        std::cerr << "furrowsim_bench: --rolling expects none, standard or epsd, got '" << m
                  << "'\n";
        std::exit(2);
      }
    } else if (a == "--cohesion") {
      const std::string m = need(i);
      if (m != "none" && m != "jkr") {
        std::cerr << "furrowsim_bench: --cohesion expects none or jkr, got '" << m << "'\n";
        std::exit(2);
      }
      o.jkr = m == "jkr";
    } else if (a == "--bonds") {
      o.bonds = true;
    } else if (a == "--compare-cohesion") {
      o.compare_cohesion = to_u(a, need(i));
    } else if (a == "--help" || a == "-h") {
      usage(std::cout);
      std::exit(0);
    } else {
      std::cerr << "furrowsim_bench: unknown option '" << a << "'\n";
      usage(std::cerr);
      std::exit(2);
    }
  }
  if (o.settle_steps > 0) o.use_cache = false;  // a truncated settle always runs
  if (o.n == 0 || o.threads < 1) {
    std::cerr << "furrowsim_bench: --n and --threads must be >= 1\n";
    std::exit(2);
  }
  return o;
}

std::uint64_t default_relax(std::size_t n) {
  if (n <= 20000) return 500;
  if (n >= 300000) return 100;
  return 200;
}

std::string cache_path(const Options& o) {
  struct stat st {};
  if (stat(o.settle_cache.c_str(), &st) == 0 && S_ISDIR(st.st_mode))
    return o.settle_cache + "/furrowsim_settled_" + std::to_string(o.n) + ".bin";
  return o.settle_cache;
}

std::string loadavg() {
  std::ifstream f("/proc/loadavg");
  std::string a, b, c;
  f >> a >> b >> c;
  return a + " " + b + " " + c;
}

long max_rss_kb() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return ru.ru_maxrss;  // KiB on Linux
}

// User + system CPU seconds of the whole process so far (all threads).
double cpu_seconds() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
}

long current_rss_kb() {
  std::ifstream f("/proc/self/statm");
  long size = 0, resident = 0;
  f >> size >> resident;
  return resident * (sysconf(_SC_PAGESIZE) / 1024);
}

furrow::dem::SolverSettings workload_settings(const Bed& bed, furrow::dem::RollingModel rolling) {
  furrow::dem::SolverSettings st;
  st.domain.lo = bed.lo;
  st.domain.hi = bed.hi;
  st.domain.periodic = {true, true, false};
  furrow::dem::Plane floor;
  floor.point = Vec3(0.0, 0.0, bed.lo[2]);
  floor.normal = Vec3::UnitZ();
  floor.material = 1;  // steel
  st.walls = {floor};
  st.gravity = Vec3(0.0, 0.0, -Workload::kGravity);
  st.dt = Workload::kDt;
  st.skin = Workload::kSkin;
  st.rolling = rolling;
  return st;
}

// The settled bed in stable-id order, positions wrapped into the box, and the box top
// shrunk to the bed as the peers do (change_box to z_max + 0.02, clean_data.py keeps
// at least the top surface + 0.01).
Bed extract_bed(const furrow::dem::Solver& solver) {
  const auto& s = solver.state();
  const auto& d = solver.settings().domain;
  const std::size_t n = s.size();
  std::vector<std::size_t> by_id(n);
  for (std::size_t i = 0; i < n; ++i) by_id[s.id[i]] = i;
  Bed bed;
  bed.lo = d.lo;
  bed.hi = d.hi;
  double zmax = bed.lo[2], ztop = bed.lo[2];
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = by_id[k];
    bed.position.push_back(d.wrap(s.position[i]));
    bed.radius.push_back(s.radius[i]);
    bed.density.push_back(s.mass[i] / (4.0 / 3.0 * std::numbers::pi * std::pow(s.radius[i], 3)));
    zmax = std::max(zmax, s.position[i][2]);
    ztop = std::max(ztop, s.position[i][2] + s.radius[i]);
  }
  bed.hi[2] = std::max(zmax + 0.02, ztop + 0.01);
  return bed;
}

Bed settle(const Options& o, const furrow::dem::MaterialTable& materials, double* wall_s,
           std::uint64_t* steps_out) {
  furrow::scenarios::peers::LatticeInfo info;
  Bed lattice = furrow::scenarios::peers::make_lattice(o.n, o.seed, &info);
  std::cerr << "lattice: N=" << o.n << " n=" << info.n << " L=" << info.length
            << " m layers=" << info.layers << " z_top=" << info.z_top
            << " m counts(r=5,3,2 mm)=" << info.counts[0] << "/" << info.counts[1] << "/"
            << info.counts[2] << "\n";
  auto state = furrow::scenarios::peers::make_state(lattice, 0);
  for (auto& v : state.velocity) v = Vec3(0.0, 0.0, -Workload::kFallSpeed);
  const std::uint64_t nset_full = furrow::scenarios::peers::settle_steps(info.z_top);
  const std::uint64_t nset = o.settle_steps > 0 ? std::min(o.settle_steps, nset_full) : nset_full;
  const int threads = o.settle_threads > 0 ? o.settle_threads : omp_get_num_procs();
  omp_set_num_threads(threads);
  std::cerr << "settle: " << nset << " steps of " << Workload::kDt << " s on " << threads
            << " threads (untimed; cached afterwards)\n";
  const auto t0 = Clock::now();
  furrow::dem::Solver solver(workload_settings(lattice, o.rolling), materials, std::move(state));
  for (std::uint64_t k = 1; k <= nset; ++k) {
    solver.step();
    if (k % 2000 == 0 || k == nset) {
      if (k == nset && nset < nset_full) break;  // truncated (profiling): skip the diagnostics
      solver.check_health();
      std::cerr << "  settle step " << k << "/" << nset << "  t=" << solver.time()
                << " s  KE/particle=" << solver.kinetic_energy() / static_cast<double>(o.n)
                << " J  builds=" << solver.neighbor_builds() << "  elapsed=" << seconds_since(t0)
                << " s\n";
    }
  }
  *wall_s = seconds_since(t0);
  *steps_out = nset;
  std::cerr << "settled: mean contacts/particle="
            << 2.0 * static_cast<double>(solver.contact_count()) / static_cast<double>(o.n) << "  "
            << static_cast<double>(o.n) * static_cast<double>(nset) / *wall_s
            << " particle-steps/s\n";
  return extract_bed(solver);
}

// Time per stage of a step, from a replica of Solver::step_with (solver.cpp) built from the
// public dem/ API. It starts from a copy of the state without contact history, so it first
// runs `warm` untimed steps.
struct Breakdown {
  double kick_drift = 0, check = 0, rebuild = 0, forces = 0, kick = 0, total = 0;
  std::uint64_t steps = 0, rebuilds = 0;
};

// The register's settings as Solver's constructor fills them (fields set by name, so the
// replica follows dem/ when a field is added or dropped).
template <class RS>
RS register_settings(double skin, double min_radius, double max_radius) {
  RS rs{};
  rs.skin = skin;
  if constexpr (requires { rs.min_radius; }) rs.min_radius = min_radius;
  if constexpr (requires { rs.max_radius; }) rs.max_radius = max_radius;
  return rs;
}

template <class Law>
Breakdown run_breakdown(const furrow::dem::SolverSettings& st,
                        const furrow::dem::MaterialTable& materials, furrow::dem::ParticleState s,
                        std::uint64_t warm, std::uint64_t steps) {
  namespace d = furrow::dem;
  d::ContactRegister<typename Law::History> reg;
  d::MeshRegister<typename Law::History> mesh_reg;  // empty: the breakdown has no meshes
  const d::MeshScene meshes;
  const auto [lo, hi] = std::minmax_element(s.radius.begin(), s.radius.end());
  const auto rs = register_settings<d::RegisterSettings>(st.skin, *lo, *hi);
  const d::ForceSettings fs{st.gravity, st.dt};
  std::vector<d::Plane> walls = st.walls;
  reg.rebuild(s, st.domain, walls, rs);
  d::compute_forces<Law>(fs, materials, walls, meshes, st.domain, reg, mesh_reg, s);
  Breakdown b;
  for (std::uint64_t k = 0; k < warm + steps; ++k) {
    const bool timed = k >= warm;
    auto t = Clock::now();
    auto lap = [&](double& acc) {
      const auto now = Clock::now();
      if (timed) acc += std::chrono::duration<double>(now - t).count();
      t = now;
    };
    d::kick_drift(s, st.dt);
    for (d::Plane& w : walls) w.point += st.dt * w.velocity;
    lap(b.kick_drift);
    const bool due = reg.needs_rebuild(s, walls);
    lap(b.check);
    if (due) {
      reg.rebuild(s, st.domain, walls, rs);
      if (timed) ++b.rebuilds;
    }
    lap(b.rebuild);
    d::compute_forces<Law>(fs, materials, walls, meshes, st.domain, reg, mesh_reg, s);
    lap(b.forces);
    d::kick(s, st.dt);
    lap(b.kick);
  }
  b.steps = steps;
  b.total = b.kick_drift + b.check + b.rebuild + b.forces + b.kick;
  return b;
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = parse(argc, argv);
  namespace d = furrow::dem;
  const std::string load_start = loadavg();
  try {
    const d::MaterialTable materials = furrow::scenarios::peers::workload_materials();

    if (!o.write_lattice.empty()) {
      furrow::scenarios::peers::LatticeInfo info;
      const Bed lattice = furrow::scenarios::peers::make_lattice(o.n, o.seed, &info);
      furrow::scenarios::peers::write_lammps_data(o.write_lattice, lattice,
                                                  "furrowsim lattice N=" + std::to_string(o.n));
      std::cout << "lattice: N=" << o.n << " n=" << info.n << " L=" << info.length
                << " m layers=" << info.layers << " z_top=" << info.z_top
                << " m counts=" << info.counts[0] << "/" << info.counts[1] << "/" << info.counts[2]
                << " -> " << o.write_lattice << "\n";
      return 0;
    }

    // --- the bed -------------------------------------------------------------------------
    Bed bed;
    std::string source;
    double settle_wall = 0.0;
    std::uint64_t settle_nsteps = 0;
    if (!o.lammps_data.empty()) {
      bed = furrow::scenarios::peers::read_lammps_data(o.lammps_data);
      source = "lammps-data:" + o.lammps_data;
    } else {
      const std::string path = cache_path(o);
      const furrow::scenarios::peers::CacheKey key{o.n,
                                                   o.seed,
                                                   Workload::kDt,
                                                   Workload::kFallSpeed,
                                                   Workload::kSettleTail,
                                                   static_cast<std::uint64_t>(o.rolling)};
      std::optional<Bed> cached;
      if (o.use_cache) cached = furrow::scenarios::peers::read_bed_cache(path, key);
      if (cached) {
        bed = std::move(*cached);
        source = "cache:" + path;
        std::cerr << "bed: settled bed from the cache " << path << "\n";
      } else {
        bed = settle(o, materials, &settle_wall, &settle_nsteps);
        if (o.settle_steps > 0) {
          std::cout << "settle: " << settle_nsteps << " steps in " << settle_wall << " s, "
                    << static_cast<double>(o.n) * static_cast<double>(settle_nsteps) / settle_wall
                    << " particle-steps/s (truncated settle, nothing cached)\n";
          return 0;
        }
        furrow::scenarios::peers::write_bed_cache(path, bed, key);
        source = "settled:" + path;
        std::cerr << "bed: settled in " << settle_wall << " s, cached in " << path << "\n";
      }
    }
    if (!o.write_lammps_data.empty())
      furrow::scenarios::peers::write_lammps_data(
          o.write_lammps_data, bed, "furrowsim settled bed N=" + std::to_string(bed.size()));
    if (o.settle_only) return 0;
    const std::size_t n = bed.size();
    const std::uint64_t relax = o.relax.value_or(default_relax(n));

    // The time step is the workload's; check it against the stability limit all the same.
    auto state = furrow::scenarios::peers::make_state(bed, 0);
    d::choose_time_step(Workload::kDt, d::kDefaultRayleighFraction,
                        d::rayleigh_time_step(state, materials));

    // --- the bench -----------------------------------------------------------------------
    omp_set_num_threads(o.threads);
    // Cohesion and bonds act on the bed settled without them (the peers' bed): the relax
    // steps let it find its new rest before the timing starts.
    const d::MaterialTable cohesive_materials =
        furrow::scenarios::peers::workload_materials(6.52, 2.798);
    auto cohesive_settings = [&](bool jkr, bool bonds) {
      auto st = workload_settings(bed, o.rolling);
      if (jkr) st.normal = d::NormalModel::kJkr;
      if (bonds) {
        d::BondSettings b;
        b.material_count = cohesive_materials.size();
        b.pairs.assign(b.material_count * b.material_count, d::BondPairSettings{});
        d::BondPairSettings& cc = b.pairs[0];  // clay–clay, the study's Table 16
        cc.enabled = true;
        cc.normal_stiffness = 4.71e7;
        cc.shear_stiffness = 2.32e6;
        cc.normal_strength = 2.75e6;
        cc.shear_strength = 23080;
        st.bonds = b;
      }
      return st;
    };
    if (o.compare_cohesion > 0) {
      // The four compositions on the same bed, timed in interleaved chunks of 100 steps in
      // one process: slow drifts of the machine hit all four alike.
      const char* names[4] = {"base", "jkr", "bonds", "jkr+bonds"};
      std::vector<d::Solver> solvers;
      for (int v = 0; v < 4; ++v) {
        const bool jkr = v == 1 || v == 3, bonds = v >= 2;
        solvers.emplace_back(cohesive_settings(jkr, bonds), jkr ? cohesive_materials : materials,
                             state);
        for (std::uint64_t k = 0; k < relax; ++k) solvers.back().step();
      }
      double wall_v[4] = {0, 0, 0, 0};
      const std::uint64_t chunk = 100;
      for (std::uint64_t r = 0; r < o.compare_cohesion; ++r)
        for (int v = 0; v < 4; ++v) {
          const auto c0 = Clock::now();
          for (std::uint64_t k = 0; k < chunk; ++k) solvers[v].step();
          wall_v[v] += seconds_since(c0);
        }
      const double steps = static_cast<double>(chunk * o.compare_cohesion);
      const double nd = static_cast<double>(n);
      std::printf("cohesion cost, N=%zu threads=%d, %.0f timed steps each, interleaved:\n", n,
                  o.threads, steps);
      std::printf("%-10s %12s %7s %7s\n", "variant", "p-steps/s", "x base", "bonds");
      for (int v = 0; v < 4; ++v) {
        const auto* b = solvers[v].bonds();
        std::printf("%-10s %12.4g %7.2f %7zu\n", names[v], nd * steps / wall_v[v],
                    wall_v[v] / wall_v[0], b ? b->intact_count() : std::size_t{0});
      }
      std::printf(
          "{\"bench\":\"cohesion\",\"version\":\"%s\",\"n\":%zu,\"threads\":%d,"
          "\"steps\":%.0f,\"particle_steps_per_s\":{\"base\":%.6g,\"jkr\":%.6g,"
          "\"bonds\":%.6g,\"jkr_bonds\":%.6g},\"bonds\":%zu}\n",
          furrow::kGitVersion, n, o.threads, steps, nd * steps / wall_v[0], nd * steps / wall_v[1],
          nd * steps / wall_v[2], nd * steps / wall_v[3], solvers[2].bonds()->intact_count());
      return 0;
    }
    const auto settings = cohesive_settings(o.jkr, o.bonds);
    const d::MaterialTable& timed_materials = o.jkr ? cohesive_materials : materials;
    d::Solver solver(settings, timed_materials, std::move(state));
    auto t0 = Clock::now();
    for (std::uint64_t k = 0; k < relax; ++k) solver.step();
    const double relax_wall = seconds_since(t0);
    solver.check_health();
    const std::uint64_t builds0 = solver.neighbor_builds();

    const double cpu0 = cpu_seconds();
    t0 = Clock::now();
    for (std::uint64_t k = 0; k < o.steps; ++k) solver.step();
    const double wall = seconds_since(t0);
    // CPU time over wall × threads: well below 1 means the threads were not running all the
    // time (other jobs on the machine); OpenMP spin-waiting still counts as running.
    const double cpu_use = (cpu_seconds() - cpu0) / (wall * o.threads);

    solver.check_health();
    const std::uint64_t builds = solver.neighbor_builds() - builds0;
    const double nd = static_cast<double>(n);
    const double pss = nd * static_cast<double>(o.steps) / wall;
    const double contacts = 2.0 * static_cast<double>(solver.contact_count()) / nd;
    const double pairs = static_cast<double>(solver.neighbor_pair_count()) / nd;
    const double mem = static_cast<double>(solver.memory_bytes()) / nd;
    const long rss = max_rss_kb();
    const long rss_now = current_rss_kb();
    const double ke = solver.kinetic_energy() / nd;
    const std::string load_end = loadavg();

    std::printf(
        "furrowsim N=%zu threads=%d steps=%llu wall=%.3f s  %.4g particle-steps/s  builds=%llu  "
        "contacts/particle=%.3f  pairs/particle=%.3f  memory=%.0f B/particle  max_rss=%ld KiB "
        "(%.0f B/particle)  cohesion=%s bonds=%zu  cpu_use=%.2f  load=[%s]->[%s]\n",
        n, o.threads, static_cast<unsigned long long>(o.steps), wall, pss,
        static_cast<unsigned long long>(builds), contacts, pairs, mem, rss,
        1024.0 * static_cast<double>(rss) / nd, o.jkr ? "jkr" : "none",
        solver.bonds() ? solver.bonds()->intact_count() : std::size_t{0}, cpu_use,
        load_start.c_str(), load_end.c_str());
    std::printf(
        "{\"bench\":\"settle\",\"code\":\"furrowsim\",\"version\":\"%s\",\"n\":%zu,\"threads\":%d,"
        "\"timed_steps\":%llu,\"relax_steps\":%llu,\"wall_s\":%.6f,\"particle_steps_per_s\":%.6g,"
        "\"neighbor_builds\":%llu,\"mean_contacts_per_particle\":%.4f,"
        "\"neighbor_pairs_per_particle\":%.4f,\"memory_bytes_per_particle\":%.1f,"
        "\"max_rss_kib\":%ld,\"rss_now_kib\":%ld,\"max_rss_bytes_per_particle\":%.1f,"
        "\"relax_wall_s\":%.4f,\"settle_wall_s\":%.3f,\"settle_steps\":%llu,"
        "\"ke_per_particle_j\":%.4g,\"max_relative_overlap\":%.4g,\"rolling\":\"%s\","
        "\"cohesion\":\"%s\",\"bonds\":%zu,"
        "\"bed\":\"%s\",\"cpu_use\":%.3f,\"loadavg_start\":\"%s\",\"loadavg_end\":\"%s\"}\n",
        furrow::kGitVersion, n, o.threads, static_cast<unsigned long long>(o.steps),
        static_cast<unsigned long long>(relax), wall, pss, static_cast<unsigned long long>(builds),
        contacts, pairs, mem, rss, rss_now, 1024.0 * static_cast<double>(rss) / nd, relax_wall,
        settle_wall, static_cast<unsigned long long>(settle_nsteps), ke,
        solver.max_relative_overlap(), rolling_name(o.rolling), o.jkr ? "jkr" : "none",
        solver.bonds() ? solver.bonds()->intact_count() : std::size_t{0}, source.c_str(), cpu_use,
        load_start.c_str(), load_end.c_str());
    std::fflush(stdout);

    if (o.breakdown > 0 && (o.jkr || o.bonds)) {
      std::cerr << "furrowsim_bench: --breakdown times the Hertz-Mindlin stages only; run it "
                   "without --cohesion jkr / --bonds\n";
    } else if (o.breakdown > 0) {
      const std::uint64_t warm = std::min<std::uint64_t>(relax, 200);
      Breakdown b;
      switch (o.rolling) {
        case d::RollingModel::kNone:
          b = run_breakdown<d::HertzMindlinNoRolling>(settings, materials, solver.state(), warm,
                                                      o.breakdown);
          break;
        case d::RollingModel::kStandard:
          b = run_breakdown<d::HertzMindlinStandardRolling>(settings, materials, solver.state(),
                                                            warm, o.breakdown);
          break;
        case d::RollingModel::kEpsd:
          b = run_breakdown<d::HertzMindlinEpsdRolling>(settings, materials, solver.state(), warm,
                                                        o.breakdown);
          break;
      }
      const double per = 1e9 / (nd * static_cast<double>(b.steps));  // ns per particle-step
      std::printf(
          "breakdown N=%zu threads=%d steps=%llu (ns per particle-step): kick_drift %.1f  "
          "rebuild-check %.1f  rebuild %.1f (%llu builds)  forces %.1f  kick %.1f  total %.1f  "
          "(%.4g particle-steps/s)\n",
          n, o.threads, static_cast<unsigned long long>(b.steps), b.kick_drift * per, b.check * per,
          b.rebuild * per, static_cast<unsigned long long>(b.rebuilds), b.forces * per,
          b.kick * per, b.total * per, nd * static_cast<double>(b.steps) / b.total);
      std::printf(
          "{\"bench\":\"settle-breakdown\",\"n\":%zu,\"threads\":%d,\"steps\":%llu,"
          "\"ns_per_particle_step\":{\"kick_drift\":%.2f,\"rebuild_check\":%.2f,\"rebuild\":%.2f,"
          "\"forces\":%.2f,\"kick\":%.2f,\"total\":%.2f},\"rebuilds\":%llu}\n",
          n, o.threads, static_cast<unsigned long long>(b.steps), b.kick_drift * per, b.check * per,
          b.rebuild * per, b.forces * per, b.kick * per, b.total * per,
          static_cast<unsigned long long>(b.rebuilds));
    }
  } catch (const std::exception& e) {
    std::cerr << "furrowsim_bench: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
