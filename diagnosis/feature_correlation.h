// How the residual features go together from one bed to the next. A bed that runs deep
// moves every window's depth, its spring deflection with it, and the forces: the features
// are not independent, and a likelihood that treats them so counts one bed offset several
// times (docs/diagnosis.md#statistics, the relabelling test). Estimated from the scatter of
// realisations about their own group's median (the recorded passes; the base model's beds),
// so a mechanism's shift of a group does not enter it, and shrunk toward independence
// (Schäfer & Strimmer 2005) because a few dozen realisations cannot fix some forty features'
// correlations. docs/diagnosis.md#statistics, correlated noise.
#pragma once

#include "diagnosis/features.h"

#include <map>
#include <string>
#include <vector>

namespace furrow::diagnosis {

/// One realisation (a recorded pass, or a simulated bed) over every condition: feature name →
/// value (the feature's unit). A feature a realisation lacks (a lost pass in one condition) is
/// absent.
using Realisation = std::map<std::string, double>;

/// The features of one realisation's recordings (recording_features of each, one condition
/// each) as one Realisation.
Realisation realisation_of(const std::vector<FeatureSet>& per_recording);

/// The correlation of the features' bed-to-bed scatter.
struct FeatureCorrelation {
  std::vector<std::string> names;  ///< the matrix's rows and columns, in this order
  /// names.size()² entries, row-major: symmetric, positive definite, unit diagonal,
  /// dimensionless. A feature without scatter to measure has 0 off its diagonal.
  std::vector<double> matrix;
  /// λ in [0, 1]: the share by which the sample correlations were pulled toward 0 (1: taken
  /// as independent), the Schäfer–Strimmer estimate of the one that minimises the expected
  /// squared error, raised where the pulled matrix was not positive definite.
  double shrinkage = 1.0;
  /// Realisations in groups of two or more, and Σ over those groups (realisations − 1): the
  /// count for a feature every realisation has (one a realisation lacks has fewer; each pair's
  /// own count sets its Var(r) in the shrinkage).
  int realisations = 0;
  int degrees_of_freedom = 0;
  /// The largest eigenvalue of the matrix over its size: the share of the standardised
  /// scatter that its first mode carries (1/size: independent; near 1: one offset moves all).
  double first_mode_share = 0.0;
  /// Whether features of different blocks (conditions) were held independent by design
  /// instead of estimated (estimate_correlation's `blocks`): each condition on beds of its own.
  bool block_diagonal = false;
  [[nodiscard]] bool empty() const { return names.empty(); }
  /// The correlation of two named features: 1 for one with itself, 0 for a name not held.
  [[nodiscard]] double at(const std::string& a, const std::string& b) const;
};

/// The correlation of `names` among themselves, names.size()² entries, row-major: the held
/// entries, 1 on the diagonal, 0 off it for a name not held (taken as uncorrelated). Built
/// once per set of features, so a hot loop indexes it instead of searching names per pair.
/// std::invalid_argument, naming `who`, if c.matrix is not c.names.size()² entries or not
/// symmetric (to 1e-12).
std::vector<double> correlation_block(const FeatureCorrelation& c,
                                      const std::vector<std::string>& names,
                                      const std::string& who);

/// Estimates the correlation of `names` from `groups`, each the realisations of one
/// configuration on independent beds (a group's realisations differ only by their bed and
/// noise; two groups must not share beds, or one bed's deviation is counted twice). Per group
/// and feature, the deviation from the group's median over the realisations that have it (a
/// group with fewer than two gives none; a value not finite counts as absent); each feature
/// scaled by 1.4826 × its median absolute deviation and winsorised at ±2.5; each pair's
/// correlation over the realisations that have both (ν = their count less their groups'); then
/// the Schäfer–Strimmer shrinkage toward 0 of all of them together (their "target D"):
/// λ = Σ Var(r_ij) / Σ r_ij² over i ≠ j, Var(r) ≈ (1 − r²)²/ν, clipped to [0, 1], raised until
/// the result's smallest eigenvalue is at least 0.01. Fewer than 3 degrees of freedom: the
/// identity (λ = 1).
///
/// `blocks`: empty (one block), or one block index per name (a condition's). Two features of
/// different blocks are independent by design, their beds and passes unrelated
/// (BedSharing::per_condition): their correlation is 0, not estimated, and their pair is left
/// out of λ. Counted, such pairs' sample correlations are noise alone, which pulls λ toward 1
/// and shrinks the real correlations within a condition with it, and a chance correlation
/// between conditions would carry a fitted condition's noise into a held-out one
/// (check_held_out's chi2_chance). std::invalid_argument if blocks is neither empty nor
/// names.size() entries.
FeatureCorrelation estimate_correlation(const std::vector<std::vector<Realisation>>& groups,
                                        const std::vector<std::string>& names,
                                        const std::vector<int>& blocks = {});

}  // namespace furrow::diagnosis
