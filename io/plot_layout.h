// Internal to io/: the geometry shared by the SVG and PNG plot writers, so that both draw
// the same picture from one computation — the canvas size, each panel's plot area, the axis
// ranges and ticks, the data → pixel mapping, the legend positions and where every text
// sits — plus the drawing style (colours, widths, dashes) both use. Pixels: x to the right,
// y down, origin at the canvas' top-left corner.
#pragma once

#include "io/plot_color.h"
#include "io/svg_plot.h"

#include <limits>
#include <string_view>
#include <vector>

namespace furrow::io::plot_layout {

/// Margins and text offsets, px. Text offsets are to the text's baseline.
struct Geometry {
  static constexpr double left = 80;   ///< canvas edge to the plot areas (y ticks, label)
  static constexpr double right = 20;  ///< plot areas to the right edge
  static constexpr double top = 40;    ///< canvas top to the first panel (the title)
  /// Between panels (x tick labels); part of SvgPlot::panel_height.
  static constexpr double gap = 50;
  static constexpr double bottom = 50;            ///< last panel to the canvas bottom (x label)
  static constexpr double title_baseline = 22;    ///< from the top, centred
  static constexpr double x_label_raise = 12;     ///< x label baseline above the bottom edge
  static constexpr double y_label_centre_x = 18;  ///< the rotated y label's centre
  static constexpr double y_tick_label_dx = -6;   ///< right end of y tick labels, from `left`
  static constexpr double y_tick_label_dy = 4;    ///< baseline below the tick (centres 12 px)
  static constexpr double x_tick_label_dy = 16;   ///< baseline below the plot area
  static constexpr double legend_inset = 10;      ///< first legend text from the area's left
  static constexpr double legend_dy = 16;         ///< legend baseline below the area's top
  static constexpr double legend_gap = 12;        ///< between legend entries
  static constexpr double legend_char = 7;        ///< assumed advance of one character
};

/// Drawing style, as SVG attribute values; the PNG writer parses the colours.
struct Style {
  static constexpr double font_size = 12;        ///< px
  static constexpr double title_font_size = 15;  ///< px
  static constexpr std::string_view background = "#fff";
  static constexpr std::string_view frame = "#333";      ///< plot area outline, 1 px
  static constexpr std::string_view y_grid = "#ddd";     ///< at the y ticks, 1 px
  static constexpr std::string_view x_grid = "#eee";     ///< at the x ticks, 1 px
  static constexpr std::string_view reference = "#888";  ///< reference lines, 1 px
  static constexpr double dash_on = 6, dash_off = 4;     ///< reference line dashes, px
  static constexpr double band_opacity = 0.15;           ///< band fill over the background
  static constexpr double line_width = 1.5;              ///< series lines, px
  static constexpr double marker_radius = 3;             ///< series markers, px
};

/// A value range of one axis, grown point by point; non-finite values are ignored.
struct AxisRange {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void add(double v);
  /// An empty range becomes [0, 1]; a flat one is widened by 5 % of its value either side,
  /// so every axis has a nonzero span.
  void fix();
};

struct PanelLayout {
  double top = 0.0;             ///< px, the plot area's top edge
  AxisRange y;                  ///< the panel's y range (values), padded 5 % either side
  std::vector<double> y_ticks;  ///< values, nice_ticks over y
  /// Legend text start (px from the left) of each band, NaN for a band that has no legend
  /// (no label, or a non-finite limit: such a band is not drawn at all).
  std::vector<double> band_legend_x;
  std::vector<double> series_legend_x;  ///< legend text start of each series, px
  double legend_baseline = 0.0;         ///< px from the top
};

struct PlotLayout {
  double width = 0.0;           ///< canvas, px
  double height = 0.0;          ///< canvas, px: the title, every panel and the x label
  double area_width = 0.0;      ///< each panel's plot area, px
  double area_height = 0.0;     ///< each panel's plot area, px
  AxisRange x;                  ///< shared x range (values), unpadded
  std::vector<double> x_ticks;  ///< values, nice_ticks over x
  std::vector<PanelLayout> panels;

  /// x value → px from the left.
  double px_x(double v) const { return Geometry::left + (v - x.lo) / (x.hi - x.lo) * area_width; }
  /// y value of panel `k` → px from the top.
  double px_y(std::size_t k, double v) const {
    const PanelLayout& p = panels[k];
    return p.top + area_height - (v - p.y.lo) / (p.y.hi - p.y.lo) * area_height;
  }
};

/// The abscissa `s` is drawn against: its own x, or else the plot's.
inline const std::vector<double>& abscissa(const SvgPlot& plot, const SvgSeries& s) {
  return s.x.empty() ? plot.x : s.x;
}

/// Checks `plot` and lays it out. Throws std::invalid_argument, its message starting with
/// `writer` (the public function's name), if a series' length differs from its abscissa,
/// a series or band colour is not one parse_plot_color reads, or the canvas leaves no room
/// for the plot areas (width ≤ left + right margins, panel_height ≤ the gap).
PlotLayout layout_plot(const SvgPlot& plot, std::string_view writer);

}  // namespace furrow::io::plot_layout
