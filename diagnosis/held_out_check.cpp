#include "diagnosis/held_out_check.h"
#include "diagnosis/number_text.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>
#include <stdexcept>

namespace furrow::diagnosis {

HeldOutCheck check_held_out(const std::vector<Residual>& before, const std::vector<Residual>& after,
                            const std::vector<std::string>& held_out,
                            const FeatureCorrelation& correlation,
                            const FeatureCorrelation& bed_correlation) {
  HeldOutCheck out;
  out.conditions = held_out;
  out.correlated = !correlation.empty();
  std::map<std::string, const Residual*> fitted;
  for (const Residual& r : after)
    if (r.scored) fitted[r.name] = &r;
  std::vector<const Residual*> b, a;
  for (const Residual& r : before) {
    if (!r.scored || std::find(held_out.begin(), held_out.end(), r.condition) == held_out.end())
      continue;
    const auto it = fitted.find(r.name);
    if (it == fitted.end()) continue;  // a feature the reruns lack (a failed final run)
    b.push_back(&r);
    a.push_back(it->second);
  }
  out.features = static_cast<int>(b.size());
  if (b.empty()) return out;
  out.chi2_before = mismatch_chi2(b, correlation, "check_held_out", "the held-out features");
  out.chi2_after = mismatch_chi2(a, correlation, "check_held_out", "the held-out features");
  out.chi2_chance = out.chi2_before;
  // The fitted conditions' scored features and their z. One the bed correlation does not hold
  // is uncorrelated with every other (correlation_block), so it carries nothing.
  std::vector<std::string> names;  // the fitted features, then the held-out ones
  std::vector<double> f_z;
  if (!bed_correlation.empty())
    for (const Residual& r : before)
      // A fitted feature without noise to measure (σ = 0: z not finite) carries nothing.
      if (r.scored && std::isfinite(r.z()) &&
          std::find(held_out.begin(), held_out.end(), r.condition) == held_out.end()) {
        names.push_back(r.name);
        f_z.push_back(r.z());
      }
  if (!f_z.empty()) {
    const auto nf = static_cast<Eigen::Index>(f_z.size());
    const auto nh = static_cast<Eigen::Index>(b.size());
    for (const Residual* r : b) names.push_back(r->name);
    const std::vector<double> block = correlation_block(bed_correlation, names, "check_held_out");
    const Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>
        C(block.data(), nf + nh, nf + nh);
    const Eigen::MatrixXd Cff = C.topLeftCorner(nf, nf);
    const Eigen::MatrixXd Chf = C.bottomLeftCorner(nh, nf);
    const Eigen::LLT<Eigen::MatrixXd> llt(Cff);
    if (llt.info() != Eigen::Success)
      throw std::invalid_argument(
          "check_held_out: the bed correlation of the fitted features is not positive definite");
    const Eigen::VectorXd zf = Eigen::Map<const Eigen::VectorXd>(f_z.data(), nf);
    const Eigen::VectorXd predicted = Chf * llt.solve(zf);
    // The held-out residuals less what the beds carry over: simulated moved by ẑ σ.
    std::vector<Residual> left;
    left.reserve(b.size());
    for (std::size_t i = 0; i < b.size(); ++i) {
      left.push_back(*b[i]);
      left.back().simulated -= predicted(static_cast<Eigen::Index>(i)) * b[i]->sigma();
    }
    std::vector<const Residual*> l;
    for (const Residual& r : left) l.push_back(&r);
    out.chi2_chance = mismatch_chi2(l, correlation, "check_held_out", "the held-out features");
  }
  return out;
}

std::string HeldOutCheck::untested_reason() const {
  if (tested()) return "";
  if (conditions.empty()) return "nothing is held out: every condition is fitted";
  if (features == 0) return "no held-out scored feature that the fitted model's runs have";
  return "a mismatch is not finite (a feature without noise to measure)";
}

void require_held_out(Ranking& ranking, const HeldOutCheck& check, const std::string& fit) {
  if (!ranking.supported || !check.contradicts()) return;
  const Candidate& top = ranking.candidates.front();
  std::ostringstream v;
  v << "no missing physics is named: " << top.mechanism << " leads " << ranking.scope
    << " (ΔBIC = " << fixed(top.delta_bic, 1) << "), but its fit on the fitted "
    << "conditions (" << fit << ") does not bring the held-out ones closer (by at least "
    << num(kHeldOutMinDrop) << "): their mismatch " << (check.correlated ? "zᵀC⁻¹z" : "Σ z²")
    << " over " << check.features << " features is " << fixed(check.chi2_before, 1)
    << " with the base model and " << fixed(check.chi2_after, 1) << " with the fit";
  ranking.supported = false;
  ranking.verdict = v.str();
}

}  // namespace furrow::diagnosis
