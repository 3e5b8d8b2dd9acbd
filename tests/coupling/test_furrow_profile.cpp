// The furrow cross-section from counted centroids, on synthetic beds whose surface is known:
// flat packed (lattice and random), a rectangular and a V trench with the removed volume
// piled into side ridges of known height. The metrics must come back within a cell.
#include <catch2/catch.hpp>

#include "coupling/furrow_profile.h"

#include <cmath>
#include <functional>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

using namespace furrow::coupling;
using Eigen::Vector3d;

namespace {

constexpr double kA = 0.0025;     // lattice spacing, m: 4 × 4 centroids per 10 mm cell in y–z
constexpr double kCell = 0.01;    // m
constexpr double kBottom = -0.1;  // m, bed floor; surface at z = 0

// A simple cubic lattice over x ∈ [0, 0.02), y ∈ [−0.2, 0.2), z ∈ [kBottom, top(y)),
// centroids at cell-centred offsets (a/2) so none sits on a cell boundary, minus the points
// `removed` rejects. Each centroid stands for an a³ volume: the bed's surface is top(y).
std::vector<Vector3d> lattice_bed(const std::function<double(double)>& top,
                                  const std::function<bool(double, double)>& removed = {}) {
  std::vector<Vector3d> p;
  for (int ix = 0; ix < 8; ++ix)
    for (int iy = 0; iy < 160; ++iy) {
      const double y = -0.2 + (iy + 0.5) * kA;
      for (int iz = 0;; ++iz) {
        const double z = kBottom + (iz + 0.5) * kA;
        if (z >= top(y)) break;
        if (removed && removed(y, z)) continue;
        p.emplace_back((ix + 0.5) * kA, y, z);
      }
    }
  return p;
}

FurrowProfileSettings settings() {
  FurrowProfileSettings s;
  s.x_min = 0.0;
  s.x_max = 0.02;
  s.y_min = -0.2;
  s.y_max = 0.2;
  s.z_min = -0.1;
  s.z_max = 0.05;
  s.cell_size = kCell;
  s.furrow_centre_y = 0.0;
  s.surface_z = 0.0;
  return s;
}

template <class F>
std::string message_of(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  FAIL("expected std::invalid_argument");
  return {};
}

}  // namespace

TEST_CASE("a flat packed bed has no furrow and no ridges", "[coupling][profile]") {
  const auto bed = lattice_bed([](double) { return 0.0; });
  const FurrowProfile p = furrow_profile(bed, settings());
  REQUIRE(p.columns == 40);
  REQUIRE(p.rows == 15);
  CHECK(p.reference_count == 8 * 4 * 4);  // every full cell: 8 × 4 × 4 centroids
  CHECK(p.count(0, 0) == 128);
  CHECK(p.count(39, 9) == 128);  // the top bed row, z ∈ [−0.01, 0)
  CHECK(p.count(5, 10) == 0);    // the first row above the surface
  CHECK(p.y.front() == Approx(-0.195));
  CHECK(p.z.back() == Approx(0.045));
  for (double s : p.surface) CHECK(s == Approx(0.0).margin(1e-12));
  CHECK_FALSE(p.has_furrow);
  CHECK(p.width == 0.0);
  CHECK(p.depth == Approx(0.0).margin(1e-12));
  CHECK(p.left_ridge == Approx(0.0).margin(1e-12));
  CHECK(p.right_ridge == Approx(0.0).margin(1e-12));
}

TEST_CASE("the interpolated surface follows a packed surface inside a cell",
          "[coupling][profile]") {
  // (surface, top of the first filled cell): one lattice layer into the top cell (a fill
  // of 0.25, below the threshold), two layers (0.5, at it), and three layers into a row
  // above the undisturbed surface.
  const std::vector<std::pair<double, double>> cases{
      {-0.0075, -0.01}, {-0.005, 0.0}, {0.0075, 0.01}};
  for (const auto& [top, cell_top] : cases) {
    const auto bed = lattice_bed([top = top](double) { return top; });
    auto s = settings();
    s.surface_z = top;  // an undisturbed bed: no furrow
    const FurrowProfile p = furrow_profile(bed, s);
    CHECK(p.surface[10] == Approx(top).margin(1e-12));
    CHECK_FALSE(p.has_furrow);
    auto raw = s;
    raw.interpolate = false;
    const FurrowProfile q = furrow_profile(bed, raw);
    CHECK(q.surface[10] == Approx(cell_top).margin(1e-12));
  }
}

TEST_CASE("a random packed bed: no furrow, surface within a cell", "[coupling][profile]") {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> ux(0.0, 0.02), uy(-0.2, 0.2), uz(-0.1, 0.0);
  std::vector<Vector3d> bed(80000);  // 80000 / (40 × 10 cells) = 200 per full cell on average
  for (auto& q : bed) q = {ux(rng), uy(rng), uz(rng)};
  const FurrowProfile p = furrow_profile(bed, settings());
  CHECK(p.reference_count == Approx(200).margin(30));  // Poisson: ±√200 ≈ 14 per cell
  for (double s : p.surface) CHECK(std::abs(s) < 0.25 * kCell);
  CHECK_FALSE(p.has_furrow);
  CHECK(std::abs(p.depth) < kCell);
  CHECK(std::abs(p.mean_ridge) < 0.25 * kCell);
}

TEST_CASE("a rectangular trench with its soil piled into ridges", "[coupling][profile]") {
  // Trench 64 mm wide × 40 mm deep (edges inside cells, not on boundaries); its volume
  // 0.064 × 0.04 shared between two ridges 15 mm high (6 layers) and L wide on each side.
  const double w = 0.064, d = 0.04, h = 0.015;
  const double len = w * d / (2 * h);  // 85.3 mm
  const auto top = [&](double y) {
    const double a = std::abs(y);
    return (a >= w / 2 && a < w / 2 + len) ? h : 0.0;
  };
  const auto trench = [&](double y, double z) { return std::abs(y) < w / 2 && z > -d; };
  const auto bed = lattice_bed(top, trench);
  // Volume conserved to the lattice's resolution (a layer of columns at the ridge ends).
  const auto flat = lattice_bed([](double) { return 0.0; });
  CHECK(std::abs(static_cast<double>(bed.size()) - static_cast<double>(flat.size())) <
        0.01 * static_cast<double>(flat.size()));

  const FurrowProfile p = furrow_profile(bed, settings());
  CHECK(p.reference_count == 128);
  REQUIRE(p.has_furrow);
  CHECK(std::abs(p.width - w) < kCell);
  CHECK(std::abs(p.depth - d) < kCell);
  CHECK(std::abs(p.left_ridge - h) < kCell);
  CHECK(std::abs(p.right_ridge - h) < kCell);
  CHECK(p.mean_ridge == Approx(0.5 * (p.left_ridge + p.right_ridge)));
  CHECK(p.furrow_left < 0.0);
  CHECK(p.furrow_right > 0.0);
  // A column wholly inside the trench and one on a ridge are exact (packed lattice).
  CHECK(p.surface[20] == Approx(-d).margin(1e-12));  // y ∈ [0, 0.01)
  CHECK(p.surface[30] == Approx(h).margin(1e-12));   // y ∈ [0.1, 0.11)
}

TEST_CASE("a V trench off the grid's centre", "[coupling][profile]") {
  // V of top width 100 mm, depth 50 mm, centred at y = 23 mm; ridges 10 mm high, no pile
  // volume balance needed here: the metrics are geometric.
  const double yc = 0.023, w = 0.1, d = 0.05, h = 0.01;
  const auto top = [&](double y) {
    const double a = std::abs(y - yc);
    return (a >= w / 2 && a < w / 2 + 0.04) ? h : 0.0;
  };
  const auto vee = [&](double y, double z) {
    const double a = std::abs(y - yc);
    return a < w / 2 && z > -d * (1 - 2 * a / w);
  };
  auto s = settings();
  s.furrow_centre_y = yc;
  const FurrowProfile p = furrow_profile(lattice_bed(top, vee), s);
  REQUIRE(p.has_furrow);
  // The width where the V is furrow_threshold deep: w (1 − thr / d) = 90 mm.
  CHECK(std::abs(p.width - w * (1 - s.furrow_threshold / d)) < kCell);
  CHECK(std::abs(p.depth - d) < kCell);
  CHECK(std::abs(0.5 * (p.furrow_left + p.furrow_right) - yc) < kCell);
  CHECK(std::abs(p.left_ridge - h) < kCell);
  CHECK(std::abs(p.right_ridge - h) < kCell);
}

TEST_CASE("bad profile settings and beds give clear errors", "[coupling][profile]") {
  const auto bed = lattice_bed([](double) { return 0.0; });
  auto s = settings();
  s.cell_size = 0.03;  // 0.4 m / 0.03 m = 13.33 cells
  CHECK(message_of([&] { furrow_profile(bed, s); }).find("whole number") != std::string::npos);
  s = settings();
  s.occupancy_threshold = 1.5;
  CHECK(message_of([&] { furrow_profile(bed, s); }).find("occupancy_threshold = 1.5") !=
        std::string::npos);
  s = settings();
  s.surface_z = 0.06;
  CHECK(message_of([&] { furrow_profile(bed, s); }).find("surface_z") != std::string::npos);
  s = settings();
  s.x_max = s.x_min;
  CHECK(message_of([&] { furrow_profile(bed, s); }).find("x_min < x_max") != std::string::npos);
  s = settings();
  s.furrow_centre_y = 0.3;
  CHECK(message_of([&] { furrow_profile(bed, s); }).find("furrow_centre_y") != std::string::npos);
  s = settings();
  s.reference_offset = 0.5;  // no column that far from the furrow
  CHECK(message_of([&] { furrow_profile(bed, s); }).find("no reference cell") != std::string::npos);
  // The bed over the grid's top: ask to raise z_max.
  s = settings();
  s.z_max = 0.0;
  s.surface_z = -0.005;
  CHECK(message_of([&] { furrow_profile(bed, s); }).find("raise z_max") != std::string::npos);
  // No particles at all: the reference is empty.
  CHECK(message_of([&] {
          furrow_profile(std::vector<Vector3d>{}, settings());
        }).find("median of 0") != std::string::npos);
  // A trench through the grid's whole width.
  const auto cut =
      lattice_bed([](double) { return 0.0; }, [](double, double z) { return z > -0.02; });
  s = settings();
  s.reference_count = 128;
  CHECK(message_of([&] { furrow_profile(cut, s); }).find("widen the y range") != std::string::npos);
}
