#include "diagnosis/features.h"

#include "doe/data_table.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <numeric>
#include <set>
#include <sstream>

namespace furrow::diagnosis {

// Windows and batches are summarised by the median, not the mean, because coarse DEM forces
// (and field force logs) carry rare spikes of many times the typical value — in the harness'
// runs the soil pressed against the bin's end wall (docs/diagnosis.md, the eighth look); in a
// field, stones and stick–slip — that would swamp a mean and its error.
double median_of(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const std::size_t h = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(h), v.end());
  const double hi = v[h];
  if (v.size() % 2 == 1) return hi;
  return 0.5 * (hi + *std::max_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(h)));
}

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
    if (s.entry_mm > 0.0)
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
  std::vector<FeatureSet> all;
  all.reserve(recs.size());
  for (const io::Recording& r : recs) all.push_back(recording_features(r, s));
  return combine_features(all);
}

namespace {

// The repeats' typical own (batch-means) error², the median over them. Not the mean: one
// pass whose batches hold a jam — the hard-pan case's uphill_3, where soil pressed against
// the bin's end wall drove the draft up to 229 kN by the region's end — has a batch error
// of tens of kN, and its mean with five passes of ~30 N set every pass's floor (uphill draft
// ± 1,800–3,000 N, the channel blind). Its median stays the others'. With two repeats the
// median is the mean; with more, for clean passes (error² ~ χ²₆/6) it is ~0.89 of the mean,
// so where the floor binds the error is ~6 % below the mean's: accepted for the robustness.
double typical_se2(const std::vector<const Feature*>& g) {
  std::vector<double> v;
  v.reserve(g.size());
  for (const Feature* f : g) v.push_back(f->se * f->se);
  return median_of(v);
}

}  // namespace

FeatureSet combine_features(const std::vector<FeatureSet>& all) {
  // name → the values of each repeat and their batch-means errors
  std::map<std::string, std::vector<const Feature*>> groups;
  std::vector<std::string> order;
  for (const FeatureSet& fs_ : all)
    for (const Feature& f : fs_) {
      auto& g = groups[f.name];
      if (g.empty()) order.push_back(f.name);
      g.push_back(&f);
    }
  // Per channel and kind of feature: the between-repeat variance over the repeats' median
  // squared batch-means error (typical_se2), pooled over those features with repeats (both
  // conditions). Kinds, not the whole channel: a fluctuation or an entry transient scatters between
  // beds in its own way, and pooled over the whole channel one kind's ratio set every other kind's
  // error.
  std::map<std::string, std::pair<double, int>> ratio;  // pool → (Σ ratio × dof, Σ dof)
  auto pool = [](const Feature& f) {
    const bool window = f.segment.size() > 1 && f.segment[0] == 'w' &&
                        std::isdigit(static_cast<unsigned char>(f.segment[1]));
    return f.channel + "/" + (window ? std::string("window") : f.segment);
  };
  for (const auto& [name, g] : groups) {
    if (g.size() < 2) continue;
    double m = 0.0;
    for (const Feature* f : g) m += f->value;
    const double count = static_cast<double>(g.size());
    m /= count;
    const double se2 = typical_se2(g);
    double var = 0.0;
    for (const Feature* f : g) var += (f->value - m) * (f->value - m);
    var /= count - 1.0;
    auto& [sum, dof] = ratio[pool(*g.front())];
    sum += var / se2 * static_cast<double>(g.size() - 1);
    dof += static_cast<int>(g.size() - 1);
  }
  FeatureSet out;
  for (const std::string& name : order) {
    const auto& g = groups[name];
    Feature f = *g.front();
    const double n = static_cast<double>(g.size());
    double m = 0.0;
    for (const Feature* q : g) m += q->value;
    f.value = m / n;
    const double se2 = typical_se2(g);
    double scale = 1.0;
    if (auto it = ratio.find(pool(f)); it != ratio.end() && it->second.second > 0)
      scale = std::max(1.0, it->second.first / it->second.second);
    f.se = std::sqrt(se2 * scale / n);
    f.spread = std::sqrt(se2 * scale);
    f.repeats = static_cast<int>(g.size());
    out.push_back(std::move(f));
  }
  return out;
}

void pool_bed_noise(FeatureSet& recorded, FeatureSet& simulated) {
  std::map<std::string, Feature*> sim;
  for (Feature& f : simulated) sim[f.name] = &f;
  for (Feature& r : recorded) {
    const auto it = sim.find(r.name);
    if (it == sim.end()) continue;
    Feature& s = *it->second;
    const double R = r.repeats, S = s.repeats;
    if (r.repeats >= 2 && s.repeats >= 2) {
      const double v =
          ((R - 1.0) * r.spread * r.spread + (S - 1.0) * s.spread * s.spread) / (R + S - 2.0);
      r.spread = s.spread = std::sqrt(v);
      r.se = std::sqrt(v / R);
      s.se = std::sqrt(v / S);
    } else if (r.repeats == 1) {
      r.se = std::max(r.se, s.spread);
      r.spread = std::max(r.spread, s.spread);
    }
  }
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

  // series.csv through the DOE table reader (header row, numeric columns; a cell that is not
  // a number is an error naming the file, line and column).
  const doe::DataTable t = doe::read_data_table((run_dir / "series.csv").string());
  const auto& time = t.numeric("time_s");
  const auto& tip_x = t.numeric("tip_x_m");
  const auto& depth = t.numeric("depth_m");
  const auto& draft = t.numeric("draft_N");
  const auto& vertical = t.numeric("vertical_N");
  const auto& spring = t.numeric("spring_compression_m");
  const auto& vx = t.numeric("opener_vx_m/s");
  if (t.rows() < 2)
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
  double next = std::ceil(tip_x.front() * 1e3 / spacing_mm) * spacing_mm;
  for (std::size_t k = 0; k < t.rows(); ++k) {
    const double xm = tip_x[k] * 1e3;
    while (xm >= next - 1e-9) {
      const double vals[] = {next,        time[k],         depth[k] * 1e3, draft[k],
                             vertical[k], spring[k] * 1e3, vx[k] * 3.6};
      for (std::size_t j = 0; j < 7; ++j) r.columns[j].values.push_back(vals[j]);
      next += spacing_mm;
    }
  }
  io::validate_recording(r);

  std::ifstream p(run_dir / "profile.csv");
  std::string line;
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
