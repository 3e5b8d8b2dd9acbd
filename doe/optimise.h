// Optimisation of a fitted response surface within the design's coded box: toward a target
// value, or to its minimum or maximum, scored by Derringer–Suich desirability, with a
// multi-start local search that says when the answer is a set rather than a point (the
// usual case for a target: a level surface of ŷ) and which rule picked the reported one.
// docs/doe.md.
#pragma once

#include "doe/response_surface.h"

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace furrow::doe {

enum class Goal {
  Target,    ///< ŷ as close as possible to OptimiseOptions::target
  Minimise,  ///< the smallest ŷ
  Maximise,  ///< the largest ŷ
};

struct OptimiseOptions {
  Goal goal = Goal::Target;
  double target = 0.0;  ///< response units; Goal::Target only
  /// |ŷ − target| at or below this counts as reaching the target, and two solutions whose ŷ
  /// differ by less are equally good (response units). ≤ 0: 1e-6 × the observed response range.
  double tolerance = 0.0;
  /// The search box in coded units: every factor in [−box, box] (1: the factorial cube; a
  /// rotatable CCD's α to include its axial points).
  double box = 1.0;
  /// Random starts besides the centre, face centres and (k ≤ 6) corners; < 0: 32 + 8k.
  int random_starts = -1;
  std::uint64_t seed = 1;  ///< of the random starts (std::mt19937_64)
  /// Desirability limits (response units); NaN: the observed response range, widened to
  /// include the target.
  double lower = std::numeric_limits<double>::quiet_NaN();
  double upper = std::numeric_limits<double>::quiet_NaN();
  double weight = 1.0;  ///< Derringer–Suich exponent (1: linear)
};

/// One candidate setting.
struct OptimumPoint {
  std::vector<double> coded;    ///< per factor, coded
  std::vector<double> natural;  ///< per factor, in its column's unit
  double predicted = 0.0;       ///< ŷ, response units
  double desirability = 0.0;    ///< in [0, 1]
};

struct OptimiseResult {
  Goal goal = Goal::Target;
  double target = 0.0;  ///< Goal::Target only
  OptimumPoint best;    ///< the reported optimum
  /// Goal::Target: |ŷ − target| ≤ tolerance at best. Minimise/Maximise: always true.
  bool reached = true;
  /// false when several factor settings are equally good (a curve, surface, … of solutions,
  /// or separate optima); `note` describes the set and `pick_rule` how best was chosen.
  bool unique = true;
  /// Dimension of the solution set when not unique and known (k − 1 for a target level set
  /// crossing the box interior); 0 for a single point; −1 when only separate points were seen.
  int solution_dimension = 0;
  std::string note;       ///< human-readable: what was found, what was picked
  std::string pick_rule;  ///< e.g. "nearest the design centre (coded Euclidean distance)"
  std::vector<OptimumPoint> alternatives;  ///< other equally good settings (up to 5)
  double reachable_min = 0.0;              ///< smallest ŷ within the box, response units
  double reachable_max = 0.0;              ///< largest ŷ within the box
  double lower = 0.0;                      ///< desirability limits used
  double upper = 0.0;
  double tolerance = 0.0;  ///< the tolerance used, response units
  int starts = 0;          ///< local searches run
  /// The desirability form, stated: e.g. "target: d = ((y-L)/(T-L))^1 for L<=y<=T, ...".
  std::string desirability_form;
};

/// Derringer–Suich (1980) desirability of a response value for a goal, with limits L < U
/// (response units) and exponent `weight`: target T: ((y−L)/(T−L))^w for L ≤ y ≤ T,
/// ((U−y)/(U−T))^w for T ≤ y ≤ U; maximise: ((y−L)/(U−L))^w; minimise: ((U−y)/(U−L))^w;
/// clipped to [0, 1] (0 outside [L, U]).
double desirability(double y, Goal goal, double target, double lower, double upper, double weight);

/// Optimises the fitted surface in the coded box. The local searches (projected gradient
/// with backtracking) minimise a smooth objective with the same optimisers as the
/// desirability — (ŷ − T)² for a target, ∓ŷ for max/min — so that the search does not stall
/// on the desirability's flat zero region; the desirability is reported. Deterministic for
/// a seed. When the best settings form a set, best is its point nearest the design centre
/// (found by minimising |x|² on the set), and alternatives are other points of it.
OptimiseResult optimise(const ResponseSurfaceFit& fit, const OptimiseOptions& options);

/// "target", "minimise", "maximise".
std::string to_string(Goal goal);

}  // namespace furrow::doe
