// One plot written both ways: an SVG for the browser and for editing, a PNG for viewers,
// reports and slides. The two files come from the same layout (io/plot_layout.h).
#pragma once

#include "io/svg_plot.h"

#include <filesystem>

namespace furrow::io {

struct PlotFiles {
  std::filesystem::path svg;  ///< stem + ".svg"
  std::filesystem::path png;  ///< stem + ".png"
};

/// Writes `plot` as `stem`.svg (write_svg_plot) and `stem`.png (write_png_plot), beside each
/// other. A trailing ".svg" or ".png" on `stem` is dropped first, so "out/depth.svg" and
/// "out/depth" both give out/depth.svg and out/depth.png; any other suffix is kept
/// ("run.1" → run.1.svg, run.1.png). Both writers check `plot` first, so bad input leaves
/// neither file written; the errors are theirs (std::invalid_argument for bad input,
/// std::runtime_error naming the file that cannot be written).
PlotFiles write_plot(const SvgPlot& plot, const std::filesystem::path& stem);

}  // namespace furrow::io
