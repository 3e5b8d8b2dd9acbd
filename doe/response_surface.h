// Response-surface fits: least squares of a linear, two-factor-interaction or full
// quadratic polynomial in coded factors, with the ANOVA a design-of-experiments user
// expects (partial sums of squares per term, lack of fit against pure error), R², adjusted
// and predicted R². docs/doe.md.
#pragma once

#include "doe/data_table.h"

#include <Eigen/Dense>

#include <stdexcept>
#include <string>
#include <vector>

namespace furrow::doe {

/// A model that cannot be fitted to the data (too few runs, aliased terms, constant
/// response, bad factor columns); the message says which terms or how many runs.
class FitError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class ModelOrder {
  Linear,       ///< b0 + Σ b_i x_i
  Interaction,  ///< linear + Σ_{i<j} b_ij x_i x_j
  Quadratic,    ///< interaction + Σ b_ii x_i²
};
/// "linear", "interaction", "quadratic".
std::string to_string(ModelOrder order);
/// Parses to_string's names; FitError listing them otherwise.
ModelOrder parse_model_order(const std::string& text);

/// How one factor is coded: natural = centre + coded × half_range.
struct FactorCoding {
  std::string name;   ///< column header
  double low = -1.0;  ///< natural value at coded −1 (the column's smallest, or −1 if coded)
  double high = 1.0;  ///< natural value at coded +1 (the column's largest, or +1 if coded)
  [[nodiscard]] double centre() const { return 0.5 * (low + high); }
  [[nodiscard]] double half_range() const { return 0.5 * (high - low); }
  [[nodiscard]] double to_coded(double natural) const {
    return (natural - centre()) / half_range();
  }
  [[nodiscard]] double to_natural(double coded) const { return centre() + coded * half_range(); }
};

/// A model term: the product of the factors raised to `powers` (all 0 for the intercept).
struct Term {
  std::string name;         ///< "intercept", "A", "A*B", "A^2" with A, B the column headers
  std::vector<int> powers;  ///< exponent of each factor, in factor order
};

/// One coefficient, on the coded factors; `natural` is the same model's coefficient of the
/// same monomial in natural units (the response unit per unit of each factor's power).
struct Coefficient {
  std::string term;
  double coded = 0.0;
  double std_error = 0.0;  ///< of the coded coefficient: sqrt(MSE · (XᵀX)⁻¹_jj)
  double t = 0.0;          ///< coded / std_error
  double p = 0.0;          ///< two-sided, Student's t on the residual df
  double vif = 1.0;        ///< variance inflation factor (1 for orthogonal terms; intercept: 1)
  double natural = 0.0;
};

/// A line of the ANOVA table. F and p are NaN where they do not apply (residual, pure
/// error, total; any F whose denominator df is 0).
struct AnovaRow {
  std::string term;
  double ss = 0.0;  ///< sum of squares, response unit squared
  int df = 0;
  double ms = 0.0;  ///< ss / df (NaN if df = 0)
  double f = 0.0;
  double p = 0.0;
};

/// The fitted surface and its statistics.
struct ResponseSurfaceFit {
  ModelOrder model = ModelOrder::Quadratic;
  std::string response;                   ///< response column name
  bool data_coded = false;                ///< true: the factor columns were taken as coded
  std::vector<FactorCoding> factors;      ///< in model order
  std::vector<Term> terms;                ///< intercept first, then linear, interactions, squares
  std::vector<Coefficient> coefficients;  ///< one per term
  /// Partial (type III) sums of squares: each term's SS is the increase of the residual SS
  /// when that term alone is dropped from the full model (Design-Expert's default; equal to
  /// the sequential SS for orthogonal terms). One row per term except the intercept.
  std::vector<AnovaRow> anova;
  AnovaRow model_row;  ///< "model": corrected total SS − residual SS on p − 1 df
  AnovaRow residual;   ///< on n − p df
  AnovaRow lack_of_fit;  ///< residual − pure error, on (distinct settings − p) df; F vs pure error
  AnovaRow pure_error;           ///< within groups of identical factor settings, on n − groups df
  AnovaRow total;                ///< corrected total, on n − 1 df
  bool has_lack_of_fit = false;  ///< replicated settings and spare distinct settings exist
  std::size_t runs = 0;
  std::size_t distinct_settings = 0;
  double r2 = 0.0;
  double r2_adj = 0.0;
  double r2_pred = 0.0;            ///< 1 − PRESS / SS_total; NaN if some run has leverage 1
  double press = 0.0;              ///< Σ (e_i / (1 − h_ii))²
  double std_dev = 0.0;            ///< sqrt(MSE), response unit
  double mean = 0.0;               ///< mean response
  double response_min = 0.0;       ///< smallest observed response
  double response_max = 0.0;       ///< largest observed response
  std::vector<double> fitted;      ///< per run
  std::vector<double> residuals;   ///< per run, observed − fitted
  std::vector<double> leverage;    ///< per run, hat-matrix diagonal
  std::vector<std::string> notes;  ///< e.g. "no replicated settings: no pure error"
};

struct FitOptions {
  ModelOrder model = ModelOrder::Quadratic;
  /// true: the factor columns are already coded (−1 … +1) and are used as they are.
  bool coded = false;
};

/// Fits `y` (one per run) on the factor columns of `x` (runs × k, natural units unless
/// options.coded), named `factor_names`, coding each factor from its smallest and largest
/// value to [−1, 1]. FitError if a factor has one value only (cannot be coded), the runs are
/// fewer than the terms, or terms are aliased (named, with what they are aliased with).
ResponseSurfaceFit fit_response_surface(const Eigen::MatrixXd& x, const Eigen::VectorXd& y,
                                        const std::vector<std::string>& factor_names,
                                        const std::string& response_name,
                                        const FitOptions& options);
/// The same from a table: `factors` are column headers (empty: every numeric column except
/// the response and the design-file bookkeeping columns "run" and "std_order").
ResponseSurfaceFit fit_response_surface(const DataTable& table, const std::string& response,
                                        std::vector<std::string> factors,
                                        const FitOptions& options);

/// The model terms of an order for k factors, named after `factor_names`.
std::vector<Term> model_terms(ModelOrder order, const std::vector<std::string>& factor_names);

/// ŷ at a coded point (size k).
double predict_coded(const ResponseSurfaceFit& fit, const Eigen::VectorXd& coded);
/// ∂ŷ/∂x_coded at a coded point.
Eigen::VectorXd gradient_coded(const ResponseSurfaceFit& fit, const Eigen::VectorXd& coded);
/// ŷ at a natural point (each factor in its column's unit).
double predict_natural(const ResponseSurfaceFit& fit, const Eigen::VectorXd& natural);
/// The coded first-order coefficients b_1 … b_k, in factor order (for steepest_path).
std::vector<double> linear_coefficients(const ResponseSurfaceFit& fit);

}  // namespace furrow::doe
