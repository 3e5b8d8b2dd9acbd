#include "diagnosis/features.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numeric>
#include <set>
#include <sstream>

namespace furrow::diagnosis {

namespace fs = std::filesystem;

const std::vector<ChannelSpec>& furrow_channels() {
  static const std::vector<ChannelSpec> c{{"depth_mm", "depth", "mm"},
                                          {"draft_N", "draft", "N"},
                                          {"vertical_N", "vertical", "N"},
                                          {"spring_deflection_mm", "spring_deflection", "mm"}};
  return c;
}

namespace {

double mean_of(const std::vector<double>& v) {
  return v.empty() ? 0.0 : std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

// The median: windows and batches are summarised by it, not the mean, because coarse DEM
// forces (and field force logs) carry rare spikes of many times the typical value — a grain
// wedged on the blade — that would swamp a mean and its error.
double median_of(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const std::size_t h = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(h), v.end());
  const double hi = v[h];
  if (v.size() % 2 == 1) return hi;
  return 0.5 * (hi + *std::max_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(h)));
}

// A robust standard deviation: the interquartile range / 1.349 (= σ for a normal law).
double robust_sd(std::vector<double> v) {
  if (v.size() < 4) return 0.0;
  std::sort(v.begin(), v.end());
  auto q = [&](double f) {
    const double i = f * static_cast<double>(v.size() - 1);
    const auto k = static_cast<std::size_t>(i);
    const double t = i - static_cast<double>(k);
    return k + 1 < v.size() ? v[k] * (1 - t) + v[k + 1] * t : v[k];
  };
  return (q(0.75) - q(0.25)) / 1.349;
}

// Values whose axis lies in [a, b).
std::vector<double> in_range(const std::vector<double>& axis, const std::vector<double>& v,
                             double a, double b) {
  std::vector<double> out;
  for (std::size_t k = 0; k < axis.size(); ++k)
    if (axis[k] >= a && axis[k] < b) out.push_back(v[k]);
  return out;
}

// The travel axis of a furrow recording, mm: its travel_mm, or time × the mean speed from
// `travel_start_mm` (metadata, default 0).
std::vector<double> travel_axis(const io::Recording& r) {
  if (const io::RecordingColumn* t = r.find("travel_mm")) return t->values;
  const auto& time = r.column("time_s");
  double start = 0.0;
  if (auto it = r.metadata.find("travel_start_mm"); it != r.metadata.end())
    start = std::stod(it->second);
  std::vector<double> x(time.size());
  for (std::size_t k = 0; k < time.size(); ++k)
    x[k] = start + time[k] * r.conditions.speed_kmh / 3.6 * 1e3;
  return x;
}

std::string fmt(double x) {
  std::ostringstream os;
  os << x;
  return os.str();
}

}  // namespace

FeatureSet recording_features(const io::Recording& r, const FeatureSettings& s) {
  FeatureSet out;
  const std::string& cond = r.conditions.condition;
  if (r.kind == "profile") {
    const auto& y = r.column("y_mm");
    const auto& z = r.column("surface_mm");
    const std::pair<const char*, std::pair<double, double>> regions[] = {
        {"floor", {0.0, s.floor_half_width_mm}},
        {"walls", {s.floor_half_width_mm, s.wall_half_width_mm}},
        {"ridges", {s.wall_half_width_mm, s.ridge_half_width_mm}}};
    for (const auto& [name, band] : regions) {
      std::vector<double> v;
      for (std::size_t k = 0; k < y.size(); ++k) {
        const double ay = std::abs(y[k]);
        if (ay >= band.first && ay <= band.second) v.push_back(z[k]);
      }
      if (v.size() < 2) continue;
      const double m = mean_of(v);
      double ss = 0.0;
      for (double x : v) ss += (x - m) * (x - m);
      // The spread across the region's columns stands for the measurement noise of one profile.
      const double se = std::max(std::sqrt(ss / static_cast<double>(v.size() - 1)) /
                                     std::sqrt(static_cast<double>(v.size())),
                                 1e-3);
      out.push_back({cond + ".profile." + name, cond, "profile", name, "mm", m, se, 1, true});
    }
    return out;
  }
  if (r.kind != "furrow") return out;
  const std::vector<double> x = travel_axis(r);
  const int W = std::max(1, s.windows);
  const int B = std::max(2, s.batches);
  const double wlen = (s.steady_end_mm - s.steady_start_mm) / W;
  // Half a batch of slack at either end: a recording registered a few mm off, or one that
  // stops at its last sample before the region's end, still covers it.
  const double slack = 0.5 * wlen / B;
  if (x.front() > s.steady_start_mm - s.entry_mm + slack || x.back() < s.steady_end_mm - slack)
    throw io::RecordingError(r.source + ": its travel " + fmt(x.front()) + "–" + fmt(x.back()) +
                             " mm does not cover the entry and steady region " +
                             fmt(s.steady_start_mm - s.entry_mm) + "–" + fmt(s.steady_end_mm) +
                             " mm of the scenario");
  for (const ChannelSpec& ch : furrow_channels()) {
    const io::RecordingColumn* col = r.find(ch.column);
    if (col == nullptr) continue;
    const auto& v = col->values;
    // Window medians and the pooled variance of batch medians about their window's mean.
    std::vector<double> wmean(W);
    double pooled = 0.0;
    int dof = 0;
    bool empty_batch = false;
    for (int w = 0; w < W; ++w) {
      const double a = s.steady_start_mm + w * wlen;
      wmean[w] = median_of(in_range(x, v, a, a + wlen));
      std::vector<double> bm;
      for (int b = 0; b < B; ++b) {
        const auto part = in_range(x, v, a + b * wlen / B, a + (b + 1) * wlen / B);
        if (part.empty()) empty_batch = true;
        bm.push_back(median_of(part));
      }
      const double m = mean_of(bm);
      for (double q : bm) pooled += (q - m) * (q - m);
      dof += B - 1;
    }
    if (empty_batch)
      throw io::RecordingError(r.source + ": column '" + ch.column +
                               "' is sampled too sparsely for " + std::to_string(W * B) +
                               " batches over the steady region (one every " + fmt(wlen / B) +
                               " mm or closer is needed)");
    pooled /= dof;
    const double floor_se = 1e-6;
    const double se_w = std::max(std::sqrt(pooled / B), floor_se);
    const auto entry = in_range(x, v, s.steady_start_mm - s.entry_mm, s.steady_start_mm);
    const auto steady = in_range(x, v, s.steady_start_mm, s.steady_end_mm + 1e-9);
    out.push_back({cond + "." + ch.channel + ".entry", cond, ch.channel, "entry", ch.unit,
                   median_of(entry), se_w, 1, true});
    for (int w = 0; w < W; ++w) {
      const std::string seg = "w" + std::to_string(w + 1);
      out.push_back({cond + "." + ch.channel + "." + seg, cond, ch.channel, seg, ch.unit, wmean[w],
                     se_w, 1, true});
    }
    out.push_back({cond + "." + ch.channel + ".steady", cond, ch.channel, "steady", ch.unit,
                   median_of(steady), std::max(std::sqrt(pooled / (B * W)), floor_se), 1, false});
    if (std::string(ch.channel) == "depth" || std::string(ch.channel) == "draft") {
      const double sd = robust_sd(steady);
      out.push_back({cond + "." + ch.channel + ".fluctuation", cond, ch.channel, "fluctuation",
                     ch.unit, sd, std::max(sd / std::sqrt(2.0 * (B * W - 1)), floor_se), 1, true});
    }
  }
  for (Feature& f : out) f.spread = f.se;
  return out;
}

FeatureSet combine_recordings(const std::vector<io::Recording>& recs, const FeatureSettings& s) {
  // name → the values of each repeat and their batch-means errors
  std::map<std::string, std::vector<const Feature*>> groups;
  std::vector<FeatureSet> all;
  all.reserve(recs.size());
  for (const io::Recording& r : recs) all.push_back(recording_features(r, s));
  std::vector<std::string> order;
  for (const FeatureSet& fs_ : all)
    for (const Feature& f : fs_) {
      auto& g = groups[f.name];
      if (g.empty()) order.push_back(f.name);
      g.push_back(&f);
    }
  // Per channel: the between-repeat variance over the mean squared batch-means error,
  // pooled over that channel's features with repeats.
  std::map<std::string, std::pair<double, int>> ratio;  // channel → (Σ ratio × dof, Σ dof)
  for (const auto& [name, g] : groups) {
    if (g.size() < 2) continue;
    double m = 0.0, se2 = 0.0;
    for (const Feature* f : g) {
      m += f->value;
      se2 += f->se * f->se;
    }
    const double count = static_cast<double>(g.size());
    m /= count;
    se2 /= count;
    double var = 0.0;
    for (const Feature* f : g) var += (f->value - m) * (f->value - m);
    var /= count - 1.0;
    auto& [sum, dof] = ratio[g.front()->channel];
    sum += var / se2 * static_cast<double>(g.size() - 1);
    dof += static_cast<int>(g.size() - 1);
  }
  FeatureSet out;
  for (const std::string& name : order) {
    const auto& g = groups[name];
    Feature f = *g.front();
    const double n = static_cast<double>(g.size());
    double m = 0.0, se2 = 0.0;
    for (const Feature* q : g) {
      m += q->value;
      se2 += q->se * q->se;
    }
    f.value = m / n;
    se2 /= n;
    double scale = 1.0;
    if (auto it = ratio.find(f.channel); it != ratio.end() && it->second.second > 0)
      scale = std::max(1.0, it->second.first / it->second.second);
    f.se = std::sqrt(se2 * scale / n);
    f.spread = std::sqrt(se2 * scale);
    f.repeats = static_cast<int>(g.size());
    out.push_back(std::move(f));
  }
  return out;
}

RunRecordings run_recordings(const fs::path& run_dir, const std::string& condition,
                             double spacing_mm) {
  RunRecordings out;
  std::ifstream sj(run_dir / "summary.json");
  if (!sj) throw io::RecordingError((run_dir / "summary.json").string() + ": cannot be read");
  const nlohmann::json sum = nlohmann::json::parse(sj);
  io::RecordingConditions c;
  c.condition = condition;
  c.slope_deg = sum.at("slope_deg").get<double>();
  c.speed_kmh = sum.at("speed_kmh").get<double>();
  c.spring_precompression_mm = sum.at("spring_precompression_mm").get<double>();
  c.soil_set = "simulation";

  std::ifstream f(run_dir / "series.csv");
  if (!f) throw io::RecordingError((run_dir / "series.csv").string() + ": cannot be read");
  std::string line;
  std::getline(f, line);
  std::vector<std::string> header;
  {
    std::istringstream is(line);
    std::string h;
    while (std::getline(is, h, ',')) header.push_back(h);
  }
  auto index = [&](const std::string& name) {
    const auto it = std::find(header.begin(), header.end(), name);
    if (it == header.end())
      throw io::RecordingError((run_dir / "series.csv").string() + ": no column " + name);
    return static_cast<std::size_t>(it - header.begin());
  };
  const std::size_t it = index("time_s"), ix = index("tip_x_m"), id = index("depth_m"),
                    idr = index("draft_N"), iv = index("vertical_N"),
                    isp = index("spring_compression_m"), ivx = index("opener_vx_m/s");
  std::vector<std::vector<double>> rows;
  while (std::getline(f, line)) {
    std::vector<double> row;
    std::istringstream is(line);
    std::string cell;
    while (std::getline(is, cell, ',')) row.push_back(std::strtod(cell.c_str(), nullptr));
    if (row.size() == header.size()) rows.push_back(std::move(row));
  }
  if (rows.size() < 2)
    throw io::RecordingError((run_dir / "series.csv").string() + ": fewer than 2 rows");
  // Resample on a regular travel grid: the first row at or past each grid point of the
  // tip's furthest travel so far (where the tip stands still or slips back it is not
  // counted twice).
  io::Recording& r = out.furrow;
  r.source = run_dir.string();
  r.id = run_dir.filename().string();
  r.kind = "furrow";
  r.conditions = c;
  r.columns = {{"travel_mm", {}}, {"time_s", {}},     {"depth_mm", {}},
               {"draft_N", {}},   {"vertical_N", {}}, {"spring_deflection_mm", {}},
               {"speed_kmh", {}}};
  const double x0 = std::ceil(rows.front()[ix] * 1e3 / spacing_mm) * spacing_mm;
  double next = x0;
  for (const auto& row : rows) {
    const double xm = row[ix] * 1e3;
    while (xm >= next - 1e-9) {
      const double vals[] = {next,    row[it],        row[id] * 1e3, row[idr],
                             row[iv], row[isp] * 1e3, row[ivx] * 3.6};
      for (std::size_t k = 0; k < 7; ++k) r.columns[k].values.push_back(vals[k]);
      next += spacing_mm;
    }
  }
  io::validate_recording(r);

  std::ifstream p(run_dir / "profile.csv");
  io::Recording pr;
  pr.source = (run_dir / "profile.csv").string();
  pr.id = r.id + "_profile";
  pr.kind = "profile";
  pr.conditions = c;
  pr.columns = {{"y_mm", {}}, {"surface_mm", {}}};
  while (std::getline(p, line)) {
    if (line.empty() || line[0] == '#' || line[0] == 'y') continue;
    const auto comma = line.find(',');
    if (comma == std::string::npos) continue;
    const double y = std::strtod(line.c_str(), nullptr);
    const double z = std::strtod(line.c_str() + comma + 1, nullptr);
    if (!std::isfinite(y) || !std::isfinite(z)) continue;
    pr.columns[0].values.push_back(y);
    pr.columns[1].values.push_back(z);
  }
  if (pr.rows() >= 2) out.profile.push_back(std::move(pr));
  return out;
}

std::map<std::string, const Feature*> by_name(const FeatureSet& f) {
  std::map<std::string, const Feature*> m;
  for (const Feature& x : f) m[x.name] = &x;
  return m;
}

}  // namespace furrow::diagnosis
