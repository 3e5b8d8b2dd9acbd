// The virtual rolling test on 65Mn (kind: rolling; study §3): one clay sphere released at
// rest on a 65Mn incline (scenarios/mesh_generators.h make_ramp, one closed mesh body) rolls
// onto the flat and stops; its horizontal distance on the flat is the result
// (`rolling_distance_mm` in summary.json). Outputs in the run directory: trajectory.csv
// (t, x, z, speed, ω, normal force, …), path.svg/.png (height and speed against distance),
// series.csv, run.h5 and particles/ (RunRecorder), summary.json, config.yaml.
#pragma once

#include "scenarios/rolling_config.h"

#include <filesystem>
#include <optional>
#include <string>

namespace furrow::scenarios {

/// The study's energy balance (§3): m g H = μ_r m g (S₁ cos θ + S₂), i.e. the distance on the
/// flat S₂ = H/μ_r − S₁ cos θ, m. H (m) the drop of the ball, S₁ (m) its path on the incline,
/// θ (rad) the incline angle. Exact for the constant-torque (EDEM type A) rolling model of a
/// sphere rolling without slip when nothing else dissipates energy.
double rolling_energy_distance(double drop, double incline_path, double theta, double mu_r);

/// Fraction of its kinetic energy a sphere rolling without slip keeps when it runs from an
/// incline of angle θ (rad) onto the flat: its angular momentum about the new contact point
/// is conserved through the impact (every impulse acts there), so v' = v (cos θ + 2/5)/(7/5)
/// and the ratio is ((cos θ + 2/5)/(7/5))², 1. Whatever the restitution: any bounce decays
/// on the flat, and the normal energy goes with it.
double kink_energy_ratio(double theta);

/// The energy balance with the kink loss: S₂ = [(H − μ_r S₁ cos θ) k] / μ_r, m, where k is
/// the kinetic-energy ratio through the kink. k = kink_energy_ratio(θ) without rolling
/// resistance during the impact; with the constant-torque model the impact's normal
/// impulse J = j m v sin θ also brings a rolling torque impulse μ_r R J, so the speed ratio is
/// (cos θ + 2/5 − μ_r j sin θ)/(7/5). j = 1 + e for one impact that ends in rolling contact;
/// j = 1 when the ball bounces until the bounces decay (flights carry no torque). j = 0 gives
/// kink_energy_ratio.
double rolling_distance_with_kink(double drop, double incline_path, double theta, double mu_r,
                                  double impulse_factor = 0.0);

/// Past the kink the ball rolls on the flat with constant deceleration μ_r g/(7/5): from speed
/// v it rolls a further 0.7 v²/(μ_r g), m (v in m/s, g in m/s²).
double flat_roll_distance(double speed, double mu_r, double g);

/// Distance past the foot (m, in units of the ball radius) where the summary samples the
/// ball's speed on the flat, well after the kink transient.
inline constexpr double kFlatProbeRadii = 10.0;

struct RollingSummary {
  /// "rest_on_flat" | "rest_on_incline" (never reached the flat: distance 0) |
  /// "left_flat" (rolled off the end or a side: no distance) | "time_limit" (still moving).
  std::string status;
  std::optional<double> distance;   ///< m, horizontal distance on the flat at rest
  double final_x = 0.0;             ///< m, the ball centre's x at the end (foot of incline 0)
  double time = 0.0;                ///< s, simulated (to rest, or to the stop)
  double max_speed = 0.0;           ///< m/s
  double speed_at_foot = 0.0;       ///< m/s, when the centre passed x = 0 (0 if never)
  double probe_x = 0.0;             ///< m, where it passed kFlatProbeRadii·R on the flat
  double probe_speed = 0.0;         ///< m/s, its speed there (0 if never)
  double drop = 0.0;                ///< m, height of the release contact point above the flat
  double incline_path = 0.0;        ///< m, S₁: release contact point to the foot, along the slope
  double theta = 0.0;               ///< rad, incline angle
  double mu_r = 0.0;                ///< ball–rig rolling friction, 1
  double analytic_distance = 0.0;   ///< m, rolling_energy_distance at these values
  double analytic_with_kink = 0.0;  ///< m, rolling_distance_with_kink
  double dt = 0.0;                  ///< s
  double wall_seconds = 0.0;        ///< s
  std::string json;                 ///< summary.json's text
  [[nodiscard]] std::string to_text() const;
};

/// Runs the test, writing outputs into out_dir; a progress line unless quiet.
RollingSummary run_rolling(const RollingConfig& cfg, const std::filesystem::path& out_dir,
                           bool quiet);

}  // namespace furrow::scenarios
