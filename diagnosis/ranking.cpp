#include "diagnosis/ranking.h"

#include "diagnosis/number_text.h"

#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/distributions/students_t.hpp>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

namespace furrow::diagnosis {

double Residual::sigma() const {
  return std::sqrt(se_recorded * se_recorded + se_simulated * se_simulated);
}
double Residual::z() const { return (simulated - recorded) / sigma(); }

std::vector<Residual> residuals(const FeatureSet& recorded, const FeatureSet& simulated) {
  const auto sim = by_name(simulated);
  std::vector<Residual> out;
  for (const Feature& r : recorded) {
    const auto it = sim.find(r.name);
    if (it == sim.end()) continue;
    const Feature& s = *it->second;
    out.push_back({r.name, r.condition, r.channel, r.segment, r.unit, r.value, s.value, r.se, s.se,
                   r.scored});
  }
  return out;
}

namespace {

std::string channel_words(const std::string& channel) {
  if (channel == "depth") return "depth";
  if (channel == "draft") return "draft";
  if (channel == "vertical") return "vertical force";
  if (channel == "spring_deflection") return "spring deflection";
  if (channel == "profile") return "furrow profile";
  return channel;
}

std::string segment_words(const std::string& seg) {
  if (seg == "steady") return "median";
  if (seg == "entry") return "entry";
  if (seg == "fluctuation") return "fluctuation (std)";
  if (seg == "floor") return "floor height";
  if (seg == "walls") return "wall height";
  if (seg == "ridges") return "ridge height";
  if (seg.size() > 1 && seg[0] == 'w') return "travel window " + seg.substr(1);
  return seg;
}

std::string direction(const Residual& r) {
  const bool more = r.simulated > r.recorded;
  if (r.channel == "depth" && r.segment != "fluctuation") return more ? "deeper" : "shallower";
  if (r.channel == "profile") return more ? "higher" : "lower";
  return more ? "larger" : "smaller";
}

double chi2_sf(double x, int n) {
  if (n <= 0) return 1.0;
  const boost::math::chi_squared d(n);
  return boost::math::cdf(boost::math::complement(d, std::max(0.0, x)));
}

}  // namespace

Located locate(const FeatureSet& recorded, const FeatureSet& simulated, double threshold) {
  Located L;
  L.residuals = residuals(recorded, simulated);
  std::vector<std::string> conditions, channels;
  for (const Residual& r : L.residuals) {
    if (std::find(conditions.begin(), conditions.end(), r.condition) == conditions.end())
      conditions.push_back(r.condition);
    if (std::find(channels.begin(), channels.end(), r.channel) == channels.end())
      channels.push_back(r.channel);
    if (!r.scored) continue;
    L.chi2 += r.z() * r.z();
    ++L.n;
    if (std::abs(r.z()) >= threshold) ++L.significant;
  }
  L.p = chi2_sf(L.chi2, L.n);
  std::set<std::string> flagged_condition, flagged_channel;
  for (const std::string& c : conditions)
    for (const std::string& ch : channels) {
      // The steady mean speaks for its windows when it is significant; otherwise each
      // significant segment is named.
      std::vector<const Residual*> hits;
      const Residual* steady = nullptr;
      for (const Residual& r : L.residuals)
        if (r.condition == c && r.channel == ch) {
          if (r.segment == "steady") steady = &r;
          if (std::abs(r.z()) >= threshold) hits.push_back(&r);
        }
      if (hits.empty()) continue;
      flagged_condition.insert(c);
      flagged_channel.insert(ch);
      auto say = [&](const Residual& r) {
        L.statements.push_back(c + " " + segment_words(r.segment) + " " + channel_words(ch) +
                               ": simulated " + fixed(std::abs(r.simulated - r.recorded), 1) + " " +
                               r.unit + " " + direction(r) + " than recorded (" +
                               fixed(std::abs(r.z()), 1) + "σ; simulated " + fixed(r.simulated, 1) +
                               ", recorded " + fixed(r.recorded, 1) + " " + r.unit + ")");
      };
      if (steady != nullptr && std::abs(steady->z()) >= threshold) say(*steady);
      for (const Residual* r : hits)
        if (r != steady && !(steady && std::abs(steady->z()) >= threshold &&
                             r->segment.size() > 1 && r->segment[0] == 'w'))
          say(*r);
    }
  for (const std::string& c : conditions)
    if (!flagged_condition.count(c)) L.statements.push_back(c + ": every channel within noise");
  for (const std::string& ch : channels)
    if (!flagged_channel.count(ch))
      L.statements.push_back(channel_words(ch) + " matches in every condition");
  return L;
}

std::vector<ChannelMismatch> channel_mismatches(const std::vector<Residual>& res,
                                                const FeatureCorrelation& correlation) {
  std::vector<ChannelMismatch> out;
  std::vector<std::vector<const Residual*>> members;
  for (const Residual& r : res) {
    if (!r.scored) continue;
    auto it = std::find_if(out.begin(), out.end(), [&](const ChannelMismatch& c) {
      return c.condition == r.condition && c.channel == r.channel;
    });
    if (it == out.end()) {
      out.push_back({r.condition, r.channel});
      members.emplace_back();
      it = out.end() - 1;
    }
    members[static_cast<std::size_t>(it - out.begin())].push_back(&r);
  }
  for (std::size_t k = 0; k < out.size(); ++k) {
    const std::vector<const Residual*>& m = members[k];
    ChannelMismatch& c = out[k];
    c.features = static_cast<int>(m.size());
    c.chi2 = mismatch_chi2(m);
    c.p = chi2_sf(c.chi2, c.features);
    c.chi2_correlated = correlation.empty()
                            ? c.chi2
                            : mismatch_chi2(m, correlation, "channel_mismatches",
                                            c.condition + " " + c.channel + "'s features");
    c.p_correlated = chi2_sf(c.chi2_correlated, c.features);
  }
  return out;
}

double mismatch_chi2(const std::vector<const Residual*>& res, const FeatureCorrelation& correlation,
                     const std::string& who, const std::string& what) {
  const auto n = static_cast<Eigen::Index>(res.size());
  Eigen::VectorXd z(n);
  std::vector<std::string> names;
  for (Eigen::Index i = 0; i < n; ++i) {
    z(i) = res[static_cast<std::size_t>(i)]->z();
    names.push_back(res[static_cast<std::size_t>(i)]->name);
  }
  if (correlation.empty()) return z.squaredNorm();
  const std::vector<double> block = correlation_block(correlation, names, who);
  const Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> C(
      block.data(), n, n);
  const Eigen::LLT<Eigen::MatrixXd> llt(C);
  if (llt.info() != Eigen::Success)
    throw std::invalid_argument(who + ": the correlation of " + what + " is not positive definite");
  return llt.matrixL().solve(z).squaredNorm();
}

Signature signature(const std::string& mechanism, double step, const FeatureSet& base,
                    const FeatureSet& probe) {
  Signature s;
  s.mechanism = mechanism;
  s.step = step;
  const auto p = by_name(probe);
  for (const Feature& b : base) {
    const auto it = p.find(b.name);
    if (it == p.end()) continue;
    const Feature& q = *it->second;
    s.slope.push_back(
        {b.name,
         {(q.value - b.value) / step, std::sqrt(b.se * b.se + q.se * q.se) / std::abs(step)}});
  }
  return s;
}

Signature with_far_level(Signature near, const Signature& far) {
  if (far.mechanism != near.mechanism)
    throw std::invalid_argument("with_far_level: the far level is of " + far.mechanism +
                                ", the near of " + near.mechanism);
  if (!(far.step * near.step > 0.0 && std::abs(far.step) > std::abs(near.step)))
    throw std::invalid_argument("with_far_level: " + near.mechanism + "'s far step " +
                                fixed(far.step, 4) + " is not beyond its near step " +
                                fixed(near.step, 4) + " on the same side of the base");
  near.far_step = far.step;
  near.far_slope = far.slope;
  return near;
}

namespace {

// One feature's signature at its levels, looked up once (the ranking's scan evaluates it at
// ~500 Δθ): slope and error per unit θ at the near step, and at the far step if `far`.
struct Knots {
  double step = 1.0, s = 0.0, ss = 0.0;
  bool far = false;
  double far_step = 0.0, fs = 0.0, fss = 0.0;
};

Knots knots_of(const Signature& sig, const std::map<std::string, std::pair<double, double>>& near,
               const std::map<std::string, std::pair<double, double>>& far,
               const std::string& name) {
  Knots k;
  k.step = sig.step;
  const auto it = near.find(name);
  const auto f = sig.has_far() ? far.find(name) : far.end();
  if (it == near.end()) {
    // Measured at the far probe alone (the near runs of too few beds had it): the line through
    // that probe. Measured at neither: unmoved, s = 0.
    if (f != far.end()) {
      k.step = sig.far_step;
      k.s = f->second.first;
      k.ss = f->second.second;
    }
    return k;
  }
  k.s = it->second.first;
  k.ss = it->second.second;
  if (f != far.end()) {
    k.far = true;
    k.far_step = sig.far_step;
    k.fs = f->second.first;
    k.fss = f->second.second;
  }
  return k;
}

// The correlation of the two levels' errors: each level is a probe run less the same bed's base
// run, of about equal noise, so the base's share of each level's variance is about half.
constexpr double kLevelCorrelation = 0.5;

// The response at Δθ and its variance: linear through 0 and the near step (on the base's
// other side too), then linear from the near to the far step and on beyond it. Between the
// levels the variance counts their shared base (kLevelCorrelation): σ still dips there, as an
// average of two measurements does, but to √¾ of equal errors at the midpoint, not √½ as
// independent ones would; beyond the far probe the term, negative there, slows its growth.
void response_at(const Knots& k, double dt, double& mean, double& var) {
  if (!k.far || dt * k.step <= 0.0 || std::abs(dt) <= std::abs(k.step)) {
    mean = dt * k.s;
    var = dt * dt * k.ss * k.ss;
    return;
  }
  const double u = (dt - k.step) / (k.far_step - k.step);
  const double e1 = k.step * k.ss, e2 = k.far_step * k.fss;  // the levels' responses' errors
  const double a = (1.0 - u) * e1, b = u * e2;
  mean = (1.0 - u) * k.step * k.s + u * k.far_step * k.fs;
  var = a * a + b * b + 2.0 * kLevelCorrelation * a * b;  // ≥ 0: (a + b/2)² + 3b²/4
}

std::map<std::string, std::pair<double, double>> slope_map(
    const std::vector<std::pair<std::string, std::pair<double, double>>>& v) {
  return {v.begin(), v.end()};
}

}  // namespace

std::pair<double, double> signature_response(const Signature& sig, const std::string& name,
                                             double delta_theta) {
  double mean = 0.0, var = 0.0;
  response_at(knots_of(sig, slope_map(sig.slope), slope_map(sig.far_slope), name), delta_theta,
              mean, var);
  return {mean, std::sqrt(var)};
}

double signature_similarity(const Signature& a, const Signature& b,
                            const std::vector<Residual>& res) {
  if (!(a.has_far() && b.has_far())) {  // the near levels alone
    std::map<std::string, double> sa, sb;
    for (const auto& [name, sl] : a.slope) sa[name] = sl.first;
    for (const auto& [name, sl] : b.slope) sb[name] = sl.first;
    double ab = 0.0, aa = 0.0, bb = 0.0;
    for (const Residual& r : res) {
      if (!r.scored) continue;
      const auto ia = sa.find(r.name), ib = sb.find(r.name);
      if (ia == sa.end() || ib == sb.end()) continue;
      const double w = 1.0 / (r.sigma() * r.sigma());
      ab += w * ia->second * ib->second;
      aa += w * ia->second * ia->second;
      bb += w * ib->second * ib->second;
    }
    return aa > 0.0 && bb > 0.0 ? ab / std::sqrt(aa * bb) : 0.0;
  }
  // Both levels, each as the response per unit θ the ranking uses there (signature_response at
  // the level's step, over it: a feature one level lacks is what the ranking makes of it), so
  // a linear mechanism's two levels weigh alike.
  const auto na = slope_map(a.slope), fa = slope_map(a.far_slope);
  const auto nb = slope_map(b.slope), fb = slope_map(b.far_slope);
  auto in = [](const auto& n, const auto& f, const std::string& name) {
    return n.count(name) > 0 || f.count(name) > 0;
  };
  auto levels = [](const Signature& s, const Knots& k) {
    double m1 = 0.0, m2 = 0.0, v = 0.0;
    response_at(k, s.step, m1, v);
    response_at(k, s.far_step, m2, v);
    return std::pair<double, double>{m1 / s.step, m2 / s.far_step};
  };
  double ab = 0.0, aa = 0.0, bb = 0.0;
  for (const Residual& r : res) {
    if (!r.scored || !in(na, fa, r.name) || !in(nb, fb, r.name)) continue;
    const auto [a1, a2] = levels(a, knots_of(a, na, fa, r.name));
    const auto [b1, b2] = levels(b, knots_of(b, nb, fb, r.name));
    const double w = 1.0 / (r.sigma() * r.sigma());
    ab += w * (a1 * b1 + a2 * b2);
    aa += w * (a1 * a1 + a2 * a2);
    bb += w * (b1 * b1 + b2 * b2);
  }
  return aa > 0.0 && bb > 0.0 ? ab / std::sqrt(aa * bb) : 0.0;
}

Signature average_signatures(const std::vector<Signature>& per_bed) {
  if (per_bed.empty()) throw std::invalid_argument("average_signatures: no signature");
  if (per_bed.size() == 1) return per_bed.front();
  Signature out;
  out.mechanism = per_bed.front().mechanism;
  out.step = per_bed.front().step;
  // Per feature, in order of first appearance: every bed's (slope, se) that has it.
  std::vector<std::string> names;
  std::map<std::string, std::vector<std::pair<double, double>>> beds;
  for (const Signature& s : per_bed)
    for (const auto& [name, sl] : s.slope) {
      auto& v = beds[name];
      if (v.empty()) names.push_back(name);
      v.push_back(sl);
    }
  std::vector<std::string> groups;                      // per output slope: its channel key
  std::map<std::string, std::pair<double, int>> ratio;  // channel: Σ (empirical / model), count
  for (const std::string& name : names) {
    const std::vector<std::pair<double, double>>& v = beds[name];
    // Two beds at least: one cannot show how much the beds' slopes scatter. A bed whose
    // probe (or base) run failed lacks that run's features; the others still measure them.
    if (v.size() < static_cast<std::size_t>(kMinBedsForScatter)) continue;
    const double n = static_cast<double>(v.size());
    // The modelled variance of the mean: the beds' median own error² over n (not their mean:
    // one bed whose run jammed against the bin's end wall would set every bed's error, as in
    // combine_features; with two beds the median is the mean).
    double mean = 0.0;
    std::vector<double> se2;
    for (const auto& [x, se] : v) {
      mean += x / n;
      se2.push_back(se * se);
    }
    const double var_model = median_of(se2) / n;
    double var_emp = 0.0;  // between-bed variance of the mean
    for (const auto& [x, se] : v) var_emp += (x - mean) * (x - mean) / ((n - 1.0) * n);
    // "<condition>.<channel>": channel and segment have no dot, a condition name may.
    const std::string group = name.substr(0, name.rfind('.'));
    if (var_model > 0.0) {
      auto& r = ratio[group];
      r.first += var_emp / var_model;
      ++r.second;
    }
    out.slope.push_back({name, {mean, std::sqrt(var_model)}});
    groups.push_back(group);
  }
  for (std::size_t k = 0; k < out.slope.size(); ++k)
    if (const auto it = ratio.find(groups[k]); it != ratio.end() && it->second.second > 0)
      out.slope[k].second.second *= std::sqrt(std::max(1.0, it->second.first / it->second.second));
  return out;
}

Ranking rank_mechanisms(const std::vector<Residual>& res, const std::vector<Signature>& sigs,
                        const std::vector<std::pair<double, double>>& bounds,
                        const RankSettings& settings, const FeatureCorrelation& correlation) {
  std::vector<const Residual*> scored;
  for (const Residual& r : res)
    if (r.scored) scored.push_back(&r);
  const double n = static_cast<double>(scored.size());
  const auto dim = static_cast<Eigen::Index>(scored.size());
  Ranking R;
  Candidate null;
  // Correlated errors: Σ_r = D C D over the scored residuals (D: their σ), its Cholesky factor
  // L, and L⁻¹ r. Every likelihood below is then in L's whitened coordinates.
  const bool correlated = !correlation.empty();
  Eigen::MatrixXd cov_r;
  Eigen::LLT<Eigen::MatrixXd> chol_r;
  Eigen::VectorXd r_vec(dim), white_r;
  double logdet_r = 0.0;
  if (correlated) {
    std::vector<std::string> names;
    for (const Residual* r : scored) names.push_back(r->name);
    const std::vector<double> c = correlation_block(correlation, names, "rank_mechanisms");
    cov_r.resize(dim, dim);
    for (Eigen::Index i = 0; i < dim; ++i)
      for (Eigen::Index j = 0; j < dim; ++j)
        cov_r(i, j) = c[static_cast<std::size_t>(i * dim + j)] *
                      scored[static_cast<std::size_t>(i)]->sigma() *
                      scored[static_cast<std::size_t>(j)]->sigma();
    chol_r.compute(cov_r);
    if (chol_r.info() != Eigen::Success)
      throw std::invalid_argument(
          "rank_mechanisms: the residuals' covariance is not positive "
          "definite (a correlation matrix that is not one?)");
    for (Eigen::Index i = 0; i < dim; ++i)
      r_vec(i) = scored[static_cast<std::size_t>(i)]->recorded -
                 scored[static_cast<std::size_t>(i)]->simulated;
    white_r = chol_r.matrixL().solve(r_vec);
    logdet_r = 2.0 * chol_r.matrixLLT().diagonal().array().log().sum();
    null.chi2 = white_r.squaredNorm();
    null.neg2_log_l = null.chi2 + logdet_r;
  } else {
    for (const Residual* r : scored) {
      const double s2 = r->sigma() * r->sigma();
      const double d = r->simulated - r->recorded;
      null.chi2 += d * d / s2;
      null.neg2_log_l += d * d / s2 + std::log(s2);
    }
  }
  null.bic = null.neg2_log_l;
  null.bic_noise_only = null.bic;  // the null is its own twin
  R.candidates.push_back(null);
  for (std::size_t m = 0; m < sigs.size(); ++m) {
    // Per scored residual: r = recorded − simulated, σ_r², the slope and its error (0 where
    // the signature lacks the feature), looked up once: the scan below evaluates ~500 Δθ.
    struct Term {
      double r, var;
      Knots k;
    };
    std::vector<Term> t;
    {
      const auto near = slope_map(sigs[m].slope), far = slope_map(sigs[m].far_slope);
      t.reserve(scored.size());
      for (const Residual* r : scored)
        t.push_back({r->recorded - r->simulated, r->sigma() * r->sigma(),
                     knots_of(sigs[m], near, far, r->name)});
    }
    // Correlated, where every feature's response is linear (Δθ s, variance Δθ² σ_s², i.e.
    // Σ = Σ_r + Δθ² S²): with M = L⁻¹ S² L⁻ᵀ = Q Λ Qᵀ, Σ = L Q (I + Δθ² Λ) Qᵀ Lᵀ, so
    // dᵀ Σ⁻¹ d = Σ_i (α_i − Δθ β_i)² / (1 + Δθ² λ_i) with α = Qᵀ L⁻¹ r, β = Qᵀ L⁻¹ s, and
    // ln det Σ = ln det Σ_r + Σ_i ln(1 + Δθ² λ_i): O(n) per Δθ after one eigensolve.
    Eigen::VectorXd alpha, beta, lambda;
    if (correlated) {
      Eigen::VectorXd s_vec(dim);
      Eigen::MatrixXd S = Eigen::MatrixXd::Zero(dim, dim);
      for (Eigen::Index i = 0; i < dim; ++i) {
        s_vec(i) = t[static_cast<std::size_t>(i)].k.s;
        S(i, i) = t[static_cast<std::size_t>(i)].k.ss;
      }
      const Eigen::MatrixXd B = chol_r.matrixL().solve(S);
      const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(B * B.transpose());
      lambda = eig.eigenvalues().cwiseMax(0.0);
      alpha = eig.eigenvectors().transpose() * white_r;
      beta = eig.eigenvectors().transpose() * chol_r.matrixL().solve(s_vec);
    }
    auto linear_at = [&](double dt) {
      return std::all_of(t.begin(), t.end(), [&](const Term& x) {
        return !x.k.far || dt * x.k.step <= 0.0 || std::abs(dt) <= std::abs(x.k.step);
      });
    };
    // r ≈ the response at Δθ (Δθ × slope without a far level); σ² = σ_r² + its variance
    // (Δθ² σ_slope²). With `direction` false the response is taken as 0: the noise-only
    // twin, which can only loosen σ by the signature's error.
    auto terms = [&](double dt, bool direction, double& chi2, double& nll) {
      chi2 = nll = 0.0;
      if (correlated && linear_at(dt)) {
        nll = logdet_r;
        for (Eigen::Index i = 0; i < dim; ++i) {
          const double q = 1.0 + dt * dt * lambda(i);
          const double d = alpha(i) - (direction ? dt * beta(i) : 0.0);
          chi2 += d * d / q;
          nll += std::log(q);
        }
        nll += chi2;
        return;
      }
      if (correlated) {  // between or beyond two levels: Σ_r + the responses' variances
        Eigen::MatrixXd cov = cov_r;
        Eigen::VectorXd d(dim);
        for (Eigen::Index i = 0; i < dim; ++i) {
          double mean = 0.0, var = 0.0;
          response_at(t[static_cast<std::size_t>(i)].k, dt, mean, var);
          cov(i, i) += var;
          d(i) = r_vec(i) - (direction ? mean : 0.0);
        }
        const Eigen::LLT<Eigen::MatrixXd> chol(cov);
        if (chol.info() != Eigen::Success)  // Σ_r plus a diagonal ≥ 0 is positive definite
          throw std::logic_error("rank_mechanisms: a covariance lost positive definiteness");
        chi2 = chol.matrixL().solve(d).squaredNorm();
        nll = chi2 + 2.0 * chol.matrixLLT().diagonal().array().log().sum();
        return;
      }
      for (const Term& x : t) {
        double mean = 0.0, var = 0.0;
        response_at(x.k, dt, mean, var);
        const double s2 = x.var + var;
        const double d = x.r - (direction ? mean : 0.0);
        chi2 += d * d / s2;
        nll += d * d / s2 + std::log(s2);
      }
    };
    // The likelihood is not quadratic in Δθ once σ depends on it: a dense scan of the
    // plausible range, refined by golden section around its best point.
    const auto [lo, hi] = bounds.at(m);
    auto best_fit = [&](bool direction, double& dt_best, double& chi2, double& nll) {
      const int N = 400;
      double best = lo, best_nll = std::numeric_limits<double>::infinity(), c2 = 0, nl = 0;
      for (int k = 0; k <= N; ++k) {
        const double dt = lo + (hi - lo) * k / N;
        terms(dt, direction, c2, nl);
        if (nl < best_nll) {
          best_nll = nl;
          best = dt;
        }
      }
      double a = std::max(lo, best - (hi - lo) / N), b = std::min(hi, best + (hi - lo) / N);
      const double g = (std::sqrt(5.0) - 1) / 2;
      for (int it = 0; it < 60; ++it) {
        const double x1 = b - g * (b - a), x2 = a + g * (b - a);
        double n1, n2;
        terms(x1, direction, c2, n1);
        terms(x2, direction, c2, n2);
        if (n1 < n2)
          b = x2;
        else
          a = x1;
      }
      dt_best = 0.5 * (a + b);
      terms(dt_best, direction, chi2, nll);
      if (best_nll < nll) {  // the scan's point, if the refinement did not beat it
        dt_best = best;
        terms(best, direction, chi2, nll);
      }
    };
    Candidate c;
    c.mechanism = sigs[m].mechanism;
    best_fit(true, c.delta_theta, c.chi2, c.neg2_log_l);
    c.parameters = 1;
    c.bic = c.neg2_log_l + std::log(std::max(1.0, n));
    {
      double dt_noise = 0.0, chi2_noise = 0.0, nll_noise = 0.0;
      best_fit(false, dt_noise, chi2_noise, nll_noise);
      c.bic_noise_only = nll_noise + std::log(std::max(1.0, n));
    }
    const double span = hi - lo;
    c.at_bound = c.delta_theta <= lo + 1e-3 * span || c.delta_theta >= hi - 1e-3 * span;
    R.candidates.push_back(c);
  }
  for (Candidate& c : R.candidates) {
    c.delta_bic_null = null.bic - c.bic;
    // A mechanism is measured against the better of the two explanations without it: the
    // noise as estimated (the null) and the noise as loose as its signature's error lets it
    // be (its twin); 0 for the null.
    c.delta_bic = std::min(null.bic, c.bic_noise_only) - c.bic;
    c.bayes_factor = std::exp(std::clamp(c.delta_bic / 2, -700.0, 700.0));
    c.explained = null.chi2 > 0 ? 1.0 - c.chi2 / null.chi2 : 0.0;
  }
  // Best evidence first (the null at 0); ties keep the registry's order.
  std::stable_sort(
      R.candidates.begin(), R.candidates.end(),
      [](const Candidate& x, const Candidate& y) { return x.delta_bic > y.delta_bic; });
  const double p_null = chi2_sf(null.chi2, static_cast<int>(n));
  const Candidate& top = R.candidates.front();
  std::ostringstream v;
  // The decision is the BIC margin alone: a χ² gate over every feature would dilute a
  // mismatch that a signature concentrates in a few of them. p only chooses the words.
  if (top.mechanism.empty() || top.delta_bic < settings.min_delta_bic) {
    const Candidate* best_mech = nullptr;
    for (const Candidate& c : R.candidates)
      if (!c.mechanism.empty()) {
        best_mech = &c;
        break;
      }
    if (p_null > settings.max_null_p)
      v << "no missing physics is supported: the mismatch as a whole is within noise "
           "(χ² = "
        << fixed(null.chi2, 1) << " on " << scored.size() << " features"
        << (correlated ? " with their correlation" : "") << ", p = " << fixed(p_null, 3) << ")";
    else
      v << "no missing physics is supported: the mismatch is significant (p = " << fixed(p_null, 4)
        << (correlated ? ", the features' correlation counted" : "")
        << ") but no candidate explains it decisively";
    if (best_mech)
      v << " (best: " << best_mech->mechanism << ", ΔBIC = " << fixed(best_mech->delta_bic, 1)
        << " < " << fixed(settings.min_delta_bic, 0) << ")";
  } else {
    R.supported = true;
    v << top.mechanism << " explains the mismatch (ΔBIC = " << fixed(top.delta_bic, 1)
      << " against the null and its noise-only twin, Bayes factor ≈ "
      << (top.delta_bic > 40 ? "10^" + fixed(top.delta_bic / 2 / std::log(10.0), 0)
                             : fixed(top.bayes_factor, 0))
      << ", " << fixed(100 * top.explained, 0) << " % of χ² explained)";
    if (R.candidates.size() > 1) {
      const Candidate& second = R.candidates[1];
      v << "; next: " << (second.mechanism.empty() ? std::string("none") : second.mechanism)
        << " (ΔBIC " << fixed(second.delta_bic, 1) << ")";
    }
  }
  R.verdict = v.str();
  return R;
}

double detection_limit(const std::vector<Residual>& res, const Signature& sig,
                       std::pair<double, double> bound, double threshold, int direction,
                       const FeatureCorrelation& correlation) {
  const double edge = direction >= 0 ? bound.second : bound.first;
  if (edge == 0.0 || (direction >= 0) != (edge > 0.0))
    return std::numeric_limits<double>::quiet_NaN();
  // The effect per unit θ the residual is made of: each slope with its noise taken out
  // (ŝ √(1 − σ_s²/ŝ²)₊, so effect² = (ŝ² − σ_s²)₊ and E[effect²] ≈ s², not s² + σ_s²): a
  // signature that is noise alone must not promise a detection.
  // Each level's slopes so shrunk (the far level's too), their response as the ranking's.
  const Signature effect = [&] {
    Signature e = sig;
    for (auto* level : {&e.slope, &e.far_slope})
      for (auto& [name, sl] : *level) {
        const double s2 = sl.first * sl.first;
        sl.first =
            s2 > 0.0 ? sl.first * std::sqrt(std::max(0.0, 1.0 - sl.second * sl.second / s2)) : 0.0;
      }
    return e;
  }();
  const auto near = slope_map(effect.slope), far = slope_map(effect.far_slope);
  auto evidence = [&](double dt) {
    std::vector<Residual> asimov = res;
    for (Residual& r : asimov) {
      double mean = 0.0, var = 0.0;
      response_at(knots_of(effect, near, far, r.name), dt, mean, var);
      r.recorded = r.simulated + mean;
    }
    const Ranking rk = rank_mechanisms(asimov, {sig}, {bound}, {}, correlation);
    for (const Candidate& c : rk.candidates)
      if (!c.mechanism.empty()) return c.delta_bic;
    return 0.0;
  };
  double a = 0.0, b = edge;
  if (sig.has_far()) {
    // A piecewise response may rise and fall (a far level below the near one): the first of
    // 200 steps toward the bound that reaches the threshold brackets the smallest |Δθ|.
    const int N = 200;
    int k = 1;
    while (k <= N && !(evidence(edge * k / N) >= threshold)) ++k;
    if (k > N) return std::numeric_limits<double>::quiet_NaN();
    a = edge * (k - 1) / N;
    b = edge * k / N;
  } else if (!(evidence(edge) >= threshold)) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  // Bisection for the crossing (with one level the evidence is taken to grow with |Δθ|, as
  // it does while the mechanism's fit stays exact and the null's χ² grows as Δθ²).
  for (int it = 0; it < 40; ++it) {
    const double m = 0.5 * (a + b);
    (evidence(m) >= threshold ? b : a) = m;
  }
  return b;
}

namespace {

// One scored feature's response curve: yhat(u) = offset + Σ_{j=first..order} coef_j (u − u0)^j,
// u the θ scaled to [−1, 1]; σ² = se_rec² + se_sim² about the recorded value.
struct CurveModel {
  double rec = 0.0, se_rec = 0.0;
  double offset = 0.0;
  int first = 0;
  double u0 = 0.0;
  Eigen::VectorXd coef;
  double se_sim = 0.0;
  [[nodiscard]] double at(double u, int order) const {
    double y = offset;
    for (int j = first; j <= order; ++j) y += coef(j - first) * std::pow(u - u0, j);
    return y;
  }
};

// Weighted least squares of the points (u_k, y_k ± se_k) on the basis (u − u0)^j, j = first …
// order: sets m.coef and m.se_sim (the curve's variance x(u)ᵀ(XᵀWX)⁻¹x(u) averaged over the
// points' u; 0 when no point has an error). Each point is weighted by 1/se²: a point averaging
// many beds counts for more than one averaging a few.
void fit_curve(CurveModel& m, const std::vector<std::pair<double, const Feature*>>& ys, int order) {
  const int terms = order + 1 - m.first;
  Eigen::MatrixXd X(ys.size(), terms);
  Eigen::VectorXd y(ys.size()), w(ys.size());
  for (std::size_t k = 0; k < ys.size(); ++k) {
    for (int j = m.first; j <= order; ++j) X(k, j - m.first) = std::pow(ys[k].first - m.u0, j);
    y(k) = ys[k].second->value;
    const double se = ys[k].second->se;
    w(k) = se > 0.0 && std::isfinite(se) ? 1.0 / (se * se) : 0.0;
  }
  const bool no_errors = w.maxCoeff() <= 0.0;
  if (no_errors) w.setOnes();  // every point alike, and the curve without an error
  const double wmax = w.maxCoeff();
  for (Eigen::Index k = 0; k < w.size(); ++k)
    if (w(k) <= 0.0) w(k) = wmax;  // a point without an error: as sure as the surest
  const Eigen::VectorXd sw = w.cwiseSqrt();
  const Eigen::MatrixXd Xw = sw.asDiagonal() * X;
  m.coef = Xw.colPivHouseholderQr().solve(sw.asDiagonal() * y);
  const Eigen::MatrixXd cov =
      (Xw.transpose() * Xw).completeOrthogonalDecomposition().pseudoInverse();
  double var = 0.0;
  for (Eigen::Index k = 0; k < X.rows(); ++k) var += X.row(k) * cov * X.row(k).transpose();
  m.se_sim = no_errors ? 0.0 : std::sqrt(std::max(0.0, var / static_cast<double>(X.rows())));
}

bool fitted_condition(const Feature& r, const std::vector<std::string>& conditions) {
  return r.scored &&
         std::find(conditions.begin(), conditions.end(), r.condition) != conditions.end();
}

// θ̂, its interval and the χ² profile from the features' curves.
ParameterFit profile_fit(const std::vector<CurveModel>& models, int order, double c0, double h,
                         double range_lo, double range_hi) {
  if (models.empty())
    throw std::invalid_argument(
        "fit_parameter: no recorded feature of the fitted conditions is "
        "in the runs");
  auto chi2_at = [&](double theta) {
    const double u = (theta - c0) / h;
    double c2 = 0.0;
    for (const CurveModel& m : models) {
      const double yhat = m.at(u, order);
      const double s2 = m.se_rec * m.se_rec + m.se_sim * m.se_sim;
      c2 += (m.rec - yhat) * (m.rec - yhat) / s2;
    }
    return c2;
  };
  ParameterFit F;
  F.n = static_cast<int>(models.size());
  const int N = 800;
  double best = range_lo, best_c2 = std::numeric_limits<double>::infinity();
  for (int k = 0; k <= N; ++k) {
    const double t = range_lo + (range_hi - range_lo) * k / N;
    const double c2 = chi2_at(t);
    F.grid_theta.push_back(t);
    F.grid_chi2.push_back(c2);
    if (c2 < best_c2) {
      best_c2 = c2;
      best = t;
    }
  }
  double a = std::max(range_lo, best - (range_hi - range_lo) / N);
  double b = std::min(range_hi, best + (range_hi - range_lo) / N);
  const double g = (std::sqrt(5.0) - 1) / 2;
  for (int it = 0; it < 60; ++it) {
    const double x1 = b - g * (b - a), x2 = a + g * (b - a);
    if (chi2_at(x1) < chi2_at(x2))
      b = x2;
    else
      a = x1;
  }
  F.theta = chi2_at(0.5 * (a + b)) <= best_c2 ? 0.5 * (a + b) : best;
  F.chi2 = chi2_at(F.theta);
  // 95 %: Δχ² = 3.84 for one parameter, widened by the misfit χ²/dof when the model does not
  // reach the noise level (a 68 % interval misses the truth one time in three by design).
  F.scale = 3.841 * std::max(1.0, F.chi2 / std::max(1, F.n - 1));
  const double level = F.chi2 + F.scale;
  // The interval: where the profile crosses χ²_min + scale on each side (bisection on the
  // grid's bracketing cell; the range's end when it never crosses).
  auto crossing = [&](double from, double to) {
    const int steps = 400;
    double prev = from;
    for (int k = 1; k <= steps; ++k) {
      const double t = from + (to - from) * k / steps;
      if (chi2_at(t) > level) {
        double l = prev, r = t;
        for (int i = 0; i < 50; ++i) {
          const double mid = 0.5 * (l + r);
          (chi2_at(mid) > level ? r : l) = mid;
        }
        return 0.5 * (l + r);
      }
      prev = t;
    }
    return to;
  };
  F.lo = crossing(F.theta, range_lo);
  F.hi = crossing(F.theta, range_hi);
  const double piece_lo = F.lo, piece_hi = F.hi;  // the piece about θ̂
  // The confidence set is every θ with χ² ≤ level, not only the piece about θ̂: a profile with
  // two minima about as deep (the rolling case's, χ² 1.23 at 0.1075 and 1.31 near 0.309: the
  // quadratic responses pass the recorded values twice) says the fitted conditions cannot tell
  // them apart, and the interval must hold both. Its hull, each outer end refined on its cell.
  auto refine = [&](double below, double above) {  // χ²(below) ≤ level < χ²(above)
    for (int i = 0; i < 50; ++i) {
      const double mid = 0.5 * (below + above);
      (chi2_at(mid) > level ? above : below) = mid;
    }
    return 0.5 * (below + above);
  };
  for (int k = 0; k <= N; ++k) {
    if (F.grid_chi2[static_cast<std::size_t>(k)] > level) continue;
    const double t = F.grid_theta[static_cast<std::size_t>(k)];
    if (t < F.lo) {
      F.lo = k == 0 ? range_lo : refine(t, F.grid_theta[static_cast<std::size_t>(k - 1)]);
      F.disjoint = true;
    }
    break;
  }
  for (int k = N; k >= 0; --k) {
    if (F.grid_chi2[static_cast<std::size_t>(k)] > level) continue;
    const double t = F.grid_theta[static_cast<std::size_t>(k)];
    if (t > F.hi) {
      F.hi = k == N ? range_hi : refine(t, F.grid_theta[static_cast<std::size_t>(k + 1)]);
      F.disjoint = true;
    }
    break;
  }
  // The deepest minimum of the profile away from θ̂'s piece (for the report).
  if (F.disjoint)
    for (int k = 1; k < N; ++k) {
      const std::size_t i = static_cast<std::size_t>(k);
      const double t = F.grid_theta[i], c = F.grid_chi2[i];
      const bool own_piece = t >= piece_lo && t <= piece_hi;
      if (own_piece || c > level || c > F.grid_chi2[i - 1] || c > F.grid_chi2[i + 1]) continue;
      if (std::isnan(F.other_minimum) || c < chi2_at(F.other_minimum)) F.other_minimum = t;
    }
  const double span = range_hi - range_lo;
  F.at_bound = F.theta <= range_lo + 1e-3 * span || F.theta >= range_hi - 1e-3 * span;
  return F;
}

}  // namespace

ParameterFit fit_parameter(const FeatureSet& recorded, const std::vector<FitPoint>& points,
                           const std::vector<std::string>& conditions, double range_lo,
                           double range_hi) {
  std::set<double> distinct;
  for (const FitPoint& p : points) distinct.insert(p.theta);
  if (distinct.size() < 2)
    throw std::invalid_argument("fit_parameter: needs runs at 2 or more parameter values");
  const int order = distinct.size() >= 3 ? 2 : 1;
  // Scale θ to [−1, 1] for a well-conditioned polynomial fit.
  const double c0 = 0.5 * (range_lo + range_hi), h = 0.5 * (range_hi - range_lo);
  // Weighted: unweighted, the fit levels' noise bent the curve away from the base point (it
  // averages sixteen beds), and the rolling case's χ² profile had a second minimum at the base
  // model (docs/diagnosis.md, the nineteenth look).
  std::vector<CurveModel> models;
  for (const Feature& r : recorded) {
    if (!fitted_condition(r, conditions)) continue;
    std::vector<std::pair<double, const Feature*>> ys;
    for (const FitPoint& p : points)
      for (const Feature& f : p.simulated)
        if (f.name == r.name) ys.push_back({(p.theta - c0) / h, &f});
    if (ys.size() < points.size()) continue;  // a feature some runs lack
    CurveModel m;
    m.rec = r.value;
    m.se_rec = r.se;
    fit_curve(m, ys, order);
    models.push_back(std::move(m));
  }
  return profile_fit(models, order, c0, h, range_lo, range_hi);
}

ParameterFit fit_parameter(const FeatureSet& recorded, const PairedFitPoints& points,
                           const std::vector<std::string>& conditions, double range_lo,
                           double range_hi) {
  std::set<double> distinct{points.base_theta};
  for (const FitPoint& p : points.differences) {
    if (p.theta == points.base_theta)
      throw std::invalid_argument(
          "fit_parameter: a difference point at the base value; allowed: θ ≠ the base");
    distinct.insert(p.theta);
  }
  if (distinct.size() < 2)
    throw std::invalid_argument("fit_parameter: needs runs at 2 or more parameter values");
  const int order = distinct.size() >= 3 ? 2 : 1;
  const double c0 = 0.5 * (range_lo + range_hi), h = 0.5 * (range_hi - range_lo);
  std::map<std::string, const Feature*> base;
  for (const Feature& f : points.base) base.emplace(f.name, &f);
  std::vector<CurveModel> models;
  for (const Feature& r : recorded) {
    if (!fitted_condition(r, conditions)) continue;
    const auto b = base.find(r.name);
    if (b == base.end()) continue;
    std::vector<std::pair<double, const Feature*>> ys;
    double shared = 0.0;  // the smallest se of the points on the fit beds (0: none)
    for (const FitPoint& p : points.differences)
      for (const Feature& f : p.simulated)
        if (f.name == r.name) {
          ys.push_back({(p.theta - c0) / h, &f});
          if (p.on_fit_beds && (shared == 0.0 || f.se < shared)) shared = f.se;
        }
    if (ys.size() < points.differences.size()) continue;  // a feature some runs lack
    CurveModel m;
    m.rec = r.value;
    m.se_rec = r.se;
    m.first = 1;  // through the base exactly: the differences are from it
    m.u0 = (points.base_theta - c0) / h;
    fit_curve(m, ys, order);
    m.se_sim = std::max(m.se_sim, shared);
    // The base's own error, shared by every point of the curve, once.
    m.offset = b->second->value;
    m.se_sim = std::hypot(m.se_sim, b->second->se);
    models.push_back(std::move(m));
  }
  return profile_fit(models, order, c0, h, range_lo, range_hi);
}

BedJackknife widen_by_bed_jackknife(ParameterFit& fit, const std::vector<double>& leave_one_out,
                                    double range_lo, double range_hi) {
  BedJackknife b;
  for (double t : leave_one_out)
    if (!std::isfinite(t))
      throw std::invalid_argument("widen_by_bed_jackknife: a leave-one-bed-out θ is not finite");
  b.leave_one_out = leave_one_out;
  const std::size_t n = leave_one_out.size();
  if (n < 2) return b;
  double mean = 0.0;
  for (double t : leave_one_out) mean += t;
  mean /= static_cast<double>(n);
  double ss = 0.0;
  for (double t : leave_one_out) ss += (t - mean) * (t - mean);
  b.se = std::sqrt(static_cast<double>(n - 1) / static_cast<double>(n) * ss);
  const boost::math::students_t dist(static_cast<double>(n - 1));
  b.half_width = boost::math::quantile(boost::math::complement(dist, 0.025)) * b.se;
  const double lo = std::max(range_lo, fit.theta - b.half_width);
  const double hi = std::min(range_hi, fit.theta + b.half_width);
  b.widened = lo < fit.lo || hi > fit.hi;
  fit.lo = std::min(fit.lo, lo);
  fit.hi = std::max(fit.hi, hi);
  return b;
}

std::vector<ChannelError> channel_errors(const std::vector<Residual>& res) {
  std::vector<ChannelError> out;
  auto find = [&](const Residual& r) -> ChannelError& {
    for (ChannelError& e : out)
      if (e.condition == r.condition && e.channel == r.channel) return e;
    out.push_back({r.condition, r.channel, r.unit, 0.0, std::nan(""), 0});
    return out.back();
  };
  for (const Residual& r : res) {
    ChannelError& e = find(r);
    if (r.segment == "steady") e.steady_error = std::abs(r.simulated - r.recorded);
    if (!r.scored) continue;
    e.rms_z += r.z() * r.z();
    ++e.n;
  }
  for (ChannelError& e : out) e.rms_z = e.n > 0 ? std::sqrt(e.rms_z / e.n) : 0.0;
  return out;
}

}  // namespace furrow::diagnosis
