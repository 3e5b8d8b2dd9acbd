// Plot colours as the plot writers accept them: "#rgb", "#rrggbb" or one of the CSS basic
// colour names. SVG would take more (rgb(), hsl(), the 147 extended names), but the PNG
// writer must draw every colour itself, so both writers accept this common set and refuse the
// rest with a clear error instead of drawing it black.
#pragma once

#include <optional>
#include <string_view>

namespace furrow::io {

/// A colour with channels in [0, 1].
struct PlotColor {
  double r = 0.0;
  double g = 0.0;
  double b = 0.0;
};

/// `text` as a colour ("#1f77b4", "#0a0", "red", case-insensitive), or nullopt if it is none
/// of those forms.
std::optional<PlotColor> parse_plot_color(std::string_view text);

/// What parse_plot_color accepts, for error messages.
inline constexpr std::string_view kPlotColorForms =
    "#rgb, #rrggbb or a CSS basic colour name (black, silver, gray, white, maroon, red, purple, "
    "fuchsia, green, lime, olive, yellow, navy, blue, teal, aqua, orange)";

}  // namespace furrow::io
