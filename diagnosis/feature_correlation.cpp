#include "diagnosis/feature_correlation.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace furrow::diagnosis {

Realisation realisation_of(const std::vector<FeatureSet>& per_recording) {
  Realisation out;
  for (const FeatureSet& set : per_recording)
    for (const Feature& f : set) out[f.name] = f.value;
  return out;
}

double FeatureCorrelation::at(const std::string& a, const std::string& b) const {
  if (a == b) return 1.0;
  const auto ia = std::find(names.begin(), names.end(), a);
  const auto ib = std::find(names.begin(), names.end(), b);
  if (ia == names.end() || ib == names.end()) return 0.0;
  return matrix[static_cast<std::size_t>(ia - names.begin()) * names.size() +
                static_cast<std::size_t>(ib - names.begin())];
}

std::vector<double> correlation_block(const FeatureCorrelation& c,
                                      const std::vector<std::string>& names,
                                      const std::string& who) {
  const std::size_t m = c.names.size();
  if (c.matrix.size() != m * m)
    throw std::invalid_argument(who + ": a correlation of " + std::to_string(m) + " features has " +
                                std::to_string(c.matrix.size()) + " entries, not " +
                                std::to_string(m * m));
  for (std::size_t i = 0; i < m; ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (std::abs(c.matrix[i * m + j] - c.matrix[j * m + i]) > 1e-12)
        throw std::invalid_argument(who + ": the correlation of " + c.names[i] + " and " +
                                    c.names[j] + " is not symmetric");
  std::map<std::string, std::size_t> row;
  for (std::size_t i = 0; i < m; ++i) row[c.names[i]] = i;
  std::vector<std::ptrdiff_t> at(names.size(), -1);
  for (std::size_t i = 0; i < names.size(); ++i)
    if (const auto it = row.find(names[i]); it != row.end())
      at[i] = static_cast<std::ptrdiff_t>(it->second);
  const std::size_t n = names.size();
  std::vector<double> out(n * n, 0.0);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j)
      out[i * n + j] =
          i == j ? 1.0
          : at[i] >= 0 && at[j] >= 0
              ? c.matrix[static_cast<std::size_t>(at[i]) * m + static_cast<std::size_t>(at[j])]
              : 0.0;
  return out;
}

FeatureCorrelation estimate_correlation(const std::vector<std::vector<Realisation>>& groups,
                                        const std::vector<std::string>& names,
                                        const std::vector<int>& blocks) {
  if (!blocks.empty() && blocks.size() != names.size())
    throw std::invalid_argument("estimate_correlation: " + std::to_string(blocks.size()) +
                                " block indices for " + std::to_string(names.size()) +
                                " features; allowed: none, or one per feature");
  const auto n = static_cast<Eigen::Index>(names.size());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  // Deviations from each group's median, one row per realisation (NaN: absent, not finite, or
  // its group has fewer than two realisations with that feature), and each row's group.
  std::vector<Eigen::VectorXd> dev;
  std::vector<std::size_t> group_of;
  int dof = 0;
  for (std::size_t g = 0; g < groups.size(); ++g) {
    const std::vector<Realisation>& gr = groups[g];
    if (gr.size() < 2) continue;
    dof += static_cast<int>(gr.size()) - 1;
    Eigen::MatrixXd x(static_cast<Eigen::Index>(gr.size()), n);
    for (std::size_t k = 0; k < gr.size(); ++k)
      for (Eigen::Index i = 0; i < n; ++i) {
        const auto it = gr[k].find(names[static_cast<std::size_t>(i)]);
        x(static_cast<Eigen::Index>(k), i) =
            it == gr[k].end() || !std::isfinite(it->second) ? nan : it->second;
      }
    // About the group's median, not its mean: one jammed realisation would move the mean,
    // and with it every other realisation's deviation.
    for (Eigen::Index i = 0; i < n; ++i) {
      std::vector<double> have;
      for (Eigen::Index k = 0; k < x.rows(); ++k)
        if (!std::isnan(x(k, i))) have.push_back(x(k, i));
      const double centre = median_of(have);
      for (Eigen::Index k = 0; k < x.rows(); ++k)
        x(k, i) = have.size() >= 2 && !std::isnan(x(k, i)) ? x(k, i) - centre : nan;
    }
    for (Eigen::Index k = 0; k < x.rows(); ++k) {
      dev.push_back(x.row(k).transpose());
      group_of.push_back(g);
    }
  }
  FeatureCorrelation out;
  out.names = names;
  out.realisations = static_cast<int>(dev.size());
  out.degrees_of_freedom = dof;
  out.block_diagonal = !blocks.empty();
  Eigen::MatrixXd R = Eigen::MatrixXd::Identity(n, n);
  if (dof >= 3 && n >= 2) {
    // Standardised by each feature's robust scale (1.4826 × the median |deviation|) and
    // winsorised at ±kClip: the harness' passes include jams against the bin's end wall, tens
    // of times the others' level (docs/diagnosis.md, the eighth look), and one such pass would
    // otherwise set the correlation of every feature it moves. A feature that does not scatter
    // stays uncorrelated.
    constexpr double kClip = 2.5;
    std::vector<double> scale(static_cast<std::size_t>(n), 0.0);
    for (Eigen::Index i = 0; i < n; ++i) {
      std::vector<double> a;
      for (const Eigen::VectorXd& d : dev)
        if (!std::isnan(d(i))) a.push_back(std::abs(d(i)));
      scale[static_cast<std::size_t>(i)] = 1.4826 * median_of(a);
    }
    for (Eigen::VectorXd& d : dev)
      for (Eigen::Index i = 0; i < n; ++i) {
        const double sc = scale[static_cast<std::size_t>(i)];
        d(i) = sc > 0.0 && !std::isnan(d(i)) ? std::clamp(d(i) / sc, -kClip, kClip) : nan;
      }
    double var_sum = 0.0, r2_sum = 0.0;
    std::vector<char> seen(groups.size());
    for (Eigen::Index i = 0; i < n; ++i)
      for (Eigen::Index j = i + 1; j < n; ++j) {
        if (!blocks.empty() &&
            blocks[static_cast<std::size_t>(i)] != blocks[static_cast<std::size_t>(j)])
          continue;  // independent by design: 0, and no part of λ
        // Over the m realisations that have both, from G groups: ν = m − G degrees of freedom
        // (each group's centre took one; a group of two gives two rows of opposite sign).
        std::vector<std::pair<double, double>> u;
        std::fill(seen.begin(), seen.end(), char{0});
        for (std::size_t k = 0; k < dev.size(); ++k)
          if (!std::isnan(dev[k](i)) && !std::isnan(dev[k](j))) {
            u.push_back({dev[k](i), dev[k](j)});
            seen[group_of[k]] = 1;
          }
        const double m = static_cast<double>(u.size());
        const double nu = m - static_cast<double>(std::count(seen.begin(), seen.end(), char{1}));
        if (nu < 3) continue;
        double sii = 0.0, sjj = 0.0, sij = 0.0;
        for (const auto& [x, y] : u) {
          sii += x * x;
          sjj += y * y;
          sij += x * y;
        }
        if (sii <= 0.0 || sjj <= 0.0) continue;
        const double r = std::clamp(sij / std::sqrt(sii * sjj), -1.0, 1.0);
        // Var(r) by normal theory, (1 − r²)²/ν. Schäfer & Strimmer's distribution-free estimate
        // (their eq. 11) takes the rows as independent; deviations about a group's centre are
        // not (a group of two gives two rows of opposite sign), and counted as rows they
        // halved the noise it saw in pairs of beds.
        var_sum += (1.0 - r * r) * (1.0 - r * r) / nu;
        r2_sum += r * r;
        R(i, j) = R(j, i) = r;
      }
    double lambda = r2_sum > 0.0 ? std::clamp(var_sum / r2_sum, 0.0, 1.0) : 1.0;
    const double e_min = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(R).eigenvalues()(0);
    constexpr double kMinEigen = 0.01;
    if ((1.0 - lambda) * e_min + lambda < kMinEigen)
      lambda = (kMinEigen - e_min) / (1.0 - e_min);  // the smallest λ that makes it so
    out.shrinkage = lambda;
    R = (1.0 - lambda) * R + lambda * Eigen::MatrixXd::Identity(n, n);
  }
  if (n > 0) {
    out.first_mode_share = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(R).eigenvalues()(n - 1) /
                           static_cast<double>(n);
  }
  out.matrix.assign(R.data(), R.data() + R.size());  // symmetric: row- and column-major agree
  return out;
}

}  // namespace furrow::diagnosis
