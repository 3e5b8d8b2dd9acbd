#include "scenarios/calibration_run.h"

#include "furrow_version.h"
#include "io/plot_files.h"
#include "scenarios/sweep_run.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

namespace furrow::scenarios {

namespace fs = std::filesystem;
using nlohmann::ordered_json;

namespace {

std::string num(double x) {
  if (!std::isfinite(x)) return "nan";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", x);
  return buf;
}

ordered_json json_number(double x) {
  return std::isfinite(x) ? ordered_json(x) : ordered_json(nullptr);
}

ordered_json anova_json(const doe::AnovaRow& r) {
  return {{"term", r.term},          {"ss", json_number(r.ss)}, {"df", r.df},
          {"ms", json_number(r.ms)}, {"f", json_number(r.f)},   {"p", json_number(r.p)}};
}

// The design's coded matrix in run order.
Eigen::MatrixXd coded_in_run_order(const doe::Design& d) {
  Eigen::MatrixXd x(static_cast<Eigen::Index>(d.runs()), static_cast<Eigen::Index>(d.factors()));
  for (std::size_t r = 0; r < d.runs(); ++r)
    x.row(static_cast<Eigen::Index>(r)) = d.coded.row(static_cast<Eigen::Index>(d.run_order[r]));
  return x;
}

std::string design_tsv(const CalibrationConfig& cfg, const doe::Design& d) {
  const std::vector<doe::Factor> factors = design_factors(cfg);
  std::ostringstream os;
  os << "# " << doe::to_string(d.type) << " design, " << d.runs() << " runs (" << cfg.source_path
     << "); case NNNN = run NNNN\nrun\tstd_order\tpoint_type";
  for (const doe::Factor& f : factors) os << "\t" << f.name;
  for (const doe::Factor& f : factors) os << "\t" << f.name << "_coded";
  os << "\n";
  for (std::size_t r = 0; r < d.runs(); ++r) {
    const auto s = static_cast<Eigen::Index>(d.run_order[r]);
    os << r << "\t" << d.run_order[r] << "\t" << doe::to_string(d.point_types[d.run_order[r]]);
    for (std::size_t j = 0; j < factors.size(); ++j)
      os << "\t" << value_text(doe::decode(d.coded(s, static_cast<Eigen::Index>(j)), factors[j]));
    for (std::size_t j = 0; j < factors.size(); ++j)
      os << "\t" << value_text(d.coded(s, static_cast<Eigen::Index>(j)));
    os << "\n";
  }
  return os.str();
}

std::string case_name(std::size_t i, std::size_t n) { return case_dir_name(i, n); }

}  // namespace

std::optional<double> summary_number(const fs::path& summary_json, const std::string& key) {
  std::ifstream in(summary_json);
  if (!in) return std::nullopt;
  nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  if (j.is_discarded()) return std::nullopt;
  std::size_t start = 0;
  while (true) {  // "a.b": nested objects
    const std::size_t dot = key.find('.', start);
    const std::string part = key.substr(start, dot == std::string::npos ? dot : dot - start);
    if (!j.is_object() || !j.contains(part)) return std::nullopt;
    j = j[part];
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  if (!j.is_number()) return std::nullopt;
  return j.get<double>();
}

CalibrationResult run_calibration(const CalibrationConfig& cfg, const CalibrationRunOptions& opts,
                                  std::ostream& progress) {
  CalibrationResult res;
  const doe::Design design = doe::make_design(cfg.design);
  const std::vector<doe::Factor> factors = design_factors(cfg);
  write_text_atomic(opts.out_dir / "design.tsv", design_tsv(cfg, design));

  // --- the design's cases (resumable through the sweep machinery)
  const SweepConfig sweep = design_sweep(cfg, design);
  res.cases = design.runs();
  std::vector<std::size_t> all(res.cases);
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  SweepRunOptions so;
  so.out_dir = opts.out_dir;
  so.executable = opts.executable;
  so.jobs = opts.jobs;
  so.threads = opts.threads;
  so.force = opts.force;
  so.prefix = "calibrate: ";
  progress << "calibrate: " << doe::to_string(design.type) << " design, " << res.cases
           << " runs of " << cfg.scenario.name << ", response " << cfg.response << "\n";
  const SweepRunResult ran = run_sweep_cases(sweep, all, so, progress);

  std::ostringstream report;
  report << "calibration " << cfg.source_path << ": " << doe::to_string(design.type) << " design, "
         << res.cases << " runs of " << cfg.scenario.name << "\n";
  std::ostringstream table;
  table << "run";
  for (const doe::Factor& f : factors) table << "\t" << f.name;
  table << "\t" << cfg.response << "\n";
  std::vector<std::size_t> missing;   // no summary: failed or not finished
  std::vector<std::size_t> no_value;  // finished, but the test could not measure it (null)
  for (std::size_t r = 0; r < res.cases; ++r) {
    const fs::path summary = opts.out_dir / "cases" / case_name(r, res.cases) / "summary.json";
    const std::optional<double> y = summary_number(summary, cfg.response);
    if (!y) {
      std::error_code ec;
      (fs::exists(summary, ec) ? no_value : missing).push_back(r);
      res.responses.push_back(std::nan(""));
      continue;
    }
    res.responses.push_back(*y);
    table << r;
    const auto s = static_cast<Eigen::Index>(design.run_order[r]);
    for (std::size_t j = 0; j < factors.size(); ++j)
      table << "\t"
            << value_text(doe::decode(design.coded(s, static_cast<Eigen::Index>(j)), factors[j]));
    table << "\t" << value_text(*y) << "\n";
  }
  write_text_atomic(opts.out_dir / "responses.tsv", table.str());
  res.failed = ran.failed;
  if (!missing.empty() || !no_value.empty()) {
    auto list = [&](const std::vector<std::size_t>& v) {
      std::string l;
      for (std::size_t r : v) {
        l += ' ';
        l += case_name(r, res.cases);
      }
      return l;
    };
    res.report = report.str();
    if (!missing.empty())
      res.report += std::string("  no summary from case(s)") + list(missing) +
                    " (failed or not finished: see their log.txt); rerun to resume\n";
    if (!no_value.empty())
      res.report += std::string("  case(s)") + list(no_value) + " finished without a number for '" +
                    cfg.response + "' (the test could not measure it there: see their " +
                    "summary.json); no surface is fitted to a partial design\n";
    write_text_atomic(opts.out_dir / "calibration.txt", res.report);
    return res;
  }

  (void)merge_sweep(sweep, opts.out_dir);  // sweep.csv/json and response-vs-factor plots

  // --- fit and optimise
  std::vector<std::string> names;
  for (const doe::Factor& f : factors) names.push_back(f.name);
  doe::FitOptions fo;
  fo.model = cfg.model;
  fo.coded = true;  // the design's own coding: exact also for a rotatable CCD's ±α
  const Eigen::VectorXd observed =
      Eigen::Map<const Eigen::VectorXd>(res.responses.data(), static_cast<Eigen::Index>(res.cases));
  res.fit =
      doe::fit_response_surface(coded_in_run_order(design), observed, names, cfg.response, fo);
  doe::OptimiseOptions oo;
  oo.goal = cfg.goal == CalibrationGoal::target     ? doe::Goal::Target
            : cfg.goal == CalibrationGoal::minimize ? doe::Goal::Minimise
                                                    : doe::Goal::Maximise;
  oo.target = cfg.target;
  oo.box = 1.0;  // within the factors' low/high
  res.optimum = doe::optimise(*res.fit, oo);
  std::vector<double> natural;
  for (std::size_t j = 0; j < factors.size(); ++j)
    natural.push_back(doe::decode(res.optimum->best.coded[j], factors[j]));

  const doe::ResponseSurfaceFit& fit = *res.fit;
  report << "  model " << doe::to_string(fit.model) << ": R2 " << num(fit.r2) << ", adjusted "
         << num(fit.r2_adj) << ", predicted " << num(fit.r2_pred);
  if (fit.has_lack_of_fit && std::isfinite(fit.lack_of_fit.p))
    report << ", lack of fit p " << num(fit.lack_of_fit.p);
  for (const std::string& n : fit.notes) report << "\n  note: " << n;
  report << "\n  coded coefficients:";
  for (const doe::Coefficient& c : fit.coefficients)
    report << " " << c.term << " " << num(c.coded) << " (p " << num(c.p) << ");";
  report << "\n  optimum (" << doe::to_string(oo.goal);
  if (oo.goal == doe::Goal::Target) report << " " << num(cfg.target);
  report << "):";
  for (std::size_t j = 0; j < factors.size(); ++j)
    report << " " << factors[j].name << " = " << num(natural[j]);
  report << "; predicted " << num(res.optimum->best.predicted) << "\n";
  if (!res.optimum->reached)
    report << "  the target is outside what the fitted surface reaches in the design box ["
           << num(res.optimum->reachable_min) << ", " << num(res.optimum->reachable_max)
           << "]: the closest setting is reported\n";
  if (!res.optimum->unique) report << "  " << res.optimum->note << "\n";

  // --- verification at the optimum
  if (cfg.verify) {
    const SweepConfig point = point_sweep(cfg, natural, res.cases);
    const std::size_t n = enumerate_cases(point).size();
    SweepRunOptions vo = so;
    vo.out_dir = opts.out_dir / "verify";
    vo.jobs = std::min<int>(opts.jobs, static_cast<int>(n));
    vo.threads = std::max(1, opts.jobs * opts.threads / vo.jobs);  // every core at work
    vo.force = true;  // a new optimum (more cases, another model) replaces the old check
    vo.prefix = "calibrate (verify): ";
    std::vector<std::size_t> which(n);
    for (std::size_t i = 0; i < n; ++i) which[i] = i;
    const SweepRunResult v = run_sweep_cases(point, which, vo, progress);
    for (std::size_t i = 0; i < n; ++i)
      if (const auto y =
              summary_number(vo.out_dir / "cases" / case_name(i, n) / "summary.json", cfg.response))
        res.verified_runs.push_back(*y);
    if (res.verified_runs.size() == n) {
      double mean = 0.0;
      for (double y : res.verified_runs) mean += y / static_cast<double>(n);
      double ss = 0.0;
      for (double y : res.verified_runs) ss += (y - mean) * (y - mean);
      res.verified = mean;
      res.verified_sd = n > 1 ? std::sqrt(ss / static_cast<double>(n - 1)) : 0.0;
    } else {
      res.verify_failure = v.failed.empty() ? "a run gave no number for the response"
                                            : "a run failed (see verify/cases/*/log.txt)";
    }
  }
  if (res.verified) {
    report << "  verified: the test at the optimum gives " << num(*res.verified);
    if (res.verified_runs.size() > 1)
      report << " (mean of " << res.verified_runs.size() << " runs of other seeds, sd "
             << num(res.verified_sd) << ", standard error "
             << num(res.verified_sd / std::sqrt(double(res.verified_runs.size()))) << ")";
    if (oo.goal == doe::Goal::Target) {
      const double err = *res.verified - cfg.target;
      report << " against the target " << num(cfg.target) << ": error " << num(err);
      if (cfg.target != 0.0) report << " (" << num(100.0 * err / cfg.target) << " %)";
    }
    report << "; the surface predicted " << num(res.optimum->best.predicted) << "\n";
  } else if (cfg.verify) {
    report << "  verification: " << res.verify_failure << "\n";
  }
  res.report = report.str();

  // --- files
  ordered_json j;
  j["calibration"] = cfg.source_path;
  j["furrowsim_version"] = std::string(kVersionText);
  j["scenario"] = cfg.scenario.path;
  j["set"] = cfg.set;
  j["response"] = cfg.response;
  j["goal"] = doe::to_string(oo.goal);
  j["target"] = oo.goal == doe::Goal::Target ? ordered_json(cfg.target) : ordered_json(nullptr);
  ordered_json fj = ordered_json::array();
  for (const CalibrationFactor& f : cfg.factors)
    fj.push_back({{"name", f.name},
                  {"key", f.key.empty() ? "materials_set: " + f.material_key : f.key},
                  {"low", f.low},
                  {"high", f.high}});
  j["factors"] = fj;
  j["design"] = {
      {"type", doe::to_string(design.type)},
      {"runs", design.runs()},
      {"center_points", cfg.design.centre_points},
      {"seed", cfg.design.seed},
      {"seed_per_run", cfg.seed_key.empty() ? ordered_json(nullptr) : ordered_json(cfg.seed_key)},
      {"randomized", cfg.design.randomise}};
  ordered_json coefs = ordered_json::array();
  for (const doe::Coefficient& c : fit.coefficients)
    coefs.push_back({{"term", c.term}, {"coded", c.coded}, {"p", json_number(c.p)}});
  ordered_json anova = ordered_json::array();
  for (const doe::AnovaRow& r : fit.anova) anova.push_back(anova_json(r));
  j["fit"] = {
      {"model", doe::to_string(fit.model)},
      {"coefficients", coefs},
      {"r2", json_number(fit.r2)},
      {"r2_adj", json_number(fit.r2_adj)},
      {"r2_pred", json_number(fit.r2_pred)},
      {"anova", anova},
      {"residual", anova_json(fit.residual)},
      {"lack_of_fit", fit.has_lack_of_fit ? anova_json(fit.lack_of_fit) : ordered_json(nullptr)},
      {"pure_error", fit.has_lack_of_fit ? anova_json(fit.pure_error) : ordered_json(nullptr)}};
  ordered_json opt;
  ordered_json nat = ordered_json::object(), cod = ordered_json::object();
  for (std::size_t k = 0; k < factors.size(); ++k) {
    nat[factors[k].name] = natural[k];
    cod[factors[k].name] = res.optimum->best.coded[k];
  }
  opt["natural"] = nat;
  opt["coded"] = cod;
  opt["predicted"] = res.optimum->best.predicted;
  opt["desirability"] = res.optimum->best.desirability;
  opt["reached"] = res.optimum->reached;
  opt["unique"] = res.optimum->unique;
  opt["solution_dimension"] = res.optimum->solution_dimension;
  opt["note"] = res.optimum->note;
  opt["pick_rule"] = res.optimum->pick_rule;
  opt["desirability_form"] = res.optimum->desirability_form;
  ordered_json alts = ordered_json::array();
  for (const doe::OptimumPoint& a : res.optimum->alternatives) {
    ordered_json an = ordered_json::object();
    for (std::size_t k = 0; k < factors.size(); ++k)
      an[factors[k].name] = doe::decode(a.coded[k], factors[k]);
    alts.push_back({{"natural", an}, {"predicted", a.predicted}});
  }
  opt["alternatives"] = alts;
  j["optimum"] = opt;
  j["verified"] = res.verified ? ordered_json(*res.verified) : ordered_json(nullptr);
  j["verified_runs"] = res.verified_runs;
  j["verified_sd"] = res.verified_sd;
  if (res.verified && oo.goal == doe::Goal::Target) {
    j["error"] = *res.verified - cfg.target;
    j["relative_error"] = cfg.target != 0.0
                              ? ordered_json((*res.verified - cfg.target) / cfg.target)
                              : ordered_json(nullptr);
  }
  write_text_atomic(opts.out_dir / "calibration.json", j.dump(2) + "\n");
  write_text_atomic(opts.out_dir / "calibration.txt", res.report);

  // Parity plot: observed against predicted, the 1:1 line, the target and the check.
  io::SvgPlot plot;
  plot.title = "calibration: " + cfg.response + " observed vs fitted";
  plot.x_label = "fitted " + cfg.response;
  io::SvgPanel panel;
  panel.y_label = "observed " + cfg.response;
  io::SvgSeries runs{"design runs", res.responses, "#1f77b4", fit.fitted, false, true};
  const auto [lo, hi] = std::minmax_element(res.responses.begin(), res.responses.end());
  panel.series.push_back(runs);
  panel.series.push_back({"1:1", {*lo, *hi}, "#7f7f7f", {*lo, *hi}, true, false});
  if (res.verified)
    panel.series.push_back(
        {"at the optimum", {*res.verified}, "#d62728", {res.optimum->best.predicted}, false, true});
  if (oo.goal == doe::Goal::Target) panel.reference_lines.push_back(cfg.target);
  plot.panels.push_back(panel);
  (void)io::write_plot(plot, opts.out_dir / "plots" / "parity");
  return res;
}

}  // namespace furrow::scenarios
