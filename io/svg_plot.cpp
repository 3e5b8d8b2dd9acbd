#include "io/svg_plot.h"

#include "io/plot_layout.h"
#include "io/xml_escape.h"

#include <algorithm>
#include <cmath>
#include <fstream>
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

}  // namespace

void write_svg_plot(const SvgPlot& plot, const std::filesystem::path& path) {
  using plot_layout::Geometry;
  using plot_layout::Style;
  const plot_layout::PlotLayout L = plot_layout::layout_plot(plot, "write_svg_plot");
  const double left = Geometry::left, w = L.area_width, h = L.area_height;
  const auto sx = [&](double v) { return L.px_x(v); };

  std::ostringstream svg;
  svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << plot.width << "\" height=\""
      << L.height << "\" font-family=\"sans-serif\" font-size=\"" << Style::font_size << "\">\n"
      << "<rect width=\"100%\" height=\"100%\" fill=\"" << Style::background << "\"/>\n"
      << "<text x=\"" << plot.width / 2 << "\" y=\"" << Geometry::title_baseline
      << "\" text-anchor=\"middle\" font-size=\"" << Style::title_font_size << "\">"
      << xml_escape(plot.title) << "</text>\n";
  for (std::size_t k = 0; k < plot.panels.size(); ++k) {
    const SvgPanel& panel = plot.panels[k];
    const plot_layout::PanelLayout& P = L.panels[k];
    const double y0 = P.top;
    const auto sy = [&](double v) { return L.px_y(k, v); };

    svg << "<rect x=\"" << left << "\" y=\"" << y0 << "\" width=\"" << w << "\" height=\"" << h
        << "\" fill=\"none\" stroke=\"" << Style::frame << "\"/>\n";
    for (std::size_t i = 0; i < panel.bands.size(); ++i) {
      const SvgBand& b = panel.bands[i];
      if (!std::isfinite(b.lo) || !std::isfinite(b.hi)) continue;
      const double top_px = sy(std::max(b.lo, b.hi)), bottom_px = sy(std::min(b.lo, b.hi));
      svg << "<rect class=\"band\" x=\"" << left << "\" y=\"" << fmt(top_px) << "\" width=\"" << w
          << "\" height=\"" << fmt(bottom_px - top_px) << "\" fill=\"" << xml_escape(b.color)
          << "\" fill-opacity=\"" << Style::band_opacity << "\" stroke=\"none\"/>\n";
      if (std::isfinite(P.band_legend_x[i]))
        svg << "<text x=\"" << P.band_legend_x[i] << "\" y=\"" << P.legend_baseline << "\" fill=\""
            << xml_escape(b.color) << "\">" << xml_escape(b.label) << "</text>\n";
    }
    for (double t : P.y_ticks) {
      svg << "<line x1=\"" << left << "\" x2=\"" << left + w << "\" y1=\"" << sy(t) << "\" y2=\""
          << sy(t) << "\" stroke=\"" << Style::y_grid << "\"/>\n<text x=\""
          << left + Geometry::y_tick_label_dx << "\" y=\"" << sy(t) + Geometry::y_tick_label_dy
          << "\" text-anchor=\"end\">" << fmt(t) << "</text>\n";
    }
    for (double t : L.x_ticks) {
      svg << "<line x1=\"" << sx(t) << "\" x2=\"" << sx(t) << "\" y1=\"" << y0 << "\" y2=\""
          << y0 + h << "\" stroke=\"" << Style::x_grid << "\"/>\n";
      if (k + 1 == plot.panels.size())
        svg << "<text x=\"" << sx(t) << "\" y=\"" << y0 + h + Geometry::x_tick_label_dy
            << "\" text-anchor=\"middle\">" << fmt(t) << "</text>\n";
    }
    for (double v : panel.reference_lines)
      svg << "<line x1=\"" << left << "\" x2=\"" << left + w << "\" y1=\"" << sy(v) << "\" y2=\""
          << sy(v) << "\" stroke=\"" << Style::reference << "\" stroke-dasharray=\""
          << Style::dash_on << "," << Style::dash_off << "\"/>\n";
    svg << "<text transform=\"translate(" << Geometry::y_label_centre_x << "," << y0 + h / 2
        << ") rotate(-90)\" text-anchor=\"middle\">" << xml_escape(panel.y_label) << "</text>\n";
    for (std::size_t j = 0; j < panel.series.size(); ++j) {
      const SvgSeries& s = panel.series[j];
      const std::vector<double>& xs = plot_layout::abscissa(plot, s);
      const std::size_t n = xs.size();
      if (s.line) {
        svg << "<polyline fill=\"none\" stroke=\"" << xml_escape(s.color) << "\" stroke-width=\""
            << Style::line_width << "\" points=\"";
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
            svg << "<circle cx=\"" << fmt(sx(xs[i])) << "\" cy=\"" << fmt(sy(s.y[i])) << "\" r=\""
                << Style::marker_radius << "\" fill=\"" << xml_escape(s.color) << "\"/>\n";
      svg << "<text x=\"" << P.series_legend_x[j] << "\" y=\"" << P.legend_baseline << "\" fill=\""
          << xml_escape(s.color) << "\">" << xml_escape(s.label) << "</text>\n";
    }
  }
  svg << "<text x=\"" << left + w / 2 << "\" y=\"" << L.height - Geometry::x_label_raise
      << "\" text-anchor=\"middle\">" << xml_escape(plot.x_label) << "</text>\n</svg>\n";

  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary);
  out << svg.str();
  if (!out.good()) throw std::runtime_error("write_svg_plot: cannot write " + path.string());
}

}  // namespace furrow::io
