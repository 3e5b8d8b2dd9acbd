// Schema-checked reading of YAML configuration files (scenarios, material sets).
//
// yaml-cpp parses permissively: it keeps duplicate keys, converts "yes" to true and
// never complains about keys nobody reads. A typo in a scenario file must not silently
// fall back to a default, so every read here goes through a schema:
//
//   ConfigReader reader(load_config_file("settle.yaml"));
//   ConfigMap root = reader.root({"kind", "time"});          // unknown keys rejected here
//   ConfigMap time = root.map("time", {"duration_s", "dt_s"});
//   double duration_s = time.number("duration_s", Range::open_closed(0, 1e4));
//   double dt_s = time.number("dt_s", Range::above(0), 1e-5);  // default recorded too
//   std::string text = reader.resolved_yaml();                // every value used, final
//
// Every error is a ConfigError whose message names the origin (file:line:column, or the
// `--set` argument that supplied the value), the dotted key path, the value as written
// and what would have been accepted. Lines and columns are 1-based.
#pragma once

#include <yaml-cpp/yaml.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace furrow::scenarios {

/// A configuration problem the user can fix. what() is the full, human-readable message.
class ConfigError : public std::runtime_error {
 public:
  ConfigError(const std::string& message, std::string file, int line, int column,
              std::string key_path);

  [[nodiscard]] const std::string& file() const { return file_; }  ///< as given by the caller
  [[nodiscard]] int line() const { return line_; }      ///< 1-based; 0 when not from a file line
  [[nodiscard]] int column() const { return column_; }  ///< 1-based; 0 when unknown
  [[nodiscard]] const std::string& key_path() const { return key_path_; }  ///< "" if none

 private:
  std::string file_;
  int line_;
  int column_;
  std::string key_path_;
};

/// A real interval with inclusive or exclusive ends. Infinite ends are always open
/// (non-finite values are rejected before the range is checked).
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_inclusive = false;
  bool hi_inclusive = false;

  static Range any() { return {}; }
  static Range closed(double a, double b) { return {a, b, true, true}; }        ///< [a, b]
  static Range open(double a, double b) { return {a, b, false, false}; }        ///< (a, b)
  static Range open_closed(double a, double b) { return {a, b, false, true}; }  ///< (a, b]
  static Range closed_open(double a, double b) { return {a, b, true, false}; }  ///< [a, b)
  static Range above(double a) {
    return {a, std::numeric_limits<double>::infinity(), false, false};
  }
  static Range at_least(double a) {
    return {a, std::numeric_limits<double>::infinity(), true, false};
  }

  [[nodiscard]] bool contains(double x) const;
  /// "a number in (0, 10000]", or "a finite number" for any().
  [[nodiscard]] std::string describe() const;
};

/// Shortest text that reads back to exactly x ("0.1", "1e+07", "-9.81").
std::string format_number(double x);

/// `items` with `sep` between them ("a, b, c" for ", "), for messages listing what is allowed.
std::string join(const std::vector<std::string>& items, std::string_view sep);

/// Records which key paths were written by `--set`, so that errors in them name the
/// command-line argument instead of a file line. Paths are canonical ("a.b[2].c").
class OverrideLog {
 public:
  void add(std::string path, std::string set_argument);
  /// The --set argument that wrote `path` or one of its ancestors (last one wins), or nullptr.
  [[nodiscard]] const std::string* origin_of(std::string_view path) const;
  [[nodiscard]] bool empty() const { return entries_.empty(); }
  /// The arguments in the order applied (for provenance in the resolved YAML).
  [[nodiscard]] std::vector<std::string> arguments() const;

 private:
  std::vector<std::pair<std::string, std::string>> entries_;  // (path, argument)
};

/// A parsed document and where it came from.
struct ConfigSource {
  std::string file;       ///< file name used in messages (the path as given)
  YAML::Node root;        ///< parsed document; null for an empty file
  OverrideLog overrides;  ///< paths changed by apply_overrides
};

/// Reads and parses a YAML file. Missing/unreadable file, YAML syntax error, more than
/// one document, or a duplicate key anywhere in the tree: ConfigError (file and line).
ConfigSource load_config_file(const std::string& path);

/// Same, from text in memory; `name` stands in for the file name in messages.
ConfigSource parse_config_text(const std::string& text, const std::string& name);

/// Applies command-line overrides `key.path=value` to `root`. Paths are dotted keys with
/// optional list indices (`particles.size_classes[0].radius_mm=4`); the value is parsed
/// as YAML (`3`, `auto`, `[0, 0, -9.81]`, `{radius_mm: 2, mass_fraction: 0.5}`).
/// Missing maps along the path are created; index == list size appends. Keys are not
/// checked against any schema here: the reader rejects unknown ones later, and `log`
/// makes it attribute them to the `--set` argument. Malformed arguments: ConfigError
/// with file `file_name`.
void apply_overrides(YAML::Node& root, const std::vector<std::string>& sets, OverrideLog& log,
                     const std::string& file_name = "--set");
/// Convenience: apply to a loaded source, logging into source.overrides.
void apply_overrides(ConfigSource& source, const std::vector<std::string>& sets);

class ConfigReader;
class ConfigMap;

/// One path segment: a map key or a list index.
struct PathSegment {
  std::string key;        ///< map key; empty for an index
  std::size_t index = 0;  ///< list index, when is_index
  bool is_index = false;
};

/// A node of the document at a known key path. Typed getters check the type and range,
/// record the value in the resolved config, and throw ConfigError otherwise.
/// Holds a reference to its ConfigReader: do not let it outlive the reader.
class ConfigValue {
 public:
  [[nodiscard]] const std::string& path() const { return path_text_; }
  [[nodiscard]] const YAML::Node& node() const { return node_; }
  [[nodiscard]] bool is_scalar() const { return node_.IsScalar(); }
  [[nodiscard]] bool is_map() const { return node_.IsMap(); }
  [[nodiscard]] bool is_list() const { return node_.IsSequence(); }

  double number(const Range& range) const;
  /// Integral value in [lo, hi]; "5e4" is accepted when it is exactly an integer.
  std::int64_t integer(std::int64_t lo, std::int64_t hi) const;
  std::uint64_t uint64() const;  ///< decimal digits only, full uint64 range
  bool boolean() const;          ///< true/false (YAML 1.2 core spellings only)
  std::string string() const;    ///< any non-null scalar, quoted or not
  std::string choice(std::initializer_list<std::string_view> allowed) const;
  /// Like choice(), for a list known only at run time (e.g. material names).
  std::string one_of(const std::vector<std::string>& allowed) const;
  /// `keyword` (returns nullopt) or a number in `range`.
  std::optional<double> number_or_keyword(std::string_view keyword, const Range& range) const;
  /// A list of exactly out.size() numbers in `range`; recorded as a flow list.
  void numbers(const Range& range, std::span<double> out) const;
  void booleans(std::span<bool> out) const;
  template <std::size_t N>
  std::array<double, N> numbers(const Range& range) const {
    std::array<double, N> a{};
    numbers(range, std::span<double>(a));
    return a;
  }
  template <std::size_t N>
  std::array<bool, N> booleans() const {
    std::array<bool, N> a{};
    booleans(std::span<bool>(a));
    return a;
  }

  /// A map whose keys must be in `allowed` (unknown keys rejected now, with a suggestion).
  ConfigMap map(std::initializer_list<std::string_view> allowed) const;
  /// The same, for a key list built at run time (e.g. shared keys plus a kind's own).
  ConfigMap map(std::span<const std::string_view> allowed) const;
  /// A map with free-form keys (e.g. material names); see ConfigMap::entries().
  ConfigMap free_map() const;
  /// A list with at least `min_size` (and at most `max_size`) elements.
  std::vector<ConfigValue> list(
      std::size_t min_size, std::size_t max_size = std::numeric_limits<std::size_t>::max()) const;

  /// Records `value` as this path's resolved value (for values built by the caller).
  void record(const YAML::Node& value) const;

  /// Throws a ConfigError at this value: "<origin>: <path>: <problem>: got <value>; expected
  /// <expected>".
  [[noreturn]] void fail(std::string_view problem, std::string_view expected) const;

 private:
  friend class ConfigReader;
  friend class ConfigMap;
  ConfigValue(const ConfigReader* reader, YAML::Node node, std::vector<PathSegment> path,
              YAML::Mark mark);
  [[nodiscard]] ConfigValue child(PathSegment seg, YAML::Node node, YAML::Mark mark) const;
  [[nodiscard]] double parse_number(const Range& range) const;
  [[nodiscard]] bool parse_boolean() const;
  void require_scalar(std::string_view expected) const;

  const ConfigReader* reader_;
  YAML::Node node_;
  std::vector<PathSegment> path_;
  std::string path_text_;
  YAML::Mark mark_;  // where to point errors: the value, or its key for empty values
};

/// A map of the document whose keys were checked against a schema. An absent optional
/// section is an empty ConfigMap, so its defaults still apply and are recorded.
class ConfigMap {
 public:
  [[nodiscard]] const std::string& path() const { return self_.path(); }
  [[nodiscard]] bool has(std::string_view key) const;
  /// The value at `key`, or nullopt if absent. `key` must be an allowed key.
  [[nodiscard]] std::optional<ConfigValue> find(std::string_view key) const;
  /// The value at `key`; absent: ConfigError "missing required key", naming `expected`.
  [[nodiscard]] ConfigValue at(std::string_view key, std::string_view expected) const;

  // Typed reads. With a default, an absent key takes (and records) the default;
  // without one, an absent key is an error.
  double number(std::string_view key, const Range& range,
                std::optional<double> fallback = std::nullopt) const;
  std::int64_t integer(std::string_view key, std::int64_t lo, std::int64_t hi,
                       std::optional<std::int64_t> fallback = std::nullopt) const;
  std::uint64_t uint64(std::string_view key,
                       std::optional<std::uint64_t> fallback = std::nullopt) const;
  bool boolean(std::string_view key, std::optional<bool> fallback = std::nullopt) const;
  std::string string(std::string_view key,
                     std::optional<std::string> fallback = std::nullopt) const;
  std::string choice(std::string_view key, std::initializer_list<std::string_view> allowed,
                     std::optional<std::string_view> fallback = std::nullopt) const;
  std::string one_of(std::string_view key, const std::vector<std::string>& allowed,
                     std::optional<std::string> fallback = std::nullopt) const;
  /// `keyword` (nullopt) or a number; absent: the default (keyword if fallback_is_keyword,
  /// else required).
  std::optional<double> number_or_keyword(std::string_view key, std::string_view keyword,
                                          const Range& range, bool fallback_is_keyword) const;
  template <std::size_t N>
  std::array<double, N> numbers(
      std::string_view key, const Range& range,
      std::optional<std::array<double, N>> fallback = std::nullopt) const {
    std::array<double, N> a{};
    read_numbers(key, range, std::span<double>(a), fallback ? fallback->data() : nullptr);
    return a;
  }
  template <std::size_t N>
  std::array<bool, N> booleans(std::string_view key,
                               std::optional<std::array<bool, N>> fallback = std::nullopt) const {
    std::array<bool, N> a{};
    read_booleans(key, std::span<bool>(a), fallback ? fallback->data() : nullptr);
    return a;
  }
  /// A nested section; absent: an empty map (its own defaults apply).
  ConfigMap map(std::string_view key, std::initializer_list<std::string_view> allowed) const;
  /// A required list with at least `min_size` elements.
  std::vector<ConfigValue> list(std::string_view key, std::size_t min_size) const;

  /// (key, value) pairs in document order; for free-form maps.
  [[nodiscard]] std::vector<std::pair<std::string, ConfigValue>> entries() const;

  /// Error at this map itself (cross-key checks), e.g. "exactly one of a / b".
  [[noreturn]] void fail(std::string_view problem, std::string_view expected) const;

 private:
  friend class ConfigValue;
  friend class ConfigReader;
  ConfigMap(ConfigValue self, std::vector<std::string> allowed, bool free_keys);
  void check_keys() const;
  void check_allowed(std::string_view key) const;  // guards against schema typos in code
  void read_numbers(std::string_view key, const Range& range, std::span<double> out,
                    const double* fallback) const;
  void read_booleans(std::string_view key, std::span<bool> out, const bool* fallback) const;
  [[nodiscard]] ConfigValue absent_child(std::string_view key) const;
  [[noreturn]] void fail_missing(std::string_view key, std::string_view expected) const;

  ConfigValue self_;
  std::vector<std::string> allowed_;
  bool free_keys_;
};

/// Owns a ConfigSource and the resolved config built while reading it.
class ConfigReader {
 public:
  explicit ConfigReader(ConfigSource source);
  ConfigReader(const ConfigReader&) = delete;  // values hold a pointer to their reader
  ConfigReader& operator=(const ConfigReader&) = delete;

  /// The top-level map; the document must be a map (an empty file is an empty map).
  [[nodiscard]] ConfigMap root(std::initializer_list<std::string_view> allowed) const;
  /// The same, for a key list built at run time (kLabSoilKeys plus a lab kind's own keys).
  [[nodiscard]] ConfigMap root(std::span<const std::string_view> allowed) const;
  /// The whole document as a value (for schemas shared between files and sections).
  [[nodiscard]] ConfigValue document() const;
  [[nodiscard]] const ConfigSource& source() const { return source_; }

  /// Every value read so far with its final value (defaults included), in read order.
  [[nodiscard]] const YAML::Node& resolved() const { return resolved_; }
  /// resolved() as YAML text, lists of scalars and list-element maps in flow style.
  /// `header` lines (without '#') are prepended as comments.
  [[nodiscard]] std::string resolved_yaml(const std::vector<std::string>& header = {}) const;

  /// Builds a ConfigError located at `mark` / `path`, attributed to --set when the
  /// path was overridden. Used by ConfigValue/ConfigMap; public for callers' own checks.
  [[nodiscard]] ConfigError error(const std::string& path, const YAML::Mark& mark,
                                  const std::string& text) const;

 private:
  friend class ConfigValue;
  void record(const std::vector<PathSegment>& path, const YAML::Node& value) const;

  ConfigSource source_;
  mutable YAML::Node resolved_;  // built up by const reads: reading is logically const
};

/// Canonical text of a path: keys joined by '.', indices as "[i]".
std::string format_path(const std::vector<PathSegment>& path);

/// Levenshtein distance, for "did you mean" suggestions.
std::size_t edit_distance(std::string_view a, std::string_view b);

}  // namespace furrow::scenarios
