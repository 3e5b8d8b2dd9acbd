// The width and height a PNG file declares (its signature and IHDR chunk, read byte by byte
// as the PNG spec lays them out), for tests that check what a writer produced.
#pragma once

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <string>
#include <utility>

namespace furrow::test {

/// (width, height) px, or nullopt if `p` does not start with the PNG signature and an IHDR.
inline std::optional<std::pair<std::uint32_t, std::uint32_t>> png_size(
    const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  const std::string b{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  // 8-byte signature, then the first chunk: 4-byte length, "IHDR", width and height as
  // big-endian 32-bit integers.
  if (b.size() < 24 || b.compare(0, 8, std::string("\x89PNG\r\n\x1a\n", 8)) != 0 ||
      b.compare(12, 4, "IHDR") != 0)
    return std::nullopt;
  const auto be32 = [&](std::size_t at) {
    std::uint32_t v = 0;
    for (std::size_t i = 0; i < 4; ++i) v = (v << 8) | static_cast<unsigned char>(b[at + i]);
    return v;
  };
  return std::pair{be32(16), be32(20)};
}

}  // namespace furrow::test
