#include "scenarios/sweep_run.h"

#include "furrow_version.h"
#include "io/svg_plot.h"
#include "scenarios/child_process.h"
#include "scenarios/config_reader.h"

#include <unistd.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <deque>
#include <fstream>
#include <limits>
#include <map>
#include <numeric>
#include <ostream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace furrow::scenarios {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr const char* kCaseFile = "case.json";
constexpr const char* kSummaryFile = "summary.json";
constexpr const char* kRunInfoFile = "run_info.json";
constexpr const char* kLogFile = "log.txt";

fs::path case_dir(const fs::path& out, std::size_t index, std::size_t count) {
  return out / "cases" / case_dir_name(index, count);
}

// The parsed JSON in `p`, or a discarded value if it is absent or unreadable (a run stopped
// while writing it).
json read_json(const fs::path& p) {
  std::ifstream in(p);
  if (!in) return json(json::value_t::discarded);
  return json::parse(in, nullptr, false);
}

// The parts of case.json that identify a case; the rest is informational. A case in a shared
// store of runs (SweepRunOptions::case_dirs) is the same run whatever its index in a sweep.
json identity(const json& record, bool with_index = true) {
  json id;
  for (const char* k : {"index", "scenario", "set"})
    if (record.is_object() && record.contains(k) && (with_index || std::string(k) != "index"))
      id[k] = record[k];
  return id;
}

// The variable value as a table cell: a number when the variable is numeric.
json value_json(const SweepVariable& v, std::size_t i) {
  if (v.numeric) return v.numbers[i];
  return v.values[i];
}

std::string last_lines(const fs::path& p, std::size_t n) {
  std::ifstream in(p);
  std::deque<std::string> lines;
  std::string line;
  while (std::getline(in, line)) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    lines.push_back(line);
    if (lines.size() > n) lines.pop_front();
  }
  std::string s;
  for (const std::string& l : lines) s += "    | " + l + "\n";
  return s;
}

// In a designed set an empty value leaves its key unset in that case (the scenario's own
// value): a sweep file cannot write one, the diagnosis' run tables do (FixedKey::base_value).
bool unset_in_case(const SweepVariable& v, std::size_t value) {
  return v.set_values.at(value).empty();
}

std::string describe_case(const SweepConfig& cfg, const SweepCase& c) {
  std::string s = cfg.scenarios[c.scenario].name;
  for (std::size_t v = 0; v < cfg.variables.size(); ++v)
    if (!unset_in_case(cfg.variables[v], c.value_index[v]))
      s += " " + cfg.variables[v].name + "=" + cfg.variables[v].values[c.value_index[v]];
  return s;
}

std::string csv_cell(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char ch : s) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return q + "\"";
}

// Every numeric leaf of a summary, nested objects flattened as "a.b" (booleans excluded).
void numeric_leaves(const json& j, const std::string& prefix,
                    std::vector<std::pair<std::string, double>>& out) {
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string name = prefix.empty() ? it.key() : prefix + "." + it.key();
    if (it->is_object()) {
      numeric_leaves(*it, name, out);
    } else if (it->is_number()) {
      out.emplace_back(name, it->get<double>());
    }
  }
}

std::string file_safe(const std::string& s) {
  std::string r;
  for (char ch : s) {
    const bool ok = (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') ||
                    (ch >= '0' && ch <= '9') || ch == '.' || ch == '-' || ch == '_';
    r += ok ? ch : '_';
  }
  return r;
}

const char* const kPalette[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd",
                                "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};

}  // namespace

void write_text_atomic(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  const fs::path tmp = p.string() + ".tmp" + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    if (!out.good()) throw std::runtime_error("cannot write " + tmp.string());
  }
  fs::rename(tmp, p);
}

std::vector<SweepCase> enumerate_cases(const SweepConfig& cfg) {
  std::vector<SweepCase> cases;
  const std::size_t nv = cfg.variables.size();
  for (std::size_t s = 0; s < cfg.scenarios.size(); ++s) {
    if (!cfg.rows.empty()) {  // a designed set: its rows in order
      for (const std::vector<std::size_t>& row : cfg.rows) {
        SweepCase c;
        c.index = cases.size();
        c.scenario = s;
        c.value_index = row;
        c.sets = cfg.set;
        for (std::size_t v = 0; v < nv; ++v)
          if (!unset_in_case(cfg.variables[v], row.at(v)))
            c.sets.push_back(cfg.variables[v].key + "=" +
                             cfg.variables[v].set_values.at(row.at(v)));
        cases.push_back(std::move(c));
      }
      continue;
    }
    std::vector<std::size_t> idx(nv, 0);
    while (true) {
      SweepCase c;
      c.index = cases.size();
      c.scenario = s;
      c.value_index = idx;
      c.sets = cfg.set;
      for (std::size_t v = 0; v < nv; ++v)
        c.sets.push_back(cfg.variables[v].key + "=" + cfg.variables[v].set_values[idx[v]]);
      cases.push_back(std::move(c));
      // Odometer step, the last variable fastest; done when every digit wrapped.
      bool carry = true;
      for (std::size_t v = nv; carry && v > 0;) {
        --v;
        carry = ++idx[v] == cfg.variables[v].values.size();
        if (carry) idx[v] = 0;
      }
      if (carry) break;
    }
  }
  return cases;
}

std::size_t case_count(const SweepConfig& cfg) {
  std::size_t n = cfg.scenarios.size();
  if (!cfg.rows.empty()) return n * cfg.rows.size();
  for (const SweepVariable& v : cfg.variables) n *= v.values.size();
  return n;
}

std::string case_dir_name(std::size_t index, std::size_t count) {
  const std::size_t width =
      std::max<std::size_t>(4, std::to_string(count > 0 ? count - 1 : 0).size());
  std::string s = std::to_string(index);
  return std::string(width > s.size() ? width - s.size() : 0, '0') + s;
}

std::string case_record_json(const SweepConfig& cfg, const SweepCase& c) {
  json j;
  j["index"] = c.index;
  j["scenario"] = cfg.scenarios[c.scenario].name;
  j["scenario_path"] = cfg.scenarios[c.scenario].path;
  json vars = json::object();
  for (std::size_t v = 0; v < cfg.variables.size(); ++v)
    if (!unset_in_case(cfg.variables[v], c.value_index[v]))
      vars[cfg.variables[v].name] = value_json(cfg.variables[v], c.value_index[v]);
  j["variables"] = vars;
  j["set"] = c.sets;
  j["sweep"] = cfg.source_path;
  return j.dump(2) + "\n";
}

const char* to_string(CaseStatus s) {
  switch (s) {
    case CaseStatus::missing:
      return "missing";
    case CaseStatus::finished:
      return "finished";
    case CaseStatus::failed:
      return "failed";
  }
  return "?";
}

namespace {

// The status of case `c` in `dir`; `by_index`: its index is part of its identity (a sweep's
// own OUT/cases/NNNN), otherwise only its scenario and set (a shared store).
CaseStatus status_in(const SweepConfig& cfg, const SweepCase& c, const fs::path& dir, bool by_index,
                     const std::string& key) {
  std::error_code ec;
  if (!fs::exists(dir / kCaseFile, ec)) return CaseStatus::missing;
  const json recorded = read_json(dir / kCaseFile);
  const json expected = json::parse(case_record_json(cfg, c));
  if (recorded.is_discarded() || identity(recorded, by_index) != identity(expected, by_index)) {
    throw ConfigError(
        cfg.source_path + ": " + (dir / kCaseFile).string() + " records another case (" +
            (recorded.is_discarded() ? std::string("unreadable")
                                     : identity(recorded, by_index).dump()) +
            ") than the sweep file now defines for case " + std::to_string(c.index) + " (" +
            identity(expected, by_index).dump() +
            "): the sweep file changed since that case ran; expected an output directory of "
            "this sweep (use another --out, or --force to rerun the changed cases)",
        cfg.source_path, 0, 0, key);
  }
  const json info = read_json(dir / kRunInfoFile);
  if (info.is_object() && info.value("exit_code", 0) != 0) return CaseStatus::failed;
  const json summary = read_json(dir / kSummaryFile);
  if (summary.is_object()) return CaseStatus::finished;
  return CaseStatus::missing;
}

// The executable as it is now: its size and modification time ("" if it cannot be read), to
// tell a run of this binary from one of an earlier build (SweepRunOptions::keep_unstable).
std::string executable_id(const fs::path& exe) {
  std::error_code ec, ec2;
  const auto size = fs::file_size(exe, ec);
  const auto time = fs::last_write_time(exe, ec2);
  if (ec || ec2) return "";
  return std::to_string(size) + "-" + std::to_string(time.time_since_epoch().count());
}

// Whether the failed run in `dir` stopped unstable, made by executable `exe_id` with `threads`.
bool unstable_by(const fs::path& dir, const std::string& exe_id, int threads) {
  const json info = read_json(dir / kRunInfoFile);
  return !exe_id.empty() && info.is_object() && info.value("exit_code", 0) == kUnstableExitCode &&
         info.value("signal", 0) == 0 && info.value("executable_id", std::string()) == exe_id &&
         info.value("threads", 0) == threads;
}

}  // namespace

CaseStatus case_status(const SweepConfig& cfg, const SweepCase& c, const fs::path& out_dir) {
  const std::size_t count = case_count(cfg);
  return status_in(cfg, c, case_dir(out_dir, c.index, count), true,
                   "cases/" + case_dir_name(c.index, count));
}

SweepRunResult run_sweep_cases(const SweepConfig& cfg, const std::vector<std::size_t>& which,
                               const SweepRunOptions& opts, std::ostream& progress) {
  const std::vector<SweepCase> cases = enumerate_cases(cfg);
  const std::size_t count = cases.size();
  SweepRunResult result;
  const bool store = !opts.case_dirs.empty();
  if (store && opts.case_dirs.size() != count)
    throw std::invalid_argument("case_dirs has " + std::to_string(opts.case_dirs.size()) +
                                " directories for a sweep of " + std::to_string(count) + " cases");
  auto dir_of = [&](std::size_t i) {
    return store ? opts.case_dirs[i] : case_dir(opts.out_dir, i, count);
  };

  // Check every selected directory before running anything: a changed sweep file stops
  // the run here, not after hours of cases.
  std::set<fs::path> seen;  // two children in one directory would overwrite each other
  for (std::size_t i : which)
    if (store && i < count && !seen.insert(dir_of(i).lexically_normal()).second)
      throw std::invalid_argument("case " + std::to_string(i) + " shares its directory " +
                                  dir_of(i).string() + " with another selected case");
  std::vector<std::size_t> todo;
  const std::string exe_id = executable_id(opts.executable);
  for (std::size_t i : which) {
    if (i >= count)
      throw std::out_of_range("case " + std::to_string(i) + " out of range: the sweep has " +
                              std::to_string(count) + " cases (0 to " + std::to_string(count - 1) +
                              ")");
    CaseStatus st = CaseStatus::missing;
    try {
      st = status_in(cfg, cases[i], dir_of(i), !store,
                     store ? dir_of(i).string() : "cases/" + case_dir_name(i, count));
    } catch (const ConfigError&) {
      if (!opts.force) throw;
      fs::remove_all(dir_of(i));
    }
    if (st == CaseStatus::finished) {
      result.skipped.push_back(i);
    } else if (st == CaseStatus::failed && opts.keep_unstable &&
               unstable_by(dir_of(i), exe_id, opts.threads)) {
      result.failed.push_back(i);
      result.failed_earlier.push_back(i);
    } else {
      todo.push_back(i);
    }
  }
  progress << opts.prefix << "sweep: " << which.size() << " of " << count << " cases here, "
           << result.skipped.size() << " finished earlier, "
           << (result.failed_earlier.empty()
                   ? std::string()
                   : std::to_string(result.failed_earlier.size()) +
                         " stopped unstable earlier with this binary (kept, not rerun), ")
           << "running " << todo.size() << " (" << opts.jobs << " at once, " << opts.threads
           << " thread(s) each)\n"
           << std::flush;

  struct Running {
    std::size_t index;
    ChildProcess child;
    std::chrono::steady_clock::time_point start;
  };
  std::vector<Running> running;
  std::size_t next = 0;
  std::size_t done = 0;
  const auto started = std::chrono::steady_clock::now();
  const int jobs = std::max(1, opts.jobs);
  while (next < todo.size() || !running.empty()) {
    while (next < todo.size() && running.size() < static_cast<std::size_t>(jobs)) {
      const SweepCase& c = cases[todo[next++]];
      const fs::path dir = dir_of(c.index);
      fs::create_directories(dir);
      // Stale results of an earlier, unfinished or failed attempt must not count.
      fs::remove(dir / kSummaryFile);
      fs::remove(dir / kRunInfoFile);
      write_text_atomic(dir / kCaseFile, case_record_json(cfg, c));
      std::vector<std::string> argv = {
          opts.executable, "run",       cfg.scenarios[c.scenario].path, "--out",
          dir.string(),    "--threads", std::to_string(opts.threads),   "--quiet"};
      for (const std::string& s : c.sets) {
        argv.push_back("--set");
        argv.push_back(s);
      }
      // The child is a plain run: it must not think it is an MPI rank. Children side by side
      // wait passively at OpenMP barriers: spinning ones starve each other (several times
      // slower on 2 cores; tests/CMakeLists.txt), unless the user chose a policy.
      std::vector<std::string> env = {"OMP_NUM_THREADS=" + std::to_string(opts.threads)};
      if (jobs > 1 && std::getenv("OMP_WAIT_POLICY") == nullptr)
        env.push_back("OMP_WAIT_POLICY=PASSIVE");
      try {
        running.push_back({c.index,
                           ChildProcess::spawn(argv, dir / kLogFile, env, {"OMPI_", "PMIX_"}),
                           std::chrono::steady_clock::now()});
      } catch (...) {  // cannot start a child (the binary is gone?): no orphans, then report
        for (Running& r : running) (void)r.child.wait();
        throw;
      }
    }
    bool reaped = false;
    for (auto it = running.begin(); it != running.end();) {
      const auto ended = it->child.poll();
      if (!ended) {
        ++it;
        continue;
      }
      reaped = true;
      const double secs =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - it->start).count();
      const fs::path dir = dir_of(it->index);
      json info;
      info["exit_code"] = ended->exit_code;
      info["signal"] = ended->signal;
      info["executable_id"] = exe_id;
      info["threads"] = opts.threads;
      info["wall_seconds"] = secs;
      info["pid"] = it->child.pid();
      info["rank"] = opts.rank;
      info["ranks"] = opts.ranks;
      char host[256] = {};
      ::gethostname(host, sizeof host - 1);
      info["host"] = std::string(host);
      write_text_atomic(dir / kRunInfoFile, info.dump(2) + "\n");
      ++done;
      const double elapsed =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
      const std::string tag = "case " + case_dir_name(it->index, count) + " [" +
                              describe_case(cfg, cases[it->index]) + "]";
      std::ostringstream line;
      line.precision(3);
      if (ended->ok() && read_json(dir / kSummaryFile).is_object()) {
        result.ran.push_back(it->index);
        line << opts.prefix << "sweep: " << done << "/" << todo.size() << " " << tag << " done in "
             << secs << " s (elapsed " << elapsed << " s)\n";
      } else {
        result.failed.push_back(it->index);
        if (ended->ok()) {  // exit 0 without a summary: not a finished run either
          info["exit_code"] = -1;
          write_text_atomic(dir / kRunInfoFile, info.dump(2) + "\n");
        }
        line << opts.prefix << "sweep: " << done << "/" << todo.size() << " " << tag << " FAILED ("
             << (ended->ok() ? "no summary.json" : ended->describe())
             << "), log: " << (dir / kLogFile).string() << "\n"
             << last_lines(dir / kLogFile, 3);
      }
      progress << line.str() << std::flush;
      it = running.erase(it);
    }
    if (!reaped && !running.empty()) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  // In index order, not completion order.
  std::sort(result.ran.begin(), result.ran.end());
  std::sort(result.failed.begin(), result.failed.end());
  std::sort(result.failed_earlier.begin(), result.failed_earlier.end());
  for (std::size_t i : result.failed_earlier)
    progress << opts.prefix << "sweep: case " << case_dir_name(i, count) << " ["
             << describe_case(cfg, cases[i])
             << "] stopped unstable earlier, log: " << (dir_of(i) / kLogFile).string() << "\n";
  return result;
}

SweepMergeResult merge_sweep(const SweepConfig& cfg, const fs::path& out_dir) {
  const std::vector<SweepCase> cases = enumerate_cases(cfg);
  SweepMergeResult res;
  res.cases = cases.size();
  std::vector<CaseStatus> status(cases.size());
  std::vector<std::map<std::string, double>> values(cases.size());
  std::vector<std::string> seen;  // numeric leaves in first-seen order
  for (const SweepCase& c : cases) {
    status[c.index] = case_status(cfg, c, out_dir);
    if (status[c.index] == CaseStatus::finished) {
      res.finished.push_back(c.index);
    } else if (status[c.index] == CaseStatus::failed) {
      res.failed.push_back(c.index);
    } else {
      res.missing.push_back(c.index);
    }
    if (status[c.index] != CaseStatus::finished) continue;
    std::vector<std::pair<std::string, double>> leaves;
    numeric_leaves(read_json(case_dir(out_dir, c.index, cases.size()) / kSummaryFile), "", leaves);
    for (const auto& [k, x] : leaves) {
      values[c.index][k] = x;
      if (std::find(seen.begin(), seen.end(), k) == seen.end()) seen.push_back(k);
    }
  }
  if (cfg.metrics.empty()) {
    res.metrics = seen;
  } else {
    res.metrics = cfg.metrics;
    if (!res.finished.empty()) {
      for (std::size_t m = 0; m < cfg.metrics.size(); ++m) {
        if (std::find(seen.begin(), seen.end(), cfg.metrics[m]) != seen.end()) continue;
        std::string avail;
        for (const std::string& k : seen) avail += (avail.empty() ? "" : ", ") + k;
        throw ConfigError(cfg.source_path + ": metrics[" + std::to_string(m) +
                              "]: not in any finished case's summary.json: got '" + cfg.metrics[m] +
                              "'; expected one of: " + avail,
                          cfg.source_path, 0, 0, "metrics[" + std::to_string(m) + "]");
      }
    }
  }

  // --- sweep.csv and sweep.json
  std::ostringstream csv;
  csv.precision(17);
  csv << "index,scenario";
  for (const SweepVariable& v : cfg.variables) csv << "," << csv_cell(v.name);
  csv << ",status";
  for (const std::string& m : res.metrics) csv << "," << csv_cell(m);
  csv << "\n";
  json rows = json::array();
  for (const SweepCase& c : cases) {
    json row;
    row["index"] = c.index;
    row["dir"] = "cases/" + case_dir_name(c.index, cases.size());
    row["scenario"] = cfg.scenarios[c.scenario].name;
    csv << c.index << "," << csv_cell(cfg.scenarios[c.scenario].name);
    json vars = json::object();
    for (std::size_t v = 0; v < cfg.variables.size(); ++v) {
      vars[cfg.variables[v].name] = value_json(cfg.variables[v], c.value_index[v]);
      csv << "," << csv_cell(cfg.variables[v].values[c.value_index[v]]);
    }
    row["variables"] = vars;
    row["status"] = to_string(status[c.index]);
    csv << "," << to_string(status[c.index]);
    json mets = json::object();
    for (const std::string& m : res.metrics) {
      const auto it = values[c.index].find(m);
      csv << ",";
      if (it == values[c.index].end()) {
        mets[m] = nullptr;
      } else {
        mets[m] = it->second;
        csv << format_number(it->second);
      }
    }
    row["metrics"] = mets;
    csv << "\n";
    rows.push_back(row);
  }
  json table;
  table["furrowsim_version"] = std::string(kVersionText);
  table["sweep"] = cfg.source_path;
  table["scenarios"] = json::array();
  for (const SweepScenario& s : cfg.scenarios) table["scenarios"].push_back(s.name);
  table["variables"] = json::array();
  for (const SweepVariable& v : cfg.variables) {
    json jv;
    jv["key"] = v.key;
    jv["name"] = v.name;
    jv["values"] = json::array();
    for (std::size_t i = 0; i < v.values.size(); ++i) jv["values"].push_back(value_json(v, i));
    table["variables"].push_back(jv);
  }
  table["metrics"] = res.metrics;
  table["counts"] = {{"cases", res.cases},
                     {"finished", res.finished.size()},
                     {"failed", res.failed.size()},
                     {"missing", res.missing.size()}};
  table["cases"] = rows;
  write_text_atomic(out_dir / "sweep.csv", csv.str());
  write_text_atomic(out_dir / "sweep.json", table.dump(2) + "\n");

  // --- plots: each metric against each variable, one series per combination of the
  // other factors (scenario included), so uphill and downhill are separate lines.
  const std::size_t nv = cfg.variables.size();
  for (std::size_t v = 0; v < nv; ++v) {
    const SweepVariable& var = cfg.variables[v];
    const std::size_t nx = var.values.size();
    // x positions: the values themselves (increasing), or 1..n for non-numeric values.
    std::vector<std::size_t> order(nx);
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::string x_label = var.name;
    if (var.numeric) {
      std::sort(order.begin(), order.end(),
                [&](std::size_t a, std::size_t b) { return var.numbers[a] < var.numbers[b]; });
    } else {
      x_label += " (";
      for (std::size_t i = 0; i < nx; ++i)
        x_label += (i ? ", " : "") + std::to_string(i + 1) + ": " + var.values[i];
      x_label += ")";
    }
    // Group cases by everything but this variable.
    std::map<std::vector<std::size_t>, std::vector<std::size_t>> groups;  // key -> case per x
    std::vector<std::vector<std::size_t>> group_order;
    for (const SweepCase& c : cases) {
      std::vector<std::size_t> key = {c.scenario};
      for (std::size_t w = 0; w < nv; ++w)
        if (w != v) key.push_back(c.value_index[w]);
      auto [it, inserted] = groups.try_emplace(key, std::vector<std::size_t>(nx, 0));
      if (inserted) group_order.push_back(key);
      it->second[c.value_index[v]] = c.index;
    }
    for (const std::string& m : res.metrics) {
      io::SvgPlot plot;
      plot.title =
          m + " against " + var.name + " (" + fs::path(cfg.source_path).filename().string() + ")";
      plot.x_label = x_label;
      for (std::size_t i = 0; i < nx; ++i)
        plot.x.push_back(var.numeric ? var.numbers[order[i]] : static_cast<double>(i + 1));
      io::SvgPanel panel;
      panel.y_label = m;
      std::size_t colour = 0;
      if (!cfg.rows.empty()) {
        // A designed set: the other variables do not form a grid, so every case is one
        // point of a scatter (per scenario) at its value of this variable.
        for (std::size_t sc = 0; sc < cfg.scenarios.size(); ++sc) {
          io::SvgSeries pts;
          pts.label = cfg.scenarios.size() > 1 ? cfg.scenarios[sc].name : m;
          pts.color = kPalette[colour++ % std::size(kPalette)];
          pts.line = false;
          pts.markers = true;
          for (const SweepCase& c : cases) {
            if (c.scenario != sc) continue;
            const auto it = values[c.index].find(m);
            pts.x.push_back(var.numeric ? var.numbers[c.value_index[v]]
                                        : static_cast<double>(c.value_index[v] + 1));
            pts.y.push_back(it == values[c.index].end() ? std::numeric_limits<double>::quiet_NaN()
                                                        : it->second);
          }
          panel.series.push_back(std::move(pts));
        }
      }
      for (const auto& key : group_order) {
        if (!cfg.rows.empty()) break;  // plotted above
        io::SvgSeries s;
        const SweepCase& first = cases[groups[key][0]];
        if (cfg.scenarios.size() > 1) s.label = cfg.scenarios[first.scenario].name;
        for (std::size_t w = 0; w < nv; ++w) {
          if (w == v || cfg.variables[w].values.size() < 2) continue;
          if (!s.label.empty()) s.label += ", ";
          s.label += cfg.variables[w].name + "=" + cfg.variables[w].values[first.value_index[w]];
        }
        if (s.label.empty()) s.label = m;
        s.color = kPalette[colour++ % std::size(kPalette)];
        for (std::size_t i = 0; i < nx; ++i) {
          const auto& vals = values[groups[key][order[i]]];
          const auto it = vals.find(m);
          s.y.push_back(it == vals.end() ? std::numeric_limits<double>::quiet_NaN() : it->second);
        }
        panel.series.push_back(std::move(s));
      }
      // write_svg_plot lays the legend out in one row, ~7 px a character: widen the plot
      // so that every series' label stays on the canvas.
      double legend = 120;
      for (const io::SvgSeries& s : panel.series)
        legend += 12 + 7.0 * static_cast<double>(s.label.size());
      plot.width = std::max(plot.width, static_cast<int>(std::ceil(legend)));
      plot.panels.push_back(std::move(panel));
      const fs::path p =
          out_dir / "plots" / (file_safe(m) + "__vs__" + file_safe(var.name) + ".svg");
      io::write_svg_plot(plot, p);
      res.plots.push_back(p);
    }
  }
  return res;
}

}  // namespace furrow::scenarios
