// Numbers in the diagnosis' words: the progress lines, the report and the ranking's own
// statements share these two forms. (The gates' and the held-out check's verdicts still write
// three significant digits, num(x, 3), with their streams: "56" where the progress says
// "56.0".)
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
