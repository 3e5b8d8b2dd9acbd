// The furrow plots: depth along travel with its band and samples, forces, profiles; each
// written as a readable SVG with the expected elements and a PNG beside it, and refusing
// mismatched input.
#include <catch2/catch.hpp>

#include "scenarios/furrow_plots.h"
#include "support/png_size.h"
#include "support/read_text.h"
#include "support/temp_dir.h"

#include <cmath>
#include <string>
#include <vector>

using namespace furrow::scenarios;
using furrow::test::TempDir;

namespace {

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

}  // namespace

TEST_CASE("the depth plot shows depth in mm with the qualified band", "[scenarios][plots]") {
  TempDir dir;
  std::vector<double> x, d;
  for (int i = 0; i <= 200; ++i) {
    x.push_back(0.01 * i);
    d.push_back(0.05 + 0.004 * std::sin(0.1 * i));
  }
  const std::vector<double> sx{0.5, 1.0, 1.5}, sd{0.051, 0.049, 0.052};
  const auto path = dir.path() / "depth.svg";
  write_depth_plot(x, d, {0.05, 0.005}, path, sx, sd);
  const std::string svg = furrow::test::read_text(path);
  CHECK(svg.find("depth (mm)") != std::string::npos);
  CHECK(svg.find("travel (m)") != std::string::npos);
  CHECK(svg.find("qualified 50 ± 5 mm") != std::string::npos);
  CHECK(count(svg, "class=\"band\"") == 1);
  CHECK(count(svg, "<circle") == 3);
  CHECK(count(svg, "stroke-dasharray") == 1);  // the target line
  // Depths are drawn in mm: ticks around 50, none at 0.05.
  CHECK(svg.find(">50</text>") != std::string::npos);
  CHECK(svg.find(">0.05</text>") == std::string::npos);
  // The PNG beside it, the SVG's size: 900 × (40 + 260) px.
  CHECK(furrow::test::png_size(dir.path() / "depth.png") ==
        std::pair<std::uint32_t, std::uint32_t>{900, 300});
  d.pop_back();
  CHECK_THROWS_AS(write_depth_plot(x, d, {}, path), std::invalid_argument);
}

TEST_CASE("the force plot has a spring panel only when given", "[scenarios][plots]") {
  TempDir dir;
  const std::vector<double> t{0, 0.1, 0.2}, fx{100, 120, 110}, fz{-50, -60, -55}, fs{600, 610, 605};
  write_force_plot(t, fx, fz, {}, dir.path() / "f.svg");
  const std::string a = furrow::test::read_text(dir.path() / "f.svg");
  CHECK(count(a, "<polyline") == 2);
  CHECK(a.find("spring force (N)") == std::string::npos);
  write_force_plot(t, fx, fz, fs, dir.path() / "g.svg");
  const std::string b = furrow::test::read_text(dir.path() / "g.svg");
  CHECK(count(b, "<polyline") == 3);
  CHECK(b.find("spring force (N)") != std::string::npos);
  // Two panels in g.png, one in f.png.
  CHECK(furrow::test::png_size(dir.path() / "f.png") ==
        std::pair<std::uint32_t, std::uint32_t>{900, 300});
  CHECK(furrow::test::png_size(dir.path() / "g.png") ==
        std::pair<std::uint32_t, std::uint32_t>{900, 560});
  CHECK_THROWS_AS(write_force_plot(t, fx, std::vector<double>{1.0}, {}, dir.path() / "h.svg"),
                  std::invalid_argument);
}

TEST_CASE("the profile plot overlays profiles about their furrow centres", "[scenarios][plots]") {
  TempDir dir;
  furrow::coupling::FurrowProfile up, down;
  up.y = {0.09, 0.10, 0.11};
  up.surface = {0.001, -0.04, 0.002};
  up.surface_z = 0.0;
  up.furrow_centre_y = 0.10;
  down = up;
  down.surface = {0.2015, 0.15, 0.2025};  // another bin: surface at 0.2 m
  down.surface_z = 0.2;
  const std::vector<ProfileCurve> curves{{"uphill 15°", &up}, {"downhill -15°", &down}};
  const auto path = dir.path() / "profile.svg";
  write_profile_plot(curves, path);
  const std::string svg = furrow::test::read_text(path);
  CHECK(svg.find("uphill 15°") != std::string::npos);
  CHECK(svg.find("undisturbed surface") != std::string::npos);
  CHECK(count(svg, "<polyline") == 3);  // two profiles and the undisturbed surface
  CHECK(count(svg, "<circle") == 6);
  // Heights relative to each surface, in mm (−50 … 2.5, ticks every 20 mm; in m, or
  // without subtracting the downhill surface_z, the ticks would differ).
  CHECK(svg.find(">-40</text>") != std::string::npos);
  CHECK(svg.find(">-20</text>") != std::string::npos);
  // Across from the furrow centre in mm: −10 … 10.
  CHECK(svg.find(">-10</text>") != std::string::npos);
  CHECK(furrow::test::png_size(dir.path() / "profile.png"));
  const std::vector<ProfileCurve> bad{{"none", nullptr}};
  CHECK_THROWS_AS(write_profile_plot(bad, path), std::invalid_argument);
  CHECK_THROWS_AS(write_profile_plot({}, path), std::invalid_argument);
}
