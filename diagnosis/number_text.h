// Numbers in the diagnosis' words: the progress lines, the report, the ranking's own
// statements and the gates' and the held-out check's verdicts share these two forms (ΔBIC and
// mismatches to one decimal, p to three significant digits; until 2026-12-25 the verdicts
// wrote "56" where the progress said "56.0").
#pragma once

#include <ios>
#include <sstream>
#include <string>

namespace furrow::diagnosis {

/// `x` with `digits` significant digits (shortest form: 0.355, 1.2e+03).
inline std::string num(double x, int digits = 3) {
  std::ostringstream os;
  os.precision(digits);
  os << x;
  return os.str();
}

/// `x` with `digits` digits after the point (56.7 for digits = 1).
inline std::string fixed(double x, int digits) {
  std::ostringstream os;
  os.setf(std::ios::fixed);
  os.precision(digits);
  os << x;
  return os.str();
}

}  // namespace furrow::diagnosis
