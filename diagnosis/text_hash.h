// A short, stable name for a text (FNV-1a, 64 bit, its first `digits` hex digits, at most
// 16): the diagnosis and the generator name run directories by what they contain, so that
// changed inputs never reuse old runs.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

namespace furrow::diagnosis {

inline std::string text_hash(const std::string& text, std::size_t digits = 8) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char ch : text) {
    h ^= ch;
    h *= 1099511628211ull;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return std::string(buf, digits < 16 ? digits : 16);
}

}  // namespace furrow::diagnosis
