// A short, stable name for a text (FNV-1a, 64 bit, first 8 hex digits): the diagnosis and the
// generator name run directories by what they contain, so that changed inputs never reuse
// old runs.
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>

namespace furrow::diagnosis {

inline std::string text_hash(const std::string& text) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char ch : text) {
    h ^= ch;
    h *= 1099511628211ull;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return std::string(buf, 8);
}

}  // namespace furrow::diagnosis
