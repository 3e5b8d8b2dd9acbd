// Experimental designs in coded units: screening (Plackett–Burman), two-level full and
// fractional factorials, central composite and Box–Behnken response-surface designs, with
// centre-point replicates, a seeded run order, decoding to natural units, and the
// steepest-ascent path from a first-order model. docs/doe.md.
//
// Coded units: each factor's low level is −1 and its high level +1 (centre 0); a factor's
// natural value is centre + coded × half-range. Designs are dimensionless; the natural
// units are whatever the user's factor ranges are in.
#pragma once

#include <Eigen/Dense>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace furrow::doe {

/// Bad design input (factor count, run count, generator text, factor range); the message
/// names the option or the text and what is allowed.
class DesignError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

enum class DesignType {
  PlackettBurman,        ///< two-level screening, N runs (a multiple of 4), up to N−1 factors
  FullFactorial,         ///< two-level 2^k
  FractionalFactorial,   ///< two-level 2^(k−p) from p generators
  FaceCentredComposite,  ///< 2^k factorial + 2k axial points at ±1 + centre
  RotatableComposite,    ///< 2^k factorial + 2k axial points at ±(2^k)^(1/4) + centre
  BoxBehnken,            ///< pairs of factors at (±1, ±1), the others at 0, + centre
};

/// What each run is, as design tables label it.
enum class PointType {
  Factorial,  ///< a corner of the cube (every factor at ±1); also every Plackett–Burman run
  Axial,      ///< one factor at ±α, the others at 0 (composite designs)
  Edge,       ///< the midpoint of an edge of the cube: two factors at ±1, the rest 0 (BBD)
  Centre,     ///< every factor at 0
};

/// "pb", "full", "fractional", "ccf", "ccd", "bbd".
std::string to_string(DesignType type);
/// "factorial", "axial", "edge", "centre".
std::string to_string(PointType type);
/// Parses the short names of to_string(DesignType); DesignError listing them otherwise.
DesignType parse_design_type(const std::string& text);

/// One factor's range in the user's natural units: the value at coded −1 and at +1.
struct Factor {
  std::string name;   ///< column header, e.g. "gamma_J_m2"
  double low = -1.0;  ///< natural value at coded −1 (any unit; the name should say it)
  double high = 1.0;  ///< natural value at coded +1; high > low
};

/// Natural value of a coded level: centre + coded × half-range.
double decode(double coded, const Factor& factor);
/// Coded level of a natural value: (natural − centre) / half-range.
double encode(double natural, const Factor& factor);
/// Decodes a runs × k coded matrix column by column; factors.size() must equal k.
Eigen::MatrixXd decode(const Eigen::MatrixXd& coded, const std::vector<Factor>& factors);

/// A design: the coded runs in standard order with their type, and the order to run them.
struct Design {
  DesignType type = DesignType::FullFactorial;
  /// Factor letters in column order: A, B, C, …, skipping I (it names the identity in a
  /// defining relation, as Design-Expert and Montgomery do).
  std::vector<std::string> letters;
  /// Runs × factors, coded; rows in standard order (Yates order for factorials: A changes
  /// fastest; then axial or edge points; centre points last).
  Eigen::MatrixXd coded;
  /// Per standard-order row.
  std::vector<PointType> point_types;
  /// run_order[r] = the standard-order row run r-th (0-based); the identity until
  /// randomise_run_order().
  std::vector<std::size_t> run_order;
  /// Axial distance of composite designs (coded); 1 otherwise.
  double alpha = 1.0;
  /// Fractional factorials: the generators as given, normalised ("D=ABC"), and every word
  /// of the defining relation ("ABCD", …), shortest first. Empty otherwise.
  std::vector<std::string> generators;
  std::vector<std::string> defining_relation;
  /// Fractional factorials: the length of the shortest word (0 when there is none).
  int resolution = 0;
  /// What the generator chose, for the design file's header (e.g. which PB generator row).
  std::string note;

  [[nodiscard]] std::size_t runs() const { return static_cast<std::size_t>(coded.rows()); }
  [[nodiscard]] std::size_t factors() const { return static_cast<std::size_t>(coded.cols()); }
};

/// Factor letter of column j (0-based): A, B, …, H, J, K, … Z (no I), then F26, F27, ….
std::string factor_letter(std::size_t j);

/// Plackett–Burman screening design of `runs` runs for `factors` factors (the first
/// `factors` columns of the N−1). runs = 0 picks the smallest supported N > factors.
/// Supported N: 8, 12, 16, 20, 24 from the cyclic generator rows of Plackett & Burman
/// (1946), and any of those times a power of two (32, 40, 48, 64, 80, 96, …) by the
/// Sylvester doubling [H H; H −H]. DesignError for other N or factors > N − 1.
Design plackett_burman(int factors, int runs = 0);
/// The Plackett–Burman run counts this library builds, up to `max_runs`.
std::vector<int> plackett_burman_sizes(int max_runs);

/// Two-level full factorial 2^k in Yates order, 1 ≤ k ≤ 20.
Design full_factorial(int factors);

/// Two-level 2^(k−p) fractional factorial: the first k−p factors form a full factorial
/// (Yates order); each of the p generators ("D=ABC", "E=-ABD"; letters as factor_letter,
/// case-insensitive, spaces ignored) defines one of the remaining factors, in any order,
/// each exactly once, as a signed product of two or more base factors. DesignError naming
/// the generator text otherwise.
Design fractional_factorial(int factors, const std::vector<std::string>& generators);
/// Splits "D=ABC,E=ABD" (commas or semicolons) into generators.
std::vector<std::string> split_generators(const std::string& text);

/// Central composite design, 2 ≤ k ≤ 10: the full 2^k factorial, then 2k axial points
/// (−α, +α on A, then on B, …); α = 1 (face-centred) or (2^k)^(1/4) (rotatable).
Design central_composite(int factors, bool rotatable);

/// Box–Behnken design for k = 3, 4 or 5: for every pair of factors (AB, AC, …, in order)
/// the four points (±1, ±1) with the others at 0 — 12, 24 or 40 edge runs. (For k ≥ 6 the
/// textbook BBDs use balanced incomplete blocks of three or more factors; not built here.)
Design box_behnken(int factors);

/// Appends `count` centre points (type Centre) to the standard order and the run order.
void add_centre_points(Design& design, int count);

/// Shuffles run_order with a Fisher–Yates shuffle driven by std::mt19937_64(seed), whose
/// output the standard fixes bit for bit, and our own unbiased integer draw (std::shuffle and
/// the std:: distributions differ between standard libraries): the same seed gives the
/// same order everywhere.
void randomise_run_order(Design& design, std::uint64_t seed);

/// Everything a design is built from, for the command line and the calibrate command.
struct DesignSpec {
  DesignType type = DesignType::FullFactorial;
  int factors = 2;                      ///< k
  int runs = 0;                         ///< Plackett–Burman only; 0: the smallest N > k
  std::vector<std::string> generators;  ///< fractional only
  int centre_points = 0;                ///< appended replicates of the centre
  bool randomise = true;
  std::uint64_t seed = 1;
};
/// Builds, adds centre points and randomises as the spec says.
Design make_design(const DesignSpec& spec);

/// One point of a steepest-ascent (or descent) path.
struct PathPoint {
  double distance_coded = 0.0;  ///< the step count × step: coded distance moved by the lead factor
  std::vector<double> coded;    ///< coded setting of every factor
  std::vector<double> natural;  ///< the same, decoded with the factors' ranges
};

/// The path of steepest ascent (ascent = true) or descent from the design centre of a
/// first-order model ŷ = b0 + Σ b_i x_i in coded units: point m (m = 0 … points) moves
/// m × step along the lead factor (the largest |b_i|) and m × step × b_i / |b_lead| along
/// every other (signs reversed for descent), the textbook construction. `linear` holds
/// b_1 … b_k (coded), `factors` their ranges; step > 0 (coded); DesignError if every b_i is 0.
std::vector<PathPoint> steepest_path(const std::vector<double>& linear,
                                     const std::vector<Factor>& factors, double step, int points,
                                     bool ascent);

}  // namespace furrow::doe
