#include "scenarios/config_reader.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>

#include <yaml-cpp/eventhandler.h>

namespace furrow::scenarios {

namespace {

constexpr std::size_t kMaxShownValue = 120;  // long lists are cut in messages

bool mark_valid(const YAML::Mark& m) { return m.line >= 0 && m.column >= 0; }

YAML::Mark top_of_file() {
  YAML::Mark m;  // pos, line and column 0: an empty document is "line 1"
  return m;
}

std::string location_prefix(const std::string& file, const YAML::Mark& mark,
                            const std::string* set_argument) {
  if (set_argument != nullptr) return file + ": --set '" + *set_argument + "'";
  if (mark_valid(mark)) {
    return file + ":" + std::to_string(mark.line + 1) + ":" + std::to_string(mark.column + 1);
  }
  return file;
}

ConfigError make_error(const std::string& file, const YAML::Mark& mark, const std::string& path,
                       const std::string* set_argument, const std::string& text) {
  std::string msg = location_prefix(file, mark, set_argument) + ": " +
                    (path.empty() ? std::string("(top level)") : path) + ": " + text;
  const bool has_line = set_argument == nullptr && mark_valid(mark);
  return ConfigError(msg, file, has_line ? mark.line + 1 : 0, has_line ? mark.column + 1 : 0, path);
}

std::string flow_text(const YAML::Node& node) {
  YAML::Emitter out;
  out.SetMapFormat(YAML::Flow);
  out.SetSeqFormat(YAML::Flow);
  out << node;
  std::string s = out.good() ? std::string(out.c_str()) : std::string("<unprintable>");
  if (s.size() > kMaxShownValue) s = s.substr(0, kMaxShownValue) + "...";
  return s;
}

// The value as the user wrote it, with its YAML type where that explains the error.
std::string describe_value(const YAML::Node& node) {
  if (!node.IsDefined()) return "nothing";
  if (node.IsNull()) return "an empty value";
  if (node.IsScalar()) {
    std::string s = "'" + node.Scalar() + "'";
    if (node.Tag() == "!") s += " (a quoted string)";
    return s;
  }
  if (node.IsSequence()) {
    const std::size_t n = node.size();
    return "a list of " + std::to_string(n) + (n == 1 ? " element " : " elements ") +
           flow_text(node);
  }
  return "a map " + flow_text(node);
}

// Closest candidate worth suggesting, or "" if none is close.
std::string closest(std::string_view given, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_d = std::numeric_limits<std::size_t>::max();
  for (const auto& c : candidates) {
    // Keys name their unit ("radius_mm"), so "radius" should find it even though
    // the edit distance is large.
    const bool unit_only =
        c.size() > given.size() && c.starts_with(given) && c[given.size()] == '_';
    const std::size_t d = unit_only ? 1 : edit_distance(given, c);
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  const std::size_t limit = std::max<std::size_t>(2, best.size() / 3);
  return best_d <= limit ? best : std::string();
}

std::string suggestion(std::string_view given, const std::vector<std::string>& candidates) {
  const std::string c = closest(given, candidates);
  return c.empty() ? std::string() : "; did you mean '" + c + "'?";
}

enum class NumberStatus { kOk, kNotNumber, kNonFinite };

struct ParsedNumber {
  NumberStatus status = NumberStatus::kNotNumber;
  double value = 0.0;
};

bool is_digit(char c) { return c >= '0' && c <= '9'; }

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

// YAML 1.2 core-schema decimal floats and integers, plus the .inf/.nan spellings (which
// are recognised only to be rejected with a clear message). Hex/octal are not accepted.
ParsedNumber parse_decimal(std::string_view s) {
  ParsedNumber r;
  const std::string l = lower(s);
  for (std::string_view special : {".inf", "+.inf", "-.inf", ".nan", "inf", "+inf", "-inf",
                                   "infinity", "+infinity", "-infinity", "nan"}) {
    if (l == special) {
      r.status = NumberStatus::kNonFinite;
      return r;
    }
  }
  std::size_t i = 0;
  if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
  const std::size_t mantissa_start = i;
  std::size_t digits = 0;
  while (i < s.size() && is_digit(s[i])) ++i, ++digits;
  if (i < s.size() && s[i] == '.') {
    ++i;
    while (i < s.size() && is_digit(s[i])) ++i, ++digits;
  }
  if (digits == 0 || i == mantissa_start) return r;
  if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
    ++i;
    if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
    std::size_t exp_digits = 0;
    while (i < s.size() && is_digit(s[i])) ++i, ++exp_digits;
    if (exp_digits == 0) return r;
  }
  if (i != s.size()) return r;
  // from_chars rejects a leading '+'.
  const std::size_t start = (s[0] == '+') ? 1 : 0;
  double v = 0.0;
  const auto res = std::from_chars(s.data() + start, s.data() + s.size(), v);
  if (res.ec == std::errc::result_out_of_range) {
    r.status = NumberStatus::kNonFinite;  // overflows (or underflows) a double
    return r;
  }
  if (res.ec != std::errc() || res.ptr != s.data() + s.size()) return r;
  r.status = std::isfinite(v) ? NumberStatus::kOk : NumberStatus::kNonFinite;
  r.value = v;
  return r;
}

bool all_digits(std::string_view s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), is_digit);
}

// Recursively rejects duplicate keys: yaml-cpp keeps both entries in iteration order and
// node[key] silently returns the first, so a later "fix" in a file would be ignored.
void check_duplicates(const YAML::Node& node, const std::string& file,
                      std::vector<PathSegment>& path) {
  if (node.IsMap()) {
    std::vector<std::pair<std::string, int>> seen;  // (key text, 1-based line)
    for (auto it = node.begin(); it != node.end(); ++it) {
      const YAML::Node key = it->first;  // a copy: it-> yields a temporary proxy
      if (!key.IsScalar()) {
        path.push_back({"<key>", 0, false});
        throw make_error(
            file, key.Mark(), format_path(path), nullptr,
            "complex map key: got " + describe_value(key) + "; expected a plain scalar key");
      }
      const std::string& k = key.Scalar();
      const auto prev =
          std::find_if(seen.begin(), seen.end(), [&](const auto& p) { return p.first == k; });
      path.push_back({k, 0, false});
      if (prev != seen.end()) {
        throw make_error(file, key.Mark(), format_path(path), nullptr,
                         "duplicate key: got '" + k + "' again (value " +
                             describe_value(YAML::Node(it->second)) + "), first defined at line " +
                             std::to_string(prev->second) +
                             "; expected each key at most once per map");
      }
      seen.emplace_back(k, key.Mark().line + 1);
      check_duplicates(it->second, file, path);
      path.pop_back();
    }
  } else if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) {
      path.push_back({"", i, true});
      check_duplicates(node[i], file, path);
      path.pop_back();
    }
  }
}

// Parses "a.b[2].c" into segments; returns false on malformed input.
bool parse_path(std::string_view text, std::vector<PathSegment>& out) {
  out.clear();
  std::size_t i = 0;
  while (true) {
    std::size_t start = i;
    while (i < text.size() && text[i] != '.' && text[i] != '[' && text[i] != ']') ++i;
    std::string key(text.substr(start, i - start));
    // Trim spaces so "a . b" is as good as "a.b".
    const auto first = key.find_first_not_of(' ');
    if (first == std::string::npos) return false;
    key = key.substr(first, key.find_last_not_of(' ') - first + 1);
    out.push_back({key, 0, false});
    while (i < text.size() && text[i] == '[') {
      const std::size_t close = text.find(']', i);
      if (close == std::string_view::npos) return false;
      const std::string_view digits = text.substr(i + 1, close - i - 1);
      if (!all_digits(digits)) return false;
      std::size_t idx = 0;
      const auto res = std::from_chars(digits.data(), digits.data() + digits.size(), idx);
      if (res.ec != std::errc()) return false;
      out.push_back({"", idx, true});
      i = close + 1;
    }
    if (i == text.size()) return true;
    if (text[i] != '.') return false;
    ++i;
  }
}

YAML::Node scalar_node(std::string text) { return YAML::Node(std::move(text)); }

YAML::Node flow_list() {
  YAML::Node n(YAML::NodeType::Sequence);
  n.SetStyle(YAML::EmitterStyle::Flow);
  return n;
}

// Flow style for lists of scalars and for all-scalar maps inside lists: resolved
// configs then read like the hand-written files ("gravity_mps2: [0, 0, -9.81]").
bool all_scalar_children(const YAML::Node& n) {
  for (auto it = n.begin(); it != n.end(); ++it) {
    const YAML::Node& v = n.IsMap() ? it->second : *it;
    if (!v.IsScalar() && !v.IsNull()) return false;
  }
  return true;
}

void stylize(YAML::Node n, bool in_list) {
  if (n.IsSequence()) {
    if (all_scalar_children(n)) n.SetStyle(YAML::EmitterStyle::Flow);
    for (std::size_t i = 0; i < n.size(); ++i) stylize(n[i], true);
  } else if (n.IsMap()) {
    if (in_list && all_scalar_children(n)) n.SetStyle(YAML::EmitterStyle::Flow);
    for (auto it = n.begin(); it != n.end(); ++it) stylize(it->second, false);
  }
}

}  // namespace

std::string join(const std::vector<std::string>& items, std::string_view sep) {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (i > 0) out += sep;
    out += items[i];
  }
  return out;
}

// ---------------------------------------------------------------------------------------

ConfigError::ConfigError(const std::string& message, std::string file, int line, int column,
                         std::string key_path)
    : std::runtime_error(message),
      file_(std::move(file)),
      line_(line),
      column_(column),
      key_path_(std::move(key_path)) {}

bool Range::contains(double x) const {
  const bool lo_ok = lo_inclusive ? x >= lo : x > lo;
  const bool hi_ok = hi_inclusive ? x <= hi : x < hi;
  return lo_ok && hi_ok;
}

std::string Range::describe() const {
  if (std::isinf(lo) && std::isinf(hi)) return "a finite number";
  const std::string a = std::isinf(lo) ? "-inf" : format_number(lo);
  const std::string b = std::isinf(hi) ? "inf" : format_number(hi);
  return std::string("a number in ") + (lo_inclusive && !std::isinf(lo) ? "[" : "(") + a + ", " +
         b + (hi_inclusive && !std::isinf(hi) ? "]" : ")");
}

std::string format_number(double x) {
  // Integers print as integers ("10000", not "1e+04") while they stay short.
  if (std::isfinite(x) && x == std::trunc(x) && std::fabs(x) < 1e9) {
    return std::to_string(static_cast<long long>(x));
  }
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, res.ptr);
}

std::string format_path(const std::vector<PathSegment>& path) {
  std::string out;
  for (const auto& seg : path) {
    if (seg.is_index) {
      out += "[" + std::to_string(seg.index) + "]";
    } else {
      if (!out.empty()) out += ".";
      out += seg.key;
    }
  }
  return out;
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t sub = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

// --- overrides ---------------------------------------------------------------------------

void OverrideLog::add(std::string path, std::string set_argument) {
  entries_.emplace_back(std::move(path), std::move(set_argument));
}

const std::string* OverrideLog::origin_of(std::string_view path) const {
  for (auto it = entries_.rbegin(); it != entries_.rend(); ++it) {
    const std::string& p = it->first;
    // p is path itself or an ancestor of it ("a.b" of "a.b.c" and "a.b[0]", not "a.bc").
    if (path.starts_with(p) &&
        (path.size() == p.size() || path[p.size()] == '.' || path[p.size()] == '[')) {
      return &it->second;
    }
  }
  return nullptr;
}

std::vector<std::string> OverrideLog::arguments() const {
  std::vector<std::string> out;
  for (const auto& [path, arg] : entries_) {
    if (std::find(out.begin(), out.end(), arg) == out.end()) out.push_back(arg);
  }
  return out;
}

void apply_overrides(YAML::Node& root, const std::vector<std::string>& sets, OverrideLog& log,
                     const std::string& file_name) {
  for (const std::string& arg : sets) {
    auto fail = [&](const std::string& path, const std::string& text) -> ConfigError {
      return make_error(file_name, YAML::Mark::null_mark(), path, &arg, text);
    };
    const std::size_t eq = arg.find('=');
    std::vector<PathSegment> segs;
    if (eq == std::string::npos || !parse_path(std::string_view(arg).substr(0, eq), segs) ||
        segs.front().is_index) {
      throw fail(arg.substr(0, eq),
                 "malformed override: got '" + arg +
                     "'; expected key.path=value, e.g. particles.size_classes[0].radius_mm=4");
    }
    YAML::Node value;
    try {
      value = YAML::Load(arg.substr(eq + 1));
    } catch (const YAML::Exception& e) {
      throw fail(format_path(segs), "value is not valid YAML (" + e.msg + "): got '" +
                                        arg.substr(eq + 1) +
                                        "'; expected a YAML scalar or flow list");
    }
    if (!root.IsDefined() || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);

    YAML::Node cur;
    cur.reset(root);
    std::vector<PathSegment> walked;
    for (std::size_t i = 0; i < segs.size(); ++i) {
      const PathSegment& seg = segs[i];
      const bool last = i + 1 == segs.size();
      const std::string parent_path = format_path(walked);
      walked.push_back(seg);
      const std::string here = format_path(walked);
      // A fresh container for what the next segment needs.
      auto fresh = [&]() {
        return YAML::Node(segs[i + 1].is_index ? YAML::NodeType::Sequence : YAML::NodeType::Map);
      };
      if (!seg.is_index) {
        if (cur.IsNull()) cur = YAML::Node(YAML::NodeType::Map);  // "section:" left empty
        if (!cur.IsMap()) {
          throw fail(here, "cannot set a key inside '" + parent_path + "': got " +
                               describe_value(cur) + "; expected a map there");
        }
        const YAML::Node& ccur = cur;  // const lookup does not insert the key
        const bool exists = ccur[seg.key].IsDefined();
        if (last) {
          // remove + add, not assignment: assignment would write through a YAML alias
          // into every other place that shares the node.
          if (exists) cur.remove(seg.key);
          cur[seg.key] = value;
        } else {
          if (!exists) {
            cur[seg.key] = fresh();
            log.add(here, arg);  // created by this override: errors inside point at it
          }
          YAML::Node next = cur[seg.key];
          cur.reset(next);
        }
      } else {
        if (cur.IsNull()) cur = YAML::Node(YAML::NodeType::Sequence);
        if (!cur.IsSequence()) {
          throw fail(here, "cannot index '" + parent_path + "': got " + describe_value(cur) +
                               "; expected a list there");
        }
        const std::size_t n = cur.size();
        if (seg.index > n) {
          throw fail(here, "list index out of range: got " + std::to_string(seg.index) +
                               "; expected an index in [0, " + std::to_string(n) + "] (" +
                               std::to_string(n) + " appends)");
        }
        if (last) {
          if (seg.index == n) {
            cur.push_back(value);
          } else {
            cur[seg.index] = value;
          }
        } else {
          if (seg.index == n) {
            cur.push_back(fresh());
            log.add(here, arg);
          }
          YAML::Node next = cur[seg.index];
          cur.reset(next);
        }
      }
    }
    log.add(format_path(segs), arg);
  }
}

void apply_overrides(ConfigSource& source, const std::vector<std::string>& sets) {
  apply_overrides(source.root, sets, source.overrides, source.file);
}

// --- loading -----------------------------------------------------------------------------

namespace {

// Records where each document of a stream starts; the nodes themselves are not built.
class DocumentStarts : public YAML::EventHandler {
 public:
  std::vector<YAML::Mark> starts;
  void OnDocumentStart(const YAML::Mark& mark) override { starts.push_back(mark); }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t,
                const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
};

// The documents' start marks. Not YAML::LoadAll: in yaml-cpp 0.7 it never returns for a
// stream with a stray ',' where a node should start (jbeder/yaml-cpp#1040, found by
// fuzz/fuzz_scenario_config): the parser reports an empty document there again and again
// without consuming anything, and LoadAll collects them until memory runs out. Every real
// document consumes at least one token, so one that starts where the previous one did is
// that loop, and is reported as the syntax error it is.
std::vector<YAML::Mark> document_starts(const std::string& text, const std::string& name) {
  std::istringstream in(text);
  YAML::Parser parser(in);
  DocumentStarts handler;
  while (parser.HandleNextDocument(handler)) {
    const auto& s = handler.starts;
    if (s.size() >= 2 && s[s.size() - 1].pos == s[s.size() - 2].pos) {
      const YAML::Mark& m = s.back();
      const std::size_t pos = static_cast<std::size_t>(std::max(m.pos, 0));
      const std::string found = pos < text.size() ? "'" + text.substr(pos, 1) + "'" : "this";
      throw make_error(name, m, "", nullptr,
                       "YAML syntax error: unexpected " + found +
                           " where a value should start; expected well-formed YAML");
    }
  }
  return handler.starts;
}

}  // namespace

ConfigSource parse_config_text(const std::string& text, const std::string& name) {
  YAML::Node root;
  try {
    const std::vector<YAML::Mark> starts = document_starts(text, name);
    if (starts.size() > 1) {
      throw make_error(name, starts[1], "", nullptr,
                       "got " + std::to_string(starts.size()) +
                           " YAML documents; expected exactly one (remove the extra '---')");
    }
    if (!starts.empty()) root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw make_error(name, e.mark, "", nullptr,
                     "YAML syntax error: " + e.msg + "; expected well-formed YAML");
  } catch (const YAML::Exception& e) {
    throw make_error(name, e.mark, "", nullptr, "cannot parse YAML: " + e.msg);
  }
  ConfigSource src;
  src.file = name;
  src.root = root;
  std::vector<PathSegment> path;
  check_duplicates(src.root, name, path);
  return src;
}

ConfigSource load_config_file(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw ConfigError(path + ": cannot read config file: it is a directory", path, 0, 0, "");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    const int err = errno;
    throw ConfigError(path + ": cannot open config file: " + std::strerror(err), path, 0, 0, "");
  }
  std::ostringstream text;
  text << in.rdbuf();
  return parse_config_text(text.str(), path);
}

// --- ConfigValue -------------------------------------------------------------------------

ConfigValue::ConfigValue(const ConfigReader* reader, YAML::Node node, std::vector<PathSegment> path,
                         YAML::Mark mark)
    : reader_(reader),
      node_(std::move(node)),
      path_(std::move(path)),
      path_text_(format_path(path_)),
      mark_(mark) {}

ConfigValue ConfigValue::child(PathSegment seg, YAML::Node node, YAML::Mark mark) const {
  std::vector<PathSegment> p = path_;
  p.push_back(std::move(seg));
  return ConfigValue(reader_, std::move(node), std::move(p), mark);
}

void ConfigValue::fail(std::string_view problem, std::string_view expected) const {
  throw reader_->error(path_text_, mark_,
                       std::string(problem) + ": got " + describe_value(node_) + "; expected " +
                           std::string(expected));
}

void ConfigValue::record(const YAML::Node& value) const { reader_->record(path_, value); }

void ConfigValue::require_scalar(std::string_view expected) const {
  if (!node_.IsDefined() || node_.IsNull()) fail("missing value", expected);
  if (!node_.IsScalar()) fail("wrong type", expected);
}

double ConfigValue::parse_number(const Range& range) const {
  const std::string expected = range.describe();
  require_scalar(expected);
  // A quoted "5" is a string in YAML; accepting it would hide a quoting mistake.
  if (node_.Tag() == "!") fail("wrong type (a string, not a number)", expected);
  const ParsedNumber p = parse_decimal(node_.Scalar());
  if (p.status == NumberStatus::kNonFinite) fail("not a finite number", expected);
  if (p.status == NumberStatus::kNotNumber) fail("not a number", expected);
  if (!range.contains(p.value)) fail("out of range", expected);
  return p.value;
}

double ConfigValue::number(const Range& range) const {
  const double v = parse_number(range);
  record(scalar_node(format_number(v)));
  return v;
}

std::int64_t ConfigValue::integer(std::int64_t lo, std::int64_t hi) const {
  const std::string expected =
      "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  require_scalar(expected);
  if (node_.Tag() == "!") fail("wrong type (a string, not a number)", expected);
  const std::string& s = node_.Scalar();
  std::int64_t v = 0;
  const std::size_t start = (s[0] == '+') ? 1 : 0;
  const std::string_view digits = std::string_view(s).substr(s[0] == '-' ? 1 : start);
  if (all_digits(digits)) {
    const auto res = std::from_chars(s.data() + start, s.data() + s.size(), v);
    if (res.ec == std::errc::result_out_of_range) fail("out of range", expected);
  } else {
    // "5e4" is a convenient way to write a count; accept it only when exact.
    const ParsedNumber p = parse_decimal(s);
    if (p.status == NumberStatus::kNonFinite) fail("not a finite number", expected);
    constexpr double kExact = 9007199254740992.0;  // 2^53
    if (p.status != NumberStatus::kOk || p.value != std::trunc(p.value) ||
        std::fabs(p.value) > kExact) {
      fail("not an integer", expected);
    }
    v = static_cast<std::int64_t>(p.value);
  }
  if (v < lo || v > hi) fail("out of range", expected);
  record(scalar_node(std::to_string(v)));
  return v;
}

std::uint64_t ConfigValue::uint64() const {
  const std::string expected = "an unsigned integer in [0, " +
                               std::to_string(std::numeric_limits<std::uint64_t>::max()) + "]";
  require_scalar(expected);
  if (node_.Tag() == "!") fail("wrong type (a string, not a number)", expected);
  const std::string& s = node_.Scalar();
  if (!all_digits(s)) {
    const ParsedNumber p = parse_decimal(s);
    fail(p.status == NumberStatus::kOk && p.value < 0 ? "out of range" : "not an unsigned integer",
         expected);
  }
  std::uint64_t v = 0;
  const auto res = std::from_chars(s.data(), s.data() + s.size(), v);
  if (res.ec != std::errc()) fail("out of range", expected);
  record(scalar_node(std::to_string(v)));
  return v;
}

bool ConfigValue::parse_boolean() const {
  constexpr std::string_view expected = "a boolean (true or false)";
  require_scalar(expected);
  if (node_.Tag() == "!") fail("wrong type (a string, not a boolean)", expected);
  const std::string& s = node_.Scalar();
  // yaml-cpp would also take yes/no/on/off; YAML 1.2 (and most other tools) would not.
  if (s == "true" || s == "True" || s == "TRUE") return true;
  if (s == "false" || s == "False" || s == "FALSE") return false;
  fail("not a boolean", expected);
}

bool ConfigValue::boolean() const {
  const bool b = parse_boolean();
  record(scalar_node(b ? "true" : "false"));
  return b;
}

std::string ConfigValue::string() const {
  require_scalar("a string");
  record(scalar_node(node_.Scalar()));
  return node_.Scalar();
}

std::string ConfigValue::choice(std::initializer_list<std::string_view> allowed) const {
  return one_of(std::vector<std::string>(allowed.begin(), allowed.end()));
}

std::string ConfigValue::one_of(const std::vector<std::string>& allowed) const {
  const std::string expected = "one of: " + join(allowed, ", ");
  require_scalar(expected);
  const std::string& s = node_.Scalar();
  if (std::find(allowed.begin(), allowed.end(), s) == allowed.end()) {
    fail("unknown value", expected + suggestion(s, allowed));
  }
  record(scalar_node(s));
  return s;
}

std::optional<double> ConfigValue::number_or_keyword(std::string_view keyword,
                                                     const Range& range) const {
  if (node_.IsScalar() && node_.Scalar() == keyword) {
    record(scalar_node(std::string(keyword)));
    return std::nullopt;
  }
  const std::string expected = "'" + std::string(keyword) + "' or " + range.describe();
  require_scalar(expected);
  if (node_.Tag() == "!") fail("wrong type (a string, not a number)", expected);
  const ParsedNumber p = parse_decimal(node_.Scalar());
  if (p.status == NumberStatus::kNonFinite) fail("not a finite number", expected);
  if (p.status == NumberStatus::kNotNumber) {
    fail("neither '" + std::string(keyword) + "' nor a number", expected);
  }
  if (!range.contains(p.value)) fail("out of range", expected);
  record(scalar_node(format_number(p.value)));
  return p.value;
}

void ConfigValue::numbers(const Range& range, std::span<double> out) const {
  const std::string expected =
      "a list of " + std::to_string(out.size()) + " numbers, each " + range.describe();
  if (!node_.IsDefined() || node_.IsNull()) fail("missing value", expected);
  if (!node_.IsSequence()) fail("wrong type", expected);
  if (node_.size() != out.size()) fail("wrong length", expected);
  YAML::Node rec = flow_list();
  for (std::size_t i = 0; i < out.size(); ++i) {
    const YAML::Node e = node_[i];
    const YAML::Mark m = (e.IsNull() || !mark_valid(e.Mark())) ? mark_ : e.Mark();
    out[i] = child({"", i, true}, e, m).parse_number(range);
    rec.push_back(scalar_node(format_number(out[i])));
  }
  record(rec);
}

void ConfigValue::booleans(std::span<bool> out) const {
  const std::string expected = "a list of " + std::to_string(out.size()) + " booleans";
  if (!node_.IsDefined() || node_.IsNull()) fail("missing value", expected);
  if (!node_.IsSequence()) fail("wrong type", expected);
  if (node_.size() != out.size()) fail("wrong length", expected);
  YAML::Node rec = flow_list();
  for (std::size_t i = 0; i < out.size(); ++i) {
    const YAML::Node e = node_[i];
    const YAML::Mark m = (e.IsNull() || !mark_valid(e.Mark())) ? mark_ : e.Mark();
    out[i] = child({"", i, true}, e, m).parse_boolean();
    rec.push_back(scalar_node(out[i] ? "true" : "false"));
  }
  record(rec);
}

ConfigMap ConfigValue::map(std::initializer_list<std::string_view> allowed) const {
  return ConfigMap(*this, std::vector<std::string>(allowed.begin(), allowed.end()), false);
}

ConfigMap ConfigValue::map(std::span<const std::string_view> allowed) const {
  return ConfigMap(*this, std::vector<std::string>(allowed.begin(), allowed.end()), false);
}

ConfigMap ConfigValue::free_map() const { return ConfigMap(*this, {}, true); }

std::vector<ConfigValue> ConfigValue::list(std::size_t min_size, std::size_t max_size) const {
  std::string expected = "a list of ";
  if (max_size == std::numeric_limits<std::size_t>::max()) {
    expected += "at least " + std::to_string(min_size) + " element(s)";
  } else {
    expected += std::to_string(min_size) + " to " + std::to_string(max_size) + " elements";
  }
  if (!node_.IsDefined() || node_.IsNull()) fail("missing value", expected);
  if (!node_.IsSequence()) fail("wrong type", expected);
  if (node_.size() < min_size || node_.size() > max_size) fail("wrong length", expected);
  std::vector<ConfigValue> out;
  out.reserve(node_.size());
  for (std::size_t i = 0; i < node_.size(); ++i) {
    const YAML::Node e = node_[i];
    const YAML::Mark m = (e.IsNull() || !mark_valid(e.Mark())) ? mark_ : e.Mark();
    out.push_back(child({"", i, true}, e, m));
  }
  return out;
}

// --- ConfigMap ---------------------------------------------------------------------------

ConfigMap::ConfigMap(ConfigValue self, std::vector<std::string> allowed, bool free_keys)
    : self_(std::move(self)), allowed_(std::move(allowed)), free_keys_(free_keys) {
  check_keys();
}

void ConfigMap::check_keys() const {
  const YAML::Node& n = self_.node_;
  const std::string expected_map =
      free_keys_ ? std::string("a map") : "a map with keys: " + join(allowed_, ", ");
  if (!n.IsDefined() || n.IsNull()) return;  // absent or empty section: all defaults
  if (!n.IsMap()) self_.fail("wrong type", expected_map);
  // Duplicates were rejected at load, but documents built in code or by --set get here too.
  std::vector<std::string> seen;
  for (auto it = n.begin(); it != n.end(); ++it) {
    const YAML::Node key = it->first;  // a copy: it-> yields a temporary proxy
    const std::string key_text = key.IsScalar() ? key.Scalar() : std::string("<complex key>");
    std::vector<PathSegment> p = self_.path_;
    p.push_back({key_text, 0, false});
    const std::string key_path = format_path(p);
    if (!key.IsScalar()) {
      throw self_.reader_->error(
          key_path, key.Mark(),
          "complex map key: got " + describe_value(key) + "; expected a plain scalar key");
    }
    if (std::find(seen.begin(), seen.end(), key_text) != seen.end()) {
      throw self_.reader_->error(
          key_path, key.Mark(),
          "duplicate key: got '" + key_text + "' again; expected each key at most once per map");
    }
    seen.push_back(key_text);
    if (free_keys_) continue;
    if (std::find(allowed_.begin(), allowed_.end(), key_text) == allowed_.end()) {
      const std::string where =
          self_.path().empty() ? std::string("at the top level") : "in '" + self_.path() + "'";
      throw self_.reader_->error(key_path, key.Mark(),
                                 "unknown key: got '" + key_text + "' (value " +
                                     describe_value(YAML::Node(it->second)) +
                                     "); expected one of the keys allowed " + where + ": " +
                                     join(allowed_, ", ") + suggestion(key_text, allowed_));
    }
  }
}

void ConfigMap::check_allowed(std::string_view key) const {
  if (free_keys_) return;
  if (std::find(allowed_.begin(), allowed_.end(), key) == allowed_.end()) {
    // A bug in the schema code, not in the user's file.
    throw std::logic_error("config schema: key '" + std::string(key) +
                           "' read but not declared for '" + self_.path() + "'");
  }
}

bool ConfigMap::has(std::string_view key) const { return find(key).has_value(); }

std::optional<ConfigValue> ConfigMap::find(std::string_view key) const {
  check_allowed(key);
  const YAML::Node& n = self_.node_;
  if (!n.IsDefined() || !n.IsMap()) return std::nullopt;
  for (auto it = n.begin(); it != n.end(); ++it) {
    if (!it->first.IsScalar() || it->first.Scalar() != key) continue;
    const YAML::Node v = it->second;  // a copy: it-> yields a temporary proxy
    // Empty values have no useful mark of their own (yaml-cpp puts it on the next line).
    const YAML::Mark m = (v.IsNull() || !mark_valid(v.Mark())) ? it->first.Mark() : v.Mark();
    return self_.child({std::string(key), 0, false}, v, mark_valid(m) ? m : self_.mark_);
  }
  return std::nullopt;
}

ConfigValue ConfigMap::absent_child(std::string_view key) const {
  return self_.child({std::string(key), 0, false}, YAML::Node(YAML::NodeType::Undefined),
                     self_.mark_);
}

void ConfigMap::fail_missing(std::string_view key, std::string_view expected) const {
  std::vector<std::string> present;
  const YAML::Node& n = self_.node_;
  if (n.IsDefined() && n.IsMap()) {
    for (auto it = n.begin(); it != n.end(); ++it) present.push_back(it->first.Scalar());
  }
  const std::string where =
      self_.path().empty() ? std::string("at the top level")
                           : "in '" + self_.path() + "'" + (n.IsMap() ? "" : " (section absent)");
  const ConfigValue missing = absent_child(key);
  throw self_.reader_->error(
      missing.path(), self_.mark_,
      "missing required key '" + std::string(key) + "' " + where +
          (present.empty() ? std::string() : " (present: " + join(present, ", ") + ")") +
          "; expected " + std::string(expected));
}

ConfigValue ConfigMap::at(std::string_view key, std::string_view expected) const {
  auto v = find(key);
  if (!v) fail_missing(key, expected);
  return *v;
}

void ConfigMap::fail(std::string_view problem, std::string_view expected) const {
  self_.fail(problem, expected);
}

double ConfigMap::number(std::string_view key, const Range& range,
                         std::optional<double> fallback) const {
  if (auto v = find(key)) return v->number(range);
  if (!fallback) fail_missing(key, range.describe());
  absent_child(key).record(scalar_node(format_number(*fallback)));
  return *fallback;
}

std::int64_t ConfigMap::integer(std::string_view key, std::int64_t lo, std::int64_t hi,
                                std::optional<std::int64_t> fallback) const {
  if (auto v = find(key)) return v->integer(lo, hi);
  if (!fallback) {
    fail_missing(key, "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
  absent_child(key).record(scalar_node(std::to_string(*fallback)));
  return *fallback;
}

std::uint64_t ConfigMap::uint64(std::string_view key, std::optional<std::uint64_t> fallback) const {
  if (auto v = find(key)) return v->uint64();
  if (!fallback) fail_missing(key, "an unsigned integer");
  absent_child(key).record(scalar_node(std::to_string(*fallback)));
  return *fallback;
}

bool ConfigMap::boolean(std::string_view key, std::optional<bool> fallback) const {
  if (auto v = find(key)) return v->boolean();
  if (!fallback) fail_missing(key, "a boolean (true or false)");
  absent_child(key).record(scalar_node(*fallback ? "true" : "false"));
  return *fallback;
}

std::string ConfigMap::string(std::string_view key, std::optional<std::string> fallback) const {
  if (auto v = find(key)) return v->string();
  if (!fallback) fail_missing(key, "a string");
  absent_child(key).record(scalar_node(*fallback));
  return *fallback;
}

std::string ConfigMap::choice(std::string_view key, std::initializer_list<std::string_view> allowed,
                              std::optional<std::string_view> fallback) const {
  if (auto v = find(key)) return v->choice(allowed);
  if (!fallback) {
    fail_missing(key,
                 "one of: " + join(std::vector<std::string>(allowed.begin(), allowed.end()), ", "));
  }
  absent_child(key).record(scalar_node(std::string(*fallback)));
  return std::string(*fallback);
}

std::string ConfigMap::one_of(std::string_view key, const std::vector<std::string>& allowed,
                              std::optional<std::string> fallback) const {
  if (auto v = find(key)) return v->one_of(allowed);
  if (!fallback) fail_missing(key, "one of: " + join(allowed, ", "));
  absent_child(key).record(scalar_node(*fallback));
  return *fallback;
}

std::optional<double> ConfigMap::number_or_keyword(std::string_view key, std::string_view keyword,
                                                   const Range& range,
                                                   bool fallback_is_keyword) const {
  if (auto v = find(key)) return v->number_or_keyword(keyword, range);
  if (!fallback_is_keyword)
    fail_missing(key, "'" + std::string(keyword) + "' or " + range.describe());
  absent_child(key).record(scalar_node(std::string(keyword)));
  return std::nullopt;
}

void ConfigMap::read_numbers(std::string_view key, const Range& range, std::span<double> out,
                             const double* fallback) const {
  if (auto v = find(key)) {
    v->numbers(range, out);
    return;
  }
  if (fallback == nullptr) {
    fail_missing(key,
                 "a list of " + std::to_string(out.size()) + " numbers, each " + range.describe());
  }
  YAML::Node rec = flow_list();
  for (std::size_t i = 0; i < out.size(); ++i) {
    out[i] = fallback[i];
    rec.push_back(scalar_node(format_number(out[i])));
  }
  absent_child(key).record(rec);
}

void ConfigMap::read_booleans(std::string_view key, std::span<bool> out,
                              const bool* fallback) const {
  if (auto v = find(key)) {
    v->booleans(out);
    return;
  }
  if (fallback == nullptr)
    fail_missing(key, "a list of " + std::to_string(out.size()) + " booleans");
  YAML::Node rec = flow_list();
  for (std::size_t i = 0; i < out.size(); ++i) {
    out[i] = fallback[i];
    rec.push_back(scalar_node(out[i] ? "true" : "false"));
  }
  absent_child(key).record(rec);
}

ConfigMap ConfigMap::map(std::string_view key,
                         std::initializer_list<std::string_view> allowed) const {
  if (auto v = find(key)) return v->map(allowed);
  return absent_child(key).map(allowed);
}

std::vector<ConfigValue> ConfigMap::list(std::string_view key, std::size_t min_size) const {
  return at(key, "a list of at least " + std::to_string(min_size) + " element(s)").list(min_size);
}

std::vector<std::pair<std::string, ConfigValue>> ConfigMap::entries() const {
  std::vector<std::pair<std::string, ConfigValue>> out;
  const YAML::Node& n = self_.node_;
  if (!n.IsDefined() || !n.IsMap()) return out;
  for (auto it = n.begin(); it != n.end(); ++it) {
    const std::string k = it->first.Scalar();
    const YAML::Node v = it->second;  // a copy: it-> yields a temporary proxy
    const YAML::Mark m = (v.IsNull() || !mark_valid(v.Mark())) ? it->first.Mark() : v.Mark();
    out.emplace_back(k, self_.child({k, 0, false}, v, mark_valid(m) ? m : self_.mark_));
  }
  return out;
}

// --- ConfigReader ------------------------------------------------------------------------

ConfigReader::ConfigReader(ConfigSource source)
    : source_(std::move(source)), resolved_(YAML::NodeType::Map) {}

ConfigValue ConfigReader::document() const {
  const YAML::Node& r = source_.root;
  const YAML::Mark m = (r.IsDefined() && mark_valid(r.Mark())) ? r.Mark() : top_of_file();
  return ConfigValue(this, r, {}, m);
}

ConfigMap ConfigReader::root(std::initializer_list<std::string_view> allowed) const {
  return document().map(allowed);
}

ConfigMap ConfigReader::root(std::span<const std::string_view> allowed) const {
  return document().map(allowed);
}

ConfigError ConfigReader::error(const std::string& path, const YAML::Mark& mark,
                                const std::string& text) const {
  return make_error(source_.file, mark, path, source_.overrides.origin_of(path), text);
}

void ConfigReader::record(const std::vector<PathSegment>& path, const YAML::Node& value) const {
  if (path.empty()) return;
  YAML::Node cur;
  cur.reset(resolved_);
  for (std::size_t i = 0; i < path.size(); ++i) {
    const PathSegment& seg = path[i];
    const bool last = i + 1 == path.size();
    // Assigning through `cur` changes the node in place (yaml-cpp nodes are handles).
    auto fresh = [&]() {
      return YAML::Node(path[i + 1].is_index ? YAML::NodeType::Sequence : YAML::NodeType::Map);
    };
    if (!seg.is_index) {
      if (!cur.IsMap()) cur = YAML::Node(YAML::NodeType::Map);
      if (last) {
        cur[seg.key] = value;
        return;
      }
      const YAML::Node& ccur = cur;
      if (!ccur[seg.key].IsDefined()) cur[seg.key] = fresh();
      YAML::Node next = cur[seg.key];
      cur.reset(next);
    } else {
      if (!cur.IsSequence()) cur = YAML::Node(YAML::NodeType::Sequence);
      while (cur.size() < seg.index) cur.push_back(YAML::Node(YAML::NodeType::Null));
      if (last) {
        if (seg.index == cur.size()) {
          cur.push_back(value);
        } else {
          cur[seg.index] = value;
        }
        return;
      }
      if (seg.index == cur.size()) cur.push_back(fresh());
      YAML::Node next = cur[seg.index];
      cur.reset(next);
    }
  }
}

std::string ConfigReader::resolved_yaml(const std::vector<std::string>& header) const {
  YAML::Node copy = YAML::Clone(resolved_);
  stylize(copy, false);
  YAML::Emitter out;
  out.SetIndent(2);
  out << copy;
  std::string text;
  for (const auto& line : header) text += "# " + line + "\n";
  text += out.c_str();
  text += "\n";
  return text;
}

}  // namespace furrow::scenarios
