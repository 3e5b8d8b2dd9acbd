#include "io/plot_color.h"

#include <array>
#include <cctype>
#include <string>
#include <utility>

namespace furrow::io {

namespace {

int hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

// CSS Color Module Level 3, section 4.1 (the basic keywords, plus CSS 2.1's orange).
// clang-format off
constexpr std::array<std::pair<std::string_view, unsigned>, 17> kNamed{{
    {"black", 0x000000},  {"silver", 0xc0c0c0}, {"gray", 0x808080},  {"white", 0xffffff},
    {"maroon", 0x800000}, {"red", 0xff0000},    {"purple", 0x800080}, {"fuchsia", 0xff00ff},
    {"green", 0x008000},  {"lime", 0x00ff00},   {"olive", 0x808000},  {"yellow", 0xffff00},
    {"navy", 0x000080},   {"blue", 0x0000ff},   {"teal", 0x008080},   {"aqua", 0x00ffff},
    {"orange", 0xffa500}}};
// clang-format on

PlotColor from_rgb(unsigned rgb) {
  return {((rgb >> 16) & 0xffu) / 255.0, ((rgb >> 8) & 0xffu) / 255.0, (rgb & 0xffu) / 255.0};
}

}  // namespace

std::optional<PlotColor> parse_plot_color(std::string_view text) {
  if (!text.empty() && text.front() == '#') {
    const std::string_view digits = text.substr(1);
    if (digits.size() != 3 && digits.size() != 6) return std::nullopt;
    unsigned rgb = 0;
    for (const char c : digits) {
      const int d = hex_digit(c);
      if (d < 0) return std::nullopt;
      // "#abc" means "#aabbcc": each short digit fills a whole channel byte.
      rgb = digits.size() == 3 ? (rgb << 8) | static_cast<unsigned>(d * 17)
                               : (rgb << 4) | static_cast<unsigned>(d);
    }
    return from_rgb(rgb);
  }
  std::string lower(text);
  for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  for (const auto& [name, rgb] : kNamed)
    if (name == lower) return from_rgb(rgb);
  return std::nullopt;
}

}  // namespace furrow::io
