#include "scenarios/planter_run.h"

#include "furrow_version.h"
#include "io/csv_series.h"
#include "io/hdf5_output.h"
#include "io/plot_files.h"
#include "mbd/planter_row_unit.h"
#include "mbd/slope_gravity.h"
#include "scenarios/progress.h"

#include <nlohmann/json.hpp>

#include <array>
#include <cmath>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>

namespace furrow::scenarios {

namespace {

// One time-series row: name, unit, value. SI units, like every HDF5 dataset here.
struct Column {
  const char* name;
  const char* unit;
};
constexpr std::array<Column, 16> kColumns{{{"depth", "m"},
                                           {"tip_x", "m"},
                                           {"tip_z", "m"},
                                           {"frame_x", "m"},
                                           {"frame_speed", "m/s"},
                                           {"linkage_angle", "rad"},
                                           {"linkage_rate", "rad/s"},
                                           {"opener_pitch", "rad"},
                                           {"spring_force", "N"},
                                           {"spring_compression", "m"},
                                           {"towing_force", "N"},
                                           {"soil_draft", "N"},
                                           {"soil_lift", "N"},
                                           {"gauge_wheel_force", "N"},
                                           {"loop_closure_error", "m"},
                                           {"opener_speed_z", "m/s"}}};

std::array<double, kColumns.size()> row_of(const mbd::PlanterRowUnit& unit,
                                           const mbd::Wrench& soil) {
  const Eigen::Vector3d tip = unit.tip_position();
  return {unit.tip_depth(),
          tip.x(),
          tip.z(),
          unit.frame_position(),
          unit.frame_speed(),
          unit.linkage_angle(),
          unit.linkage_rate(),
          unit.opener_pitch(),
          unit.spring_force(),
          unit.spring_compression(),
          unit.towing_force(),
          -soil.force.x(),
          soil.force.z(),
          unit.gauge_wheel_force().z(),
          unit.loop_closure_error(),
          unit.opener_twist().linear.z()};
}

}  // namespace

std::string PlanterSummary::to_json() const {
  nlohmann::json j;
  j["simulated_time_s"] = simulated_time;
  j["steps"] = steps;
  j["wall_seconds"] = wall_seconds;
  j["samples"] = samples;
  j["mean_depth_m"] = mean_depth;
  j["depth_cv"] = depth_cv;
  j["qualified_rate"] = qualified_rate;
  j["min_depth_m"] = min_depth;
  j["max_depth_m"] = max_depth;
  j["mean_spring_force_n"] = mean_spring_force;
  j["mean_towing_force_n"] = mean_towing_force;
  j["mean_soil_draft_n"] = mean_soil_draft;
  j["mean_soil_lift_n"] = mean_soil_lift;
  j["mean_linkage_angle_rad"] = mean_linkage_angle;
  j["max_loop_closure_error_m"] = max_loop_closure_error;
  j["max_opener_pitch_rad"] = max_opener_pitch;
  j["furrowsim_version"] = std::string(kVersionText);
  return j.dump(2);
}

std::string PlanterSummary::to_text() const {
  std::ostringstream os;
  os << "planter: " << simulated_time << " s simulated in " << steps << " steps, wall time "
     << format_duration(wall_seconds) << "\n"
     << "  depth mean " << mean_depth * 1e3 << " mm (min " << min_depth * 1e3 << ", max "
     << max_depth * 1e3 << "), CV " << depth_cv * 100 << " %, qualified rate "
     << qualified_rate * 100 << " %  [" << samples << " samples]\n"
     << "  spring force " << mean_spring_force << " N, towing force " << mean_towing_force
     << " N, soil draft " << mean_soil_draft << " N, lift " << mean_soil_lift << " N\n"
     << "  loop closure error max " << max_loop_closure_error << " m, opener pitch max "
     << max_opener_pitch << " rad\n";
  return os.str();
}

PlanterSummary run_planter(const PlanterConfig& cfg, const std::filesystem::path& out_dir,
                           bool quiet) {
  std::filesystem::create_directories(out_dir);
  {
    std::ofstream c(out_dir / "config.yaml");
    c << "# furrowsim " << kVersionText << ", resolved configuration\n" << cfg.resolved_yaml;
  }
  mbd::PlanterSimSettings settings;
  settings.time_step = cfg.dt;
  settings.gravity = mbd::bin_gravity(cfg.slope, cfg.gravity);
  settings.towing = cfg.towing;
  mbd::PlanterRowUnit unit(cfg.model, settings);

  std::optional<io::Hdf5Output> h5;
  std::optional<io::CsvSeries> csv;
  if (cfg.output.hdf5) {
    h5.emplace(out_dir / "run.h5", cfg.resolved_yaml, std::string(kVersionText), 0);
    for (const auto& c : kColumns) h5->add_series(c.name, c.unit);
    h5->write_attribute("/", "scenario_kind", std::string_view("planter"));
  }
  if (cfg.output.csv) {
    csv.emplace(out_dir / "series.csv");
    for (const auto& c : kColumns) csv->add_series(c.name, c.unit);
  }
  std::vector<double> plot_t, plot_depth, plot_spring, plot_tow;

  PlanterSummary sum;
  double sum_d = 0, sum_d2 = 0, sum_spring = 0, sum_tow = 0, sum_draft = 0, sum_lift = 0,
         sum_phi = 0;
  std::size_t qualified = 0;
  sum.min_depth = std::numeric_limits<double>::infinity();
  sum.max_depth = -std::numeric_limits<double>::infinity();

  const auto steps = static_cast<std::uint64_t>(std::llround(cfg.duration / cfg.dt));
  const auto rows_every = std::max<std::uint64_t>(
      1, static_cast<std::uint64_t>(std::llround(cfg.output.series_interval / cfg.dt)));
  Progress progress(cfg.duration, quiet);
  mbd::Wrench soil = cfg.soil.at_tip(unit.tip_position());
  const auto record = [&] {
    const auto row = row_of(unit, soil);
    for (double v : row) {
      if (!std::isfinite(v)) {
        if (h5) h5->flush();
        if (csv) csv->flush();
        throw std::runtime_error("planter run unstable at t = " + std::to_string(unit.time()) +
                                 " s: non-finite state (linkage angle " +
                                 std::to_string(unit.linkage_angle()) + " rad)");
      }
    }
    if (unit.loop_closure_error() > 1e-3) {
      if (h5) h5->flush();
      if (csv) csv->flush();
      throw std::runtime_error("planter run unstable at t = " + std::to_string(unit.time()) +
                               " s: linkage loop opened by " +
                               std::to_string(unit.loop_closure_error()) +
                               " m (> 1 mm); reduce time.dt_s");
    }
    if (h5) h5->append_row(unit.time(), row);
    if (csv) csv->append_row(unit.time(), row);
    plot_t.push_back(unit.time());
    plot_depth.push_back(row[0] * 1e3);
    plot_spring.push_back(row[8]);
    plot_tow.push_back(row[10]);
    if (unit.time() >= cfg.settle_time - 0.5 * cfg.dt) {
      const double d = row[0];
      ++sum.samples;
      sum_d += d;
      sum_d2 += d * d;
      sum.min_depth = std::min(sum.min_depth, d);
      sum.max_depth = std::max(sum.max_depth, d);
      if (std::abs(d - cfg.target_depth) <= 0.005) ++qualified;
      sum_spring += row[8];
      sum_tow += row[10];
      sum_draft += row[11];
      sum_lift += row[12];
      sum_phi += row[5];
    }
  };
  record();
  for (std::uint64_t k = 1; k <= steps; ++k) {
    // The soil force from the state at the start of the step (explicit, as coupling is).
    soil = cfg.soil.at_tip(unit.tip_position());
    unit.set_opener_wrench(soil);
    unit.step();
    sum.max_loop_closure_error = std::max(sum.max_loop_closure_error, unit.loop_closure_error());
    sum.max_opener_pitch = std::max(sum.max_opener_pitch, std::abs(unit.opener_pitch()));
    if (k % rows_every == 0) record();
    progress.update(unit.time(), k);
  }
  progress.finish();

  sum.simulated_time = unit.time();
  sum.steps = unit.steps();
  sum.wall_seconds = progress.elapsed();
  if (sum.samples > 0) {
    const double n = static_cast<double>(sum.samples);
    sum.mean_depth = sum_d / n;
    const double var = std::max(0.0, sum_d2 / n - sum.mean_depth * sum.mean_depth);
    sum.depth_cv = sum.mean_depth != 0 ? std::sqrt(var) / sum.mean_depth : 0.0;
    sum.qualified_rate = static_cast<double>(qualified) / n;
    sum.mean_spring_force = sum_spring / n;
    sum.mean_towing_force = sum_tow / n;
    sum.mean_soil_draft = sum_draft / n;
    sum.mean_soil_lift = sum_lift / n;
    sum.mean_linkage_angle = sum_phi / n;
  }

  const std::string json = sum.to_json();
  {
    std::ofstream js(out_dir / "summary.json");
    js << json << "\n";
  }
  if (h5) {
    h5->write_summary_json(json);
    h5->close();
  }
  if (csv) csv->close();
  if (cfg.output.plot) {
    io::SvgPlot plot;
    plot.title = "Row unit, slope " +
                 std::to_string(std::lround(cfg.slope * 180 / 3.14159265358979)) + " deg, " +
                 std::to_string(cfg.towing.speed * 3.6).substr(0, 4) +
                 " km/h, prescribed soil force";
    plot.x_label = "time (s)";
    plot.x = plot_t;
    plot.panels.push_back(
        {"opener depth (mm)", {{"tip depth", plot_depth, "#1f77b4"}}, {cfg.target_depth * 1e3}});
    plot.panels.push_back(
        {"spring force (N)", {{"down-force spring", plot_spring, "#d62728"}}, {}});
    plot.panels.push_back({"towing force (N)", {{"towing reaction", plot_tow, "#2ca02c"}}, {}});
    io::write_plot(plot, out_dir / "plot.svg");  // and plot.png
  }
  return sum;
}

}  // namespace furrow::scenarios
