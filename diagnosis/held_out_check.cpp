#include "diagnosis/held_out_check.h"

#include <algorithm>
#include <map>
#include <sstream>

namespace furrow::diagnosis {

HeldOutCheck check_held_out(const std::vector<Residual>& before, const std::vector<Residual>& after,
                            const std::vector<std::string>& held_out,
                            const FeatureCorrelation& correlation) {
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
  v.precision(3);
  v << "no missing physics is named: " << top.mechanism
    << " leads on all the data (ΔBIC = " << top.delta_bic << "), but its fit on the fitted "
    << "conditions (" << fit << ") does not bring the held-out ones closer: their mismatch "
    << (check.correlated ? "zᵀC⁻¹z" : "Σ z²") << " over " << check.features << " features is "
    << check.chi2_before << " with the base model and " << check.chi2_after << " with the fit";
  ranking.supported = false;
  ranking.verdict = v.str();
}

}  // namespace furrow::diagnosis
