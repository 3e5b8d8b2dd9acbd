#include "io/plot_layout.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace furrow::io {

std::vector<double> nice_ticks(double lo, double hi, int target) {
  std::vector<double> ticks;
  if (!(hi > lo) || target < 1) return ticks;
  const double raw = (hi - lo) / target;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    step = m * mag;
    if (step >= raw) break;
  }
  // Multiples of step (not a running sum, which would drift off the round values).
  for (double k = std::ceil(lo / step); k * step <= hi + 1e-9 * step; k += 1.0)
    ticks.push_back(k == 0.0 ? 0.0 : k * step);
  return ticks;
}

}  // namespace furrow::io

namespace furrow::io::plot_layout {

void AxisRange::add(double v) {
  if (!std::isfinite(v)) return;
  lo = std::min(lo, v);
  hi = std::max(hi, v);
}

void AxisRange::fix() {
  if (!(lo <= hi)) lo = 0, hi = 1;
  if (hi - lo < 1e-12 * std::max(1.0, std::abs(hi))) {
    const double pad = std::max(1e-12, 0.05 * std::abs(hi));
    lo -= pad;
    hi += pad;
  }
}

namespace {

void check(const SvgPlot& plot, std::string_view writer) {
  const std::string fn(writer);
  const auto check_color = [&](const std::string& color, const std::string& what) {
    if (!parse_plot_color(color))
      throw std::invalid_argument(fn + ": " + what + " has colour '" + color + "'; expected " +
                                  std::string(kPlotColorForms));
  };
  if (plot.width <= Geometry::left + Geometry::right)
    throw std::invalid_argument(fn + ": width is " + std::to_string(plot.width) +
                                " px; expected more than " +
                                std::to_string(static_cast<int>(Geometry::left + Geometry::right)));
  if (plot.panel_height <= Geometry::gap)
    throw std::invalid_argument(fn + ": panel_height is " + std::to_string(plot.panel_height) +
                                " px; expected more than " +
                                std::to_string(static_cast<int>(Geometry::gap)));
  for (const auto& p : plot.panels) {
    for (const auto& s : p.series) {
      const std::vector<double>& xs = abscissa(plot, s);
      if (s.y.size() != xs.size())
        throw std::invalid_argument(
            fn + ": series '" + s.label + "' has " + std::to_string(s.y.size()) + " values, " +
            (s.x.empty() ? "the plot's x" : "its own x") + " has " + std::to_string(xs.size()));
      check_color(s.color, "series '" + s.label + "'");
    }
    for (const auto& b : p.bands) check_color(b.color, "band '" + b.label + "'");
  }
}

double legend_advance(const std::string& label) {
  return Geometry::legend_gap + Geometry::legend_char * static_cast<double>(label.size());
}

}  // namespace

PlotLayout layout_plot(const SvgPlot& plot, std::string_view writer) {
  check(plot, writer);
  PlotLayout out;
  out.width = plot.width;
  out.area_width = plot.width - Geometry::left - Geometry::right;
  out.area_height = plot.panel_height - Geometry::gap;
  out.height = Geometry::top + static_cast<double>(plot.panels.size()) * plot.panel_height +
               Geometry::bottom - Geometry::gap;

  for (double v : plot.x) out.x.add(v);
  for (const auto& p : plot.panels)
    for (const auto& s : p.series)
      for (double v : s.x) out.x.add(v);
  out.x.fix();
  out.x_ticks = nice_ticks(out.x.lo, out.x.hi, 8);

  for (std::size_t k = 0; k < plot.panels.size(); ++k) {
    const SvgPanel& panel = plot.panels[k];
    PanelLayout pl;
    pl.top = Geometry::top + static_cast<double>(k) * plot.panel_height;
    for (const auto& s : panel.series)
      for (double v : s.y) pl.y.add(v);
    for (double v : panel.reference_lines) pl.y.add(v);
    for (const auto& b : panel.bands) pl.y.add(b.lo), pl.y.add(b.hi);
    pl.y.fix();
    const double pad = 0.05 * (pl.y.hi - pl.y.lo);
    pl.y.lo -= pad;
    pl.y.hi += pad;
    pl.y_ticks = nice_ticks(pl.y.lo, pl.y.hi, 5);

    // One row of legend entries: labelled bands first, then every series.
    pl.legend_baseline = pl.top + Geometry::legend_dy;
    double legend_x = Geometry::left + Geometry::legend_inset;
    for (const auto& b : panel.bands) {
      const bool shown = std::isfinite(b.lo) && std::isfinite(b.hi) && !b.label.empty();
      pl.band_legend_x.push_back(shown ? legend_x : std::nan(""));
      if (shown) legend_x += legend_advance(b.label);
    }
    for (const auto& s : panel.series) {
      pl.series_legend_x.push_back(legend_x);
      legend_x += legend_advance(s.label);
    }
    out.panels.push_back(std::move(pl));
  }
  return out;
}

}  // namespace furrow::io::plot_layout
