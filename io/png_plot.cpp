#include "io/png_plot.h"

#include "io/plot_color.h"
#include "io/plot_layout.h"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <system_error>

namespace furrow::io {

namespace {

using plot_layout::Geometry;
using plot_layout::Style;

struct SurfaceDeleter {
  void operator()(cairo_surface_t* s) const { cairo_surface_destroy(s); }
};
struct ContextDeleter {
  void operator()(cairo_t* c) const { cairo_destroy(c); }
};

// Tick labels as the SVG writes them (6 significant digits).
std::string fmt(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

enum class Anchor { start, middle, end };

// Draws the cairo side of the plot; each call mirrors one SVG element of write_svg_plot.
class Painter {
 public:
  explicit Painter(cairo_t* cr) : cr_(cr) {
    cairo_select_font_face(cr_, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(cr_, Style::font_size);
  }

  // Colours were checked by layout_plot, so they parse.
  void color(std::string_view c, double alpha = 1.0) {
    const PlotColor rgb = parse_plot_color(c).value_or(PlotColor{});
    cairo_set_source_rgba(cr_, rgb.r, rgb.g, rgb.b, alpha);
  }

  void line(double x1, double y1, double x2, double y2, std::string_view c, bool dashed = false) {
    color(c);
    cairo_set_line_width(cr_, 1.0);
    if (dashed) {
      const double dashes[] = {Style::dash_on, Style::dash_off};
      cairo_set_dash(cr_, dashes, 2, 0.0);
    }
    cairo_move_to(cr_, x1, y1);
    cairo_line_to(cr_, x2, y2);
    cairo_stroke(cr_);
    cairo_set_dash(cr_, nullptr, 0, 0.0);
  }

  // `x`, `baseline` as SVG's text x, y; `rotate` turns it a quarter left around that point.
  void text(const std::string& s, double x, double baseline, Anchor anchor, std::string_view c,
            double size = Style::font_size, bool rotate = false) {
    if (s.empty()) return;
    cairo_save(cr_);
    cairo_set_font_size(cr_, size);
    color(c);
    cairo_text_extents_t e;
    cairo_text_extents(cr_, s.c_str(), &e);
    const double shift = anchor == Anchor::start    ? 0.0
                         : anchor == Anchor::middle ? -e.x_advance / 2
                                                    : -e.x_advance;
    cairo_translate(cr_, x, baseline);
    if (rotate) cairo_rotate(cr_, -std::numbers::pi / 2);
    cairo_move_to(cr_, shift, 0.0);
    cairo_show_text(cr_, s.c_str());
    cairo_restore(cr_);
  }

  cairo_t* cr() const { return cr_; }

 private:
  cairo_t* cr_;
};

void draw_series(Painter& pt, const SvgPlot& plot, const plot_layout::PlotLayout& L, std::size_t k,
                 const SvgSeries& s) {
  cairo_t* cr = pt.cr();
  const std::vector<double>& xs = plot_layout::abscissa(plot, s);
  const auto finite = [&](std::size_t i) { return std::isfinite(s.y[i]) && std::isfinite(xs[i]); };
  if (s.line) {
    // Like the SVG polyline: one path through the finite points, in order.
    bool first = true;
    for (std::size_t i = 0; i < xs.size(); ++i) {
      if (!finite(i)) continue;
      if (first)
        cairo_move_to(cr, L.px_x(xs[i]), L.px_y(k, s.y[i]));
      else
        cairo_line_to(cr, L.px_x(xs[i]), L.px_y(k, s.y[i]));
      first = false;
    }
    pt.color(s.color);
    cairo_set_line_width(cr, Style::line_width);
    cairo_stroke(cr);
  }
  if (s.markers) {
    pt.color(s.color);
    for (std::size_t i = 0; i < xs.size(); ++i) {
      if (!finite(i)) continue;
      cairo_new_sub_path(cr);
      cairo_arc(cr, L.px_x(xs[i]), L.px_y(k, s.y[i]), Style::marker_radius, 0.0,
                2 * std::numbers::pi);
    }
    cairo_fill(cr);
  }
}

void draw_panel(Painter& pt, const SvgPlot& plot, const plot_layout::PlotLayout& L, std::size_t k) {
  cairo_t* cr = pt.cr();
  const SvgPanel& panel = plot.panels[k];
  const plot_layout::PanelLayout& P = L.panels[k];
  const double left = Geometry::left, w = L.area_width, h = L.area_height, y0 = P.top;

  pt.color(Style::frame);
  cairo_set_line_width(cr, 1.0);
  cairo_rectangle(cr, left, y0, w, h);
  cairo_stroke(cr);
  for (std::size_t i = 0; i < panel.bands.size(); ++i) {
    const SvgBand& b = panel.bands[i];
    if (!std::isfinite(b.lo) || !std::isfinite(b.hi)) continue;
    const double top_px = L.px_y(k, std::max(b.lo, b.hi));
    const double bottom_px = L.px_y(k, std::min(b.lo, b.hi));
    pt.color(b.color, Style::band_opacity);
    cairo_rectangle(cr, left, top_px, w, bottom_px - top_px);
    cairo_fill(cr);
    if (std::isfinite(P.band_legend_x[i]))
      pt.text(b.label, P.band_legend_x[i], P.legend_baseline, Anchor::start, b.color);
  }
  for (double t : P.y_ticks) {
    pt.line(left, L.px_y(k, t), left + w, L.px_y(k, t), Style::y_grid);
    pt.text(fmt(t), left + Geometry::y_tick_label_dx, L.px_y(k, t) + Geometry::y_tick_label_dy,
            Anchor::end, "#000");
  }
  for (double t : L.x_ticks) {
    pt.line(L.px_x(t), y0, L.px_x(t), y0 + h, Style::x_grid);
    if (k + 1 == plot.panels.size())
      pt.text(fmt(t), L.px_x(t), y0 + h + Geometry::x_tick_label_dy, Anchor::middle, "#000");
  }
  for (double v : panel.reference_lines)
    pt.line(left, L.px_y(k, v), left + w, L.px_y(k, v), Style::reference, true);
  pt.text(panel.y_label, Geometry::y_label_centre_x, y0 + h / 2, Anchor::middle, "#000",
          Style::font_size, true);
  for (std::size_t j = 0; j < panel.series.size(); ++j) {
    draw_series(pt, plot, L, k, panel.series[j]);
    pt.text(panel.series[j].label, P.series_legend_x[j], P.legend_baseline, Anchor::start,
            panel.series[j].color);
  }
}

}  // namespace

void write_png_plot(const SvgPlot& plot, const std::filesystem::path& path) {
  const plot_layout::PlotLayout L = plot_layout::layout_plot(plot, "write_png_plot");
  const auto fail = [&](const std::string& why) {
    throw std::runtime_error("write_png_plot: cannot write " + path.string() + ": " + why);
  };
  std::unique_ptr<cairo_surface_t, SurfaceDeleter> surface(cairo_image_surface_create(
      CAIRO_FORMAT_RGB24, plot.width, static_cast<int>(std::lround(L.height))));
  if (cairo_surface_status(surface.get()) != CAIRO_STATUS_SUCCESS)
    fail(cairo_status_to_string(cairo_surface_status(surface.get())));
  std::unique_ptr<cairo_t, ContextDeleter> cr(cairo_create(surface.get()));
  Painter pt(cr.get());

  pt.color(Style::background);
  cairo_paint(cr.get());
  pt.text(plot.title, plot.width / 2, Geometry::title_baseline, Anchor::middle, "#000",
          Style::title_font_size);
  for (std::size_t k = 0; k < plot.panels.size(); ++k) draw_panel(pt, plot, L, k);
  pt.text(plot.x_label, Geometry::left + L.area_width / 2, L.height - Geometry::x_label_raise,
          Anchor::middle, "#000");
  if (cairo_status(cr.get()) != CAIRO_STATUS_SUCCESS)
    fail(std::string("drawing failed: ") + cairo_status_to_string(cairo_status(cr.get())));

  if (path.has_parent_path()) {
    std::error_code ec;
    std::filesystem::create_directories(path.parent_path(), ec);
    if (ec) fail("cannot create " + path.parent_path().string() + ": " + ec.message());
  }
  const cairo_status_t st = cairo_surface_write_to_png(surface.get(), path.c_str());
  if (st != CAIRO_STATUS_SUCCESS) fail(cairo_status_to_string(st));
}

}  // namespace furrow::io
