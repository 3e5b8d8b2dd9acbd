// Numbers in the diagnosis' words (verdicts, progress, the report): one formatting for all,
// so a value reads the same in the verdict, the progress line and the report.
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
