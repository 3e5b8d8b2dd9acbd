#include "doe/optimise.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>
#include <sstream>

namespace furrow::doe {

namespace {

using Eigen::VectorXd;
// Value and gradient of a smooth objective in coded units.
using Objective = std::function<double(const VectorXd&, VectorXd&)>;

VectorXd project(const VectorXd& x, double box) { return x.cwiseMax(-box).cwiseMin(box); }

// Projected gradient descent in the box with Barzilai–Borwein trial steps and Armijo
// backtracking along the projection arc. Small problems (k ≤ ~10), smooth objectives.
VectorXd local_minimise(const Objective& f, VectorXd x, double box, int max_iterations = 4000) {
  x = project(x, box);
  VectorXd g(x.size());
  double fx = f(x, g);
  double step = 1.0 / std::max(1.0, g.norm());
  VectorXd gn(x.size());
  for (int it = 0; it < max_iterations; ++it) {
    VectorXd xn, d;
    double fn = 0.0;
    bool accepted = false;
    for (int back = 0; back < 80; ++back) {
      xn = project(x - step * g, box);
      d = xn - x;
      if (d.lpNorm<Eigen::Infinity>() < 1e-15) break;
      fn = f(xn, gn);
      if (fn <= fx + 1e-4 * g.dot(d)) {
        accepted = true;
        break;
      }
      step *= 0.5;
    }
    if (!accepted) break;
    const VectorXd s = d;
    const VectorXd y = gn - g;
    x = xn;
    g = gn;
    const double fprev = fx;
    fx = fn;
    if (s.lpNorm<Eigen::Infinity>() < 1e-13 && std::abs(fprev - fx) <= 1e-16 * std::abs(fx)) break;
    const double sy = s.dot(y);
    step = sy > 0.0 ? std::clamp(s.squaredNorm() / sy, 1e-12, 1e12) : 2.0 * step;
    // Stationary in the box: the projected gradient step vanishes.
    if ((project(x - g, box) - x).lpNorm<Eigen::Infinity>() < 1e-14) break;
  }
  return x;
}

std::vector<double> to_std(const VectorXd& v) { return {v.data(), v.data() + v.size()}; }

std::string fmt(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

struct Candidate {
  VectorXd x;
  double y = 0.0;
};

// The factors of the coded point that sit on a bound, and whether a first-order move along
// the level set ŷ = const stays in the box (a nonzero feasible d with ∇ŷ·d = 0).
bool level_set_continues(const VectorXd& x, const VectorXd& grad, double box, int& free_count) {
  free_count = 0;
  std::vector<double> bound_products;
  const double gscale = grad.lpNorm<Eigen::Infinity>();
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    if (std::abs(x(i)) < box - 1e-7) {
      ++free_count;
    } else {
      const double feasible_sign = x(i) > 0 ? -1.0 : 1.0;
      bound_products.push_back(feasible_sign * grad(i) / gscale);
    }
  }
  if (free_count >= 2) return true;
  if (free_count == 1) return !bound_products.empty();
  bool pos = false, neg = false;
  for (double v : bound_products) {
    if (std::abs(v) < 1e-9) return true;
    (v > 0 ? pos : neg) = true;
  }
  return pos && neg;
}

// Rank of the cloud of points around their mean (singular values above 1e-3 coded).
int cloud_rank(const std::vector<Candidate>& pts) {
  if (pts.size() < 2) return 0;
  const Eigen::Index k = pts.front().x.size();
  Eigen::MatrixXd m(static_cast<Eigen::Index>(pts.size()), k);
  VectorXd mean = VectorXd::Zero(k);
  for (const Candidate& c : pts) mean += c.x;
  mean /= static_cast<double>(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i)
    m.row(static_cast<Eigen::Index>(i)) = (pts[i].x - mean).transpose();
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(m);
  int r = 0;
  for (Eigen::Index i = 0; i < svd.singularValues().size(); ++i)
    if (svd.singularValues()(i) > 1e-3) ++r;
  return r;
}

std::string set_word(int dim) {
  switch (dim) {
    case 1:
      return "a curve";
    case 2:
      return "a surface";
    default:
      return "a hypersurface";
  }
}

}  // namespace

std::string to_string(Goal goal) {
  switch (goal) {
    case Goal::Target:
      return "target";
    case Goal::Minimise:
      return "minimise";
    case Goal::Maximise:
      return "maximise";
  }
  return "?";
}

double desirability(double y, Goal goal, double target, double lower, double upper, double weight) {
  // A target is undesirable outside [L, U]; a maximum above U and a minimum below L are
  // fully desirable (the clip below).
  if (goal == Goal::Target && !(y >= lower && y <= upper)) return 0.0;
  double d = 0.0;
  switch (goal) {
    case Goal::Target:
      if (y <= target)
        d = target > lower ? (y - lower) / (target - lower) : 1.0;
      else
        d = upper > target ? (upper - y) / (upper - target) : 1.0;
      break;
    case Goal::Maximise:
      d = (y - lower) / (upper - lower);
      break;
    case Goal::Minimise:
      d = (upper - y) / (upper - lower);
      break;
  }
  return std::pow(std::clamp(d, 0.0, 1.0), weight);
}

OptimiseResult optimise(const ResponseSurfaceFit& fit, const OptimiseOptions& o) {
  const auto k = static_cast<Eigen::Index>(fit.factors.size());
  if (k == 0) throw FitError("optimise: the fit has no factors");
  if (!(o.box > 0.0) || !std::isfinite(o.box))
    throw FitError("optimise: box half-width " + fmt(o.box) + " must be positive (coded)");
  if (o.goal == Goal::Target && !std::isfinite(o.target))
    throw FitError("optimise: --target " + fmt(o.target) + " is not a finite number");
  if (!(o.weight > 0.0)) throw FitError("optimise: desirability weight must be positive");

  OptimiseResult res;
  res.goal = o.goal;
  res.target = o.target;
  const double range = fit.response_max - fit.response_min;
  res.tolerance = o.tolerance > 0.0 ? o.tolerance : std::max(1e-6 * range, 1e-12);
  const double tol = res.tolerance;

  auto yhat = [&](const VectorXd& x) { return predict_coded(fit, x); };

  // Deterministic starts: centre, face centres, corners (k ≤ 6), then seeded random points.
  std::vector<VectorXd> starts;
  starts.push_back(VectorXd::Zero(k));
  for (Eigen::Index i = 0; i < k; ++i)
    for (double s : {-1.0, 1.0}) {
      VectorXd x = VectorXd::Zero(k);
      x(i) = s * o.box;
      starts.push_back(x);
    }
  if (k <= 6)
    for (std::uint32_t c = 0; c < (1U << k); ++c) {
      VectorXd x(k);
      for (Eigen::Index i = 0; i < k; ++i) x(i) = ((c >> i) & 1U) != 0 ? o.box : -o.box;
      starts.push_back(x);
    }
  const int n_random = o.random_starts >= 0 ? o.random_starts : 32 + 8 * static_cast<int>(k);
  std::mt19937_64 engine(o.seed);
  for (int r = 0; r < n_random; ++r) {
    VectorXd x(k);
    for (Eigen::Index i = 0; i < k; ++i)
      x(i) = o.box * (2.0 * (static_cast<double>(engine() >> 11) * 0x1.0p-53) - 1.0);
    starts.push_back(x);
  }
  res.starts = static_cast<int>(starts.size());

  auto run_all = [&](const Objective& f) {
    std::vector<Candidate> out;
    for (const VectorXd& s : starts) {
      const VectorXd x = local_minimise(f, s, o.box);
      out.push_back({x, yhat(x)});
    }
    return out;
  };
  const Objective minimise_y = [&](const VectorXd& x, VectorXd& g) {
    g = gradient_coded(fit, x);
    return yhat(x);
  };
  const Objective maximise_y = [&](const VectorXd& x, VectorXd& g) {
    g = -gradient_coded(fit, x);
    return -yhat(x);
  };
  const std::vector<Candidate> lows = run_all(minimise_y);
  const std::vector<Candidate> highs = run_all(maximise_y);
  res.reachable_min =
      std::min_element(lows.begin(), lows.end(), [](auto& a, auto& b) { return a.y < b.y; })->y;
  res.reachable_max =
      std::max_element(highs.begin(), highs.end(), [](auto& a, auto& b) { return a.y < b.y; })->y;

  // The goal's candidates, and the value v* they reach.
  std::vector<Candidate> cands;
  // max_like: the best set is {ŷ ≥ v*} (an upper extreme); min_like: {ŷ ≤ v*}; otherwise the
  // level set ŷ = v* (a reachable target).
  bool max_like = false, min_like = false;
  double v_star = 0.0;
  if (o.goal == Goal::Maximise) {
    cands = highs;
    max_like = true;
    v_star = res.reachable_max;
  } else if (o.goal == Goal::Minimise) {
    cands = lows;
    min_like = true;
    v_star = res.reachable_min;
  } else if (o.target > res.reachable_max - tol) {
    // At or above the largest ŷ: the maximiser searches converge far better than (ŷ − T)²,
    // which is flat to fourth order at an extremum.
    cands = highs;
    max_like = true;
    v_star = res.reachable_max;
  } else if (o.target < res.reachable_min + tol) {
    cands = lows;
    min_like = true;
    v_star = res.reachable_min;
  } else {
    const Objective to_target = [&](const VectorXd& x, VectorXd& g) {
      const double r = yhat(x) - o.target;
      g = 2.0 * r * gradient_coded(fit, x);
      return r * r;
    };
    cands = run_all(to_target);
    v_star = o.target;
  }
  auto is_solution = [&](double y) {
    if (max_like) return y >= v_star - tol;
    if (min_like) return y <= v_star + tol;
    return std::abs(y - v_star) <= tol;
  };

  // Solutions, clustered (1e-3 coded apart), ordered by distance from the centre.
  std::vector<Candidate> sols;
  for (const Candidate& c : cands)
    if (is_solution(c.y)) sols.push_back(c);
  if (sols.empty()) {
    // A target inside the reachable range that no start reached to the tolerance (only on a
    // badly scaled surface): keep the closest.
    const auto it = std::min_element(cands.begin(), cands.end(), [&](auto& a, auto& b) {
      return std::abs(a.y - v_star) < std::abs(b.y - v_star);
    });
    sols.push_back(*it);
  }
  std::sort(sols.begin(), sols.end(),
            [](const Candidate& a, const Candidate& b) { return a.x.norm() < b.x.norm(); });
  std::vector<Candidate> clusters;
  for (const Candidate& c : sols) {
    bool seen = false;
    for (const Candidate& q : clusters)
      if ((q.x - c.x).lpNorm<Eigen::Infinity>() < 1e-3) seen = true;
    if (!seen) clusters.push_back(c);
  }

  Candidate best = clusters.front();
  const bool target_reached = o.goal == Goal::Target && std::abs(best.y - o.target) <= tol;
  res.reached = o.goal != Goal::Target || target_reached;

  // Is it a set? Several clusters, or (a reached target) the level set continues in the box.
  int free_count = 0;
  const VectorXd grad = gradient_coded(fit, best.x);
  const bool gradient_nonzero =
      grad.norm() > 1e-8 * std::max(1.0, std::abs(range)) && std::isfinite(grad.norm());
  const bool level_set = target_reached && !max_like && !min_like && gradient_nonzero &&
                         level_set_continues(best.x, grad, o.box, free_count);
  res.unique = clusters.size() == 1 && !level_set;

  if (!res.unique) {
    res.pick_rule =
        "nearest the design centre (smallest Euclidean distance in coded units) "
        "among the settings that reach the best value";
    // The point of the solution set nearest the centre: minimise |x|² on the set, from each
    // cluster (augmented Lagrangian for the level set ŷ = v*, a one-sided penalty for an
    // extreme ŷ ≥ v* or ŷ ≤ v*), in response units scaled by the reachable range.
    const double scale = std::max(res.reachable_max - res.reachable_min, 1e-300);
    const std::size_t n_refine = std::min<std::size_t>(clusters.size(), 24);
    for (std::size_t c = 0; c < n_refine; ++c) {
      VectorXd x = clusters[c].x;
      double lambda = 0.0;
      double mu = 1e2;
      for (int outer = 0; outer < 14; ++outer) {
        const Objective phi = [&](const VectorXd& z, VectorXd& g) {
          const double y = yhat(z);
          const VectorXd gy = gradient_coded(fit, z) / scale;
          double v = z.squaredNorm();
          g = 2.0 * z;
          if (max_like || min_like) {
            const double viol = max_like ? std::max(0.0, (v_star - 0.5 * tol - y) / scale)
                                         : std::max(0.0, (y - v_star - 0.5 * tol) / scale);
            v += 0.5 * mu * viol * viol;
            g += (max_like ? -1.0 : 1.0) * mu * viol * gy;
          } else {
            const double cval = (y - v_star) / scale;
            v += lambda * cval + 0.5 * mu * cval * cval;
            g += (lambda + mu * cval) * gy;
          }
          return v;
        };
        x = local_minimise(phi, x, o.box);
        if (!max_like && !min_like) lambda += mu * (yhat(x) - v_star) / scale;
        mu *= 10.0;
      }
      const double y = yhat(x);
      if (is_solution(y) && x.norm() < best.x.norm() - 1e-12) best = {x, y};
    }
  } else {
    res.pick_rule = "the only setting found";
  }

  const double lower =
      std::isnan(o.lower)
          ? std::min(fit.response_min, o.goal == Goal::Target ? o.target : fit.response_min)
          : o.lower;
  const double upper =
      std::isnan(o.upper)
          ? std::max(fit.response_max, o.goal == Goal::Target ? o.target : fit.response_max)
          : o.upper;
  if (!(upper > lower))
    throw FitError("optimise: desirability limits " + fmt(lower) + " to " + fmt(upper) +
                   " need lower < upper");
  res.lower = lower;
  res.upper = upper;
  std::ostringstream form;
  form << "Derringer-Suich, weight " << o.weight << ", L = " << lower << ", U = " << upper;
  if (o.goal == Goal::Target)
    form << ", T = " << o.target
         << ": d = ((y-L)/(T-L))^w for L<=y<=T, ((U-y)/(U-T))^w for "
            "T<=y<=U, 0 outside";
  else if (o.goal == Goal::Maximise)
    form << ": d = ((y-L)/(U-L))^w clipped to [0, 1]";
  else
    form << ": d = ((U-y)/(U-L))^w clipped to [0, 1]";
  res.desirability_form = form.str();

  auto make_point = [&](const Candidate& c) {
    OptimumPoint p;
    p.coded = to_std(c.x);
    for (Eigen::Index i = 0; i < k; ++i)
      p.natural.push_back(fit.factors[static_cast<std::size_t>(i)].to_natural(c.x(i)));
    p.predicted = c.y;
    p.desirability = desirability(c.y, o.goal, o.target, lower, upper, o.weight);
    return p;
  };
  res.best = make_point(best);
  // Alternatives spread over the set: repeatedly the solution farthest from those taken.
  std::vector<VectorXd> taken{best.x};
  while (res.alternatives.size() < 5) {
    double far = 1e-3;
    const Candidate* pick = nullptr;
    for (const Candidate& c : clusters) {
      double nearest = 1e300;
      for (const VectorXd& t : taken)
        nearest = std::min(nearest, (c.x - t).lpNorm<Eigen::Infinity>());
      if (nearest > far) {
        far = nearest;
        pick = &c;
      }
    }
    if (pick == nullptr) break;
    taken.push_back(pick->x);
    res.alternatives.push_back(make_point(*pick));
  }

  // What the set is, in words.
  std::ostringstream note;
  const std::string starts_text = std::to_string(res.starts) + " starts";
  if (o.goal == Goal::Target && !target_reached)
    note << "the target " << fmt(o.target) << " is outside the range the surface reaches "
         << "within the bounds [" << fmt(res.reachable_min) << ", " << fmt(res.reachable_max)
         << "]: reported the closest achievable, y = " << fmt(best.y) << "; ";
  if (res.unique) {
    note << "unique: every one of the " << starts_text
         << " that reached the best value converged to the same setting";
  } else if (level_set) {
    const int dim = static_cast<int>(k) - 1;
    res.solution_dimension = dim;
    note << "not unique: the target is reached on " << set_word(dim) << " (a " << dim
         << "-dimensional set) of factor settings within the bounds (" << clusters.size()
         << " distinct solutions from " << starts_text
         << "); picked the one nearest the design centre";
  } else {
    // Several optimal points: one connected set if the midpoints between them are optimal too.
    bool connected = true;
    for (const Candidate& c : clusters)
      if (!is_solution(yhat(0.5 * (c.x + clusters.front().x)))) connected = false;
    if (connected) {
      const int dim = std::max(1, cloud_rank(clusters));
      res.solution_dimension = dim;
      note << "not unique: the best value is reached on " << set_word(dim) << " (a " << dim
           << "-dimensional set) of factor settings (" << clusters.size()
           << " distinct solutions from " << starts_text << "); picked the one nearest the "
           << "design centre";
    } else {
      res.solution_dimension = -1;
      note << "not unique: " << clusters.size() << " separate settings reach the best value ("
           << starts_text << "); picked the one nearest the design centre";
    }
  }
  res.note = note.str();
  return res;
}

}  // namespace furrow::doe
