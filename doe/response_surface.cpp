#include "doe/response_surface.h"

#include <boost/math/distributions/fisher_f.hpp>
#include <boost/math/distributions/students_t.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>

namespace furrow::doe {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Upper-tail probability of F(df1, df2) beyond f; NaN where the test does not apply.
double f_p_value(double f, int df1, int df2) {
  if (df1 <= 0 || df2 <= 0 || std::isnan(f) || f < 0.0) return kNaN;
  if (std::isinf(f)) return 0.0;
  const boost::math::fisher_f dist(df1, df2);
  return boost::math::cdf(boost::math::complement(dist, f));
}

// Two-sided p of Student's t on df degrees of freedom.
double t_p_value(double t, int df) {
  if (df <= 0 || std::isnan(t)) return kNaN;
  if (std::isinf(t)) return 0.0;
  const boost::math::students_t dist(df);
  return 2.0 * boost::math::cdf(boost::math::complement(dist, std::abs(t)));
}

double monomial(const std::vector<int>& powers, const Eigen::VectorXd& z) {
  double v = 1.0;
  for (std::size_t i = 0; i < powers.size(); ++i)
    for (int e = 0; e < powers[i]; ++e) v *= z(static_cast<Eigen::Index>(i));
  return v;
}

AnovaRow make_row(std::string term, double ss, int df, double denominator_ms, int denominator_df) {
  AnovaRow r;
  r.term = std::move(term);
  r.ss = ss;
  r.df = df;
  r.ms = df > 0 ? ss / df : kNaN;
  r.f = denominator_df > 0 && df > 0 ? r.ms / denominator_ms : kNaN;
  r.p = f_p_value(r.f, df, denominator_df);
  return r;
}

AnovaRow plain_row(std::string term, double ss, int df) {
  AnovaRow r;
  r.term = std::move(term);
  r.ss = ss;
  r.df = df;
  r.ms = df > 0 ? ss / df : kNaN;
  r.f = kNaN;
  r.p = kNaN;
  return r;
}

std::string format_number(double v) {
  std::ostringstream s;
  s.precision(4);
  s << v;
  return s.str();
}

// Throws FitError naming every term that is a linear combination of the terms before it
// (in model order), with the combination.
void check_aliasing(const Eigen::MatrixXd& x, const std::vector<Term>& terms, ModelOrder order,
                    std::size_t runs, std::size_t distinct) {
  std::vector<Eigen::Index> kept;
  std::vector<std::string> relations;
  for (Eigen::Index j = 0; j < x.cols(); ++j) {
    const Eigen::VectorXd col = x.col(j);
    const double norm = col.norm();
    bool aliased = norm == 0.0;
    std::string relation = terms[static_cast<std::size_t>(j)].name + " = 0";
    if (!aliased && !kept.empty()) {
      Eigen::MatrixXd a(x.rows(), static_cast<Eigen::Index>(kept.size()));
      for (std::size_t q = 0; q < kept.size(); ++q)
        a.col(static_cast<Eigen::Index>(q)) = x.col(kept[q]);
      const Eigen::HouseholderQR<Eigen::MatrixXd> qr(a);
      const Eigen::VectorXd c = qr.solve(col);
      if ((col - a * c).norm() <= 1e-9 * norm) {
        aliased = true;
        relation = terms[static_cast<std::size_t>(j)].name + " =";
        bool first = true;
        for (std::size_t q = 0; q < kept.size(); ++q) {
          const double cq = c(static_cast<Eigen::Index>(q));
          if (std::abs(cq) < 1e-9) continue;
          relation += (first ? " " : (cq < 0 ? " - " : " + "));
          if (first && cq < 0) relation += "-";
          first = false;
          const double mag = std::abs(cq);
          if (std::abs(mag - 1.0) > 1e-9) relation += format_number(mag) + "*";
          relation += terms[static_cast<std::size_t>(kept[q])].name;
        }
      }
    }
    if (aliased)
      relations.push_back(relation);
    else
      kept.push_back(j);
  }
  if (relations.empty()) return;
  std::string msg =
      "the " + to_string(order) + " model cannot be fitted: " + std::to_string(relations.size()) +
      " of its " + std::to_string(terms.size()) + " terms are aliased with terms before them (" +
      std::to_string(runs) + " runs at " + std::to_string(distinct) + " distinct settings):";
  for (const std::string& r : relations) msg += "\n  " + r;
  msg +=
      "\n(a two-level design cannot estimate squares; fit --model linear or interaction, or "
      "add runs at more levels)";
  throw FitError(msg);
}

// The model's polynomial in natural units: expands Π ((x_i − c_i) / h_i)^p_i of each term.
std::vector<double> natural_coefficients(const std::vector<Term>& terms,
                                         const std::vector<double>& coded,
                                         const std::vector<FactorCoding>& factors) {
  std::map<std::vector<int>, double> poly;
  const std::size_t k = factors.size();
  for (std::size_t t = 0; t < terms.size(); ++t) {
    std::map<std::vector<int>, double> term_poly{{std::vector<int>(k, 0), coded[t]}};
    for (std::size_t i = 0; i < k; ++i) {
      const double c = factors[i].centre(), h = factors[i].half_range();
      for (int e = 0; e < terms[t].powers[i]; ++e) {
        // Multiply by (x_i − c) / h.
        std::map<std::vector<int>, double> next;
        for (const auto& [mono, v] : term_poly) {
          std::vector<int> up = mono;
          ++up[i];
          next[up] += v / h;
          next[mono] -= v * c / h;
        }
        term_poly = std::move(next);
      }
    }
    for (const auto& [mono, v] : term_poly) poly[mono] += v;
  }
  std::vector<double> out(terms.size(), 0.0);
  for (std::size_t t = 0; t < terms.size(); ++t) {
    const auto it = poly.find(terms[t].powers);
    if (it != poly.end()) out[t] = it->second;
  }
  return out;
}

}  // namespace

std::string to_string(ModelOrder order) {
  switch (order) {
    case ModelOrder::Linear:
      return "linear";
    case ModelOrder::Interaction:
      return "interaction";
    case ModelOrder::Quadratic:
      return "quadratic";
  }
  return "?";
}

ModelOrder parse_model_order(const std::string& text) {
  for (ModelOrder m : {ModelOrder::Linear, ModelOrder::Interaction, ModelOrder::Quadratic})
    if (text == to_string(m)) return m;
  throw FitError("--model '" + text + "': unknown model (allowed: linear, interaction, quadratic)");
}

std::vector<Term> model_terms(ModelOrder order, const std::vector<std::string>& names) {
  const std::size_t k = names.size();
  std::vector<Term> terms;
  terms.push_back({"intercept", std::vector<int>(k, 0)});
  for (std::size_t i = 0; i < k; ++i) {
    Term t{names[i], std::vector<int>(k, 0)};
    t.powers[i] = 1;
    terms.push_back(t);
  }
  if (order != ModelOrder::Linear)
    for (std::size_t i = 0; i < k; ++i)
      for (std::size_t j = i + 1; j < k; ++j) {
        Term t{names[i] + "*" + names[j], std::vector<int>(k, 0)};
        t.powers[i] = 1;
        t.powers[j] = 1;
        terms.push_back(t);
      }
  if (order == ModelOrder::Quadratic)
    for (std::size_t i = 0; i < k; ++i) {
      Term t{names[i] + "^2", std::vector<int>(k, 0)};
      t.powers[i] = 2;
      terms.push_back(t);
    }
  return terms;
}

ResponseSurfaceFit fit_response_surface(const Eigen::MatrixXd& x, const Eigen::VectorXd& y,
                                        const std::vector<std::string>& factor_names,
                                        const std::string& response_name,
                                        const FitOptions& options) {
  const auto n = static_cast<std::size_t>(x.rows());
  const auto k = static_cast<std::size_t>(x.cols());
  if (k == 0) throw FitError("no factors to fit (give --factors, or a table with factor columns)");
  if (factor_names.size() != k || static_cast<std::size_t>(y.size()) != n)
    throw FitError("fit: " + std::to_string(k) + " factor columns, " +
                   std::to_string(factor_names.size()) + " names, " + std::to_string(n) +
                   " rows and " + std::to_string(y.size()) + " responses do not match");
  if (!x.allFinite() || !y.allFinite()) throw FitError("fit: factor or response values not finite");

  ResponseSurfaceFit fit;
  fit.model = options.model;
  fit.response = response_name;
  fit.data_coded = options.coded;
  fit.runs = n;
  Eigen::MatrixXd z(x.rows(), x.cols());
  for (std::size_t i = 0; i < k; ++i) {
    const auto col = x.col(static_cast<Eigen::Index>(i));
    FactorCoding c{factor_names[i], -1.0, 1.0};
    if (!options.coded) {
      c.low = col.minCoeff();
      c.high = col.maxCoeff();
      if (!(c.high > c.low))
        throw FitError("factor '" + factor_names[i] + "' has the single value " +
                       format_number(c.low) + " in all " + std::to_string(n) +
                       " runs: it cannot be coded or estimated (leave it out of --factors)");
    } else if (col.cwiseAbs().maxCoeff() > 1.0 + 1e-12) {
      fit.notes.push_back("factor '" + factor_names[i] +
                          "' has values outside [-1, 1] although --coded says the data are coded");
    }
    for (Eigen::Index r = 0; r < x.rows(); ++r)
      z(r, static_cast<Eigen::Index>(i)) = c.to_coded(col(r));
    fit.factors.push_back(c);
  }
  fit.terms = model_terms(options.model, factor_names);
  const std::size_t p = fit.terms.size();

  // Groups of identical settings (coded, to 1e-9): the replicates that give pure error.
  std::vector<std::size_t> group(n, 0);
  std::size_t groups = 0;
  for (std::size_t r = 0; r < n; ++r) {
    group[r] = groups;
    for (std::size_t q = 0; q < r; ++q)
      if ((z.row(static_cast<Eigen::Index>(r)) - z.row(static_cast<Eigen::Index>(q)))
              .cwiseAbs()
              .maxCoeff() <= 1e-9) {
        group[r] = group[q];
        break;
      }
    if (group[r] == groups) ++groups;
  }
  fit.distinct_settings = groups;

  std::string term_list;
  for (const Term& t : fit.terms) term_list += (term_list.empty() ? "" : ", ") + t.name;
  if (n < p)
    throw FitError("the " + to_string(options.model) + " model in " + std::to_string(k) +
                   " factors has " + std::to_string(p) + " terms (" + term_list +
                   ") but the data have " + std::to_string(n) + " runs: at least " +
                   std::to_string(p) + " runs at " + std::to_string(p) +
                   " distinct settings are needed (and more to estimate the error)");
  if (groups < p)
    throw FitError("the " + to_string(options.model) + " model in " + std::to_string(k) +
                   " factors has " + std::to_string(p) + " terms (" + term_list + ") but the " +
                   std::to_string(n) + " runs have only " + std::to_string(groups) +
                   " distinct factor settings: at least " + std::to_string(p) + " are needed");

  Eigen::MatrixXd xm(x.rows(), static_cast<Eigen::Index>(p));
  for (Eigen::Index r = 0; r < x.rows(); ++r)
    for (std::size_t t = 0; t < p; ++t)
      xm(r, static_cast<Eigen::Index>(t)) = monomial(fit.terms[t].powers, z.row(r).transpose());
  check_aliasing(xm, fit.terms, options.model, n, groups);

  const double mean = y.mean();
  const double sst = (y.array() - mean).square().sum();
  if (!(sst > 0.0))
    throw FitError("response '" + response_name + "' has the same value " + format_number(mean) +
                   " in all " + std::to_string(n) + " runs: nothing to fit");

  // Householder QR of the model matrix: b = R⁻¹ Qᵀ y, (XᵀX)⁻¹ = R⁻¹ R⁻ᵀ, hat diagonal from
  // the thin Q; no normal equations.
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(xm);
  const Eigen::VectorXd b = qr.solve(y);
  const Eigen::MatrixXd r_factor =
      qr.matrixQR().topRows(static_cast<Eigen::Index>(p)).triangularView<Eigen::Upper>();
  const Eigen::MatrixXd r_inv = r_factor.triangularView<Eigen::Upper>().solve(
      Eigen::MatrixXd::Identity(static_cast<Eigen::Index>(p), static_cast<Eigen::Index>(p)));
  const Eigen::MatrixXd cov_unscaled = r_inv * r_inv.transpose();
  const Eigen::MatrixXd q_thin =
      qr.householderQ() * Eigen::MatrixXd::Identity(x.rows(), static_cast<Eigen::Index>(p));

  const Eigen::VectorXd fitted = xm * b;
  const Eigen::VectorXd e = y - fitted;
  const double sse = e.squaredNorm();
  const int df_res = static_cast<int>(n - p);
  const double mse = df_res > 0 ? sse / df_res : kNaN;
  if (df_res == 0)
    fit.notes.push_back("as many terms as runs: the fit is exact and has no error estimate");

  fit.mean = mean;
  fit.response_min = y.minCoeff();
  fit.response_max = y.maxCoeff();
  const std::vector<double> bvec(b.data(), b.data() + b.size());
  const std::vector<double> natural = natural_coefficients(fit.terms, bvec, fit.factors);
  for (std::size_t t = 0; t < p; ++t) {
    const auto ti = static_cast<Eigen::Index>(t);
    Coefficient c;
    c.term = fit.terms[t].name;
    c.coded = b(ti);
    c.std_error = std::sqrt(mse * cov_unscaled(ti, ti));
    c.t = c.coded / c.std_error;
    c.p = t_p_value(c.t, df_res);
    c.natural = natural[t];
    if (t > 0) {
      const double centred = (xm.col(ti).array() - xm.col(ti).mean()).square().sum();
      c.vif = cov_unscaled(ti, ti) * centred;
      // Partial SS of a one-df term: b² / (XᵀX)⁻¹_jj, the residual-SS increase on dropping it.
      fit.anova.push_back(
          make_row(c.term, c.coded * c.coded / cov_unscaled(ti, ti), 1, mse, df_res));
    }
    fit.coefficients.push_back(c);
  }

  fit.model_row = make_row("model", sst - sse, static_cast<int>(p - 1), mse, df_res);
  fit.residual = plain_row("residual", sse, df_res);
  fit.total = plain_row("total", sst, static_cast<int>(n - 1));

  std::vector<double> gsum(groups, 0.0), gcount(groups, 0.0);
  for (std::size_t r = 0; r < n; ++r) {
    gsum[group[r]] += y(static_cast<Eigen::Index>(r));
    gcount[group[r]] += 1.0;
  }
  double sspe = 0.0;
  for (std::size_t r = 0; r < n; ++r) {
    const double d = y(static_cast<Eigen::Index>(r)) - gsum[group[r]] / gcount[group[r]];
    sspe += d * d;
  }
  const int df_pe = static_cast<int>(n - groups);
  const int df_lof = static_cast<int>(groups - p);
  fit.pure_error = plain_row("pure_error", sspe, df_pe);
  fit.lack_of_fit = make_row("lack_of_fit", sse - sspe, df_lof, fit.pure_error.ms, df_pe);
  fit.has_lack_of_fit = df_pe > 0 && df_lof > 0;
  if (df_pe == 0)
    fit.notes.push_back("no replicated factor settings: no pure error, no lack-of-fit test");
  else if (df_lof == 0)
    fit.notes.push_back("as many terms as distinct settings: no lack-of-fit test");
  // Replicates that agree exactly (a deterministic simulation run twice with one seed) give
  // no scale to test the lack of fit against: F would be infinite and p 0 for any model.
  if (fit.has_lack_of_fit && !(fit.pure_error.ms > 1e-14 * std::max(fit.total.ms, 1e-300))) {
    fit.lack_of_fit.f = kNaN;
    fit.lack_of_fit.p = kNaN;
    fit.notes.push_back(
        "the replicated settings agree exactly (zero pure error): no lack-of-fit test; "
        "replicates need independent samples (calibrate: design.seed_per_run)");
  }

  fit.r2 = 1.0 - sse / sst;
  fit.r2_adj = df_res > 0 ? 1.0 - (sse / df_res) / (sst / static_cast<double>(n - 1)) : kNaN;
  fit.std_dev = std::sqrt(mse);
  double press = 0.0;
  bool press_defined = true;
  for (std::size_t r = 0; r < n; ++r) {
    const auto ri = static_cast<Eigen::Index>(r);
    const double h = q_thin.row(ri).squaredNorm();
    fit.fitted.push_back(fitted(ri));
    fit.residuals.push_back(e(ri));
    fit.leverage.push_back(h);
    if (h > 1.0 - 1e-10)
      press_defined = false;
    else
      press += (e(ri) / (1.0 - h)) * (e(ri) / (1.0 - h));
  }
  fit.press = press_defined ? press : kNaN;
  fit.r2_pred = press_defined ? 1.0 - press / sst : kNaN;
  if (!press_defined)
    fit.notes.push_back(
        "a run has leverage 1 (it alone determines a term): PRESS and "
        "predicted R^2 are undefined");
  return fit;
}

ResponseSurfaceFit fit_response_surface(const DataTable& table, const std::string& response,
                                        std::vector<std::string> factors,
                                        const FitOptions& options) {
  const std::vector<double>& yv = table.numeric(response);
  if (factors.empty()) {
    for (const DataColumn& c : table.columns())
      if (c.numeric && c.name != response && c.name != "run" && c.name != "std_order")
        factors.push_back(c.name);
    if (factors.empty())
      throw FitError(table.source() + ": no numeric factor columns besides the response '" +
                     response + "'");
  }
  Eigen::MatrixXd x(static_cast<Eigen::Index>(table.rows()),
                    static_cast<Eigen::Index>(factors.size()));
  for (std::size_t j = 0; j < factors.size(); ++j) {
    if (factors[j] == response)
      throw FitError("--factors: '" + response + "' is the response, not a factor");
    for (std::size_t q = 0; q < j; ++q)
      if (factors[q] == factors[j])
        throw FitError("--factors: '" + factors[j] + "' is listed twice");
    const std::vector<double>& col = table.numeric(factors[j]);
    for (std::size_t r = 0; r < col.size(); ++r)
      x(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(j)) = col[r];
  }
  const Eigen::VectorXd y =
      Eigen::Map<const Eigen::VectorXd>(yv.data(), static_cast<Eigen::Index>(yv.size()));
  try {
    return fit_response_surface(x, y, factors, response, options);
  } catch (const FitError& e) {
    throw FitError(table.source() + ": " + e.what());
  }
}

double predict_coded(const ResponseSurfaceFit& fit, const Eigen::VectorXd& coded) {
  double y = 0.0;
  for (std::size_t t = 0; t < fit.terms.size(); ++t)
    y += fit.coefficients[t].coded * monomial(fit.terms[t].powers, coded);
  return y;
}

Eigen::VectorXd gradient_coded(const ResponseSurfaceFit& fit, const Eigen::VectorXd& coded) {
  const std::size_t k = fit.factors.size();
  Eigen::VectorXd g = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(k));
  for (std::size_t t = 0; t < fit.terms.size(); ++t) {
    const std::vector<int>& pw = fit.terms[t].powers;
    for (std::size_t i = 0; i < k; ++i) {
      if (pw[i] == 0) continue;
      std::vector<int> d = pw;
      --d[i];
      g(static_cast<Eigen::Index>(i)) += fit.coefficients[t].coded * pw[i] * monomial(d, coded);
    }
  }
  return g;
}

double predict_natural(const ResponseSurfaceFit& fit, const Eigen::VectorXd& natural) {
  Eigen::VectorXd z(natural.size());
  for (Eigen::Index i = 0; i < natural.size(); ++i)
    z(i) = fit.factors[static_cast<std::size_t>(i)].to_coded(natural(i));
  return predict_coded(fit, z);
}

std::vector<double> linear_coefficients(const ResponseSurfaceFit& fit) {
  std::vector<double> b(fit.factors.size(), 0.0);
  for (std::size_t t = 0; t < fit.terms.size(); ++t) {
    int order = 0;
    std::size_t which = 0;
    for (std::size_t i = 0; i < fit.factors.size(); ++i)
      if (fit.terms[t].powers[i] != 0) {
        order += fit.terms[t].powers[i];
        which = i;
      }
    if (order == 1) b[which] = fit.coefficients[t].coded;
  }
  return b;
}

}  // namespace furrow::doe
