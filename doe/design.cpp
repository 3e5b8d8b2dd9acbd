#include "doe/design.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <random>
#include <sstream>

namespace furrow::doe {

namespace {

// Plackett & Burman (1946) first rows for the cyclic designs: row r is the first row shifted
// r places to the right, and a last row of all minus signs completes the N runs. Which
// generators are built into the library is a choice; these five are the ones every design
// text tabulates (the N = 28 and 36 designs are not cyclic in this simple way).
struct CyclicGenerator {
  int runs;
  const char* row;
};
constexpr CyclicGenerator kCyclicGenerators[] = {
    {8, "+++-+--"},
    {12, "++-+++---+-"},
    {16, "++++-+-++--+---"},
    {20, "++--++++-+-+----++-"},
    {24, "+++++-+-++--++--+-+----"},
};

Eigen::MatrixXd cyclic_plackett_burman(const CyclicGenerator& g) {
  const int n = g.runs;
  const int m = n - 1;
  Eigen::MatrixXd d = Eigen::MatrixXd::Constant(n, m, -1.0);
  for (int r = 0; r < m; ++r)
    for (int j = 0; j < m; ++j) d(r, j) = g.row[((j - r) % m + m) % m] == '+' ? 1.0 : -1.0;
  return d;
}

// The N × (N−1) Plackett–Burman matrix for a supported N (see plackett_burman), or an empty
// matrix. Doubling: with H = [1 | D] Hadamard, [H H; H −H] is Hadamard of order 2N; its
// columns after the first (all +1) are the 2N − 1 factor columns.
Eigen::MatrixXd plackett_burman_matrix(int runs) {
  for (const CyclicGenerator& g : kCyclicGenerators)
    if (g.runs == runs) return cyclic_plackett_burman(g);
  if (runs < 16 || runs % 2 != 0) return {};
  const Eigen::MatrixXd half = plackett_burman_matrix(runs / 2);
  if (half.size() == 0) return {};
  const int h = runs / 2;
  Eigen::MatrixXd hd(h, h);
  hd.col(0).setOnes();
  hd.rightCols(h - 1) = half;
  Eigen::MatrixXd full(runs, runs);
  full << hd, hd, hd, -hd;
  return full.rightCols(runs - 1);
}

void check_factor_count(int factors, int lo, int hi, const std::string& what) {
  if (factors < lo || factors > hi)
    throw DesignError(what + ": --factors " + std::to_string(factors) + " is not allowed (" +
                      std::to_string(lo) + " to " + std::to_string(hi) + ")");
}

Eigen::MatrixXd yates(int factors) {
  const std::size_t n = std::size_t{1} << factors;
  Eigen::MatrixXd x(static_cast<Eigen::Index>(n), factors);
  for (std::size_t i = 0; i < n; ++i)
    for (int j = 0; j < factors; ++j)
      x(static_cast<Eigen::Index>(i), j) = ((i >> j) & 1U) != 0 ? 1.0 : -1.0;
  return x;
}

std::vector<std::size_t> identity_order(std::size_t n) {
  std::vector<std::size_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = i;
  return order;
}

Design base_design(DesignType type, Eigen::MatrixXd coded, std::vector<PointType> types) {
  Design d;
  d.type = type;
  for (Eigen::Index j = 0; j < coded.cols(); ++j)
    d.letters.push_back(factor_letter(static_cast<std::size_t>(j)));
  d.run_order = identity_order(static_cast<std::size_t>(coded.rows()));
  d.coded = std::move(coded);
  d.point_types = std::move(types);
  return d;
}

// Index of a factor letter (no I), or −1.
int letter_index(char c) {
  if (c < 'A' || c > 'Z' || c == 'I') return -1;
  return c < 'I' ? c - 'A' : c - 'A' - 1;
}

std::string word_of(std::uint32_t mask) {
  std::string w;
  for (std::size_t j = 0; j < 32; ++j)
    if ((mask >> j) & 1U) w += factor_letter(j);
  return w;
}

// Unbiased integer in [0, n) from the engine's raw 64-bit output (rejection sampling).
std::uint64_t draw_below(std::mt19937_64& engine, std::uint64_t n) {
  const std::uint64_t limit = UINT64_MAX - UINT64_MAX % n;
  std::uint64_t r = engine();
  while (r >= limit) r = engine();
  return r % n;
}

}  // namespace

std::string to_string(DesignType type) {
  switch (type) {
    case DesignType::PlackettBurman:
      return "pb";
    case DesignType::FullFactorial:
      return "full";
    case DesignType::FractionalFactorial:
      return "fractional";
    case DesignType::FaceCentredComposite:
      return "ccf";
    case DesignType::RotatableComposite:
      return "ccd";
    case DesignType::BoxBehnken:
      return "bbd";
  }
  return "?";
}

std::string to_string(PointType type) {
  switch (type) {
    case PointType::Factorial:
      return "factorial";
    case PointType::Axial:
      return "axial";
    case PointType::Edge:
      return "edge";
    case PointType::Centre:
      return "centre";
  }
  return "?";
}

DesignType parse_design_type(const std::string& text) {
  for (DesignType t :
       {DesignType::PlackettBurman, DesignType::FullFactorial, DesignType::FractionalFactorial,
        DesignType::FaceCentredComposite, DesignType::RotatableComposite, DesignType::BoxBehnken})
    if (text == to_string(t)) return t;
  throw DesignError("--type '" + text +
                    "': unknown design type (allowed: pb, full, fractional, ccf, ccd, bbd)");
}

double decode(double coded, const Factor& factor) {
  return 0.5 * (factor.high + factor.low) + coded * 0.5 * (factor.high - factor.low);
}

double encode(double natural, const Factor& factor) {
  return (natural - 0.5 * (factor.high + factor.low)) / (0.5 * (factor.high - factor.low));
}

Eigen::MatrixXd decode(const Eigen::MatrixXd& coded, const std::vector<Factor>& factors) {
  if (static_cast<std::size_t>(coded.cols()) != factors.size())
    throw DesignError("decode: the design has " + std::to_string(coded.cols()) + " factors but " +
                      std::to_string(factors.size()) + " ranges were given");
  Eigen::MatrixXd natural(coded.rows(), coded.cols());
  for (Eigen::Index j = 0; j < coded.cols(); ++j) {
    const Factor& f = factors[static_cast<std::size_t>(j)];
    if (!(f.high > f.low) || !std::isfinite(f.low) || !std::isfinite(f.high))
      throw DesignError("factor '" + f.name + "': low " + std::to_string(f.low) + ", high " +
                        std::to_string(f.high) + " (need finite low < high)");
    for (Eigen::Index i = 0; i < coded.rows(); ++i) natural(i, j) = decode(coded(i, j), f);
  }
  return natural;
}

std::string factor_letter(std::size_t j) {
  // Beyond Z (large screening designs): F26, F27, …
  if (j >= 25) return "F" + std::to_string(j + 1);
  const char c = static_cast<char>('A' + j + (j >= 8 ? 1 : 0));
  return std::string(1, c);
}

std::vector<int> plackett_burman_sizes(int max_runs) {
  std::vector<int> sizes;
  for (int n = 4; n <= max_runs; n += 4)
    if (plackett_burman_matrix(n).size() != 0) sizes.push_back(n);
  return sizes;
}

Design plackett_burman(int factors, int runs) {
  check_factor_count(factors, 1, 191, "Plackett-Burman design");
  std::string allowed;
  for (int n : plackett_burman_sizes(200))
    allowed += (allowed.empty() ? "" : ", ") + std::to_string(n);
  if (runs == 0) {
    for (int n : plackett_burman_sizes(256))
      if (n > factors) {
        runs = n;
        break;
      }
  }
  const Eigen::MatrixXd pb = plackett_burman_matrix(runs);
  if (pb.size() == 0)
    throw DesignError("Plackett-Burman design: --runs " + std::to_string(runs) +
                      " is not built (allowed: " + allowed +
                      ", …: 8, 12, 16, 20, 24 times a power of 2)");
  if (factors > runs - 1)
    throw DesignError("Plackett-Burman design: " + std::to_string(runs) + " runs screen at most " +
                      std::to_string(runs - 1) + " factors; --factors " + std::to_string(factors) +
                      " needs --runs " + std::to_string(4 * (factors / 4 + 1)) + " or more");
  Design d =
      base_design(DesignType::PlackettBurman, pb.leftCols(factors),
                  std::vector<PointType>(static_cast<std::size_t>(runs), PointType::Factorial));
  bool cyclic = false;
  for (const CyclicGenerator& g : kCyclicGenerators)
    if (g.runs == runs) {
      cyclic = true;
      d.note = std::string("Plackett-Burman N=") + std::to_string(runs) +
               ", cyclic generator row " + g.row + ", last row all minus";
    }
  if (!cyclic)
    d.note = "Plackett-Burman N=" + std::to_string(runs) +
             " by Sylvester doubling of the smaller cyclic design";
  return d;
}

Design full_factorial(int factors) {
  check_factor_count(factors, 1, 20, "full factorial");
  Eigen::MatrixXd x = yates(factors);
  const auto n = static_cast<std::size_t>(x.rows());
  Design d = base_design(DesignType::FullFactorial, std::move(x),
                         std::vector<PointType>(n, PointType::Factorial));
  d.note = "2^" + std::to_string(factors) + " full factorial, Yates order";
  return d;
}

std::vector<std::string> split_generators(const std::string& text) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : text) {
    if (c == ',' || c == ';') {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(cur);
  // An empty text is no generators; an empty item between separators is kept so the
  // fractional-factorial check can name it.
  if (out.size() == 1 && out[0].find_first_not_of(" \t") == std::string::npos) out.clear();
  return out;
}

Design fractional_factorial(int factors, const std::vector<std::string>& generators) {
  check_factor_count(factors, 3, 25, "fractional factorial");
  const int p = static_cast<int>(generators.size());
  if (p < 1 || p > factors - 2)
    throw DesignError("fractional factorial of " + std::to_string(factors) +
                      " factors: " + std::to_string(p) +
                      " generators given (--generators needs 1 to " + std::to_string(factors - 2) +
                      ", e.g. \"" + factor_letter(static_cast<std::size_t>(factors - 1)) + "=" +
                      word_of((1U << (factors - 1)) - 1U) + "\")");
  const int base = factors - p;
  std::string base_letters = word_of((1U << base) - 1U);
  std::string added_letters;
  for (int j = base; j < factors; ++j) added_letters += factor_letter(static_cast<std::size_t>(j));

  struct Parsed {
    int factor;
    std::uint32_t rhs;
    bool negative;
  };
  std::vector<Parsed> parsed;
  std::vector<std::string> normalised;
  for (const std::string& g : generators) {
    std::string s;
    for (char c : g)
      if (c != ' ' && c != '\t')
        s += static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    const std::string ex = added_letters.substr(0, 1);
    const std::string allowed = "; the form is " + ex + "=ABC or " + ex + "=-ABC with " + ex +
                                " one of " + added_letters +
                                " and two or more distinct letters of " + base_letters;
    const auto eq = s.find('=');
    if (eq == std::string::npos || eq != 1 || s.size() < 3)
      throw DesignError("generator '" + g + "': not of the form " + ex + "=ABC" + allowed);
    const int lhs = letter_index(s[0]);
    if (lhs < base || lhs >= factors)
      throw DesignError("generator '" + g + "': '" + s.substr(0, 1) +
                        "' is not one of the generated factors" + allowed);
    for (const Parsed& q : parsed)
      if (q.factor == lhs)
        throw DesignError("generator '" + g + "': factor " + s.substr(0, 1) +
                          " is generated twice" + allowed);
    std::size_t pos = eq + 1;
    bool negative = false;
    if (s[pos] == '-' || s[pos] == '+') {
      negative = s[pos] == '-';
      ++pos;
    }
    std::uint32_t rhs = 0;
    int count = 0;
    for (; pos < s.size(); ++pos) {
      const int idx = letter_index(s[pos]);
      if (idx < 0 || idx >= base)
        throw DesignError("generator '" + g + "': '" + std::string(1, s[pos]) +
                          "' is not a base factor" + allowed);
      if ((rhs >> idx) & 1U)
        throw DesignError("generator '" + g + "': letter " + std::string(1, s[pos]) + " repeated" +
                          allowed);
      rhs |= 1U << idx;
      ++count;
    }
    if (count < 2)
      throw DesignError("generator '" + g + "': a product of one factor makes " + s.substr(0, 1) +
                        " a copy of a main effect" + allowed);
    parsed.push_back({lhs, rhs, negative});
    normalised.push_back(s.substr(0, 1) + "=" + (negative ? "-" : "") + word_of(rhs));
  }

  // The defining relation: every product of the generator words I = ±X·(rhs).
  struct Word {
    std::uint32_t mask;
    bool negative;
  };
  std::vector<Word> words;
  for (std::uint32_t subset = 1; subset < (1U << p); ++subset) {
    Word w{0, false};
    for (int q = 0; q < p; ++q)
      if ((subset >> q) & 1U) {
        w.mask ^= parsed[static_cast<std::size_t>(q)].rhs |
                  (1U << parsed[static_cast<std::size_t>(q)].factor);
        w.negative = w.negative != parsed[static_cast<std::size_t>(q)].negative;
      }
    words.push_back(w);
  }
  std::sort(words.begin(), words.end(), [](const Word& a, const Word& b) {
    const int la = std::popcount(a.mask), lb = std::popcount(b.mask);
    return la != lb ? la < lb : word_of(a.mask) < word_of(b.mask);
  });
  const int resolution = std::popcount(words.front().mask);
  if (resolution < 3) {
    std::string gens;
    for (const std::string& g : generators) gens += (gens.empty() ? "'" : ", '") + g + "'";
    throw DesignError("generators " + gens + ": the defining relation has the word " +
                      word_of(words.front().mask) +
                      ", so two main effects are the same column (resolution II); choose "
                      "different products");
  }

  Eigen::MatrixXd x(Eigen::Index{1} << base, factors);
  x.leftCols(base) = yates(base);
  for (const Parsed& q : parsed) {
    auto col = x.col(q.factor);
    col.setConstant(q.negative ? -1.0 : 1.0);
    for (int j = 0; j < base; ++j)
      if ((q.rhs >> j) & 1U) col = col.cwiseProduct(x.col(j));
  }
  const auto n = static_cast<std::size_t>(x.rows());
  Design d = base_design(DesignType::FractionalFactorial, std::move(x),
                         std::vector<PointType>(n, PointType::Factorial));
  d.generators = normalised;
  for (const Word& w : words)
    d.defining_relation.push_back((w.negative ? "-" : "") + word_of(w.mask));
  d.resolution = resolution;
  std::ostringstream note;
  note << "2^(" << factors << "-" << p << ") fractional factorial, resolution " << resolution
       << ", I";
  for (const std::string& w : d.defining_relation) note << " = " << w;
  d.note = note.str();
  return d;
}

Design central_composite(int factors, bool rotatable) {
  check_factor_count(
      factors, 2, 10,
      rotatable ? "rotatable central composite design" : "face-centred central composite design");
  const Eigen::MatrixXd cube = yates(factors);
  const double alpha = rotatable ? std::pow(static_cast<double>(cube.rows()), 0.25) : 1.0;
  Eigen::MatrixXd x = Eigen::MatrixXd::Zero(cube.rows() + 2 * factors, factors);
  x.topRows(cube.rows()) = cube;
  std::vector<PointType> types(static_cast<std::size_t>(cube.rows()), PointType::Factorial);
  for (int j = 0; j < factors; ++j) {
    x(cube.rows() + 2 * j, j) = -alpha;
    x(cube.rows() + 2 * j + 1, j) = alpha;
    types.push_back(PointType::Axial);
    types.push_back(PointType::Axial);
  }
  Design d =
      base_design(rotatable ? DesignType::RotatableComposite : DesignType::FaceCentredComposite,
                  std::move(x), std::move(types));
  d.alpha = alpha;
  std::ostringstream note;
  note << "central composite: 2^" << factors << " factorial + " << 2 * factors
       << " axial points at alpha = " << alpha << (rotatable ? " (rotatable)" : " (face-centred)");
  d.note = note.str();
  return d;
}

Design box_behnken(int factors) {
  check_factor_count(factors, 3, 5, "Box-Behnken design");
  std::vector<Eigen::VectorXd> rows;
  for (int a = 0; a < factors; ++a)
    for (int b = a + 1; b < factors; ++b)
      for (int s = 0; s < 4; ++s) {
        Eigen::VectorXd r = Eigen::VectorXd::Zero(factors);
        r(a) = (s & 1) != 0 ? 1.0 : -1.0;
        r(b) = (s & 2) != 0 ? 1.0 : -1.0;
        rows.push_back(r);
      }
  Eigen::MatrixXd x(static_cast<Eigen::Index>(rows.size()), factors);
  for (std::size_t i = 0; i < rows.size(); ++i) x.row(static_cast<Eigen::Index>(i)) = rows[i];
  Design d = base_design(DesignType::BoxBehnken, std::move(x),
                         std::vector<PointType>(rows.size(), PointType::Edge));
  d.note = "Box-Behnken: every pair of factors at (+-1, +-1), the others at 0";
  return d;
}

void add_centre_points(Design& design, int count) {
  if (count < 0) throw DesignError("--center " + std::to_string(count) + ": must be 0 or more");
  const Eigen::Index n = design.coded.rows();
  design.coded.conservativeResize(n + count, Eigen::NoChange);
  design.coded.bottomRows(count).setZero();
  for (int i = 0; i < count; ++i) {
    design.point_types.push_back(PointType::Centre);
    design.run_order.push_back(static_cast<std::size_t>(n + i));
  }
}

void randomise_run_order(Design& design, std::uint64_t seed) {
  std::mt19937_64 engine(seed);
  auto& order = design.run_order;
  for (std::size_t i = order.size(); i > 1; --i)
    std::swap(order[i - 1], order[static_cast<std::size_t>(draw_below(engine, i))]);
}

Design make_design(const DesignSpec& spec) {
  Design d;
  switch (spec.type) {
    case DesignType::PlackettBurman:
      d = plackett_burman(spec.factors, spec.runs);
      break;
    case DesignType::FullFactorial:
      d = full_factorial(spec.factors);
      break;
    case DesignType::FractionalFactorial:
      d = fractional_factorial(spec.factors, spec.generators);
      break;
    case DesignType::FaceCentredComposite:
      d = central_composite(spec.factors, false);
      break;
    case DesignType::RotatableComposite:
      d = central_composite(spec.factors, true);
      break;
    case DesignType::BoxBehnken:
      d = box_behnken(spec.factors);
      break;
  }
  if (spec.runs != 0 && spec.type != DesignType::PlackettBurman)
    throw DesignError("--runs applies to Plackett-Burman designs only (the " +
                      to_string(spec.type) + " design of " + std::to_string(spec.factors) +
                      " factors has " + std::to_string(d.runs()) + " runs before centre points)");
  if (!spec.generators.empty() && spec.type != DesignType::FractionalFactorial)
    throw DesignError("--generators applies to fractional designs only");
  add_centre_points(d, spec.centre_points);
  if (spec.randomise) randomise_run_order(d, spec.seed);
  return d;
}

std::vector<PathPoint> steepest_path(const std::vector<double>& linear,
                                     const std::vector<Factor>& factors, double step, int points,
                                     bool ascent) {
  if (linear.size() != factors.size())
    throw DesignError("steepest path: " + std::to_string(linear.size()) + " coefficients for " +
                      std::to_string(factors.size()) + " factors");
  if (!(step > 0.0) || !std::isfinite(step))
    throw DesignError("--step " + std::to_string(step) + ": must be a positive coded distance");
  if (points < 1) throw DesignError("--points " + std::to_string(points) + ": must be 1 or more");
  std::size_t lead = 0;
  for (std::size_t i = 1; i < linear.size(); ++i)
    if (std::abs(linear[i]) > std::abs(linear[lead])) lead = i;
  if (linear.empty() || linear[lead] == 0.0 || !std::isfinite(linear[lead]))
    throw DesignError("steepest path: every first-order coefficient is 0; there is no direction");
  const double sign = ascent ? 1.0 : -1.0;
  std::vector<PathPoint> path;
  for (int m = 0; m <= points; ++m) {
    PathPoint pt;
    pt.distance_coded = m * step;
    for (std::size_t i = 0; i < linear.size(); ++i) {
      const double c = sign * m * step * linear[i] / std::abs(linear[lead]);
      pt.coded.push_back(c);
      pt.natural.push_back(decode(c, factors[i]));
    }
    path.push_back(std::move(pt));
  }
  return path;
}

}  // namespace furrow::doe
