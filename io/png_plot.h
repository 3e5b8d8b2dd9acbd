// Line charts as PNG images, drawn with cairo: the same picture as write_svg_plot (the same
// canvas, panels, axes, ticks, legend, bands, reference lines and series, from the layout
// both writers share), for viewers and reports that do not take SVG.
#pragma once

#include "io/svg_plot.h"

#include <filesystem>

namespace furrow::io {

/// Writes `plot` to `path` as an 8-bit RGB PNG of SvgPlot::width × (title + panels + x label)
/// px, the size of the SVG (parent directories created). Series lines are drawn through
/// every finite point (the SVG thins long ones to two points a pixel). Throws
/// std::invalid_argument if a series' length differs from its abscissa or a colour is not one
/// io/plot_color.h reads, std::runtime_error naming `path` if the file cannot be written.
void write_png_plot(const SvgPlot& plot, const std::filesystem::path& path);

}  // namespace furrow::io
