#include "io/svg_plot.h"

#include "io/xml_escape.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace furrow::io {

namespace {

std::string fmt(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

struct Range1 {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void add(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  void fix() {  // empty or flat ranges still get an axis
    if (!(lo <= hi)) lo = 0, hi = 1;
    if (hi - lo < 1e-12 * std::max(1.0, std::abs(hi))) {
      const double pad = std::max(1e-12, 0.05 * std::abs(hi));
      lo -= pad;
      hi += pad;
    }
  }
};

}  // namespace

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

void write_svg_plot(const SvgPlot& plot, const std::filesystem::path& path) {
  const auto abscissa = [&](const SvgSeries& s) -> const std::vector<double>& {
    return s.x.empty() ? plot.x : s.x;
  };
  for (const auto& p : plot.panels)
    for (const auto& s : p.series)
      if (s.y.size() != abscissa(s).size())
        throw std::invalid_argument("write_svg_plot: series '" + s.label + "' has " +
                                    std::to_string(s.y.size()) + " values, " +
                                    (s.x.empty() ? "the plot's x" : "its own x") + " has " +
                                    std::to_string(abscissa(s).size()));
  const double left = 80, right = 20, top = 40, gap = 50, bottom = 50;
  const double w = plot.width - left - right;
  const double h = plot.panel_height - gap;
  const double height =
      top + static_cast<double>(plot.panels.size()) * plot.panel_height + bottom - gap;

  Range1 xr;
  for (double v : plot.x) xr.add(v);
  for (const auto& p : plot.panels)
    for (const auto& s : p.series)
      for (double v : s.x) xr.add(v);
  xr.fix();
  const auto sx = [&](double v) { return left + (v - xr.lo) / (xr.hi - xr.lo) * w; };

  std::ostringstream svg;
  svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << plot.width << "\" height=\""
      << height << "\" font-family=\"sans-serif\" font-size=\"12\">\n"
      << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
      << "<text x=\"" << plot.width / 2 << "\" y=\"22\" text-anchor=\"middle\" font-size=\"15\">"
      << xml_escape(plot.title) << "</text>\n";
  for (std::size_t k = 0; k < plot.panels.size(); ++k) {
    const SvgPanel& panel = plot.panels[k];
    const double y0 = top + static_cast<double>(k) * plot.panel_height;
    Range1 yr;
    for (const auto& s : panel.series)
      for (double v : s.y) yr.add(v);
    for (double v : panel.reference_lines) yr.add(v);
    for (const auto& b : panel.bands) yr.add(b.lo), yr.add(b.hi);
    yr.fix();
    const double pad = 0.05 * (yr.hi - yr.lo);
    yr.lo -= pad;
    yr.hi += pad;
    const auto sy = [&](double v) { return y0 + h - (v - yr.lo) / (yr.hi - yr.lo) * h; };

    svg << "<rect x=\"" << left << "\" y=\"" << y0 << "\" width=\"" << w << "\" height=\"" << h
        << "\" fill=\"none\" stroke=\"#333\"/>\n";
    double legend_x = left + 10;
    for (const auto& b : panel.bands) {
      if (!std::isfinite(b.lo) || !std::isfinite(b.hi)) continue;
      const double top_px = sy(std::max(b.lo, b.hi)), bottom_px = sy(std::min(b.lo, b.hi));
      svg << "<rect class=\"band\" x=\"" << left << "\" y=\"" << fmt(top_px) << "\" width=\"" << w
          << "\" height=\"" << fmt(bottom_px - top_px) << "\" fill=\"" << xml_escape(b.color)
          << "\" fill-opacity=\"0.15\" stroke=\"none\"/>\n";
      if (!b.label.empty()) {
        svg << "<text x=\"" << legend_x << "\" y=\"" << y0 + 16 << "\" fill=\""
            << xml_escape(b.color) << "\">" << xml_escape(b.label) << "</text>\n";
        legend_x += 12 + 7.0 * static_cast<double>(b.label.size());
      }
    }
    for (double t : nice_ticks(yr.lo, yr.hi, 5)) {
      svg << "<line x1=\"" << left << "\" x2=\"" << left + w << "\" y1=\"" << sy(t) << "\" y2=\""
          << sy(t) << "\" stroke=\"#ddd\"/>\n<text x=\"" << left - 6 << "\" y=\"" << sy(t) + 4
          << "\" text-anchor=\"end\">" << fmt(t) << "</text>\n";
    }
    for (double t : nice_ticks(xr.lo, xr.hi, 8)) {
      svg << "<line x1=\"" << sx(t) << "\" x2=\"" << sx(t) << "\" y1=\"" << y0 << "\" y2=\""
          << y0 + h << "\" stroke=\"#eee\"/>\n";
      if (k + 1 == plot.panels.size())
        svg << "<text x=\"" << sx(t) << "\" y=\"" << y0 + h + 16 << "\" text-anchor=\"middle\">"
            << fmt(t) << "</text>\n";
    }
    for (double v : panel.reference_lines)
      svg << "<line x1=\"" << left << "\" x2=\"" << left + w << "\" y1=\"" << sy(v) << "\" y2=\""
          << sy(v) << "\" stroke=\"#888\" stroke-dasharray=\"6,4\"/>\n";
    svg << "<text transform=\"translate(" << 18 << "," << y0 + h / 2
        << ") rotate(-90)\" text-anchor=\"middle\">" << xml_escape(panel.y_label) << "</text>\n";
    for (const auto& s : panel.series) {
      const std::vector<double>& xs = abscissa(s);
      const std::size_t n = xs.size();
      if (s.line) {
        svg << "<polyline fill=\"none\" stroke=\"" << xml_escape(s.color)
            << "\" stroke-width=\"1.5\" points=\"";
        // Thin to about two points per pixel: SVG viewers choke on 1e5-point lines.
        const std::size_t stride = std::max<std::size_t>(1, n / static_cast<std::size_t>(2 * w));
        for (std::size_t i = 0; i < n; i += stride)
          if (std::isfinite(s.y[i]) && std::isfinite(xs[i]))
            svg << fmt(sx(xs[i])) << "," << fmt(sy(s.y[i])) << " ";
        svg << "\"/>\n";
      }
      if (s.markers)
        for (std::size_t i = 0; i < n; ++i)
          if (std::isfinite(s.y[i]) && std::isfinite(xs[i]))
            svg << "<circle cx=\"" << fmt(sx(xs[i])) << "\" cy=\"" << fmt(sy(s.y[i]))
                << "\" r=\"3\" fill=\"" << xml_escape(s.color) << "\"/>\n";
      svg << "<text x=\"" << legend_x << "\" y=\"" << y0 + 16 << "\" fill=\"" << xml_escape(s.color)
          << "\">" << xml_escape(s.label) << "</text>\n";
      legend_x += 12 + 7.0 * static_cast<double>(s.label.size());
    }
  }
  svg << "<text x=\"" << left + w / 2 << "\" y=\"" << height - 12 << "\" text-anchor=\"middle\">"
      << xml_escape(plot.x_label) << "</text>\n</svg>\n";

  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary);
  out << svg.str();
  if (!out.good()) throw std::runtime_error("write_svg_plot: cannot write " + path.string());
}

}  // namespace furrow::io
