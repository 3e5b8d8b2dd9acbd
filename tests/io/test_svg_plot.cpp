// The SVG plot writer: nice ticks, a well-formed file with its labels, and refusing
// mismatched series.
#include <catch2/catch.hpp>

#include "io/svg_plot.h"
#include "support/read_text.h"
#include "support/temp_dir.h"

#include <fstream>
#include <sstream>

using namespace furrow::io;

TEST_CASE("nice ticks step by 1, 2 or 5 times a power of ten", "[io][svg]") {
  CHECK(nice_ticks(0.0, 10.0, 5) == std::vector<double>{0, 2, 4, 6, 8, 10});
  // range 0.065 / 6 = 0.0108 per tick → step 0.02
  const auto t = nice_ticks(-0.013, 0.052, 6);
  REQUIRE(t.size() == 3);
  CHECK(t[0] == 0.0);
  CHECK(t[1] == Approx(0.02));
  CHECK(t[2] == Approx(0.04));
  CHECK(nice_ticks(-0.013, 0.052, 12).front() == Approx(-0.01));
  CHECK(nice_ticks(1.0, 1.0).empty());
}

TEST_CASE("an SVG plot has its panels, labels and polylines", "[io][svg]") {
  furrow::test::TempDir dir;
  SvgPlot plot;
  plot.title = "depth & force <test>";
  plot.x_label = "time (s)";
  for (int i = 0; i <= 100; ++i) plot.x.push_back(0.01 * i);
  std::vector<double> a(plot.x.size()), b(plot.x.size());
  for (std::size_t i = 0; i < a.size(); ++i) a[i] = 50 + std::sin(plot.x[i] * 10), b[i] = 600;
  a[7] = std::nan("");  // skipped, not written as "nan"
  plot.panels.push_back({"depth (mm)", {{"tip", a, "#00f"}}, {50.0}});
  plot.panels.push_back({"spring force (N)", {{"spring", b, "#f00"}}, {}});
  const auto path = dir.path() / "sub" / "plot.svg";
  write_svg_plot(plot, path);
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string svg = ss.str();
  CHECK(svg.rfind("<svg xmlns=\"http://www.w3.org/2000/svg\"", 0) == 0);
  CHECK(svg.find("depth &amp; force &lt;test&gt;") != std::string::npos);
  CHECK(svg.find("spring force (N)") != std::string::npos);
  CHECK(svg.find("stroke-dasharray") != std::string::npos);  // the reference line
  CHECK(svg.find("nan") == std::string::npos);
  std::size_t polylines = 0;
  for (auto at = svg.find("<polyline"); at != std::string::npos; at = svg.find("<polyline", at + 1))
    ++polylines;
  CHECK(polylines == 2);
  CHECK(svg.find("</svg>") != std::string::npos);

  plot.panels[0].series[0].y.pop_back();
  CHECK_THROWS_AS(write_svg_plot(plot, path), std::invalid_argument);
}

TEST_CASE("bands, markers and series with their own abscissa", "[io][svg]") {
  furrow::test::TempDir dir;
  SvgPlot plot;
  plot.x = {0.0, 1.0, 2.0};
  SvgPanel panel;
  panel.y_label = "depth (mm)";
  panel.series.push_back({"dense", {50, 51, 52}, "#00f"});
  SvgSeries samples{"samples", {40, 60}, "#f00"};
  samples.x = {0.5, 4.0};  // beyond the plot's x: the axis must reach 4
  samples.line = false;
  samples.markers = true;
  panel.series.push_back(samples);
  panel.bands.push_back({45.0, 55.0, "#0a0", "±5 mm"});
  plot.panels.push_back(panel);
  const auto path = dir.path() / "bands.svg";
  write_svg_plot(plot, path);
  const std::string svg = furrow::test::read_text(path);
  const auto count = [&](const std::string& what) {
    std::size_t n = 0;
    for (auto at = svg.find(what); at != std::string::npos; at = svg.find(what, at + 1)) ++n;
    return n;
  };
  CHECK(count("<polyline") == 1);  // the scatter draws no line
  CHECK(count("<circle") == 2);
  CHECK(count("class=\"band\"") == 1);
  CHECK(svg.find("±5 mm") != std::string::npos);
  // x axis 0 … 4: the last sample sits at the right end of the plot area (80 + 800 px).
  CHECK(svg.find("<circle cx=\"880\"") != std::string::npos);
  // y range 40 … 60 padded 5 % → band 45 … 55 spans half the 210 px panel / 1.1 = 95.45 px.
  const auto at = svg.find("class=\"band\"");
  const auto hpos = svg.find("height=\"", at);
  CHECK(std::stod(svg.substr(hpos + 8)) == Approx(210.0 * 10.0 / 22.0).epsilon(1e-4));

  plot.panels[0].series[1].x.pop_back();
  CHECK_THROWS_AS(write_svg_plot(plot, path), std::invalid_argument);
}
