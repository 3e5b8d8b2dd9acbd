#include "scenarios/direct_shear_run.h"

#include "scenarios/lab_bed.h"

#include "dem/mesh_body.h"
#include "furrow_version.h"
#include "io/plot_files.h"
#include "scenarios/material_set.h"
#include "scenarios/mesh_generators.h"
#include "scenarios/progress.h"
#include "scenarios/run_recorder.h"
#include "scenarios/settle_scene.h"

#include <omp.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <memory>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace furrow::scenarios {

namespace fs = std::filesystem;

namespace {

constexpr double kMm = 1e-3;
constexpr double kKpa = 1e3;
constexpr double kGravity = 9.81;  // m/s², the lab's

std::string model_name(bool bonds, bool jkr) {
  if (bonds && jkr) return "bonds+jkr";
  if (bonds) return "bonds";
  if (jkr) return "jkr";
  return "none";
}

// Mean particle–particle overlap over the smaller radius, over all touching pairs (a cell
// list would be faster; this runs once, on a few thousand particles).
double mean_relative_overlap(const dem::ParticleState& s) {
  double sum = 0.0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < s.size(); ++i)
    for (std::size_t j = i + 1; j < s.size(); ++j) {
      const double gap = (s.position[i] - s.position[j]).norm() - s.radius[i] - s.radius[j];
      if (gap < 0.0) {
        sum += -gap / std::min(s.radius[i], s.radius[j]);
        ++n;
      }
    }
  return n ? sum / static_cast<double>(n) : 0.0;
}

void write_curve_csv(const fs::path& path, const std::vector<ShearSample>& curve,
                     const std::vector<double>& smoothed_kpa) {
  std::ofstream f(path);
  if (!f) throw std::runtime_error("cannot write " + path.string());
  f << "time_s,displacement_mm,shear_force_n,upper_force_n,lid_force_n,lower_force_n,"
       "shear_stress_kpa,shear_stress_smoothed_kpa,shear_stress_corrected_kpa,normal_stress_kpa,"
       "lid_height_mm,dilation_mm,bonds_intact\n";
  f.precision(8);
  for (std::size_t i = 0; i < curve.size(); ++i) {
    const ShearSample& c = curve[i];
    f << c.time << ',' << c.displacement / kMm << ',' << c.shear_force << ',' << c.upper_force
      << ',' << c.lid_force << ',' << c.lower_force << ',' << c.shear_stress / kKpa << ','
      << smoothed_kpa[i] << ',' << c.shear_stress_corrected / kKpa << ',' << c.normal_stress / kKpa
      << ',' << c.lid_height / kMm << ',' << c.dilation / kMm << ',' << c.bonds_intact << '\n';
  }
}

}  // namespace

std::vector<double> moving_average(const std::vector<double>& x, const std::vector<double>& y,
                                   double window) {
  if (x.size() != y.size())
    throw std::invalid_argument("moving_average: " + std::to_string(x.size()) + " abscissae for " +
                                std::to_string(y.size()) + " values");
  if (!(window >= 0.0)) throw std::invalid_argument("moving_average: window must be >= 0");
  std::vector<double> out(y.size());
  // Two pointers over the sorted abscissa: each output averages the samples within ±w/2.
  std::size_t lo = 0, hi = 0;
  double sum = 0.0;
  for (std::size_t i = 0; i < y.size(); ++i) {
    // A relative slack so that a uniform grid gets symmetric windows despite rounding.
    const double h = 0.5 * window, eps = 1e-9 * (std::abs(x[i]) + h);
    while (hi < y.size() && x[hi] <= x[i] + h + eps) sum += y[hi++];
    while (x[lo] < x[i] - h - eps) sum -= y[lo++];
    out[i] = sum / static_cast<double>(hi - lo);
  }
  return out;
}

ShearPeak find_shear_peak(const std::vector<double>& displacement,
                          const std::vector<double>& stress, double window, double drop) {
  if (displacement.empty() || displacement.size() != stress.size())
    throw std::invalid_argument("find_shear_peak: need equally long, non-empty curves (got " +
                                std::to_string(displacement.size()) + " and " +
                                std::to_string(stress.size()) + " samples)");
  for (std::size_t i = 0; i < displacement.size(); ++i)
    if (!std::isfinite(displacement[i]) || !std::isfinite(stress[i]) ||
        (i > 0 && displacement[i] < displacement[i - 1]))
      throw std::invalid_argument(
          "find_shear_peak: displacement must be finite and non-decreasing, stress finite "
          "(sample " +
          std::to_string(i) + ")");
  if (!(drop >= 0.0 && drop < 1.0))
    throw std::invalid_argument("find_shear_peak: drop must be in [0, 1)");
  const std::vector<double> s = moving_average(displacement, stress, window);
  ShearPeak p;
  p.index = static_cast<std::size_t>(std::max_element(s.begin(), s.end()) - s.begin());
  p.value = s[p.index];
  p.displacement = displacement[p.index];
  const double floor = p.value - drop * std::abs(p.value);
  p.past_peak = std::any_of(s.begin() + static_cast<std::ptrdiff_t>(p.index), s.end(),
                            [&](double v) { return v < floor; });
  return p;
}

std::string DirectShearSummary::to_text() const {
  std::ostringstream os;
  os.precision(4);
  os << "direct_shear (" << model << "): " << particles << " particles (scale " << particle_scale
     << ", " << particles_across_min << "–" << particles_across_max << " across the "
     << box_side / kMm << " mm box), G " << shear_modulus << " Pa, dt " << dt << " s\n"
     << "  consolidated to " << normal_stress_target / kKpa << " kPa in " << consolidation_time
     << " s: sample " << sample_height / kMm << " mm, solid fraction " << solid_fraction
     << ", mean overlap " << mean_overlap * 100 << " % (max " << max_overlap * 100 << " %)\n"
     << "  sheared at " << shear_speed / kMm << " mm/s (inertial number " << inertial_number
     << "): peak " << peak_shear_stress / kKpa << " kPa at " << peak_displacement / kMm << " mm"
     << (past_peak ? "" : " (no softening after it)") << ", corrected area "
     << peak_shear_stress_corrected / kKpa << " kPa, tau/sigma " << stress_ratio_at_peak << "\n"
     << "  normal stress during shearing " << normal_stress_mean / kKpa << " kPa (max deviation "
     << normal_stress_max_deviation * 100 << " %, band " << band * 100 << " %), dilation "
     << dilation_final / kMm << " mm, lid share at peak " << lid_share_at_peak * 100 << " %\n";
  if (bonds_formed > 0)
    os << "  bonds: " << bonds_formed << " formed, " << bonds_broken << " broken\n";
  os << "  wall time " << format_duration(wall_seconds) << "\n";
  return os.str();
}

DirectShearSummary run_direct_shear(const DirectShearConfig& cfg, const fs::path& out_dir,
                                    bool quiet) {
  Progress wall_clock(1.0, true);
  const LabSoilSpec& soil = cfg.soil;
  const double L = cfg.inner_side, H = cfg.lower_depth, U = cfg.upper_height,
               t = cfg.wall_thickness;
  const double rmax = soil.max_radius(), rmin = soil.min_radius();

  // --- the scene: loose fill in the aligned halves, the lid (the domain's top plane) raised
  const double v_mean = mean_particle_volume(soil.size_classes, soil.particle_scale);
  const auto count = static_cast<std::int64_t>(
      std::ceil(cfg.area() * cfg.sample_height * cfg.solid_fraction / v_mean));
  SettleConfig sc = lab_settle_base(soil, cfg.source_path);
  const double margin = t + 2.0 * rmax;
  sc.domain_min = {-0.5 * L - margin, -0.5 * L - margin, -H - margin};
  sc.domain_max = {0.5 * L + cfg.shear_displacement + margin, 0.5 * L + margin, U};
  sc.plane_walls = true;
  sc.open_top = false;  // the top plane is the lid
  sc.walls_material = cfg.box_material;
  sc.count = count;
  const double gap = 1e-3 * rmin;  // keeps the inserted spheres off the walls
  sc.insert_min = {-0.5 * L + gap, -0.5 * L + gap, -H + gap};
  sc.insert_max = {0.5 * L - gap, 0.5 * L - gap, U - gap};
  sc.gravity = {0.0, 0.0, -kGravity};
  if (soil.bonds) {
    sc.bonds = *soil.bonds;
    sc.bonds->form_at = 1e9;  // s, never reached: this procedure calls form_bonds()
  }
  const dem::MaterialTable table =
      make_material_table(soil.material_set, soil.contact.epsd_viscous_damping);
  const auto box_material = table.index_of(cfg.box_material);
  auto half = [&](const char* name, ShearBoxHalf which, double height) {
    dem::MeshBodySettings m;
    m.name = name;
    m.mesh = std::make_shared<const dem::TriangleMesh>(
        make_shear_box_half(ShearBoxSettings{L, height, t}, which));
    m.material = box_material;
    m.two_sided = false;  // closed solids: only the faces toward the sample act
    return m;
  };
  std::vector<dem::MeshBodySettings> rig;
  rig.push_back(half("upper_half", ShearBoxHalf::upper, U));
  rig.push_back(half("lower_half", ShearBoxHalf::lower, H));
  constexpr std::size_t kUpper = 0, kLower = 1;
  if (!quiet)
    std::fprintf(
        stderr, "direct_shear: %lld particles into a %.0f mm box (%s)\n",
        static_cast<long long>(count), L / kMm,
        model_name(soil.bonds.has_value(), soil.contact.normal_model == dem::NormalModel::kJkr)
            .c_str());
  // The fill settles cohesionless and unbonded (so that it packs, as the furrow bin does);
  // the test's own model (JKR or not, bond settings) acts from consolidation on, in a second
  // solver started from the settled particles. Same seed and count: the same particles, so
  // the second scene's time step is that of this one.
  SettleConfig fill_cfg = sc;
  fill_cfg.normal_model = dem::NormalModel::kHertz;
  fill_cfg.bonds.reset();
  auto build = [&](const SettleConfig& c) {
    try {
      return build_settle_scene(c, rig);
    } catch (const ConfigError& e) {
      throw ConfigError(cfg.source_path + ": sample: the loose fill does not fit the box (" +
                            e.what() +
                            "); lower sample.height_mm or sample.solid_fraction, or raise "
                            "shear_box.upper_height_mm",
                        cfg.source_path, 0, 0, "sample.height_mm");
    }
  };
  SettleScene fill = build(fill_cfg);
  const SettleScene scene = build(sc);
  std::size_t lid = 0;
  for (std::size_t w = 0; w < scene.wall_names.size(); ++w)
    if (scene.wall_names[w] == "zmax") lid = w;

  // --- 1: settle under gravity, lid raised
  {
    Progress progress(cfg.settle_time, quiet);
    run_solver_until(fill.solver, cfg.settle_time, &progress);
    progress.finish();
  }
  // Times in the outputs count from the start of consolidation.
  dem::Solver solver(scene.solver.settings(), scene.solver.materials(), fill.solver.state());
  const double dt = solver.settings().dt;
  RecorderSettings rs;
  rs.directory = out_dir;
  rs.resolved_yaml = cfg.resolved_yaml;
  rs.seed = soil.seed;
  rs.snapshot_interval = cfg.output.snapshot_interval;
  rs.series_interval = cfg.output.series_interval;
  rs.hdf5 = cfg.output.hdf5;
  rs.vtk = cfg.output.vtk;
  rs.csv = cfg.output.csv;
  rs.wall_names = scene.wall_names;
  rs.meshes = {{"upper_half", false}, {"lower_half", false}};
  rs.bonds = solver.bonds() != nullptr;
  rs.extra_columns = {{"phase", "1"},  // 1 consolidation, 2 shearing
                      {"lid_height_m", "m"},
                      {"normal_stress_pa", "Pa"},
                      {"shear_displacement_m", "m"},
                      {"shear_force_n", "N"}};
  RunRecorder recorder(rs);

  ServoLid servo(cfg.servo);
  bool servo_on = false;
  double phase = 0.0, displacement = 0.0;
  auto lid_height = [&] { return solver.settings().walls[lid].point.z(); };
  auto shear_force = [&] {
    return solver.mesh_wrench(kUpper).force.x() + solver.wall_force(lid).x();
  };
  auto record = [&] {
    const std::array<double, 5> extra{phase, lid_height(), solver.wall_force(lid).z() / cfg.area(),
                                      displacement, shear_force()};
    recorder.record(solver, extra);
  };
  auto advance = [&] {
    solver.step();
    if (servo_on) {
      const double v = servo.update(solver.wall_force(lid).z(), dt);
      solver.set_wall_motion(lid, solver.settings().walls[lid].point, dem::Vec3(0, 0, -v));
    }
    record();
  };

  DirectShearSummary sum;
  sum.model =
      model_name(soil.bonds.has_value(), soil.contact.normal_model == dem::NormalModel::kJkr);
  sum.particles = solver.state().size();
  sum.particle_scale = soil.particle_scale;
  sum.shear_modulus =
      soil.material_set.materials
          .at(static_cast<std::size_t>(soil.material_set.index_of(soil.particle_material)))
          .shear_modulus;
  sum.dt = dt;
  sum.box_side = L;
  sum.particles_across_min = L / (2.0 * rmax);
  sum.particles_across_max = L / (2.0 * rmin);
  sum.normal_stress_target = cfg.normal_stress;
  sum.band = cfg.band;
  sum.shear_speed = cfg.shear_speed;

  // --- 2: consolidate: the lid is set down on the settled sample (just above its highest
  // particle, as one places the loading cap), then the servo lowers it until the stress
  // holds within the band.
  phase = 1.0;
  double fill_top = -H;  // m, highest particle top of the settled fill
  {
    const auto& s = solver.state();
    for (std::size_t i = 0; i < s.size(); ++i)
      fill_top = std::max(fill_top, s.position[i].z() + s.radius[i]);
    if (fill_top + 0.5 * rmin < lid_height())
      solver.set_wall_motion(lid, dem::Vec3(0, 0, fill_top + 0.5 * rmin), dem::Vec3::Zero());
  }
  record();
  servo_on = true;
  std::vector<double> cons_t, cons_sigma, cons_lid;
  const double t_cons = solver.time();
  ShearSample rest;  // the last interval of consolidation: the sample at rest under the lid
  double in_band_since = -1.0;
  std::uint64_t every = std::max<std::uint64_t>(
      1, static_cast<std::uint64_t>(std::llround(cfg.output.series_interval / dt)));
  {
    Progress progress(cfg.max_consolidation, quiet);
    // The band is judged on means over output intervals (as during shearing): single-step
    // forces carry the contact noise of the few particles touching the lid.
    double force_sum = 0.0, shear_sum = 0.0;
    std::uint64_t force_n = 0;
    for (;;) {
      advance();
      const double now = solver.time();
      force_sum += solver.wall_force(lid).z();
      shear_sum += shear_force();
      if (++force_n == every) {
        const double sigma = force_sum / static_cast<double>(force_n) / cfg.area();
        rest.time = now;
        rest.normal_stress = sigma;
        rest.shear_force = shear_sum / static_cast<double>(force_n);
        force_sum = 0.0;
        shear_sum = 0.0;
        force_n = 0;
        if (std::abs(sigma - cfg.normal_stress) <= cfg.band * cfg.normal_stress) {
          if (in_band_since < 0) in_band_since = now;
        } else {
          in_band_since = -1.0;
        }
        cons_t.push_back(now - t_cons);
        cons_sigma.push_back(sigma / kKpa);
        cons_lid.push_back(lid_height() / kMm);
      }
      progress.update(now - t_cons, solver.step_count());
      if (in_band_since >= 0 && now - in_band_since >= cfg.hold_time) break;
      if (now - t_cons > cfg.max_consolidation)
        throw ConfigError(cfg.source_path + ": consolidation.max_s: the servo did not hold " +
                              format_number(cfg.normal_stress / kKpa) + " kPa within ±" +
                              format_number(cfg.band * 100) + " % for " +
                              format_number(cfg.hold_time) + " s within " +
                              format_number(cfg.max_consolidation) + " s (normal stress now " +
                              format_number(cons_sigma.empty() ? 0.0 : cons_sigma.back()) +
                              " kPa); raise consolidation.max_s or servo_gain_mps",
                          cfg.source_path, 0, 0, "consolidation.max_s");
    }
    progress.finish();
  }
  sum.consolidation_time = solver.time() - t_cons;
  sum.settled_height = fill_top + H;
  sum.sample_height = lid_height() + H;
  {
    double solids = 0.0;
    for (double r : solver.state().radius) solids += 4.0 / 3.0 * std::numbers::pi * r * r * r;
    sum.solid_fraction = solids / (cfg.area() * sum.sample_height);
  }
  sum.mean_overlap = mean_relative_overlap(solver.state());
  sum.max_overlap = solver.max_relative_overlap();
  {
    const double rho = table.material(table.index_of(soil.particle_material)).density;
    sum.inertial_number = 0.1 * cfg.shear_speed * std::sqrt(rho / cfg.normal_stress);
  }

  // --- 3: bonds form now, in the consolidated sample (the bond forces start from zero)
  if (solver.bonds() != nullptr) sum.bonds_formed = solver.form_bonds();

  // --- 4: shear: the lower half moves along +x; upper half and lid are held horizontally
  phase = 2.0;
  const double t_shear = solver.time();
  const double lid0 = lid_height();
  // The curve starts at rest: displacement 0, the forces of the last consolidation interval.
  rest.shear_stress = rest.shear_stress_corrected = rest.shear_force / cfg.area();
  rest.lid_height = lid0;
  rest.bonds_intact = solver.bonds() ? solver.bonds()->intact_count() : 0;
  sum.curve.push_back(rest);
  solver.set_mesh_state(kLower, solver.meshes().pose(kLower),
                        dem::Twist{dem::Vec3(cfg.shear_speed, 0, 0), dem::Vec3::Zero()});
  const auto shear_steps =
      static_cast<std::uint64_t>(std::ceil(cfg.shear_displacement / cfg.shear_speed / dt - 1e-9));
  {
    Progress progress(static_cast<double>(shear_steps) * dt, quiet);
    std::array<double, 7> acc{};  // sums over one sample: d, upper, lid, lower, Fz, lid z, t
    std::uint64_t n = 0;
    for (std::uint64_t k = 0; k < shear_steps; ++k) {
      displacement = cfg.shear_speed * (solver.time() + dt - t_shear);
      advance();
      acc[0] += displacement;
      acc[1] += solver.mesh_wrench(kUpper).force.x();
      acc[2] += solver.wall_force(lid).x();
      acc[3] += solver.mesh_wrench(kLower).force.x();
      acc[4] += solver.wall_force(lid).z();
      acc[5] += lid_height();
      acc[6] += solver.time();
      if (++n == every || k + 1 == shear_steps) {
        const double inv = 1.0 / static_cast<double>(n);
        ShearSample c;
        c.time = acc[6] * inv;
        c.displacement = acc[0] * inv;
        c.upper_force = acc[1] * inv;
        c.lid_force = acc[2] * inv;
        c.lower_force = acc[3] * inv;
        c.shear_force = c.upper_force + c.lid_force;
        c.shear_stress = c.shear_force / cfg.area();
        c.shear_stress_corrected = c.shear_force / (L * (L - c.displacement));
        c.normal_stress = acc[4] * inv / cfg.area();
        c.lid_height = acc[5] * inv;
        c.dilation = c.lid_height - lid0;
        c.bonds_intact = solver.bonds() ? solver.bonds()->intact_count() : 0;
        sum.curve.push_back(c);
        acc.fill(0.0);
        n = 0;
      }
      progress.update(solver.time() - t_shear, solver.step_count());
    }
    progress.finish();
  }
  sum.wall_seconds = wall_clock.elapsed();

  // --- the curve and its peak
  std::vector<double> d_mm, tau_kpa, tauc_kpa;
  for (const ShearSample& c : sum.curve) {
    d_mm.push_back(c.displacement / kMm);
    tau_kpa.push_back(c.shear_stress / kKpa);
    tauc_kpa.push_back(c.shear_stress_corrected / kKpa);
  }
  const double window_mm = cfg.smoothing / kMm;
  const ShearPeak peak = find_shear_peak(d_mm, tau_kpa, window_mm);
  const ShearPeak peak_c = find_shear_peak(d_mm, tauc_kpa, window_mm);
  const std::vector<double> smooth = moving_average(d_mm, tau_kpa, window_mm);
  sum.peak_shear_stress = peak.value * kKpa;
  sum.peak_displacement = peak.displacement * kMm;
  sum.past_peak = peak.past_peak;
  sum.peak_shear_stress_corrected = peak_c.value * kKpa;
  sum.final_shear_stress = smooth.back() * kKpa;
  const ShearSample& at_peak = sum.curve[peak.index];
  sum.stress_ratio_at_peak = sum.peak_shear_stress / at_peak.normal_stress;
  sum.dilation_at_peak = at_peak.dilation;
  sum.dilation_final = sum.curve.back().dilation;
  sum.lid_share_at_peak = at_peak.shear_force != 0 ? at_peak.lid_force / at_peak.shear_force : 0;
  double sigma_sum = 0.0, fmax = 0.0, imbalance = 0.0;
  for (const ShearSample& c : sum.curve) {
    sigma_sum += c.normal_stress;
    sum.normal_stress_max_deviation =
        std::max(sum.normal_stress_max_deviation,
                 std::abs(c.normal_stress - cfg.normal_stress) / cfg.normal_stress);
    fmax = std::max(fmax, std::abs(c.shear_force));
    imbalance = std::max(imbalance, std::abs(c.lower_force + c.shear_force));
  }
  sum.normal_stress_mean = sigma_sum / static_cast<double>(sum.curve.size());
  sum.equilibrium_error = fmax > 0 ? imbalance / fmax : 0.0;
  if (const dem::BondSet* b = solver.bonds()) sum.bonds_broken = b->broken_count();

  // Particles that left the box: outside the union of the two cavities (a tolerance of
  // one smallest radius for the overlaps with the walls).
  {
    const double tol = rmin, dx = cfg.shear_displacement, top = lid_height();
    for (const dem::Vec3& x : solver.state().position)
      if (x.x() < -0.5 * L - tol || x.x() > 0.5 * L + dx + tol || std::abs(x.y()) > 0.5 * L + tol ||
          x.z() < -H - tol || x.z() > top + tol)
        ++sum.particles_lost;
  }

  // --- outputs
  nlohmann::json j;
  j["scenario"] = "direct_shear";
  j["furrowsim_version"] = std::string(kVersionText);
  j["model"] = sum.model;
  j["peak_shear_stress_kPa"] = sum.peak_shear_stress / kKpa;
  j["peak_shear_stress_corrected_area_kPa"] = sum.peak_shear_stress_corrected / kKpa;
  j["peak_displacement_mm"] = sum.peak_displacement / kMm;
  j["past_peak"] = sum.past_peak;
  j["final_shear_stress_kPa"] = sum.final_shear_stress / kKpa;
  j["shear_stress_at_rest_kPa"] = rest.shear_stress / kKpa;
  j["stress_ratio_at_peak"] = sum.stress_ratio_at_peak;
  j["smoothing_window_mm"] = window_mm;
  j["normal_stress_target_kPa"] = cfg.normal_stress / kKpa;
  j["normal_stress_mean_kPa"] = sum.normal_stress_mean / kKpa;
  j["normal_stress_max_deviation"] = sum.normal_stress_max_deviation;
  j["normal_stress_band"] = cfg.band;
  j["dilation_at_peak_mm"] = sum.dilation_at_peak / kMm;
  j["dilation_final_mm"] = sum.dilation_final / kMm;
  j["lid_share_at_peak"] = sum.lid_share_at_peak;
  j["equilibrium_error"] = sum.equilibrium_error;
  j["shear_speed_mm_s"] = cfg.shear_speed / kMm;
  j["shear_displacement_mm"] = cfg.shear_displacement / kMm;
  j["inertial_number"] = sum.inertial_number;
  j["box_side_mm"] = L / kMm;
  j["particles_across_box"] = {{"largest", sum.particles_across_min},
                               {"smallest", sum.particles_across_max}};
  j["consolidation_time_s"] = sum.consolidation_time;
  j["settled_height_mm"] = sum.settled_height / kMm;
  j["sample_height_mm"] = sum.sample_height / kMm;
  j["solid_fraction"] = sum.solid_fraction;
  j["mean_overlap"] = sum.mean_overlap;
  j["max_overlap"] = sum.max_overlap;
  j["particles"] = sum.particles;
  j["particles_lost"] = sum.particles_lost;
  j["particle_scale"] = sum.particle_scale;
  j["shear_modulus_pa"] = sum.shear_modulus;
  j["dt_s"] = dt;
  j["wall_time_s"] = sum.wall_seconds;
  j["threads"] = omp_get_max_threads();
  j["bonds"] = {{"formed", sum.bonds_formed}, {"broken", sum.bonds_broken}};
  add_measurement(j, cfg.measured, sum.peak_shear_stress / kKpa);
  sum.json = j.dump(2);
  recorder.finish(solver, sum.json);

  write_curve_csv(out_dir / "shear_curve.csv", sum.curve, smooth);
  {
    io::SvgPlot p;
    p.title = "Direct shear (" + sum.model + "), " + format_number(cfg.normal_stress / kKpa) +
              " kPa, " + format_number(cfg.shear_speed / kMm) + " mm/s";
    p.x_label = "shear displacement (mm)";
    p.x = d_mm;
    io::SvgPanel tau{"shear stress (kPa)", {}};
    tau.series.push_back({"nominal area", tau_kpa, "#9ecae1"});
    tau.series.push_back({"corrected area", tauc_kpa, "#fdae6b"});
    tau.series.push_back({"nominal, smoothed", smooth, "#08519c"});
    if (cfg.measured) tau.reference_lines.push_back(cfg.measured->value);
    std::vector<double> sigma, dil;
    for (const ShearSample& c : sum.curve) {
      sigma.push_back(c.normal_stress / kKpa);
      dil.push_back(c.dilation / kMm);
    }
    io::SvgPanel sig{"normal stress (kPa)", {}};
    sig.series.push_back({"lid", sigma, "#d62728"});
    sig.bands.push_back({cfg.normal_stress * (1 - cfg.band) / kKpa,
                         cfg.normal_stress * (1 + cfg.band) / kKpa, "#2ca02c", "servo band"});
    io::SvgPanel dl{"dilation (mm)", {}};
    dl.series.push_back({"lid rise", dil, "#2ca02c"});
    p.panels = {tau, sig, dl};
    io::write_plot(p, out_dir / "shear_curve");
  }
  if (!cons_t.empty()) {
    io::SvgPlot p;
    p.title = "Consolidation under the servo lid";
    p.x_label = "time since consolidation start (s)";
    p.x = cons_t;
    io::SvgPanel sig{"normal stress (kPa)", {}};
    sig.series.push_back({"lid (interval means)", cons_sigma, "#d62728"});
    sig.bands.push_back({cfg.normal_stress * (1 - cfg.band) / kKpa,
                         cfg.normal_stress * (1 + cfg.band) / kKpa, "#2ca02c", "servo band"});
    io::SvgPanel lh{"lid height (mm)", {}};
    lh.series.push_back({"above the shear plane", cons_lid, "#1f77b4"});
    p.panels = {sig, lh};
    io::write_plot(p, out_dir / "consolidation");
  }
  return sum;
}

}  // namespace furrow::scenarios
