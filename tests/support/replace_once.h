// `text` with the first occurrence of `from` replaced by `to`, for tests that derive a variant
// of a scenario or document; the test fails if `from` is not there (a stale edit would
// otherwise test the unedited text).
#pragma once

#include <catch2/catch.hpp>

#include <string>

namespace furrow::test {

inline std::string replace_once(std::string text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  REQUIRE(pos != std::string::npos);
  return text.replace(pos, from.size(), to);
}

}  // namespace furrow::test
