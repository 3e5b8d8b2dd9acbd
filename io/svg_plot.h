// Line charts as standalone SVG files (no plotting dependency): one or more panels stacked
// vertically over a shared x axis, each with its own y axis, title and unit labels, for
// time series such as furrow depth and spring force against time or travel. The same plot
// as PNG: io/png_plot.h; both at once: io/plot_files.h.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace furrow::io {

struct SvgSeries {
  std::string label;              ///< legend text
  std::vector<double> y;          ///< values, same length as the abscissa; non-finite skipped
  std::string color = "#1f77b4";  ///< "#rgb", "#rrggbb" or a basic name (io/plot_color.h)
  /// The series' own abscissa (same unit as SvgPlot::x); empty: SvgPlot::x. Lets a panel
  /// mix a dense series with sparse samples, or curves on different grids.
  std::vector<double> x = {};
  bool line = true;      ///< draw a polyline through the points
  bool markers = false;  ///< draw a small circle at each finite point (a scatter if !line)
};

/// A horizontal shaded band between two y values (e.g. a tolerance band), drawn under the
/// series.
struct SvgBand {
  double lo = 0.0;                ///< y, the panel's unit
  double hi = 0.0;                ///< y; lo and hi may come in either order
  std::string color = "#2ca02c";  ///< fill colour as SvgSeries::color, drawn translucent
  std::string label = {};         ///< legend text; empty: none
};

struct SvgPanel {
  std::string y_label;  ///< with unit, e.g. "depth (mm)"
  std::vector<SvgSeries> series;
  std::vector<double> reference_lines = {};  ///< horizontal dashed lines at these y values
  std::vector<SvgBand> bands = {};           ///< shaded horizontal bands
};

struct SvgPlot {
  std::string title;
  std::string x_label;    ///< with unit, e.g. "time (s)"
  std::vector<double> x;  ///< shared abscissa, increasing
  std::vector<SvgPanel> panels;
  int width = 900;         ///< px
  int panel_height = 260;  ///< px per panel
};

/// Writes `plot` to `path` (parent directories created); the x axis covers SvgPlot::x and
/// every series' own x. Throws std::invalid_argument if a series' length differs from its
/// abscissa or a colour is not one io/plot_color.h reads, std::runtime_error if the file
/// cannot be written.
void write_svg_plot(const SvgPlot& plot, const std::filesystem::path& path);

/// "Nice" tick positions (1, 2, 5 × 10ⁿ steps) covering [lo, hi], about `target` of them.
std::vector<double> nice_ticks(double lo, double hi, int target = 6);

}  // namespace furrow::io
