#include "scenarios/furrow_plots.h"

#include "io/plot_files.h"
#include "scenarios/config_reader.h"

#include <algorithm>
#include <array>
#include <limits>
#include <stdexcept>
#include <utility>
#include <vector>

namespace furrow::scenarios {

namespace {

constexpr double kMm = 1e3;  // m → mm
constexpr std::array<const char*, 6> kPalette{"#d62728", "#1f77b4", "#2ca02c",
                                              "#9467bd", "#ff7f0e", "#8c564b"};

std::vector<double> scaled(std::span<const double> v, double k, double offset = 0.0) {
  std::vector<double> out(v.begin(), v.end());
  for (double& x : out) x = (x - offset) * k;
  return out;
}

void require_same(const char* fn, const char* name, std::size_t n, const char* ref_name,
                  std::size_t ref) {
  if (n != ref)
    throw std::invalid_argument(std::string(fn) + ": " + name + " has " + std::to_string(n) +
                                " values, " + ref_name + " has " + std::to_string(ref) +
                                "; expected the same length");
}

}  // namespace

void write_depth_plot(std::span<const double> travel, std::span<const double> depth,
                      const coupling::DepthStatsSettings& settings,
                      const std::filesystem::path& path, std::span<const double> sample_travel,
                      std::span<const double> sample_depth, const std::string& title) {
  require_same("write_depth_plot", "depth", depth.size(), "travel", travel.size());
  require_same("write_depth_plot", "sample_depth", sample_depth.size(), "sample_travel",
               sample_travel.size());
  io::SvgPlot plot;
  plot.title = title;
  plot.x_label = "travel (m)";
  plot.x.assign(travel.begin(), travel.end());
  io::SvgPanel panel;
  panel.y_label = "depth (mm)";
  panel.series.push_back({"tip depth", scaled(depth, kMm), "#1f77b4"});
  if (!sample_travel.empty()) {
    io::SvgSeries samples{"sampled", scaled(sample_depth, kMm), "#d62728"};
    samples.x.assign(sample_travel.begin(), sample_travel.end());
    samples.line = false;
    samples.markers = true;
    panel.series.push_back(std::move(samples));
  }
  const double t = settings.target * kMm, tol = settings.tolerance * kMm;
  panel.reference_lines = {t};
  panel.bands.push_back({t - tol, t + tol, "#2ca02c",
                         "qualified " + format_number(t) + " ± " + format_number(tol) + " mm"});
  plot.panels.push_back(std::move(panel));
  io::write_plot(plot, path);
}

void write_force_plot(std::span<const double> time, std::span<const double> draft,
                      std::span<const double> vertical, std::span<const double> spring,
                      const std::filesystem::path& path, const std::string& title) {
  require_same("write_force_plot", "draft", draft.size(), "time", time.size());
  require_same("write_force_plot", "vertical", vertical.size(), "time", time.size());
  if (!spring.empty())
    require_same("write_force_plot", "spring", spring.size(), "time", time.size());
  io::SvgPlot plot;
  plot.title = title;
  plot.x_label = "time (s)";
  plot.x.assign(time.begin(), time.end());
  io::SvgPanel forces;
  forces.y_label = "force on the opener (N)";
  forces.series.push_back({"draft", scaled(draft, 1.0), "#d62728"});
  forces.series.push_back({"vertical", scaled(vertical, 1.0), "#1f77b4"});
  forces.reference_lines = {0.0};
  plot.panels.push_back(std::move(forces));
  if (!spring.empty()) {
    io::SvgPanel s;
    s.y_label = "spring force (N)";
    s.series.push_back({"spring", scaled(spring, 1.0), "#2ca02c"});
    plot.panels.push_back(std::move(s));
  }
  io::write_plot(plot, path);
}

void write_profile_plot(std::span<const ProfileCurve> curves, const std::filesystem::path& path,
                        const std::string& title) {
  if (curves.empty())
    throw std::invalid_argument("write_profile_plot: no profile given; expected at least one");
  io::SvgPlot plot;
  plot.title = title;
  plot.x_label = "across the furrow, from its centre (mm)";
  io::SvgPanel panel;
  panel.y_label = "surface above the undisturbed surface (mm)";
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (std::size_t i = 0; i < curves.size(); ++i) {
    const ProfileCurve& c = curves[i];
    if (c.profile == nullptr)
      throw std::invalid_argument("write_profile_plot: curve " + std::to_string(i) + " ('" +
                                  c.label + "') has no profile; expected a FurrowProfile");
    const coupling::FurrowProfile& p = *c.profile;
    io::SvgSeries s{c.label, scaled(p.surface, kMm, p.surface_z),
                    c.color.empty() ? kPalette[i % kPalette.size()] : c.color};
    s.x = scaled(p.y, kMm, p.furrow_centre_y);
    s.markers = true;
    if (!s.x.empty()) lo = std::min(lo, s.x.front()), hi = std::max(hi, s.x.back());
    panel.series.push_back(std::move(s));
  }
  if (lo < hi) {
    io::SvgSeries ground{"undisturbed surface", {0.0, 0.0}, "#7f7f7f"};
    ground.x = {lo, hi};
    panel.series.push_back(std::move(ground));
  }
  plot.panels.push_back(std::move(panel));
  io::write_plot(plot, path);
}

}  // namespace furrow::scenarios
