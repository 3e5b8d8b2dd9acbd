#include "scenarios/peer_settle_bed.h"

#include "dem/random.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <numeric>
#include <sstream>
#include <stdexcept>

namespace furrow::scenarios::peers {

Bed make_lattice(std::size_t n_atoms, std::uint64_t seed, LatticeInfo* info) {
  if (n_atoms == 0) throw std::invalid_argument("make_lattice: N must be > 0");
  const auto& radii = Workload::kRadii;
  const auto& w = Workload::kMassFraction;

  // Number fractions ∝ w / r³; counts as gen_lattice.py: round() for all classes but the
  // last (std::nearbyint rounds half to even, like Python's round), the rest to the last.
  std::array<double, 3> x{};
  double sum = 0.0;
  for (std::size_t k = 0; k < 3; ++k) {
    x[k] = w[k] / (radii[k] * radii[k] * radii[k]);
    sum += x[k];
  }
  std::array<std::size_t, 3> counts{};
  std::size_t assigned = 0;
  for (std::size_t k = 0; k + 1 < 3; ++k) {
    counts[k] = static_cast<std::size_t>(std::nearbyint(static_cast<double>(n_atoms) * x[k] / sum));
    assigned += counts[k];
  }
  if (assigned > n_atoms) throw std::invalid_argument("make_lattice: N too small for the classes");
  counts[2] = n_atoms - assigned;

  std::vector<double> r;
  r.reserve(n_atoms);
  for (std::size_t k = 0; k < 3; ++k) r.insert(r.end(), counts[k], radii[k]);
  dem::Random rng(seed);
  for (std::size_t k = r.size(); k > 1; --k) {  // Fisher–Yates
    const auto m = static_cast<std::size_t>(rng.below(k));
    std::swap(r[k - 1], r[m]);
  }

  const double s = Workload::kSpacingFactor * 2.0 * radii[0];
  const int n = std::max(1, static_cast<int>(std::nearbyint(std::sqrt(static_cast<double>(n_atoms) /
                                                                      Workload::kTargetLayers))));
  const double lx = n * s;
  const double dz = s / std::sqrt(2.0);
  const std::size_t per_layer = static_cast<std::size_t>(n) * static_cast<std::size_t>(n);
  const std::size_t n_layers = (n_atoms + per_layer - 1) / per_layer;
  const double z_top = s / 2 + static_cast<double>(n_layers - 1) * dz;
  const double zhi = z_top + 2 * s;

  Bed bed;
  bed.lo = Vec3::Zero();
  bed.hi = Vec3(lx, lx, zhi);
  bed.position.reserve(n_atoms);
  bed.radius = r;
  bed.density.assign(n_atoms, Workload::kClayDensity);
  std::size_t idx = 0;
  for (std::size_t k = 0; k < n_layers && idx < n_atoms; ++k) {
    const double off = 0.5 * s * static_cast<double>(k % 2);
    const double z = s / 2 + static_cast<double>(k) * dz;
    for (int j = 0; j < n && idx < n_atoms; ++j) {
      for (int i = 0; i < n && idx < n_atoms; ++i) {
        double px = (i + 0.5) * s + off;
        double py = (j + 0.5) * s + off;
        if (px >= lx) px -= lx;
        if (py >= lx) py -= lx;
        bed.position.emplace_back(px, py, z);
        ++idx;
      }
    }
  }
  if (info != nullptr) {
    info->n = n;
    info->layers = static_cast<int>(n_layers);
    info->spacing = s;
    info->length = lx;
    info->z_top = z_top;
    info->counts = counts;
  }
  return bed;
}

std::uint64_t settle_steps(double z_top) {
  const double v0 = Workload::kFallSpeed, g = Workload::kGravity;
  const double t_fall = (-v0 + std::sqrt(v0 * v0 + 2.0 * g * z_top)) / g;
  return static_cast<std::uint64_t>(std::ceil((t_fall + Workload::kSettleTail) / Workload::kDt));
}

namespace {

constexpr char kMagic[8] = {'F', 'R', 'W', 'B', 'E', 'D', '0', '1'};

template <class T>
void put(std::ofstream& f, const T& v) {
  f.write(reinterpret_cast<const char*>(&v), sizeof(T));
}
template <class T>
bool get(std::ifstream& f, T& v) {
  return static_cast<bool>(f.read(reinterpret_cast<char*>(&v), sizeof(T)));
}

}  // namespace

void write_bed_cache(const std::string& path, const Bed& bed, const CacheKey& key) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) throw std::runtime_error("cannot write the settle cache '" + tmp + "'");
    f.write(kMagic, sizeof kMagic);
    put(f, key.n);
    put(f, key.seed);
    put(f, key.dt);
    put(f, key.v0);
    put(f, key.ttail);
    put(f, key.rolling);
    for (int k = 0; k < 3; ++k) put(f, bed.lo[k]);
    for (int k = 0; k < 3; ++k) put(f, bed.hi[k]);
    for (std::size_t i = 0; i < bed.size(); ++i) {
      for (int k = 0; k < 3; ++k) put(f, bed.position[i][k]);
      put(f, bed.radius[i]);
      put(f, bed.density[i]);
    }
    if (!f) throw std::runtime_error("error writing the settle cache '" + tmp + "'");
  }
  // Rename so a reader never sees a half-written file.
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
    throw std::runtime_error("cannot rename '" + tmp + "' to '" + path + "'");
}

std::optional<Bed> read_bed_cache(const std::string& path, const CacheKey& key) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return std::nullopt;
  char magic[sizeof kMagic];
  if (!f.read(magic, sizeof magic) || std::memcmp(magic, kMagic, sizeof kMagic) != 0)
    return std::nullopt;
  CacheKey k;
  if (!get(f, k.n) || !get(f, k.seed) || !get(f, k.dt) || !get(f, k.v0) || !get(f, k.ttail) ||
      !get(f, k.rolling))
    return std::nullopt;
  if (k.n != key.n || k.seed != key.seed || k.dt != key.dt || k.v0 != key.v0 ||
      k.ttail != key.ttail || k.rolling != key.rolling)
    return std::nullopt;
  Bed bed;
  for (int d = 0; d < 3; ++d)
    if (!get(f, bed.lo[d])) return std::nullopt;
  for (int d = 0; d < 3; ++d)
    if (!get(f, bed.hi[d])) return std::nullopt;
  bed.position.resize(k.n);
  bed.radius.resize(k.n);
  bed.density.resize(k.n);
  for (std::size_t i = 0; i < k.n; ++i) {
    for (int d = 0; d < 3; ++d)
      if (!get(f, bed.position[i][d])) return std::nullopt;
    if (!get(f, bed.radius[i]) || !get(f, bed.density[i])) return std::nullopt;
  }
  return bed;
}

Bed read_lammps_data(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error("cannot open LAMMPS data file '" + path + "'");
  std::string line;
  std::getline(f, line);  // title
  std::size_t n_atoms = 0;
  bool have_n = false;
  Bed bed;
  int have_box = 0;
  bool in_atoms = false;
  while (std::getline(f, line)) {
    const auto hash = line.find('#');
    const std::string body = line.substr(0, hash);
    std::istringstream is(body);
    std::vector<std::string> tok;
    for (std::string t; is >> t;) tok.push_back(t);
    if (tok.empty()) continue;
    if (tok.size() >= 2 && tok[1] == "atoms") {
      n_atoms = std::stoull(tok[0]);
      have_n = true;
    } else if (tok.size() >= 4 && (tok[2] == "xlo" || tok[2] == "ylo" || tok[2] == "zlo") &&
               tok[3].size() == 3 && tok[3][0] == tok[2][0] && tok[3].substr(1) == "hi") {
      const int d = tok[2][0] - 'x';
      bed.lo[d] = std::stod(tok[0]);
      bed.hi[d] = std::stod(tok[1]);
      ++have_box;
    } else if (tok[0] == "Atoms") {
      in_atoms = true;
      break;
    }
  }
  if (!have_n || have_box != 3 || !in_atoms)
    throw std::runtime_error("'" + path + "' is not a LAMMPS data file with an atom count, a " +
                             "box and an Atoms section");
  struct Row {
    long long id;
    double d, rho;
    Vec3 x;
  };
  std::vector<Row> rows;
  rows.reserve(n_atoms);
  while (rows.size() < n_atoms && std::getline(f, line)) {
    std::istringstream is(line);
    Row r{};
    int type = 0;
    if (!(is >> r.id)) continue;  // blank line after "Atoms"
    if (!(is >> type >> r.d >> r.rho >> r.x[0] >> r.x[1] >> r.x[2]))
      throw std::runtime_error("'" + path + "': bad Atoms line (expected 'atom-ID atom-type " +
                               "diameter density x y z'): " + line);
    rows.push_back(r);
  }
  if (rows.size() != n_atoms) {
    std::ostringstream os;
    os << "'" << path << "': " << rows.size() << " Atoms lines, header says " << n_atoms;
    throw std::runtime_error(os.str());
  }
  std::sort(rows.begin(), rows.end(), [](const Row& a, const Row& b) { return a.id < b.id; });
  for (const Row& r : rows) {
    bed.position.push_back(r.x);
    bed.radius.push_back(0.5 * r.d);
    bed.density.push_back(r.rho);
  }
  return bed;
}

void write_lammps_data(const std::string& path, const Bed& bed, const std::string& title) {
  std::ofstream f(path);
  if (!f) throw std::runtime_error("cannot write '" + path + "'");
  f << title << "\n\n" << bed.size() << " atoms\n2 atom types\n\n";
  f << std::setprecision(10);
  f << bed.lo[0] << ' ' << bed.hi[0] << " xlo xhi\n";
  f << bed.lo[1] << ' ' << bed.hi[1] << " ylo yhi\n";
  f << bed.lo[2] << ' ' << bed.hi[2] << " zlo zhi\n\nAtoms\n\n";
  for (std::size_t i = 0; i < bed.size(); ++i) {
    f << i + 1 << " 1 " << std::setprecision(6) << 2.0 * bed.radius[i] << ' ' << bed.density[i]
      << ' ' << std::setprecision(10) << bed.position[i][0] << ' ' << bed.position[i][1] << ' '
      << bed.position[i][2] << '\n';
  }
  if (!f) throw std::runtime_error("error writing '" + path + "'");
}

dem::MaterialTable workload_materials(double surface_energy_pp, double surface_energy_pw) {
  dem::MaterialTable t;
  dem::Material clay;
  clay.name = "clay";
  clay.density = Workload::kClayDensity;
  clay.shear_modulus = Workload::kClayShear;
  clay.poisson = Workload::kClayPoisson;
  clay.youngs_modulus = 2.0 * clay.shear_modulus * (1.0 + clay.poisson);  // 2.8e7 Pa
  dem::Material steel;
  steel.name = "steel";
  steel.density = Workload::kSteelDensity;
  steel.shear_modulus = Workload::kSteelShear;
  steel.poisson = Workload::kSteelPoisson;
  steel.youngs_modulus = 2.0 * steel.shear_modulus * (1.0 + steel.poisson);  // 2.054e11 Pa
  const auto c = t.add(clay);
  const auto s = t.add(steel);
  t.set_interaction(
      c, c,
      {Workload::kFrictionPP, Workload::kRollingPP, Workload::kRestitutionPP, surface_energy_pp});
  t.set_interaction(
      c, s,
      {Workload::kFrictionPW, Workload::kRollingPW, Workload::kRestitutionPW, surface_energy_pw});
  t.finalize(0.0);  // η_r: type-C rolling only, unused by the standard model
  return t;
}

dem::ParticleState make_state(const Bed& bed, std::uint16_t material) {
  dem::ParticleState s;
  s.reserve(bed.size());
  for (std::size_t i = 0; i < bed.size(); ++i)
    s.add_sphere(bed.position[i], bed.radius[i], bed.density[i], material);
  return s;
}

}  // namespace furrow::scenarios::peers
