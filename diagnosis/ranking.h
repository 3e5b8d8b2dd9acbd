// The statistics of a diagnosis, as pure functions over feature sets: residuals and their
// significance (locate), each candidate mechanism's fit of the residual by its simulated
// signature with an information criterion against "nothing missing" (rank), a parameter's
// fit to the recordings from runs along its range with an interval (fit), and the error
// per channel before and after (errors). docs/diagnosis.md#statistics.
#pragma once

#include "diagnosis/feature_correlation.h"
#include "diagnosis/features.h"

#include <limits>
#include <string>
#include <vector>

namespace furrow::diagnosis {

/// One feature, recorded against simulated.
struct Residual {
  std::string name, condition, channel, segment, unit;
  double recorded = 0.0, simulated = 0.0;  ///< unit
  double se_recorded = 0.0, se_simulated = 0.0;
  bool scored = true;
  [[nodiscard]] double sigma() const;  ///< √(se_rec² + se_sim²)
  /// (simulated − recorded) / σ: positive when the model gives more than was recorded.
  [[nodiscard]] double z() const;
};

/// Residuals of the features both sets have, in `recorded` order.
std::vector<Residual> residuals(const FeatureSet& recorded, const FeatureSet& simulated);

struct Located {
  std::vector<Residual> residuals;
  std::vector<std::string> statements;  ///< significant mismatches in words, then what matches
  double chi2 = 0.0;                    ///< Σ z² over the scored residuals
  int n = 0;                            ///< scored residuals
  double p = 1.0;       ///< P(χ²_n ≥ chi2): the chance of so large a mismatch from noise alone
  int significant = 0;  ///< scored residuals with |z| ≥ threshold
};

/// Compares, words the significant mismatches (|z| ≥ threshold_sigma) per condition and
/// channel ("downhill mean depth 6.1 mm deeper than recorded (4.3σ)"), and says which
/// conditions and channels are within noise.
Located locate(const FeatureSet& recorded, const FeatureSet& simulated,
               double threshold_sigma = 3.0);

/// One condition's channel: how improbable its scored features' mismatch is together. Why:
/// a mismatch spread over a channel's windows at 2σ each is as real as one feature at 3σ,
/// but its windows go together from bed to bed (a bed that runs deep moves them all), so
/// Σ z² over them misstates it: it overstates a shared offset and understates features that
/// go against their correlation (docs/diagnosis.md, the fourteenth look).
struct ChannelMismatch {
  std::string condition, channel;
  int features = 0;   ///< scored features of the channel in the condition
  double chi2 = 0.0;  ///< Σ z²: the features taken as independent
  double p = 1.0;     ///< P(χ²_features ≥ chi2)
  /// zᵀ C⁻¹ z, C the correlation's block of these features (correlation_block): the features'
  /// bed-to-bed correlation counted; chi2 for an empty correlation.
  double chi2_correlated = 0.0;
  double p_correlated = 1.0;  ///< P(χ²_features ≥ chi2_correlated)
};

/// Per condition and channel, in the residuals' order of first appearance, those with a
/// scored feature. std::invalid_argument as correlation_block, or if a channel's block is not
/// positive definite.
std::vector<ChannelMismatch> channel_mismatches(const std::vector<Residual>& res,
                                                const FeatureCorrelation& correlation = {});

/// The mismatch of the residuals `res` together (each counted: pass the scored ones),
/// dimensionless: zᵀ C⁻¹ z, C their block of `correlation` (correlation_block); Σ z² for an
/// empty correlation. std::invalid_argument naming `who` as correlation_block, or saying that
/// the correlation of `what` (the residuals in words) is not positive definite.
double mismatch_chi2(const std::vector<const Residual*>& res,
                     const FeatureCorrelation& correlation = {}, const std::string& who = "",
                     const std::string& what = "");

/// A mechanism's simulated signature: features at its probe value minus the base run's
/// (the same bed: common random numbers), per unit of (probe − base).
///
/// With a far level (a second probe further along the same side, `--probe-levels 2`) the
/// response is piecewise linear: through the base and the near probe, then through the near
/// and the far probe, and beyond the far one along that segment. A mechanism that acts only
/// past a threshold (Coulomb friction that must exceed the spring's torque to hold) leaves
/// nothing at a near probe below it and all of its effect at the far one (docs/diagnosis.md,
/// the twelfth look). Without one it is linear through the base and the probe.
struct Signature {
  std::string mechanism;
  double step = 1.0;  ///< near probe − base, parameter unit
  /// Per feature name: Δ feature per unit θ at the near probe, and its standard error.
  std::vector<std::pair<std::string, std::pair<double, double>>> slope;
  /// far probe − base, parameter unit: the same sign as `step` and larger; 0 for none.
  double far_step = 0.0;
  /// Per feature name: Δ feature per unit θ at the far probe (Δ / far_step), and its error.
  /// A feature it lacks is extrapolated linearly from the near probe; one only it has is
  /// linear through the far probe.
  std::vector<std::pair<std::string, std::pair<double, double>>> far_slope{};
  [[nodiscard]] bool has_far() const { return far_step != 0.0; }
};
Signature signature(const std::string& mechanism, double step, const FeatureSet& base,
                    const FeatureSet& probe);

/// `near` with `far`'s level as its far probe (far.step → far_step, far.slope → far_slope).
/// std::invalid_argument unless far.step has near.step's sign and a larger magnitude, and
/// both are of one mechanism.
Signature with_far_level(Signature near, const Signature& far);

/// The change of feature `name` that a Δθ (parameter unit) away from the base predicts, and
/// its standard error (between and beyond the levels, their errors combined with a
/// correlation of ½: each level is a probe run less the same base run, of about equal noise);
/// (0, 0) for a feature the signature lacks.
std::pair<double, double> signature_response(const Signature& sig, const std::string& name,
                                             double delta_theta);

/// The mean of one mechanism's signatures on several beds, each paired with its own bed's
/// base run (the beds' own differences cancel in each pair): per feature, the mean slope and
/// its error √(median se² / n) (the median, so that one jammed bed does not set every bed's
/// error; with two beds it is √(Σ se²) / n), scaled up per channel ("<condition>.<channel>", every
/// kind of feature together: with two or three beds a finer pool has too few degrees of freedom)
/// when the beds' slopes scatter more than their errors say (the pooled ratio of the between-bed
/// variance of the mean to the modelled one; never scaled down). n is per feature: the beds
/// that have it (a bed whose probe run failed lacks that run's features). A feature fewer than
/// two beds have is dropped, and rank_mechanisms then reads it as unmoved, so a diagnosis
/// ranks a mechanism only where enough beds ran (signature_coverage, diagnosis/diagnose.h).
/// One signature is returned as it is. The pairing shares the bed's seed; a
/// mechanism in the bed's cache key (rolling friction) settles its own bed from that seed.
Signature average_signatures(const std::vector<Signature>& per_bed);
/// Beds a feature needs in average_signatures: one bed cannot show how much the beds scatter.
inline constexpr int kMinBedsForScatter = 2;

/// How alike two signatures look to the ranking: the cosine of the angle between them with
/// each scored residual's feature weighted by 1/σ² (σ: the residual's), over the features
/// both have (with a far level in both, the response per unit θ at each level, as the ranking
/// reads it, both levels counted; else the near slopes); in [−1, 1], 0 when either is zero. Near ±1
/// the residuals cannot tell the two mechanisms apart whatever their ΔBIC says about the null.
double signature_similarity(const Signature& a, const Signature& b,
                            const std::vector<Residual>& res);

struct Candidate {
  std::string mechanism;   ///< "" for the null: no missing physics
  double delta_theta = 0;  ///< fitted θ − base, parameter unit (signature_response)
  double chi2 = 0.0;  ///< Σ (r − response(Δθ))² / σ²(Δθ); the response Δθ s with one level
  double neg2_log_l = 0.0;  ///< chi2 + Σ ln σ²(Δθ) (σ depends on Δθ through the signature's error)
  int parameters = 0;  ///< 0 (null) or 1
  double bic = 0.0;    ///< neg2_log_l + parameters × ln n
  /// BIC of the mechanism's noise-only twin: the same σ²(Δθ), its slope set to 0, Δθ fitted.
  /// It explains a residual by loosening the noise where the signature is uncertain, as the
  /// mechanism itself can: a noisy signature would otherwise soak up any feature whose noise
  /// was underestimated (docs/diagnosis.md#signature-not-noise). The null's: its own BIC.
  double bic_noise_only = 0.0;
  double delta_bic_null = 0.0;  ///< BIC(null) − BIC(this)
  /// The evidence: min(BIC(null), bic_noise_only) − BIC(this); > 0 favours this mechanism
  /// over both explanations without it; 0 for the null. Candidates are sorted by it.
  double delta_bic = 0.0;
  double bayes_factor = 1.0;  ///< ≈ exp(delta_bic / 2) against the better of null and twin
  double explained = 0.0;     ///< 1 − chi2 / chi2(null): share of the mismatch explained
  bool at_bound = false;      ///< Δθ clipped to the plausible range
};

struct Ranking {
  std::vector<Candidate> candidates;  ///< most evidence (delta_bic) first; the null among them
  bool supported = false;             ///< a mechanism beats the null and its twin decisively
  std::string verdict;                ///< in words
  /// What the ranking is of, for the verdicts that withdraw its leader ("X leads on all the
  /// data"): a ranking after a withdrawal is of the candidates left (attempts.h).
  std::string scope = "on all the data";
};

struct RankSettings {
  double min_delta_bic = 10.0;  ///< "very strong" evidence (Kass & Raftery 1995), BF ≈ 150
  /// Below this p the mismatch is called significant in the verdict's words (the decision is
  /// the BIC margin's alone).
  double max_null_p = 0.01;
  /// Whether the likelihood counts how the features go together: the ranking counts the
  /// bed-to-bed correlation that assess always estimates (estimate_correlation;
  /// `--correlated-noise`). false: independent features, as before 2026-12-22.
  bool correlated = false;
};

/// Ranks the mechanisms by how well the signature's response to Δθ (signature_response:
/// Δθ × slope without a far level) explains the scored residuals (weighted
/// least squares; Δθ within [lo − base, hi − base] of each), against the better of the null
/// and each mechanism's noise-only twin (Candidate::delta_bic). `bounds` per
/// signature: (lo − base, hi − base).
///
/// With a `correlation` (not empty) the residuals' errors are correlated as it says: their
/// covariance is σ_i σ_j C_ij, plus the signature's own variance on the diagonal, and
/// −2 ln L = dᵀ Σ⁻¹ d + ln det Σ (d: the residual less the response). A feature it does not hold
/// is uncorrelated with the others. Empty: the features independent (every C_ij = 0 off the
/// diagonal, computed as before, to the bit).
Ranking rank_mechanisms(const std::vector<Residual>& res, const std::vector<Signature>& sigs,
                        const std::vector<std::pair<double, double>>& bounds,
                        const RankSettings& settings = {},
                        const FeatureCorrelation& correlation = {});

/// How far a mechanism must be off before these data would name it: the |Δθ| (parameter
/// unit, returned with the sign of `direction`, ±1; bisection, the evidence taken to grow
/// with |Δθ|; with a far level, whose response may rise and fall, the smallest such |Δθ|: a
/// scan of 200 steps, then bisection) at which residuals that are
/// exactly its response to Δθ (signature_response; the Asimov data set: the noise at its
/// expectation, every σ as estimated in `res`; each slope ŝ shrunk to ŝ √(1 − σ_s²/ŝ²)₊, so that
/// the signature's own noise is not counted as effect) reach `threshold` in the ranking's evidence
/// (against the null and the noise-only twin, as rank_mechanisms, with the signature as measured).
/// The mechanism is ranked alone: being confused with another is not counted. NaN when the range's
/// bound in that direction does not reach it. `correlation`: as in rank_mechanisms.
double detection_limit(const std::vector<Residual>& res, const Signature& sig,
                       std::pair<double, double> bound, double threshold, int direction,
                       const FeatureCorrelation& correlation = {});

/// Runs of one mechanism at parameter values θ, each a simulated feature set.
struct FitPoint {
  double theta = 0.0;
  FeatureSet simulated;
  /// The point's runs are on the fit beds, as every other such point's (the fit levels): what is
  /// left of a bed's own response after pairing is in all of them alike (paired form only).
  bool on_fit_beds = false;
};

struct ParameterFit {
  double theta = 0.0;  ///< best fit, parameter unit
  /// 95 % interval: Δχ² ≤ 3.84 max(1, χ²_min / dof) (profile likelihood, scaled by the misfit);
  /// the hull of every θ within it, so it holds a second minimum as deep (see `disjoint`)
  double lo = 0.0;
  double hi = 0.0;
  /// The θ within Δχ² of the minimum are not one piece about θ̂: the profile has another
  /// minimum about as deep (at `other_minimum`, parameter unit), which the fitted conditions
  /// cannot tell from θ̂; lo and hi span both (since 2026-12-25: the piece about θ̂ alone before).
  bool disjoint = false;
  double other_minimum = std::numeric_limits<double>::quiet_NaN();
  double chi2 = 0.0;
  int n = 0;           ///< scored features used
  double scale = 1.0;  ///< the Δχ² of the interval
  bool at_bound = false;
  std::vector<double> grid_theta, grid_chi2;  ///< the χ² profile, for the plot
};

/// Fits θ in [range_lo, range_hi] to the recorded features of `conditions`: each feature's
/// response to θ is a quadratic (linear with 2 points) through the points by least squares,
/// each point weighted by 1/se² (since 2026-12-25; unweighted before); χ²(θ) over the scored
/// features with σ² = se_rec² + se_sim², se_sim² the curve's variance x(θ)ᵀ(XᵀWX)⁻¹x(θ)
/// averaged over the points' θ. Needs ≥ 2 distinct θ.
ParameterFit fit_parameter(const FeatureSet& recorded, const std::vector<FitPoint>& points,
                           const std::vector<std::string>& conditions, double range_lo,
                           double range_hi);

/// A fit's runs as differences from the base model (paired_difference, bed_pairing.h): the base
/// model's features over every bed, and each other θ's Δ features, each with its own error.
struct PairedFitPoints {
  double base_theta = 0.0;            ///< parameter unit
  FeatureSet base;                    ///< the base model: value and se, the curves' anchor
  std::vector<FitPoint> differences;  ///< each at θ ≠ base_theta: Δ from the base, and its se
};

/// As above, each feature's response the base value plus a quadratic (linear with one other θ)
/// through zero at the base, fitted to the differences by least squares weighted by 1/se²; σ² =
/// se_rec² + se_base² + se_curve². The base's error enters once, as the offset every point
/// shares, not once per point. se_curve is the curve's variance averaged over the points' θ,
/// but at least the smallest se of the points `on_fit_beds`: those share their beds, so their
/// errors may go together whole, and a curve through them is then no surer than one of them
/// (counted as independent, a fit on one bed put the 15 mm linkage case's interval past the
/// truth: docs/diagnosis.md, the twenty-first look). Needs one θ other than the base
/// (std::invalid_argument, as for a difference point at the base value).
ParameterFit fit_parameter(const FeatureSet& recorded, const PairedFitPoints& points,
                           const std::vector<std::string>& conditions, double range_lo,
                           double range_hi);

/// What leaving out one fit bed at a time says about a fit whose levels ran on B ≥ 2 beds
/// (DiagnoseOptions::fit_beds): the delete-one jackknife over the beds.
struct BedJackknife {
  /// θ̂ with bed b's level runs left out (the other beds' levels and the shared base and probe
  /// points), parameter unit; with B = 2, the other bed's fit alone
  std::vector<double> leave_one_out;
  /// √((B − 1)/B Σ (θ̂₋b − mean)²): the jackknife's standard error of θ̂, parameter unit
  double se = 0.0;
  double half_width = 0.0;  ///< t₀.₉₇₅(B − 1) se, parameter unit
  bool widened = false;     ///< the profile's interval did not already cover θ̂ ± half_width
};

/// Widens `fit`'s interval to cover θ̂ ± t₀.₉₇₅(B − 1)·se_J within [range_lo, range_hi], se_J
/// the delete-one jackknife's standard error from `leave_one_out` (B fits, each with one bed's
/// level runs left out). Why: the profile's Δχ² counts each feature's noise as independent, but
/// one run moves many features together (a deeper pass draws harder and presses more), and
/// the response surface bends with its noisiest points; leaving a bed out carries all of that
/// (docs/diagnosis.md, the nineteenth look). The jackknife, not the spread of each bed's fit
/// alone: θ̂ is a nonlinear function of the levels, and a bed's levels alone can put the χ²
/// minimum elsewhere (the rolling case's went back to the base model on two of four beds); for
/// a statistic linear in the beds the two agree. A Student t, as B is small. Never narrows: the
/// union of the two intervals, not a sum in quadrature, because the profile's σ already holds
/// the levels' noise (counted as independent) and adding the two would count it twice. B < 2:
/// nothing to measure, `fit` unchanged, se and half-width 0. std::invalid_argument for a
/// non-finite θ in `leave_one_out`.
BedJackknife widen_by_bed_jackknife(ParameterFit& fit, const std::vector<double>& leave_one_out,
                                    double range_lo, double range_hi);

/// Error of one channel in one condition: RMS z over its scored features and the absolute
/// error of its steady mean.
struct ChannelError {
  std::string condition, channel, unit;
  double rms_z = 0.0;
  double steady_error = 0.0;  ///< |simulated − recorded| of the steady mean, unit (NaN: none)
  int n = 0;
};
std::vector<ChannelError> channel_errors(const std::vector<Residual>& res);

}  // namespace furrow::diagnosis
