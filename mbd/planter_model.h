// The planter row unit as plain numbers: geometry, masses, spring, travel stops, gauge
// wheel. Filled from models/planter/*.yaml by scenarios/planter_model_file.h, or by code
// (the coupling layer replaces `opener` by the mass properties of the 65Mn mesh).
//
// Geometry lives in the linkage plane x–z (y = 0). Frame coordinates: origin on the soil
// surface below the row unit's mounting, x forward (travel), z up, normal to the soil
// surface; the frame slides along the slope without rotating. The linkage is a
// parallelogram: upper link from frame pin A to shank pin C, lower link from frame pin B
// to shank pin D, |AC| = |BD| = link length and C − D = A − B, so the shank translates
// without rotating. Shank coordinates: origin at pin D, axes parallel to the frame's.
//
// The linkage angle φ is the angle of the links below the frame's x axis, measured from
// the rearward direction: the lower link points along u(φ) = (−cos φ, 0, −sin φ), so
// φ > 0 lowers the opener. D = B + L u(φ).
#pragma once

#include "mbd/compression_spring.h"
#include "mbd/rigid_mass.h"

#include <Eigen/Core>

namespace furrow::mbd {

struct LinkParams {
  double length = 0.0;  ///< m, pin to pin, > 0
  double mass = 0.0;    ///< kg, > 0; a uniform bar (centre of mass at mid-length)
};

/// A depth-limiting wheel on the shank that rolls on the undisturbed soil surface (z = 0).
/// Modelled as a one-sided spring–damper on the wheel's lowest point.
struct GaugeWheelParams {
  bool enabled = false;
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  ///< m, wheel centre, shank coords
  double radius = 0.0;                               ///< m, > 0
  double stiffness = 0.0;                            ///< N/m, tyre + soil, > 0
  double damping = 0.0;                              ///< N·s/m, >= 0
};

/// Friction and damping in the depth-control linkage, lumped at the lower link's frame pin B
/// (the revolute that carries the travel stops): worn pins and bushings, a parallelogram
/// that binds. Both resist the linkage rate dφ/dt, on top of the spring's own damping; both
/// 0 (off) by default. DART applies them at the joint (mbd/planter_row_unit.cpp).
struct LinkageFrictionParams {
  double coulomb_torque = 0.0;  ///< N·m, >= 0: dry-friction torque at B (sticks below it)
  double viscous = 0.0;         ///< N·m·s/rad, >= 0: viscous torque per linkage rate at B
};

struct PlanterModel {
  RigidMass frame;  ///< frame coords (the row unit's share of the toolbar and hopper)
  Eigen::Vector3d upper_frame_pin = Eigen::Vector3d::Zero();  ///< A, m, frame coords
  Eigen::Vector3d lower_frame_pin = Eigen::Vector3d::Zero();  ///< B, m, frame coords
  LinkParams upper_link;                                      ///< A to C
  LinkParams lower_link;  ///< B to D; its joint carries the travel stops
  Eigen::Vector3d upper_shank_pin = Eigen::Vector3d::Zero();  ///< C, m, shank coords (D = 0)
  RigidMass shank;                                            ///< shank + mounting, shank coords
  RigidMass opener;  ///< opener blade (65Mn), shank coords; replaceable by the mesh's values
  Eigen::Vector3d tip = Eigen::Vector3d::Zero();  ///< m, opener tip (deepest point), shank coords
  CompressionSpringParams spring;
  double min_angle = 0.0;      ///< rad, travel stop: smallest φ (opener highest)
  double max_angle = 0.0;      ///< rad, travel stop: largest φ (opener lowest), > min_angle
  double initial_angle = 0.0;  ///< rad, φ at t = 0, within the stops
  GaugeWheelParams gauge_wheel;
  LinkageFrictionParams linkage_friction;  ///< off (0, 0) unless a scenario sets it
};

/// Checks the model is physically consistent: positive masses and positive-definite
/// inertias, points in the linkage plane, a loop that closes at every angle
/// (parallelogram), stops ordered with the initial angle between them, and a spring that
/// is longer than solid when free and never goes solid within the travel. Throws
/// ModelError naming the model-file key, the value and what is allowed.
void validate_planter_model(const PlanterModel& model);

/// Attachment distance of the spring (m) at linkage angle `phi` (rad), from the model's
/// geometry alone (no simulation): |B + L u(φ) + s − f|.
double spring_attachment_distance(const PlanterModel& model, double phi);

/// Shank + opener as the one rigid body they form, shank coords.
RigidMass opener_body_mass(const PlanterModel& model);

/// Sum of every body's mass (frame, links, shank, opener), kg.
double total_mass(const PlanterModel& model);

}  // namespace furrow::mbd
