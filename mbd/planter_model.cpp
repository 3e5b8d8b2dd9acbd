#include "mbd/planter_model.h"

#include "mbd/model_error.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <string>

namespace furrow::mbd {

namespace {

constexpr double kMm = 1e3;                        // m → mm, for messages in file units
constexpr double kDeg = 180.0 / std::numbers::pi;  // rad → deg
constexpr double kLoopTolerance = 1e-6;            // m; pins are given to µm at best

std::string num(double x) {
  std::ostringstream s;
  s.precision(6);
  s << x;
  return s.str();
}

std::string mm3(const Eigen::Vector3d& v) {
  // Appended piecewise: GCC 12 -O3 gives a false -Wrestrict on "[" + std::string&&.
  std::string s = "[";
  s += num(v.x() * kMm);
  s += ", ";
  s += num(v.y() * kMm);
  s += ", ";
  s += num(v.z() * kMm);
  s += "]";
  return s;
}

[[noreturn]] void fail(const std::string& key, const std::string& problem, const std::string& got,
                       const std::string& expected) {
  throw ModelError(key, problem, got, expected);
}

void check_mass(const RigidMass& m, const std::string& section) {
  if (!(m.mass > 0.0) || !std::isfinite(m.mass))
    fail(section + ".mass_kg", "mass must be positive", num(m.mass), "a number > 0 (kg)");
  if (!m.inertia.allFinite() || (m.inertia - m.inertia.transpose()).norm() > 1e-12)
    fail(section + ".inertia_kgm2", "inertia must be a finite symmetric tensor", "non-symmetric",
         "principal moments or a symmetric 3x3");
  const Eigen::Vector3d eig =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(m.inertia).eigenvalues();
  if (!(eig.minCoeff() > 0.0))
    fail(section + ".inertia_kgm2", "inertia must be positive definite",
         "smallest principal moment " + num(eig.minCoeff()), "all principal moments > 0 (kg·m²)");
}

void check_in_plane(const Eigen::Vector3d& p, const std::string& key) {
  if (std::abs(p.y()) > kLoopTolerance)
    fail(key, "point is off the linkage plane (y must be 0)", mm3(p), "[x, 0, z] (mm)");
}

Eigen::Vector3d link_direction(double phi) { return {-std::cos(phi), 0.0, -std::sin(phi)}; }

}  // namespace

double spring_attachment_distance(const PlanterModel& m, double phi) {
  const Eigen::Vector3d s =
      m.lower_frame_pin + m.lower_link.length * link_direction(phi) + m.spring.shank_point;
  return (s - m.spring.frame_point).norm();
}

RigidMass opener_body_mass(const PlanterModel& m) { return combine(m.shank, m.opener); }

double total_mass(const PlanterModel& m) {
  return m.frame.mass + m.upper_link.mass + m.lower_link.mass + m.shank.mass + m.opener.mass;
}

void validate_planter_model(const PlanterModel& m) {
  check_mass(m.frame, "frame");
  check_mass(m.shank, "shank");
  check_mass(m.opener, "opener");
  for (const auto& [link, name] :
       {std::pair{&m.upper_link, "upper_link"}, std::pair{&m.lower_link, "lower_link"}}) {
    if (!(link->mass > 0.0) || !std::isfinite(link->mass))
      fail(std::string(name) + ".mass_kg", "mass must be positive", num(link->mass),
           "a number > 0 (kg)");
    if (!(link->length > 0.0) || !std::isfinite(link->length))
      fail(std::string(name) + ".length_mm", "length must be positive", num(link->length * kMm),
           "a number > 0 (mm)");
  }
  check_in_plane(m.upper_frame_pin, "frame.upper_pin_mm");
  check_in_plane(m.lower_frame_pin, "frame.lower_pin_mm");
  check_in_plane(m.upper_shank_pin, "shank.upper_pin_mm");
  check_in_plane(m.spring.frame_point, "spring.frame_point_mm");
  check_in_plane(m.spring.shank_point, "spring.shank_point_mm");
  check_in_plane(m.tip, "opener.tip_mm");

  // Travel stops first: the loop and spring checks below sweep the travel.
  const double right = std::numbers::pi / 2;
  if (!(m.min_angle > -right && m.min_angle < right))
    fail("travel_stops.min_angle_deg", "stop outside the linkage's range", num(m.min_angle * kDeg),
         "an angle in (-90, 90) deg");
  if (!(m.max_angle > m.min_angle && m.max_angle < right))
    fail("travel_stops.max_angle_deg", "stops out of order", num(m.max_angle * kDeg),
         "an angle in (min_angle_deg = " + num(m.min_angle * kDeg) + ", 90) deg");
  if (!(m.initial_angle >= m.min_angle && m.initial_angle <= m.max_angle))
    fail("initial_angle_deg", "initial angle outside the travel stops", num(m.initial_angle * kDeg),
         "an angle in [" + num(m.min_angle * kDeg) + ", " + num(m.max_angle * kDeg) + "] deg");

  // Loop closure. Assembled at the initial angle with the shank parallel to the frame,
  // the upper link must reach from A to C; a parallelogram (equal links, C − D = A − B)
  // is what makes it reach at every angle and keeps the shank's attitude.
  const Eigen::Vector3d d =
      m.lower_frame_pin + m.lower_link.length * link_direction(m.initial_angle);
  const Eigen::Vector3d c = d + m.upper_shank_pin;
  const double reach = (c - m.upper_frame_pin).norm();
  if (std::abs(reach - m.upper_link.length) > kLoopTolerance)
    fail("shank.upper_pin_mm",
         "the pins cannot close the linkage loop: the upper link (" +
             num(m.upper_link.length * kMm) + " mm) must reach from frame pin A " +
             mm3(m.upper_frame_pin) + " to shank pin C, which is " + num(reach * kMm) +
             " mm away at the initial angle",
         mm3(m.upper_shank_pin),
         "C - D = A - B = " + mm3(m.upper_frame_pin - m.lower_frame_pin) +
             " mm with equal link lengths (a parallelogram)");
  if ((m.upper_shank_pin - (m.upper_frame_pin - m.lower_frame_pin)).norm() > kLoopTolerance)
    fail("shank.upper_pin_mm",
         "the loop closes at the initial angle only, not through the travel (not a parallelogram)",
         mm3(m.upper_shank_pin), "C - D = A - B = " + mm3(m.upper_frame_pin - m.lower_frame_pin));
  if ((m.upper_frame_pin - m.lower_frame_pin).norm() < 1e-3)
    fail("frame.upper_pin_mm", "frame pins coincide (no linkage)", mm3(m.upper_frame_pin),
         "pins at least 1 mm apart");

  // Spring: longer than solid when free, and never solid between the stops.
  const CompressionSpringParams& s = m.spring;
  if (!(s.stiffness > 0.0))
    fail("spring.stiffness_npmm", "stiffness must be positive", num(s.stiffness / 1e3),
         "a number > 0 (N/mm)");
  if (!(s.solid_length > 0.0))
    fail("spring.solid_length_mm", "solid length must be positive", num(s.solid_length * kMm),
         "a number > 0 (mm)");
  if (!(s.free_length > s.solid_length))
    fail("spring.free_length_mm", "free length must exceed the solid length",
         num(s.free_length * kMm),
         "a length > solid_length_mm = " + num(s.solid_length * kMm) + " mm");
  if (!(s.precompression >= 0.0))
    fail("spring.precompression_mm", "pre-compression must not be negative",
         num(s.precompression * kMm), "a number >= 0 (mm)");
  if (!(s.damping >= 0.0))
    fail("spring.damping_nspm", "damping must not be negative", num(s.damping),
         "a number >= 0 (N·s/m)");
  if (!(s.reference_angle >= m.min_angle && s.reference_angle <= m.max_angle))
    fail("spring.reference_angle_deg", "reference angle outside the travel stops",
         num(s.reference_angle * kDeg),
         "an angle in [" + num(m.min_angle * kDeg) + ", " + num(m.max_angle * kDeg) + "] deg");
  const double d_ref = spring_attachment_distance(m, s.reference_angle);
  constexpr int kSweep = 2000;
  for (int i = 0; i <= kSweep; ++i) {
    const double phi = m.min_angle + (m.max_angle - m.min_angle) * i / kSweep;
    const double dist = spring_attachment_distance(m, phi);
    if (dist < 1e-3)
      fail("spring.shank_point_mm", "the spring attachments meet within the travel",
           mm3(s.shank_point), "attachments at least 1 mm apart at every angle");
    const double coil = s.free_length - spring_compression(s, dist, d_ref);
    if (coil < s.solid_length)
      fail("spring.precompression_mm",
           "the spring goes solid within the travel stops (coil " + num(coil * kMm) +
               " mm < solid " + num(s.solid_length * kMm) + " mm at linkage angle " +
               num(phi * kDeg) + " deg)",
           num(s.precompression * kMm),
           "a pre-compression, free length or stop that keeps the coil longer than solid");
  }

  const GaugeWheelParams& g = m.gauge_wheel;
  if (g.enabled) {
    check_in_plane(g.center, "gauge_wheel.center_mm");
    if (!(g.radius > 0.0))
      fail("gauge_wheel.radius_mm", "radius must be positive", num(g.radius * kMm),
           "a number > 0 (mm)");
    if (!(g.stiffness > 0.0))
      fail("gauge_wheel.stiffness_npmm", "stiffness must be positive", num(g.stiffness / 1e3),
           "a number > 0 (N/mm)");
    if (!(g.damping >= 0.0))
      fail("gauge_wheel.damping_nspm", "damping must not be negative", num(g.damping),
           "a number >= 0 (N·s/m)");
  }

  // Keys as the furrow scenario spells them (the model file has no linkage friction).
  const LinkageFrictionParams& f = m.linkage_friction;
  if (!(f.coulomb_torque >= 0.0) || !std::isfinite(f.coulomb_torque))
    fail("planter.linkage_friction_nm", "friction torque must be finite and not negative",
         num(f.coulomb_torque), "a number >= 0 (N·m)");
  if (!(f.viscous >= 0.0) || !std::isfinite(f.viscous))
    fail("planter.linkage_damping_nms", "damping must be finite and not negative", num(f.viscous),
         "a number >= 0 (N·m·s/rad)");
}

}  // namespace furrow::mbd
