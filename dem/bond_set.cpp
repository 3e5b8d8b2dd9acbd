#include "dem/bond_set.h"

#include "dem/cell_grid.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

namespace furrow::dem {

namespace {

std::string format(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

[[noreturn]] void bad_value(const std::string& key, double value, const std::string& allowed) {
  throw std::invalid_argument("bond settings: " + key + " = " + format(value) + ", must be " +
                              allowed);
}

std::string pair_key(std::size_t a, std::size_t b, const char* field) {
  return "pairs[" + std::to_string(a) + "," + std::to_string(b) + "]." + field;
}

}  // namespace

const BondPairSettings& BondSettings::pair(std::uint16_t a, std::uint16_t b) const {
  if (a >= material_count || b >= material_count)
    throw std::out_of_range("bond settings: material pair (" + std::to_string(a) + ", " +
                            std::to_string(b) + ") outside the " + std::to_string(material_count) +
                            " materials");
  return pairs[static_cast<std::size_t>(a) * material_count + b];
}

void BondSettings::validate() const {
  if (!(disk_radius_ratio > 0.0) || !std::isfinite(disk_radius_ratio))
    bad_value("disk_radius_ratio", disk_radius_ratio, "> 0 and finite");
  // Below 1 a pair in contact could be left unbonded; EDEM requires it too.
  if (!(contact_radius_ratio >= 1.0) || !std::isfinite(contact_radius_ratio))
    bad_value("contact_radius_ratio", contact_radius_ratio, ">= 1 and finite");
  const std::size_t n = material_count;
  if (pairs.size() != n * n)
    throw std::invalid_argument("bond settings: pairs has " + std::to_string(pairs.size()) +
                                " entries, must be material_count² = " + std::to_string(n * n));
  for (std::size_t a = 0; a < n; ++a) {
    for (std::size_t b = 0; b < n; ++b) {
      const BondPairSettings& p = pairs[a * n + b];
      if (!p.enabled) continue;
      auto positive_finite = [&](double v, const char* field) {
        if (!(v > 0.0) || !std::isfinite(v))
          bad_value(pair_key(a, b, field), v, "> 0 and finite for an enabled pair");
      };
      auto positive = [&](double v, const char* field) {
        if (!(v > 0.0))
          bad_value(pair_key(a, b, field), v, "> 0 for an enabled pair (inf: unbreakable)");
      };
      positive_finite(p.normal_stiffness, "normal_stiffness");
      positive_finite(p.shear_stiffness, "shear_stiffness");
      positive(p.normal_strength, "normal_strength");
      positive(p.shear_strength, "shear_strength");
      if (!(p.damping_ratio >= 0.0) || !std::isfinite(p.damping_ratio))
        bad_value(pair_key(a, b, "damping_ratio"), p.damping_ratio,
                  ">= 0 and finite for an enabled pair");
    }
  }
  // The table is per unordered pair; an asymmetric entry is an input error, not a choice.
  auto same = [](double x, double y) { return x == y || (std::isnan(x) && std::isnan(y)); };
  for (std::size_t a = 0; a < n; ++a) {
    for (std::size_t b = a + 1; b < n; ++b) {
      const BondPairSettings& p = pairs[a * n + b];
      const BondPairSettings& q = pairs[b * n + a];
      if (p.enabled != q.enabled || !same(p.normal_stiffness, q.normal_stiffness) ||
          !same(p.shear_stiffness, q.shear_stiffness) ||
          !same(p.normal_strength, q.normal_strength) ||
          !same(p.shear_strength, q.shear_strength) || !same(p.damping_ratio, q.damping_ratio))
        throw std::invalid_argument("bond settings: " + pair_key(a, b, "*") + " differs from " +
                                    pair_key(b, a, "*") + ", the table must be symmetric");
    }
  }
}

BondSet::BondSet(BondSettings settings) : settings_(std::move(settings)) { settings_.validate(); }

bool BondSet::ever_bonded(std::uint32_t i, std::uint32_t j) const {
  if (i >= particle_count_) return false;
  for (std::uint32_t m = incidence_start_[i]; m < incidence_start_[i + 1]; ++m) {
    const std::uint32_t k = incidence_[m];
    if ((i_[k] == i && j_[k] == j) || (i_[k] == j && j_[k] == i)) return true;
  }
  return false;
}

bool BondSet::bonded(std::uint32_t i, std::uint32_t j) const {
  if (i >= particle_count_) return false;
  for (std::uint32_t m = incidence_start_[i]; m < incidence_start_[i + 1]; ++m) {
    const std::uint32_t k = incidence_[m];
    if (state_[k] == kIntact && ((i_[k] == i && j_[k] == j) || (i_[k] == j && j_[k] == i)))
      return true;
  }
  return false;
}

void BondSet::rebuild_incidence(std::size_t particle_count) {
  particle_count_ = particle_count;
  incidence_start_.assign(particle_count + 1, 0);
  const std::size_t nb = size();
  for (std::size_t k = 0; k < nb; ++k) {
    ++incidence_start_[i_[k] + 1];
    ++incidence_start_[j_[k] + 1];
  }
  for (std::size_t p = 0; p < particle_count; ++p) incidence_start_[p + 1] += incidence_start_[p];
  incidence_.assign(2 * nb, 0);
  std::vector<std::uint32_t> fill(incidence_start_.begin(), incidence_start_.end() - 1);
  for (std::size_t k = 0; k < nb; ++k) {
    incidence_[fill[i_[k]]++] = static_cast<std::uint32_t>(k);
    incidence_[fill[j_[k]]++] = static_cast<std::uint32_t>(k);
  }
  // The fused force pass (forces.h): bonds are sorted by their smaller endpoint index
  // (sort_for_locality), so the bonds particle p owns are one contiguous range; the bonds
  // whose other end is p are listed, in increasing bond index, for p's gather.
  owner_start_.assign(particle_count + 1, 0);
  partner_start_.assign(particle_count + 1, 0);
  for (std::size_t k = 0; k < nb; ++k) {
    ++owner_start_[std::min(i_[k], j_[k]) + 1];
    ++partner_start_[std::max(i_[k], j_[k]) + 1];
  }
  for (std::size_t p = 0; p < particle_count; ++p) {
    owner_start_[p + 1] += owner_start_[p];
    partner_start_[p + 1] += partner_start_[p];
  }
  partner_bonds_.assign(nb, 0);
  {
    std::vector<std::uint32_t> pf(partner_start_.begin(), partner_start_.end() - 1);
    for (std::size_t k = 0; k < nb; ++k)
      partner_bonds_[pf[std::max(i_[k], j_[k])]++] = static_cast<std::uint32_t>(k);
  }
  // Each particle sums its bonds in the order of the partners' stable ids: the summation
  // order, and so every rounding, depends neither on the thread count nor on where the
  // bonds or the particles sit in memory.
  for (std::size_t p = 0; p < particle_count; ++p) {
    const auto partner_id = [&](std::uint32_t k) { return i_[k] == p ? id_j_[k] : id_i_[k]; };
    std::sort(incidence_.begin() + incidence_start_[p],
              incidence_.begin() + incidence_start_[p + 1],
              [&](std::uint32_t a, std::uint32_t b) { return partner_id(a) < partner_id(b); });
  }
}

void BondSet::sort_for_locality() {
  // Bonds in the memory order of their endpoints (particles are sorted by cell): the force
  // pass then walks the particle arrays nearly in order instead of jumping for every bond.
  const std::size_t nb = size();
  std::vector<std::uint32_t> perm(nb);
  for (std::size_t k = 0; k < nb; ++k) perm[k] = static_cast<std::uint32_t>(k);
  std::sort(perm.begin(), perm.end(), [&](std::uint32_t a, std::uint32_t b) {
    const auto ka = std::minmax(i_[a], j_[a]);
    const auto kb = std::minmax(i_[b], j_[b]);
    return ka < kb;
  });
  auto apply = [&](auto& v) {
    std::remove_reference_t<decltype(v)> out;
    out.reserve(v.size());
    for (std::uint32_t k : perm) out.push_back(v[k]);
    v.swap(out);
  };
  apply(i_);
  apply(j_);
  apply(id_i_);
  apply(id_j_);
  apply(params_);
  apply(created_at_);
  apply(history_);
  apply(state_);
  apply(broke_now_);
  apply(mode_);
  apply(force_);
  apply(torque_i_);
  apply(torque_j_);
}

std::size_t BondSet::create(const ParticleState& s, const Domain& d, double time) {
  const std::size_t n = s.size();
  if (n < particle_count_)
    throw std::invalid_argument("BondSet::create: the state has " + std::to_string(n) +
                                " particles but the bonds refer to " +
                                std::to_string(particle_count_));
  if (n > std::numeric_limits<std::uint32_t>::max())
    throw std::invalid_argument("BondSet::create: too many particles for 32-bit indices");
  for (std::size_t p = 0; p < n; ++p)
    if (s.material[p] >= settings_.material_count)
      throw std::invalid_argument("BondSet::create: particle id " + std::to_string(s.id[p]) +
                                  " has material " + std::to_string(s.material[p]) +
                                  " but bond settings cover " +
                                  std::to_string(settings_.material_count) + " materials");
  // Incidence lists of the current size, so that ever_bonded() sees appended particles.
  if (n != particle_count_) rebuild_incidence(n);
  if (n < 2) return 0;

  const double ratio = settings_.contact_radius_ratio;
  double r_max = 0.0;
  for (double r : s.radius) r_max = std::max(r_max, r);
  if (!(r_max > 0.0)) return 0;  // no particle reaches another
  // Cells no smaller than the longest reach, ratio·2 R_max: a neighbour is then at most one
  // cell away (per axis), and clamping out-of-domain particles into the edge cells keeps it so.
  CellGrid grid;
  grid.setup(d, ratio * 2.0 * r_max, std::max<std::size_t>(64, 8 * n));
  std::vector<Vec3> x(n);
  for (std::size_t p = 0; p < n; ++p) x[p] = d.wrap(s.position[p]);
  std::vector<std::uint32_t> order, cell_start;
  grid.bin(x, order, cell_start);
  const auto& dims = grid.dims();

  struct Candidate {
    std::uint32_t id_lo, id_hi, lo, hi;  // stable ids and current indices, id_lo < id_hi
  };
  std::vector<Candidate> found;
  for (std::size_t ii = 0; ii < n; ++ii) {
    const auto i = static_cast<std::uint32_t>(ii);
    const auto c = grid.coords(x[i]);
    int lo[3], hi[3];
    for (int k = 0; k < 3; ++k) {
      if (d.periodic[k] && dims[k] <= 3) {
        lo[k] = 0;  // the stencil spans the whole periodic axis: visit each cell once
        hi[k] = dims[k] - 1;
      } else if (d.periodic[k]) {
        lo[k] = c[k] - 1;
        hi[k] = c[k] + 1;
      } else {
        lo[k] = std::max(0, c[k] - 1);
        hi[k] = std::min(dims[k] - 1, c[k] + 1);
      }
    }
    for (int z = lo[2]; z <= hi[2]; ++z) {
      const int cz = (z + dims[2]) % dims[2];
      for (int y = lo[1]; y <= hi[1]; ++y) {
        const int cy = (y + dims[1]) % dims[1];
        for (int xc = lo[0]; xc <= hi[0]; ++xc) {
          const int cx = (xc + dims[0]) % dims[0];
          const std::uint32_t cell = grid.index(cx, cy, cz);
          for (std::uint32_t q = cell_start[cell]; q < cell_start[cell + 1]; ++q) {
            const std::uint32_t j = order[q];
            if (j <= i) continue;  // each unordered pair once
            const double cut = ratio * (s.radius[i] + s.radius[j]);
            if (d.minimum_image(x[i] - x[j]).squaredNorm() >= cut * cut) continue;
            if (!settings_.pair(s.material[i], s.material[j]).enabled) continue;
            if (ever_bonded(i, j)) continue;  // intact, or broken: never re-forms
            if (s.id[i] < s.id[j])
              found.push_back({s.id[i], s.id[j], i, j});
            else
              found.push_back({s.id[j], s.id[i], j, i});
          }
        }
      }
    }
  }
  // Bond order by stable ids: independent of the particle order at creation.
  std::sort(found.begin(), found.end(), [](const Candidate& a, const Candidate& b) {
    return a.id_lo != b.id_lo ? a.id_lo < b.id_lo : a.id_hi < b.id_hi;
  });

  const std::size_t total = size() + found.size();
  for (auto* v : {&i_, &j_, &id_i_, &id_j_}) v->reserve(total);
  for (const Candidate& f : found) {
    const BondPairSettings& ps = settings_.pair(s.material[f.lo], s.material[f.hi]);
    BondLaw::Params p;
    p.normal_stiffness = ps.normal_stiffness;
    p.shear_stiffness = ps.shear_stiffness;
    p.normal_strength = ps.normal_strength;
    p.shear_strength = ps.shear_strength;
    p.damping_ratio = ps.damping_ratio;
    p.radius = settings_.disk_radius_ratio * std::min(s.radius[f.lo], s.radius[f.hi]);
    i_.push_back(f.lo);
    j_.push_back(f.hi);
    id_i_.push_back(f.id_lo);
    id_j_.push_back(f.id_hi);
    params_.push_back(p);
    created_at_.push_back(time);
    history_.push_back(BondLaw::History{});
    state_.push_back(kIntact);
    broke_now_.push_back(0);
    mode_.push_back(BondBreakMode::kNone);
    force_.push_back(Vec3::Zero());
    torque_i_.push_back(Vec3::Zero());
    torque_j_.push_back(Vec3::Zero());
  }
  intact_count_ += found.size();
  sort_for_locality();
  rebuild_incidence(n);
  return found.size();
}

void BondSet::scale_strength(std::size_t k, double factor) {
  if (k >= size())
    throw std::invalid_argument("BondSet::scale_strength: bond " + std::to_string(k) + " of " +
                                std::to_string(size()));
  if (!(factor > 0.0) || !std::isfinite(factor))
    throw std::invalid_argument("BondSet::scale_strength: factor " + std::to_string(factor) +
                                " is not allowed: it must be a finite number > 0");
  params_[k].normal_strength *= factor;
  params_[k].shear_strength *= factor;
}

void BondSet::reorder(const std::vector<std::uint32_t>& order) {
  const std::size_t n = order.size();
  if (n < particle_count_)
    throw std::invalid_argument("BondSet::reorder: order has " + std::to_string(n) +
                                " entries but the bonds refer to " +
                                std::to_string(particle_count_) + " particles");
  constexpr std::uint32_t kUnset = std::numeric_limits<std::uint32_t>::max();
  std::vector<std::uint32_t> new_of_old(n, kUnset);
  for (std::size_t k = 0; k < n; ++k) {
    if (order[k] >= n || new_of_old[order[k]] != kUnset)
      throw std::invalid_argument("BondSet::reorder: order is not a permutation (entry " +
                                  std::to_string(k) + " = " + std::to_string(order[k]) + ")");
    new_of_old[order[k]] = static_cast<std::uint32_t>(k);
  }
  for (std::size_t k = 0; k < size(); ++k) {
    i_[k] = new_of_old[i_[k]];
    j_[k] = new_of_old[j_[k]];
  }
  sort_for_locality();
  rebuild_incidence(n);
}

int BondSet::update(std::size_t k, const ParticleState& s, const Domain& d, double dt) {
  const std::uint32_t i = i_[k];
  const std::uint32_t j = j_[k];
  if (s.id[i] != id_i_[k] || s.id[j] != id_j_[k]) return kUpdateStale;
  BondLaw::History& h = history_[k];
  const Vec3 dx = d.minimum_image(s.position[i] - s.position[j]);
  const double dist = dx.norm();
  const double ri = s.radius[i];
  const double rj = s.radius[j];
  ContactGeometry g;
  // Coincident centres (never in a sane run) keep the last axis.
  g.normal = dist > 0.0 ? Vec3(dx * (1.0 / dist))
                        : (h.normal.squaredNorm() > 0.0 ? h.normal : Vec3(Vec3::UnitX()));
  g.overlap = ri + rj - dist;
  g.r_eff = 0.0;  // unused by the bond law
  g.arm_i = ri - 0.5 * g.overlap;
  g.arm_j = rj - 0.5 * g.overlap;
  g.omega_i = s.angular_velocity[i];
  g.omega_j = s.angular_velocity[j];
  g.v_rel =
      s.velocity[i] - s.velocity[j] - (g.arm_i * g.omega_i + g.arm_j * g.omega_j).cross(g.normal);
  g.dt = dt;
  if (params_[k].damping_ratio > 0.0) {               // the dashpots alone need masses and inertias
    g.m_eff = 1.0 / (s.inv_mass[i] + s.inv_mass[j]);  // +∞ when both are held fixed
    g.inertia_i = 1.0 / s.inv_inertia[i];
    g.inertia_j = 1.0 / s.inv_inertia[j];
  } else {
    g.m_eff = g.inertia_i = g.inertia_j = 0.0;
  }
  const BondLaw::Result r = BondLaw::compute(params_[k], g, h);
  force_[k] = r.force;
  torque_i_[k] = r.torque_i;
  torque_j_[k] = r.torque_j;
  if (r.broken) {
    // Not state_: other threads read state_ in this pass (bonded()); the serial
    // finish_step() turns the flag into kBroken.
    broke_now_[k] = 1;
    mode_[k] = r.mode;
    return kUpdateBroke;
  }
  return kUpdateIntact;
}

void BondSet::check_state_size(const ParticleState& s, const char* who) const {
  if (s.size() < particle_count_)
    throw std::logic_error(std::string("BondSet::") + who + ": the state has " +
                           std::to_string(s.size()) + " particles but the bonds refer to " +
                           std::to_string(particle_count_));
}

void BondSet::compute(const ParticleState& s, const Domain& d, double dt, double time) {
  check_state_size(s, "compute");
  const std::size_t nb = size();
  int stale = 0;
#pragma omp parallel for schedule(static) reduction(| : stale)
  for (std::size_t k = 0; k < nb; ++k)
    if (state_[k] == kIntact && update(k, s, d, dt) == kUpdateStale) stale = 1;
  if (stale != 0) throw_stale();
  finish_step(s, d, time);
}

void BondSet::throw_stale() {
  throw std::logic_error(
      "BondSet::compute: a bond endpoint holds another particle than it was made with; "
      "call reorder() whenever the particles are permuted");
}

int BondSet::owner_forces(std::uint32_t p, const ParticleState& s, const Domain& d, double dt,
                          Vec3& f, Vec3& t) {
  int stale = 0;
  for (std::uint32_t k = owner_start_[p]; k < owner_start_[p + 1]; ++k) {
    if (state_[k] != kIntact) continue;
    const int u = update(k, s, d, dt);
    if (u == kUpdateStale) stale = 1;
    if (u != kUpdateIntact) continue;
    if (i_[k] == p) {
      f += force_[k];
      t += torque_i_[k];
    } else {
      f -= force_[k];
      t += torque_j_[k];
    }
  }
  return stale;
}

void BondSet::partner_forces(std::uint32_t p, Vec3& f, Vec3& t) const {
  for (std::uint32_t m = partner_start_[p]; m < partner_start_[p + 1]; ++m) {
    const std::uint32_t k = partner_bonds_[m];
    if (state_[k] != kIntact || broke_now_[k] != 0) continue;
    if (i_[k] == p) {
      f += force_[k];
      t += torque_i_[k];
    } else {
      f -= force_[k];
      t += torque_j_[k];
    }
  }
}

void BondSet::finish_step(const ParticleState& s, const Domain& d, double time) {
  // Record this step's breaks serially, in bond order (deterministic). A scan of one byte
  // per bond: negligible next to the update.
  const std::size_t nb = size();
  std::size_t broke = 0;
  for (std::size_t k = 0; k < nb; ++k) {
    if (broke_now_[k] == 0) continue;
    ++broke;
    broke_now_[k] = 0;
    state_[k] = kBroken;
    const std::uint32_t i = i_[k];
    const std::uint32_t j = j_[k];
    const Vec3 dx = d.minimum_image(s.position[i] - s.position[j]);
    const double dist = dx.norm();
    const Vec3 n = dist > 0.0 ? Vec3(dx / dist) : history_[k].normal;
    const double arm_i = s.radius[i] - 0.5 * (s.radius[i] + s.radius[j] - dist);
    BondBreak b;
    b.time = time;
    b.position = d.wrap(s.position[i] - arm_i * n);
    b.id_i = id_i_[k];
    b.id_j = id_j_[k];
    b.mode = mode_[k];
    b.normal_stress = BondLaw::normal_stress(params_[k], history_[k]);
    b.shear_stress = BondLaw::shear_stress(params_[k], history_[k]);
    breaks_.push_back(b);
  }
  intact_count_ -= broke;
}

void BondSet::add_forces(ParticleState& s) const {
  const std::size_t n = std::min(s.size(), particle_count_);
#pragma omp parallel for schedule(static)
  for (std::size_t p = 0; p < n; ++p) {
    const std::uint32_t begin = incidence_start_[p];
    const std::uint32_t end = incidence_start_[p + 1];
    if (begin == end) continue;
    Vec3 f = Vec3::Zero();
    Vec3 t = Vec3::Zero();
    for (std::uint32_t m = begin; m < end; ++m) {
      const std::uint32_t k = incidence_[m];
      if (state_[k] != kIntact) continue;
      if (i_[k] == p) {
        f += force_[k];
        t += torque_i_[k];
      } else {
        f -= force_[k];
        t += torque_j_[k];
      }
    }
    s.force[p] += f;
    s.torque[p] += t;
  }
}

}  // namespace furrow::dem
