#include "scenarios/furrow_compare.h"

#include "coupling/furrow_profile.h"
#include "scenarios/field_comparison.h"
#include "scenarios/furrow_plots.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace furrow::scenarios {

namespace fs = std::filesystem;

namespace {

nlohmann::json read_json(const fs::path& p) {
  std::ifstream in(p);
  if (!in) throw std::runtime_error(p.string() + ": missing (run the scenario first)");
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(p.string() + ": not valid JSON (" + e.what() + ")");
  }
}

coupling::FurrowProfile read_profile(const fs::path& p) {
  std::ifstream in(p);
  if (!in) throw std::runtime_error(p.string() + ": missing (run the scenario first)");
  coupling::FurrowProfile prof;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line[0] == 'y') continue;
    std::istringstream row(line);
    double y = 0, s = 0;
    char comma = 0;
    if (!(row >> y >> comma >> s) || comma != ',')
      throw std::runtime_error(p.string() + ": malformed row '" + line + "'");
    prof.y.push_back(y * 1e-3);
    prof.surface.push_back(s * 1e-3);
  }
  prof.columns = prof.y.size();
  return prof;
}

}  // namespace

void compare_furrow_runs(const std::vector<fs::path>& run_dirs, const std::string& field_file,
                         const fs::path& out_dir, std::string& table) {
  const FieldData field = load_field_data(field_file);
  std::vector<SimulatedCondition> sims;
  std::vector<coupling::FurrowProfile> profiles;
  std::vector<std::string> labels;
  for (const fs::path& dir : run_dirs) {
    const nlohmann::json s = read_json(dir / "summary.json");
    const double slope = s.at("slope_deg").get<double>();
    const FieldCondition* match = nullptr;
    for (const FieldCondition& c : field.conditions)
      if (std::abs(c.slope_deg - slope) <= 0.01) match = &c;
    if (match == nullptr)
      throw std::runtime_error((dir / "summary.json").string() + ": slope " +
                               std::to_string(slope) + " deg matches no condition of " +
                               field_file);
    SimulatedCondition sc;
    sc.name = match->name;
    sc.slope_deg = match->slope_deg;
    sc.depth_mean_mm = s.at("depth_mean_mm").get<double>();
    sc.qualified_rate_pct = s.at("qualified_rate_pct").get<double>();
    sc.cv_pct = s.at("cv_pct").is_number() ? s.at("cv_pct").get<double>() : std::nan("");
    sc.samples = s.at("depth_samples").get<std::size_t>();
    sims.push_back(sc);
    profiles.push_back(read_profile(dir / "profile.csv"));
    labels.push_back(match->name + " (" + std::to_string(static_cast<int>(std::lround(slope))) +
                     " deg)");
  }
  const FieldComparison cmp = compare_with_field(field, sims);
  table = comparison_table(cmp);
  fs::create_directories(out_dir);
  std::ofstream(out_dir / "comparison.json") << comparison_json(cmp).dump(2) << "\n";
  std::vector<ProfileCurve> curves;
  for (std::size_t k = 0; k < profiles.size(); ++k)
    if (!profiles[k].y.empty()) curves.push_back({labels[k], &profiles[k], ""});
  if (!curves.empty())
    write_profile_plot(curves, out_dir / "profiles.svg", "Furrow cross-sections");
}

}  // namespace furrow::scenarios
