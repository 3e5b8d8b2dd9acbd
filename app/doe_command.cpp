#include "app/doe_command.h"

#include "doe/data_table.h"
#include "doe/design.h"
#include "doe/optimise.h"
#include "doe/response_surface.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

namespace furrow::app {

using namespace furrow::doe;
using nlohmann::json;

struct DoeOptions {
  CLI::App* design = nullptr;
  CLI::App* fit = nullptr;
  CLI::App* optimize = nullptr;
  CLI::App* steepest = nullptr;
  // design
  std::string type;
  int factors = 0;
  int runs = 0;
  std::string generators;
  int centre = 0;
  std::uint64_t seed = 1;
  bool no_randomise = false;
  std::vector<std::string> factor_specs;
  // fit, optimize, steepest
  std::string data;
  std::string response;
  bool coded = false;
  std::string model = "quadratic";
  std::string factor_list;
  bool json_out = false;
  // optimize
  double target = std::numeric_limits<double>::quiet_NaN();
  bool minimize = false;
  bool maximize = false;
  double tolerance = 0.0;
  double box = 1.0;
  // steepest
  bool descent = false;
  double step = 0.5;
  int points = 5;
  // every subcommand
  std::string out;
};

namespace {

class UsageError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

std::string num(double v, int precision = 6) {
  if (std::isnan(v)) return "-";
  std::ostringstream s;
  s.precision(precision);
  s << v;
  return s.str();
}

std::string pad(const std::string& s, std::size_t w) {
  return s.size() >= w ? s + " " : s + std::string(w - s.size(), ' ');
}
std::string rpad(const std::string& s, std::size_t w) {
  return s.size() >= w ? " " + s : std::string(w - s.size(), ' ') + s;
}

// "name:low:high" (the name may itself hold colons: the last two fields are the numbers).
Factor parse_factor(const std::string& spec) {
  const auto c2 = spec.rfind(':');
  const auto c1 = c2 == std::string::npos || c2 == 0 ? std::string::npos : spec.rfind(':', c2 - 1);
  const std::string form =
      "--factor '" + spec + "': expected name:low:high with numbers low < high";
  if (c1 == std::string::npos || c1 == 0) throw UsageError(form);
  Factor f;
  f.name = spec.substr(0, c1);
  try {
    std::size_t used = 0;
    const std::string lo = spec.substr(c1 + 1, c2 - c1 - 1), hi = spec.substr(c2 + 1);
    f.low = std::stod(lo, &used);
    if (used != lo.size()) throw std::invalid_argument(lo);
    f.high = std::stod(hi, &used);
    if (used != hi.size()) throw std::invalid_argument(hi);
  } catch (const std::logic_error&) {
    throw UsageError(form);
  }
  if (!(f.high > f.low) || !std::isfinite(f.low) || !std::isfinite(f.high)) throw UsageError(form);
  return f;
}

std::vector<std::string> split_list(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

// Writes to --out if given, else stdout.
void emit(const DoeOptions& o, const std::string& text) {
  if (o.out.empty()) {
    std::cout << text;
    return;
  }
  std::ofstream f(o.out, std::ios::binary);
  f << text;
  if (!f.good()) throw std::runtime_error("--out " + o.out + ": cannot write");
}

int run_design(const DoeOptions& o) {
  std::vector<Factor> factors;
  for (const std::string& s : o.factor_specs) factors.push_back(parse_factor(s));
  DesignSpec spec;
  spec.type = parse_design_type(o.type);
  spec.factors = o.factors;
  if (!factors.empty()) {
    if (o.factors != 0 && o.factors != static_cast<int>(factors.size()))
      throw UsageError("--factors " + std::to_string(o.factors) + " but " +
                       std::to_string(factors.size()) + " --factor ranges were given");
    spec.factors = static_cast<int>(factors.size());
  }
  if (spec.factors == 0) throw UsageError("doe design: give --factors K or the --factor ranges");
  spec.runs = o.runs;
  spec.generators = split_generators(o.generators);
  spec.centre_points = o.centre;
  spec.randomise = !o.no_randomise;
  spec.seed = o.seed;
  const Design d = make_design(spec);
  const Eigen::MatrixXd values = factors.empty() ? d.coded : decode(d.coded, factors);

  std::ostringstream s;
  s << "# furrowsim doe design --type " << to_string(d.type) << ": " << d.note << "; " << d.runs()
    << " runs"
    << (spec.centre_points > 0 ? " incl. " + std::to_string(spec.centre_points) + " centre" : "")
    << (spec.randomise ? ", run order randomised with seed " + std::to_string(spec.seed)
                       : ", standard order")
    << "; " << (factors.empty() ? "coded levels" : "natural units") << "\n";
  s << "run\tstd_order\tpoint_type";
  for (std::size_t j = 0; j < d.factors(); ++j)
    s << "\t" << (factors.empty() ? d.letters[j] : factors[j].name);
  s << "\n";
  char buf[64];
  for (std::size_t r = 0; r < d.runs(); ++r) {
    const std::size_t i = d.run_order[r];
    s << r + 1 << "\t" << i + 1 << "\t" << to_string(d.point_types[i]);
    for (std::size_t j = 0; j < d.factors(); ++j) {
      std::snprintf(buf, sizeof buf, "%.10g",
                    values(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)));
      s << "\t" << buf;
    }
    s << "\n";
  }
  emit(o, s.str());
  if (!o.out.empty())
    std::cout << "doe design: " << d.runs() << " runs of " << d.factors() << " factors (" << d.note
              << ") written to " << o.out << "\n";
  return 0;
}

ResponseSurfaceFit fit_from(const DoeOptions& o, ModelOrder order) {
  const DataTable table = read_data_table(o.data);
  FitOptions fo;
  fo.model = order;
  fo.coded = o.coded;
  return fit_response_surface(table, o.response, split_list(o.factor_list), fo);
}

json row_json(const AnovaRow& r) {
  return {{"term", r.term}, {"ss", r.ss}, {"df", r.df}, {"ms", r.ms}, {"f", r.f}, {"p", r.p}};
}

json fit_json(const ResponseSurfaceFit& f) {
  json j;
  j["response"] = f.response;
  j["model"] = to_string(f.model);
  j["coding"] =
      f.data_coded ? "as given (--coded)" : "linear from each column's min and max to [-1, 1]";
  j["runs"] = f.runs;
  j["distinct_settings"] = f.distinct_settings;
  j["factors"] = json::array();
  for (const FactorCoding& c : f.factors)
    j["factors"].push_back({{"name", c.name}, {"low", c.low}, {"high", c.high}});
  j["coefficients"] = json::array();
  for (const Coefficient& c : f.coefficients)
    j["coefficients"].push_back({{"term", c.term},
                                 {"coded", c.coded},
                                 {"natural", c.natural},
                                 {"std_error", c.std_error},
                                 {"t", c.t},
                                 {"p", c.p},
                                 {"vif", c.vif}});
  j["r2"] = f.r2;
  j["r2_adj"] = f.r2_adj;
  j["r2_pred"] = f.r2_pred;
  j["press"] = f.press;
  j["std_dev"] = f.std_dev;
  j["mean"] = f.mean;
  j["ss_type"] = "partial (type III)";
  j["model_anova"] = row_json(f.model_row);
  j["anova"] = json::array();
  for (const AnovaRow& r : f.anova) j["anova"].push_back(row_json(r));
  j["residual"] = row_json(f.residual);
  j["lack_of_fit"] = row_json(f.lack_of_fit);
  j["pure_error"] = row_json(f.pure_error);
  j["total"] = row_json(f.total);
  j["notes"] = f.notes;
  return j;
}

std::string fit_text(const ResponseSurfaceFit& f) {
  std::ostringstream s;
  s << "response " << f.response << ": " << to_string(f.model) << " model, " << f.runs
    << " runs at " << f.distinct_settings << " distinct settings; factors "
    << (f.data_coded ? "taken as coded (--coded)"
                     : "coded linearly from each column's min and max to [-1, 1]")
    << "\n";
  std::size_t w = 10;
  for (const Coefficient& c : f.coefficients) w = std::max(w, c.term.size() + 4);
  if (!f.data_coded)
    for (const FactorCoding& c : f.factors)
      s << "  " << pad(c.name, w) << "-1 = " << num(c.low) << ", +1 = " << num(c.high) << "\n";
  s << "\n"
    << pad("term", w) << rpad("coded", 12) << rpad("std error", 12) << rpad("t", 10)
    << rpad("p", 11) << rpad("VIF", 8) << rpad("natural", 14) << "\n";
  for (const Coefficient& c : f.coefficients)
    s << pad(c.term, w) << rpad(num(c.coded), 12) << rpad(num(c.std_error, 4), 12)
      << rpad(num(c.t, 4), 10) << rpad(num(c.p, 4), 11) << rpad(num(c.vif, 4), 8)
      << rpad(num(c.natural), 14) << "\n";
  s << "\nANOVA (partial, type III, sums of squares)\n"
    << pad("source", w) << rpad("SS", 14) << rpad("df", 5) << rpad("MS", 14) << rpad("F", 11)
    << rpad("p", 11) << "\n";
  auto line = [&](const AnovaRow& r, const std::string& label) {
    s << pad(label, w) << rpad(num(r.ss), 14) << rpad(std::to_string(r.df), 5)
      << rpad(num(r.ms), 14) << rpad(num(r.f), 11) << rpad(num(r.p, 4), 11) << "\n";
  };
  line(f.model_row, "model");
  for (const AnovaRow& r : f.anova) line(r, "  " + r.term);
  line(f.residual, "residual");
  line(f.lack_of_fit, "  lack of fit");
  line(f.pure_error, "  pure error");
  line(f.total, "total");
  s << "\nR^2 " << num(f.r2, 4) << ", adjusted R^2 " << num(f.r2_adj, 4) << ", predicted R^2 "
    << num(f.r2_pred, 4) << " (PRESS " << num(f.press) << "); std. dev. " << num(f.std_dev, 4)
    << ", mean " << num(f.mean) << "\n";
  for (const std::string& n : f.notes) s << "note: " << n << "\n";
  return s.str();
}

json point_json(const ResponseSurfaceFit& f, const OptimumPoint& p) {
  json coded = json::object(), natural = json::object();
  for (std::size_t i = 0; i < f.factors.size(); ++i) {
    coded[f.factors[i].name] = p.coded[i];
    natural[f.factors[i].name] = p.natural[i];
  }
  return {{"coded", coded},
          {"natural", natural},
          {"predicted", p.predicted},
          {"desirability", p.desirability}};
}

int run_fit(const DoeOptions& o) {
  const ResponseSurfaceFit f = fit_from(o, parse_model_order(o.model));
  emit(o, o.json_out ? fit_json(f).dump(2) + "\n" : fit_text(f));
  return 0;
}

int run_optimize(const DoeOptions& o) {
  const int goals = (std::isnan(o.target) ? 0 : 1) + (o.minimize ? 1 : 0) + (o.maximize ? 1 : 0);
  if (goals != 1)
    throw UsageError("doe optimize: give exactly one of --target V, --minimize, --maximize");
  const ResponseSurfaceFit f = fit_from(o, parse_model_order(o.model));
  OptimiseOptions oo;
  oo.goal = o.minimize ? Goal::Minimise : (o.maximize ? Goal::Maximise : Goal::Target);
  if (oo.goal == Goal::Target) oo.target = o.target;
  oo.tolerance = o.tolerance;
  oo.box = o.box;
  oo.seed = o.seed;
  const OptimiseResult r = optimise(f, oo);
  if (o.json_out) {
    json j;
    j["response"] = f.response;
    j["model"] = to_string(f.model);
    j["goal"] = to_string(r.goal);
    if (r.goal == Goal::Target) j["target"] = r.target;
    j["best"] = point_json(f, r.best);
    j["reached"] = r.reached;
    j["unique"] = r.unique;
    j["solution_dimension"] = r.solution_dimension;
    j["note"] = r.note;
    j["pick_rule"] = r.pick_rule;
    j["desirability_form"] = r.desirability_form;
    j["alternatives"] = json::array();
    for (const OptimumPoint& p : r.alternatives) j["alternatives"].push_back(point_json(f, p));
    j["reachable_min"] = r.reachable_min;
    j["reachable_max"] = r.reachable_max;
    j["tolerance"] = r.tolerance;
    j["box_coded"] = o.box;
    j["starts"] = r.starts;
    emit(o, j.dump(2) + "\n");
    return 0;
  }
  std::ostringstream s;
  s << "optimise " << f.response << " (" << to_string(f.model) << " model) in the coded box [-"
    << num(o.box) << ", " << num(o.box) << "]^" << f.factors.size() << ": "
    << (r.goal == Goal::Target ? "target " + num(r.target) : to_string(r.goal)) << "\n";
  std::size_t w = 8;
  for (const FactorCoding& c : f.factors) w = std::max(w, c.name.size() + 2);
  s << pad("factor", w) << rpad("coded", 12) << rpad("natural", 14) << "\n";
  for (std::size_t i = 0; i < f.factors.size(); ++i)
    s << pad(f.factors[i].name, w) << rpad(num(r.best.coded[i]), 12)
      << rpad(num(r.best.natural[i]), 14) << "\n";
  s << "predicted " << f.response << " = " << num(r.best.predicted) << ", desirability "
    << num(r.best.desirability, 4) << " (" << r.desirability_form << ")\n"
    << "reachable within the box: [" << num(r.reachable_min) << ", " << num(r.reachable_max)
    << "]\n"
    << r.note << "\n"
    << "pick rule: " << r.pick_rule << "\n";
  if (!r.alternatives.empty()) {
    s << "alternatives (natural units):\n";
    for (const OptimumPoint& p : r.alternatives) {
      s << " ";
      for (std::size_t i = 0; i < f.factors.size(); ++i)
        s << " " << f.factors[i].name << "=" << num(p.natural[i], 5);
      s << "  -> " << num(p.predicted) << "\n";
    }
  }
  emit(o, s.str());
  return 0;
}

int run_steepest(const DoeOptions& o) {
  const ResponseSurfaceFit f = fit_from(o, ModelOrder::Linear);
  const std::vector<double> b = linear_coefficients(f);
  std::vector<Factor> ranges;
  for (const FactorCoding& c : f.factors) ranges.push_back({c.name, c.low, c.high});
  const std::vector<PathPoint> path = steepest_path(b, ranges, o.step, o.points, !o.descent);
  std::size_t lead = 0;
  for (std::size_t i = 1; i < b.size(); ++i)
    if (std::abs(b[i]) > std::abs(b[lead])) lead = i;
  auto predicted = [&](const PathPoint& p) {
    return predict_coded(f, Eigen::Map<const Eigen::VectorXd>(
                                p.coded.data(), static_cast<Eigen::Index>(p.coded.size())));
  };
  if (o.json_out) {
    json j;
    j["response"] = f.response;
    j["direction"] = o.descent ? "descent" : "ascent";
    j["step_coded"] = o.step;
    j["lead_factor"] = f.factors[lead].name;
    j["r2"] = f.r2;
    j["coefficients"] = json::object();
    for (const Coefficient& c : f.coefficients) j["coefficients"][c.term] = c.coded;
    j["path"] = json::array();
    for (const PathPoint& p : path) {
      json coded = json::object(), natural = json::object();
      for (std::size_t i = 0; i < f.factors.size(); ++i) {
        coded[f.factors[i].name] = p.coded[i];
        natural[f.factors[i].name] = p.natural[i];
      }
      j["path"].push_back({{"distance_coded", p.distance_coded},
                           {"coded", coded},
                           {"natural", natural},
                           {"predicted_first_order", predicted(p)}});
    }
    emit(o, j.dump(2) + "\n");
    return 0;
  }
  std::ostringstream s;
  s << "steepest " << (o.descent ? "descent" : "ascent") << " of " << f.response
    << " from the first-order fit (R^2 " << num(f.r2, 4) << "); lead factor "
    << f.factors[lead].name << " (coded coefficient " << num(b[lead]) << "), step " << num(o.step)
    << " coded\n";
  s << rpad("step", 5) << rpad("distance", 10);
  for (const FactorCoding& c : f.factors)
    s << rpad(c.name, std::max<std::size_t>(12, c.name.size() + 2));
  s << rpad("y_first_order", 15) << "\n";
  for (std::size_t m = 0; m < path.size(); ++m) {
    s << rpad(std::to_string(m), 5) << rpad(num(path[m].distance_coded), 10);
    for (std::size_t i = 0; i < f.factors.size(); ++i)
      s << rpad(num(path[m].natural[i]), std::max<std::size_t>(12, f.factors[i].name.size() + 2));
    s << rpad(num(predicted(path[m])), 15) << "\n";
  }
  s << "(factor values in natural units; the first-order prediction is only a guide beyond the "
       "design region)\n";
  emit(o, s.str());
  return 0;
}

void add_data_options(CLI::App* sub, DoeOptions& o, bool model) {
  sub->add_option("data", o.data, "Data table (TSV or CSV with a header row)")
      ->required()
      ->check(CLI::ExistingFile);
  sub->add_option("--response", o.response, "Response column")->required();
  sub->add_flag("--coded", o.coded, "The factor columns are already coded (-1 … +1)");
  if (model)
    sub->add_option("--model", o.model, "linear, interaction or quadratic (default quadratic)");
  sub->add_option("--factors", o.factor_list,
                  "Factor columns, comma-separated (default: every other numeric column except "
                  "run and std_order)");
  sub->add_flag("--json", o.json_out, "JSON instead of the readable table");
  sub->add_option("--out", o.out, "Write to this file instead of standard output");
}

}  // namespace

DoeCommand add_doe_command(CLI::App& app) {
  auto o = std::make_shared<DoeOptions>();
  auto* doe = app.add_subcommand("doe", "Design of experiments: design, fit, optimize, steepest");
  doe->require_subcommand(1);

  o->design = doe->add_subcommand("design", "Generate a design table (TSV)");
  o->design->add_option("--type", o->type, "pb, full, fractional, ccf, ccd or bbd")->required();
  o->design->add_option("--factors", o->factors, "Number of factors K")->check(CLI::Range(1, 25));
  o->design->add_option("--runs", o->runs, "Plackett-Burman runs N (default: smallest N > K)")
      ->check(CLI::Range(1, 100000));
  o->design->add_option("--generators", o->generators,
                        "Fractional factorial generators, e.g. \"D=ABC,E=ABD\"");
  o->design->add_option("--center,--centre", o->centre, "Centre-point replicates")
      ->check(CLI::Range(0, 10000));
  o->design->add_option("--seed", o->seed, "Seed of the randomised run order (default 1)");
  o->design->add_flag("--no-randomise,--no-randomize", o->no_randomise, "Keep the standard order");
  o->design->add_option("--factor", o->factor_specs,
                        "Factor name:low:high in natural units (repeatable, in order)");
  o->design->add_option("--out", o->out, "Write the TSV here instead of standard output");

  o->fit = doe->add_subcommand("fit", "Fit a response surface with its ANOVA");
  add_data_options(o->fit, *o, true);

  o->optimize = doe->add_subcommand("optimize", "Optimise a fitted surface (desirability)");
  o->optimize->alias("optimise");
  add_data_options(o->optimize, *o, true);
  auto* target = o->optimize->add_option("--target", o->target, "Target response value");
  auto* mn = o->optimize->add_flag("--minimize,--minimise", o->minimize, "Minimise the response");
  auto* mx = o->optimize->add_flag("--maximize,--maximise", o->maximize, "Maximise the response");
  target->excludes(mn)->excludes(mx);
  mn->excludes(mx);
  o->optimize->add_option("--tolerance", o->tolerance,
                          "|y - target| that counts as reached (default 1e-6 x response range)");
  o->optimize->add_option("--box", o->box, "Coded half-width of the search box (default 1)")
      ->check(CLI::PositiveNumber);
  o->optimize->add_option("--seed", o->seed, "Seed of the random starts (default 1)");

  o->steepest = doe->add_subcommand("steepest", "Path of steepest ascent from a first-order fit");
  add_data_options(o->steepest, *o, false);
  o->steepest->add_flag("--descent", o->descent, "Steepest descent instead of ascent");
  o->steepest->add_option("--step", o->step, "Coded step of the lead factor (default 0.5)")
      ->check(CLI::PositiveNumber);
  o->steepest->add_option("--points", o->points, "Points after the centre (default 5)")
      ->check(CLI::Range(1, 1000));
  return DoeCommand(doe, o);
}

int DoeCommand::run() const {
  const DoeOptions& o = *opts_;
  try {
    if (o.design->parsed()) return run_design(o);
    if (o.fit->parsed()) return run_fit(o);
    if (o.optimize->parsed()) return run_optimize(o);
    if (o.steepest->parsed()) return run_steepest(o);
    std::cerr << "error: doe: choose design, fit, optimize or steepest\n";
    return 2;
  } catch (const DataTableError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  } catch (const FitError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  } catch (const DesignError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  } catch (const UsageError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace furrow::app
