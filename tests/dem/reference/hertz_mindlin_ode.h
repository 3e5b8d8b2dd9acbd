// Independent reference for single impacts under the Hertz–Mindlin (no slip) law, written
// from the equations documented in dem/hertz_mindlin.h and dem/contact_law.h only — no dem
// code is called, so a slip in the solver's implementation shows up as a disagreement.
//
// The model (continuous time), for a contact with overlap δ > 0, unit normal n from b to a,
// tangent t = z × n (planar motion in x–y, spins about +z):
//   a = √(R* δ), S_n = 2 E* a, S_t = 8 G* a, β = ln e/√(ln²e + π²)
//   F_n = 4/3 E* a δ + 2√(5/6) β √(S_n m*) v_n                 (v_n = v_rel·n)
//   f_t = −S_t ξ + 2√(5/6) β √(S_t m*) v_t,  ξ' = v_t            (v_t = v_rel·t)
//   |f_t| ≤ μ max(F_n, 0); when the cap binds f_t is scaled onto it and ξ = −f_t/S_t
//   torques about the centres: τ_a = −arm_a f_t, τ_b = −arm_b f_t, arm = R − δ/2
//   v_rel = v_a − v_b − (arm_a ω_a + arm_b ω_b) t
// A wall is the fixed plane y = 0 with normal +y (infinite mass and radius).
//
// Integration: classical RK4 with the spring projected back onto the Coulomb cone after
// every step (the only non-smooth part). Its error is first order in h at stick–slip
// transitions, so h is chosen ~100× finer than the solver's step by the callers.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <optional>

namespace furrow::test::ref {

/// A sphere in planar motion (x, y), spinning about +z.
struct Body {
  double x = 0, y = 0;    ///< m
  double vx = 0, vy = 0;  ///< m/s
  double w = 0;           ///< rad/s, about +z
  double radius = 0;      ///< m
  double mass = 0;        ///< kg
  double inertia = 0;     ///< kg·m²
};

/// Solid sphere of density rho, radius r, at rest at (x, y).
inline Body solid_sphere(double r, double rho, double x = 0, double y = 0) {
  Body b;
  b.x = x;
  b.y = y;
  b.radius = r;
  b.mass = rho * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  b.inertia = 0.4 * b.mass * r * r;
  return b;
}

struct Law {
  double e_star = 0;       ///< Pa
  double g_star = 0;       ///< Pa
  double restitution = 1;  ///< e
  double mu = 0;           ///< sliding friction
};

/// β of the damping for restitution e (0 for e = 1).
inline double beta_of(double e) {
  if (e >= 1.0) return 0.0;
  const double l = std::log(e);
  return l / std::sqrt(l * l + std::numbers::pi * std::numbers::pi);
}

struct ImpactResult {
  Body a, b;                    ///< states just after separation
  double max_overlap = 0;       ///< m
  double max_normal_force = 0;  ///< N
  double duration = 0;          ///< s, contact start to end (end interpolated)
  double stick_fraction = 0;    ///< fraction of the steps with the Coulomb cap not binding
};

namespace detail {

// State: a (x, y, vx, vy, w), b (x, y, vx, vy, w), ξ.
using State = std::array<double, 11>;

struct Eval {
  double overlap = 0;
  double fn = 0;          // total normal force on a along n
  double ft_trial = 0;    // uncapped tangential force along t
  double ft = 0;          // capped
  double st = 0;          // S_t
  double vt = 0;          // tangential relative velocity along t
  double nx = 0, ny = 0;  // normal
  double arm_a = 0, arm_b = 0;
};

class Impact {
 public:
  Impact(const Body& a, const std::optional<Body>& b, const Law& law)
      : a_(a), b_(b), law_(law), beta_(beta_of(law.restitution)) {}

  Eval evaluate(const State& s) const {
    Eval e;
    double dist, r_eff, m_eff;
    if (b_) {
      const double dx = s[0] - s[5], dy = s[1] - s[6];
      dist = std::hypot(dx, dy);
      e.nx = dx / dist;
      e.ny = dy / dist;
      e.overlap = a_.radius + b_->radius - dist;
      r_eff = a_.radius * b_->radius / (a_.radius + b_->radius);
      m_eff = a_.mass * b_->mass / (a_.mass + b_->mass);
      e.arm_b = b_->radius - 0.5 * e.overlap;
    } else {
      e.nx = 0;
      e.ny = 1;
      e.overlap = a_.radius - s[1];
      r_eff = a_.radius;
      m_eff = a_.mass;
    }
    if (e.overlap <= 0) return e;
    e.arm_a = a_.radius - 0.5 * e.overlap;
    const double tx = -e.ny, ty = e.nx;  // z × n
    const double spin = e.arm_a * s[4] + (b_ ? e.arm_b * s[9] : 0.0);
    const double vrx = s[2] - (b_ ? s[7] : 0.0) - spin * tx;
    const double vry = s[3] - (b_ ? s[8] : 0.0) - spin * ty;
    const double vn = vrx * e.nx + vry * e.ny;
    e.vt = vrx * tx + vry * ty;
    const double a = std::sqrt(r_eff * e.overlap);
    const double sn = 2.0 * law_.e_star * a;
    const double c = 2.0 * std::sqrt(5.0 / 6.0) * beta_;
    e.fn = 4.0 / 3.0 * law_.e_star * a * e.overlap + c * std::sqrt(sn * m_eff) * vn;
    e.st = 8.0 * law_.g_star * a;
    e.ft_trial = -e.st * s[10] + c * std::sqrt(e.st * m_eff) * e.vt;
    const double cap = law_.mu * std::max(e.fn, 0.0);
    e.ft = std::abs(e.ft_trial) > cap ? std::copysign(cap, e.ft_trial) : e.ft_trial;
    return e;
  }

  State derivative(const State& s) const {
    const Eval e = evaluate(s);
    State d{};
    d[0] = s[2];
    d[1] = s[3];
    d[5] = s[7];
    d[6] = s[8];
    if (e.overlap <= 0) return d;
    const double tx = -e.ny, ty = e.nx;
    const double fx = e.fn * e.nx + e.ft * tx, fy = e.fn * e.ny + e.ft * ty;
    d[2] = fx / a_.mass;
    d[3] = fy / a_.mass;
    d[4] = -e.arm_a * e.ft / a_.inertia;
    if (b_) {
      d[7] = -fx / b_->mass;
      d[8] = -fy / b_->mass;
      d[9] = -e.arm_b * e.ft / b_->inertia;
    }
    d[10] = e.vt;
    return d;
  }

  // After a full step: the spring of a sliding contact sits on the cone.
  void project(State& s) const {
    const Eval e = evaluate(s);
    if (e.overlap <= 0) {
      s[10] = 0;
      return;
    }
    if (e.ft != e.ft_trial) s[10] = e.st > 0 ? -e.ft / e.st : 0.0;
  }

  State initial() const {
    State s{};
    s[0] = a_.x;
    s[1] = a_.y;
    s[2] = a_.vx;
    s[3] = a_.vy;
    s[4] = a_.w;
    if (b_) {
      s[5] = b_->x;
      s[6] = b_->y;
      s[7] = b_->vx;
      s[8] = b_->vy;
      s[9] = b_->w;
    }
    return s;
  }

  ImpactResult unpack(const State& s) const {
    ImpactResult r;
    r.a = a_;
    r.a.x = s[0];
    r.a.y = s[1];
    r.a.vx = s[2];
    r.a.vy = s[3];
    r.a.w = s[4];
    if (b_) {
      r.b = *b_;
      r.b.x = s[5];
      r.b.y = s[6];
      r.b.vx = s[7];
      r.b.vy = s[8];
      r.b.w = s[9];
    }
    return r;
  }

 private:
  Body a_;
  std::optional<Body> b_;
  Law law_;
  double beta_;
};

inline State axpy(const State& y, double h, const State& k) {
  State r;
  for (std::size_t i = 0; i < r.size(); ++i) r[i] = y[i] + h * k[i];
  return r;
}

}  // namespace detail

/// Integrates one impact from first touch (the bodies must be placed exactly touching and
/// approaching) to separation, with RK4 step h (s).
inline ImpactResult integrate_impact(const Body& a, const std::optional<Body>& b, const Law& law,
                                     double h) {
  const detail::Impact imp(a, b, law);
  detail::State y = imp.initial();
  double t = 0, max_overlap = 0, max_fn = 0;
  long stuck = 0, steps = 0;
  for (long step = 0; step < 100'000'000L; ++step) {
    const auto k1 = imp.derivative(y);
    const auto k2 = imp.derivative(detail::axpy(y, 0.5 * h, k1));
    const auto k3 = imp.derivative(detail::axpy(y, 0.5 * h, k2));
    const auto k4 = imp.derivative(detail::axpy(y, h, k3));
    detail::State next;
    for (std::size_t i = 0; i < y.size(); ++i)
      next[i] = y[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    const double ov_before = imp.evaluate(y).overlap;
    const auto e_next = imp.evaluate(next);
    if (step > 0 && e_next.overlap <= 0) {
      // Separation inside this step: interpolate the end time, keep the post-step velocities
      // (no force acts once apart).
      ImpactResult r = imp.unpack(next);
      r.max_overlap = max_overlap;
      r.max_normal_force = max_fn;
      r.duration = t + h * ov_before / (ov_before - e_next.overlap);
      r.stick_fraction = steps > 0 ? static_cast<double>(stuck) / static_cast<double>(steps) : 0.0;
      return r;
    }
    max_overlap = std::max(max_overlap, e_next.overlap);
    max_fn = std::max(max_fn, e_next.fn);
    ++steps;
    if (e_next.ft == e_next.ft_trial) ++stuck;  // judged before the projection below
    imp.project(next);
    y = next;
    t += h;
  }
  return {};  // not reached for a bounded impact
}

/// The dimensionless damped Hertz impact
///   x'' = −x^{3/2} − √5 |β| x^{1/4} x',  x(0) = 0, x'(0) = 1,
/// which is the normal law above in the units δ = L x, t = T τ with T² = m*/(4/3 E* √(R* L))
/// and L chosen so the impact speed is 1: everything below depends on β alone. RK4, step h.
struct DimensionlessImpact {
  double restitution = 0;          ///< −x'(end)
  double impulse = 0;              ///< ∫ F dt (= 1 + e), F = −x''
  double compressive_impulse = 0;  ///< ∫ max(F, 0) dt: what a Coulomb cap μ max(F_n, 0) sees
  double compressive_moment = 0;   ///< ∫ x max(F, 0) dt: for the mean lever-arm shortening
};

inline DimensionlessImpact dimensionless_impact(double e, double h = 1e-4) {
  const double c = std::sqrt(5.0) * std::abs(beta_of(e));
  auto acc = [c](double x, double v) {
    return x > 0 ? -std::pow(x, 1.5) - c * std::pow(x, 0.25) * v : 0.0;
  };
  DimensionlessImpact r;
  double x = 0, v = 1;
  for (long step = 0; step < 1'000'000'000L; ++step) {
    const double k1x = v, k1v = acc(x, v);
    const double k2x = v + 0.5 * h * k1v, k2v = acc(x + 0.5 * h * k1x, v + 0.5 * h * k1v);
    const double k3x = v + 0.5 * h * k2v, k3v = acc(x + 0.5 * h * k2x, v + 0.5 * h * k2v);
    const double k4x = v + h * k3v, k4v = acc(x + h * k3x, v + h * k3v);
    const double xn = x + h / 6.0 * (k1x + 2 * k2x + 2 * k3x + k4x);
    const double vn = v + h / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v);
    // Impulse of this step by Simpson's rule on the stage forces (F = −x'').
    const double f0 = -k1v, fm = -0.5 * (k2v + k3v), f1 = -acc(std::max(xn, 0.0), vn);
    r.impulse += h / 6.0 * (f0 + 4.0 * fm + f1);
    r.compressive_impulse +=
        h / 6.0 * (std::max(f0, 0.0) + 4.0 * std::max(fm, 0.0) + std::max(f1, 0.0));
    const double xm = std::max(x + 0.25 * h * (k1x + 0.5 * (k2x + k3x)), 0.0);  // ≈ x(τ + h/2)
    r.compressive_moment += h / 6.0 *
                            (x * std::max(f0, 0.0) + 4.0 * xm * std::max(fm, 0.0) +
                             std::max(xn, 0.0) * std::max(f1, 0.0));
    if (step > 0 && xn <= 0) {
      r.restitution = -vn;
      return r;
    }
    x = xn;
    v = vn;
  }
  return r;  // not reached
}

}  // namespace furrow::test::ref
