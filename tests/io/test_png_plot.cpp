// The PNG plot writer: a valid PNG of the plot's size, and pixels where the shared layout
// puts them (read back with cairo): a horizontal series on its row, a band's colour between
// its limits, a dashed reference line, the title's text; and its errors.
#include <catch2/catch.hpp>

#include "io/plot_files.h"
#include "io/png_plot.h"
#include "support/png_size.h"
#include "support/read_text.h"
#include "support/temp_dir.h"

#include <cairo.h>

#include <cmath>
#include <cstdint>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

using namespace furrow::io;
using furrow::test::TempDir;

namespace {

struct Rgb {
  int r, g, b;
};

// A PNG read back with cairo, pixel by pixel.
class Image {
 public:
  explicit Image(const std::filesystem::path& p)
      : s_(cairo_image_surface_create_from_png(p.c_str()), cairo_surface_destroy) {
    REQUIRE(cairo_surface_status(s_.get()) == CAIRO_STATUS_SUCCESS);
    cairo_surface_flush(s_.get());
  }
  int width() const { return cairo_image_surface_get_width(s_.get()); }
  int height() const { return cairo_image_surface_get_height(s_.get()); }
  Rgb at(int x, int y) const {
    const unsigned char* row =
        cairo_image_surface_get_data(s_.get()) + y * cairo_image_surface_get_stride(s_.get());
    const std::uint32_t p = reinterpret_cast<const std::uint32_t*>(row)[x];
    return {static_cast<int>((p >> 16) & 0xffu), static_cast<int>((p >> 8) & 0xffu),
            static_cast<int>(p & 0xffu)};
  }

 private:
  std::unique_ptr<cairo_surface_t, void (*)(cairo_surface_t*)> s_;
};

bool white(Rgb c) { return c.r == 255 && c.g == 255 && c.b == 255; }
bool dark(Rgb c) { return c.r < 100 && c.g < 100 && c.b < 100; }  // white is 255, grid 221

// Row pixel `px` (a y coordinate) falls in; |row - px| ≥ margin for rows to be left alone.
bool near(int row, double px, double margin = 2.5) { return std::abs(row + 0.5 - px) < margin; }

// 0 … 10 along x, one panel: a black series flat at y = 0 and a reference line at y = 10.
// The y range is then 0 … 10 padded 5 % (−0.5 … 10.5) over the 210 px plot area below the
// 40 px title: y = 0 at 40 + 210 − 0.5/11·210 = 240.45 px, y = 10 at 49.55 px; y ticks 0, 5,
// 10 (145 px); x ticks every 2, so x = 1 (px 160) is between two.
SvgPlot flat_line_plot() {
  SvgPlot plot;
  plot.title = "flat";
  plot.x_label = "x (m)";
  for (int i = 0; i <= 10; ++i) plot.x.push_back(i);
  SvgPanel panel;
  panel.y_label = "y (mm)";
  panel.series.push_back({"a", std::vector<double>(plot.x.size(), 0.0), "#000"});
  panel.reference_lines = {10.0};
  plot.panels.push_back(panel);
  return plot;
}

}  // namespace

TEST_CASE("a PNG plot is a PNG of the plot's width and total height", "[io][png]") {
  TempDir dir;
  SvgPlot plot = flat_line_plot();
  plot.width = 640;
  plot.panel_height = 200;
  plot.panels.push_back(plot.panels[0]);
  const auto path = dir.path() / "sub" / "two.png";
  write_png_plot(plot, path);
  const auto size = furrow::test::png_size(path);  // the signature, then IHDR's fields
  REQUIRE(size);
  CHECK(size->first == 640);
  CHECK(size->second == 40 + 2 * 200);  // title 40 + panels; the last gap holds the x label
  const Image img(path);
  CHECK(img.width() == 640);
  CHECK(img.height() == 440);
}

TEST_CASE("write_plot writes the SVG and the PNG with the same stem", "[io][png]") {
  TempDir dir;
  const SvgPlot plot = flat_line_plot();
  const PlotFiles f = write_plot(plot, dir.path() / "depth.svg");
  CHECK(f.svg == dir.path() / "depth.svg");
  CHECK(f.png == dir.path() / "depth.png");
  CHECK(furrow::test::read_text(f.svg).find("height=\"300\"") != std::string::npos);
  CHECK(Image(f.png).height() == 300);
  CHECK(write_plot(plot, dir.path() / "run.1").png == dir.path() / "run.1.png");
  CHECK(std::filesystem::exists(dir.path() / "run.1.svg"));
}

TEST_CASE("a horizontal series is drawn on the row the layout maps it to", "[io][png]") {
  TempDir dir;
  const auto path = dir.path() / "flat.png";
  write_png_plot(flat_line_plot(), path);
  const Image img(path);
  const int col = 160;            // x = 1
  CHECK(dark(img.at(col, 240)));  // y = 0 at 240.45 px: the 1.5 px line covers row 240 whole
  int checked = 0;
  for (int row = 42; row < 248; ++row) {  // inside the plot area's frame
    if (near(row, 240.45) || near(row, 145.0) || near(row, 49.55)) continue;  // line, grid
    INFO("row " << row);
    CHECK(white(img.at(col, row)));
    ++checked;
  }
  CHECK(checked > 180);
  // Moving the series moves its row: at y = 5 it lies on the 145 px grid line instead.
  SvgPlot moved = flat_line_plot();
  moved.panels[0].series[0].y.assign(moved.x.size(), 5.0);
  moved.panels[0].reference_lines = {0.0, 10.0};  // keep the range −0.5 … 10.5
  write_png_plot(moved, path);
  const Image img2(path);
  CHECK(dark(img2.at(col, 144)));
  CHECK(dark(img2.at(col, 145)));
  CHECK(white(img2.at(col, 235)));
}

TEST_CASE("a shaded band colours the rows between its limits", "[io][png]") {
  TempDir dir;
  SvgPlot plot;
  plot.x = {0.0, 4.0};
  SvgPanel panel;
  panel.y_label = "depth (mm)";
  SvgSeries samples{"s", {40.0, 60.0}, "#00f"};
  samples.line = false;  // two markers at the plot's corners, away from the column below
  samples.markers = true;
  panel.series.push_back(samples);
  panel.bands.push_back({55.0, 45.0, "#0a0"});  // limits in either order
  plot.panels.push_back(panel);
  const auto path = dir.path() / "band.png";
  write_png_plot(plot, path);
  const Image img(path);
  // y 39 … 61 (40 … 60 padded 5 %) over 210 px from 40 px: band 55 … 45 at 97.27 … 192.73 px,
  // ticks 40, 45, …, 60 at 240.45, 192.73, 145, 97.27, 49.55 px. x 0 … 4 over 800 px from
  // 80 px, ticks every 0.5: x = 2.25 at 530 px is between two.
  const int col = 530;
  const std::vector<double> ticks{240.45, 192.73, 145.0, 97.27, 49.55};
  const auto on_grid = [&](int row) {
    for (double t : ticks)
      if (near(row, t)) return true;
    return false;
  };
  int inside = 0, outside = 0;
  for (int row = 42; row < 248; ++row) {
    if (on_grid(row)) continue;
    const Rgb c = img.at(col, row);
    INFO("row " << row << ": " << c.r << " " << c.g << " " << c.b);
    if (row >= 98 && row <= 191) {
      // #0a0 at 15 % over white: 0.85·255 + 0.15·(0, 170, 0) = (216.75, 242.25, 216.75).
      CHECK(std::abs(c.r - 217) <= 1);
      CHECK(std::abs(c.g - 242) <= 1);
      CHECK(std::abs(c.b - 217) <= 1);
      ++inside;
    } else if (row < 96 || row > 193) {
      CHECK(white(c));
      ++outside;
    }
  }
  CHECK(inside > 80);
  CHECK(outside > 90);
  // The markers: blue at the corners of the plot area, (80, 240.45) and (880, 49.55).
  const Rgb m = img.at(878, 50);
  CHECK((m.b > 200 && m.r < 100 && m.g < 100));
}

TEST_CASE("a reference line is dashed and the title is drawn in text", "[io][png]") {
  TempDir dir;
  const auto path = dir.path() / "ref.png";
  SvgPlot plot = flat_line_plot();
  write_png_plot(plot, path);
  const Image img(path);
  // Along y = 10 (row 49, 95 % covered), right of the legend and off the x grid lines: the
  // 6 px on / 4 px off dashes in #888 over the #ddd grid line under them.
  int on = 0, off = 0;
  for (int col = 200; col < 870; ++col) {
    if ((col - 80) % 160 == 0 || (col - 80) % 160 == 159) continue;  // x grid, every 160 px
    const Rgb c = img.at(col, 49);
    if (c.r < 170) ++on;
    if (c.r > 200) ++off;
  }
  const double n = on + off;
  CHECK(n > 600);
  CHECK(on / n == Approx(0.6).margin(0.05));
  CHECK(off / n == Approx(0.4).margin(0.05));

  const auto dark_in_title = [](const Image& im) {
    int count = 0;
    for (int row = 0; row < 30; ++row)
      for (int col = 0; col < im.width(); ++col) count += dark(im.at(col, row)) ? 1 : 0;
    return count;
  };
  CHECK(dark_in_title(img) > 10);  // "flat", 15 px, centred
  plot.title.clear();
  write_png_plot(plot, path);
  CHECK(dark_in_title(Image(path)) == 0);
}

TEST_CASE("PNG plot errors: bad series, bad colours, unwritable paths", "[io][png]") {
  TempDir dir;
  SvgPlot plot = flat_line_plot();
  SECTION("a series whose length differs from its abscissa") {
    plot.panels[0].series[0].y.pop_back();
    CHECK_THROWS_AS(write_png_plot(plot, dir.path() / "a.png"), std::invalid_argument);
    CHECK_THROWS_AS(write_plot(plot, dir.path() / "a"), std::invalid_argument);
    CHECK_FALSE(std::filesystem::exists(dir.path() / "a.svg"));  // checked before writing
    CHECK_FALSE(std::filesystem::exists(dir.path() / "a.png"));
  }
  SECTION("a colour the writers cannot draw") {
    plot.panels[0].series[0].color = "rgb(1,2,3)";
    CHECK_THROWS_WITH(write_png_plot(plot, dir.path() / "c.png"),
                      Catch::Contains("rgb(1,2,3)") && Catch::Contains("#rrggbb"));
    CHECK_THROWS_AS(write_svg_plot(plot, dir.path() / "c.svg"), std::invalid_argument);
    plot.panels[0].series[0].color = "Navy";  // names are case-insensitive
    CHECK_NOTHROW(write_png_plot(plot, dir.path() / "c.png"));
  }
  SECTION("a canvas too small for the plot area") {
    plot.width = 100;
    CHECK_THROWS_AS(write_png_plot(plot, dir.path() / "s.png"), std::invalid_argument);
  }
  SECTION("a path that is a directory") {
    const auto p = dir.path() / "is_a_dir.png";
    std::filesystem::create_directories(p);
    CHECK_THROWS_AS(write_png_plot(plot, p), std::runtime_error);
    CHECK_THROWS_WITH(write_png_plot(plot, p), Catch::Contains(p.string()));
  }
  SECTION("a path under a regular file") {
    std::ofstream(dir.path() / "file") << "x";
    const auto p = dir.path() / "file" / "plot.png";
    CHECK_THROWS_AS(write_png_plot(plot, p), std::runtime_error);
    CHECK_THROWS_WITH(write_png_plot(plot, p), Catch::Contains(p.string()));
  }
}
