#include "mbd/planter_row_unit.h"

#include "mbd/compression_spring.h"

#include <dart/constraint/BallJointConstraint.hpp>
#include <dart/constraint/ConstraintSolver.hpp>
#include <dart/dynamics/BodyNode.hpp>
#include <dart/dynamics/PrismaticJoint.hpp>
#include <dart/dynamics/RevoluteJoint.hpp>
#include <dart/dynamics/Skeleton.hpp>
#include <dart/simulation/World.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

namespace furrow::mbd {

namespace dd = dart::dynamics;

namespace {

Eigen::Isometry3d translation(const Eigen::Vector3d& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = p;
  return t;
}

dd::Inertia dart_inertia(const RigidMass& m) { return dd::Inertia(m.mass, m.com, m.inertia); }

// Every revolute axis is −y so that a positive joint angle lowers the rear of a link
// (the linkage angle φ of planter_model.h).
const Eigen::Vector3d kPitchAxis(0.0, -1.0, 0.0);

template <class JointT>
std::pair<JointT*, dd::BodyNode*> add_body(const dd::SkeletonPtr& skel, dd::BodyNode* parent,
                                           const std::string& name, const Eigen::Vector3d& axis,
                                           const Eigen::Vector3d& joint_in_parent) {
  typename JointT::Properties jp;
  jp.mName = name + "_joint";
  jp.mAxis = axis;
  jp.mT_ParentBodyToJoint = translation(joint_in_parent);
  dd::BodyNode::Properties bp;
  bp.mName = name;
  return skel->createJointAndBodyNodePair<JointT>(parent, jp, bp);
}

}  // namespace

// DART's ball joint warm-starts its LCP from the impulse it applied last step (a private
// member); a checkpoint must carry that impulse for a restored run to continue bit for bit.
// This subclass records each applied impulse and, once after a restore, hands the saved
// one to the solver as the warm start in its place.
class RecordingBallJoint : public dart::constraint::BallJointConstraint {
 public:
  using BallJointConstraint::BallJointConstraint;
  [[nodiscard]] const std::array<double, 3>& last_impulse() const { return last_; }
  void restore_impulse(const std::array<double, 3>& impulse) {
    warm_ = impulse;
    pending_ = true;
  }

 protected:
  void getInformation(dart::constraint::ConstraintInfo* info) override {
    BallJointConstraint::getInformation(info);
    if (pending_) {
      for (int k = 0; k < 3; ++k) info->x[k] = warm_[static_cast<std::size_t>(k)];
      pending_ = false;
    }
  }
  void applyImpulse(double* lambda) override {
    for (std::size_t k = 0; k < 3; ++k) last_[k] = lambda[k];
    BallJointConstraint::applyImpulse(lambda);
  }

 private:
  std::array<double, 3> last_{0.0, 0.0, 0.0};
  std::array<double, 3> warm_{0.0, 0.0, 0.0};
  bool pending_ = false;
};

struct PlanterRowUnit::Impl {
  PlanterModel model;
  PlanterSimSettings settings;
  dart::simulation::WorldPtr world;
  dd::SkeletonPtr skel;
  dd::PrismaticJoint* tow = nullptr;
  dd::RevoluteJoint* lower_joint = nullptr;
  dd::RevoluteJoint* shank_joint = nullptr;
  dd::RevoluteJoint* upper_joint = nullptr;
  dd::BodyNode* frame = nullptr;
  dd::BodyNode* lower = nullptr;
  dd::BodyNode* shank = nullptr;
  dd::BodyNode* upper = nullptr;
  std::shared_ptr<RecordingBallJoint> closure;
  double spring_reference_distance = 0.0;  // m, attachment distance at the reference angle
  Wrench wrench;
  bool has_wrench = false;
  double towing_force = 0.0;
  Eigen::Vector3d gauge_force = Eigen::Vector3d::Zero();
  std::uint64_t steps = 0;
  double total_mass = 0.0;  // kg, of every body in the skeleton

  // Spring state from the current configuration: distance, its rate, unit vector frame →
  // shank, all bin frame.
  struct SpringState {
    double distance, rate, compression, force;
    Eigen::Vector3d direction;
  };
  [[nodiscard]] SpringState spring_state() const {
    const Eigen::Vector3d pf = frame->getWorldTransform() * model.spring.frame_point;
    const Eigen::Vector3d ps = shank->getWorldTransform() * model.spring.shank_point;
    const Eigen::Vector3d vf = frame->getLinearVelocity(model.spring.frame_point);
    const Eigen::Vector3d vs = shank->getLinearVelocity(model.spring.shank_point);
    SpringState s{};
    const Eigen::Vector3d d = ps - pf;
    s.distance = d.norm();
    s.direction = d / s.distance;
    s.rate = (vs - vf).dot(s.direction);
    s.compression = mbd::spring_compression(model.spring, s.distance, spring_reference_distance);
    s.force = mbd::spring_force(model.spring, s.compression, s.rate);
    return s;
  }

  [[nodiscard]] Eigen::Vector3d gauge_wheel_contact(Eigen::Vector3d* point) const {
    const GaugeWheelParams& g = model.gauge_wheel;
    if (!g.enabled) return Eigen::Vector3d::Zero();
    // The wheel's lowest point on a flat surface z = 0; the shank does not rotate, so the
    // contact point stays below the centre.
    const Eigen::Vector3d c = shank->getWorldTransform() * g.center;
    const double penetration = g.radius - c.z();
    if (penetration <= 0.0) return Eigen::Vector3d::Zero();
    const double rate = -shank->getLinearVelocity(g.center).z();
    *point = c - Eigen::Vector3d(0.0, 0.0, g.radius);
    return {0.0, 0.0, std::max(0.0, g.stiffness * penetration + g.damping * rate)};
  }

  void build() {
    world = dart::simulation::World::create("planter");
    world->setTimeStep(settings.time_step);
    world->setGravity(settings.gravity);
    skel = dd::Skeleton::create("row_unit");

    std::tie(tow, frame) =
        add_body<dd::PrismaticJoint>(skel, nullptr, "frame", Eigen::Vector3d::UnitX(),
                                     Eigen::Vector3d(settings.start_x, 0.0, 0.0));
    frame->setInertia(dart_inertia(model.frame));
    tow->setActuatorType(dd::Joint::VELOCITY);

    const double l_lower = model.lower_link.length;
    const double l_upper = model.upper_link.length;
    std::tie(lower_joint, lower) =
        add_body<dd::RevoluteJoint>(skel, frame, "lower_link", kPitchAxis, model.lower_frame_pin);
    lower->setInertia(dart_inertia({model.lower_link.mass,
                                    {-0.5 * l_lower, 0.0, 0.0},
                                    slender_bar_inertia(model.lower_link.mass, l_lower)}));
    std::tie(shank_joint, shank) = add_body<dd::RevoluteJoint>(skel, lower, "opener", kPitchAxis,
                                                               Eigen::Vector3d(-l_lower, 0.0, 0.0));
    shank->setInertia(dart_inertia(opener_body_mass(model)));
    std::tie(upper_joint, upper) =
        add_body<dd::RevoluteJoint>(skel, frame, "upper_link", kPitchAxis, model.upper_frame_pin);
    upper->setInertia(dart_inertia({model.upper_link.mass,
                                    {-0.5 * l_upper, 0.0, 0.0},
                                    slender_bar_inertia(model.upper_link.mass, l_upper)}));

    // Travel stops on the lower link; the loop carries them to the rest of the linkage.
    lower_joint->setPositionLowerLimit(0, model.min_angle);
    lower_joint->setPositionUpperLimit(0, model.max_angle);
    lower_joint->setLimitEnforcement(true);
    // Friction and damping of the linkage at B (both 0 = DART's defaults unless set). The
    // Coulomb torque is a JointCoulombFrictionConstraint that DART's constraint solver
    // builds afresh each step (no warm start, so nothing to checkpoint) and solves in the
    // same LCP as the loop closure and the stops; the damping acts in the joint's forward
    // dynamics, implicitly in the step.
    lower_joint->setCoulombFriction(0, model.linkage_friction.coulomb_torque);
    lower_joint->setDampingCoefficient(0, model.linkage_friction.viscous);

    // Assemble at the initial angle: both links at φ, the shank counter-rotated to keep
    // the frame's attitude, everything moving with the frame.
    lower_joint->setPosition(0, model.initial_angle);
    upper_joint->setPosition(0, model.initial_angle);
    shank_joint->setPosition(0, -model.initial_angle);
    tow->setVelocity(0, settings.towing.speed_at(0.0));
    world->addSkeleton(skel);

    const Eigen::Vector3d pin_c = upper->getWorldTransform() * Eigen::Vector3d(-l_upper, 0.0, 0.0);
    closure = std::make_shared<RecordingBallJoint>(upper, shank, pin_c);
    world->getConstraintSolver()->addConstraint(closure);

    spring_reference_distance = spring_attachment_distance(model, model.spring.reference_angle);
    total_mass = skel->getMass();
  }

  void step() {
    const double dt = settings.time_step;
    skel->clearExternalForces();
    tow->setCommand(0, settings.towing.speed_at(world->getTime() + dt));

    const SpringState s = spring_state();
    if (s.force > 0.0) {
      shank->addExtForce(s.force * s.direction, model.spring.shank_point, false, true);
      frame->addExtForce(-s.force * s.direction, model.spring.frame_point, false, true);
    }
    if (has_wrench) {
      shank->addExtForce(wrench.force, wrench.reference_point, false, false);
      shank->addExtTorque(wrench.torque, false);
    }
    Eigen::Vector3d contact = Eigen::Vector3d::Zero();
    gauge_force = gauge_wheel_contact(&contact);
    if (gauge_force.squaredNorm() > 0.0) shank->addExtForce(gauge_force, contact, false, false);

    // The towing reaction comes from the machine's momentum balance along x over the
    // step, not from tow->getForce(0): with the loop constraint present, DART 6.12
    // reports a force for the velocity-driven joint that drifts by newtons per step in a
    // bare four-bar (and by 4e5 N in this model) while the frame holds its speed exactly,
    // so the constraint solver's impulse bookkeeping pollutes it. Internal forces (spring,
    // loop constraint, stops) cancel in the sum; what is left is the tow, gravity and the
    // external loads: F_tow = ΔP_x/dt − M g_x − F_ext,x.
    const double momentum_before = momentum_x();
    world->step(false);
    const double external_x =
        (has_wrench ? wrench.force.x() : 0.0) + gauge_force.x() + total_mass * settings.gravity.x();
    towing_force = (momentum_x() - momentum_before) / dt - external_x;
    ++steps;
  }

  [[nodiscard]] double momentum_x() const {
    double p = 0.0;
    for (std::size_t i = 0; i < skel->getNumBodyNodes(); ++i) {
      const dd::BodyNode* b = skel->getBodyNode(i);
      p += b->getMass() * b->getCOMLinearVelocity().x();
    }
    return p;
  }
};

PlanterRowUnit::PlanterRowUnit(const PlanterModel& model, const PlanterSimSettings& settings)
    : impl_(std::make_unique<Impl>()) {
  validate_planter_model(model);
  if (!(settings.time_step > 0.0) || !std::isfinite(settings.time_step))
    throw std::invalid_argument("PlanterRowUnit: time step must be > 0 s, got " +
                                std::to_string(settings.time_step));
  if (!settings.gravity.allFinite())
    throw std::invalid_argument("PlanterRowUnit: gravity must be finite");
  impl_->model = model;
  impl_->settings = settings;
  impl_->build();
}

PlanterRowUnit::~PlanterRowUnit() = default;
PlanterRowUnit::PlanterRowUnit(PlanterRowUnit&&) noexcept = default;
PlanterRowUnit& PlanterRowUnit::operator=(PlanterRowUnit&&) noexcept = default;

void PlanterRowUnit::step() { impl_->step(); }

void PlanterRowUnit::advance(double duration) {
  const double n = duration / impl_->settings.time_step;
  const double whole = std::round(n);
  if (!(duration >= 0.0) || std::abs(n - whole) > 1e-9 * std::max(1.0, whole))
    throw std::invalid_argument("PlanterRowUnit::advance: duration " + std::to_string(duration) +
                                " s is not a whole number of time steps of " +
                                std::to_string(impl_->settings.time_step) + " s");
  for (std::int64_t i = 0; i < static_cast<std::int64_t>(whole); ++i) impl_->step();
}

void PlanterRowUnit::set_opener_wrench(const Wrench& wrench) {
  if (!wrench.force.allFinite() || !wrench.torque.allFinite() ||
      !wrench.reference_point.allFinite())
    throw std::invalid_argument("PlanterRowUnit::set_opener_wrench: non-finite wrench");
  impl_->wrench = wrench;
  impl_->has_wrench = true;
}
void PlanterRowUnit::clear_opener_wrench() {
  impl_->wrench = Wrench{};
  impl_->has_wrench = false;
}
const Wrench& PlanterRowUnit::opener_wrench() const { return impl_->wrench; }

void PlanterRowUnit::set_lower_stop(double phi) {
  const PlanterModel& m = impl_->model;
  impl_->lower_joint->setPositionUpperLimit(0, std::clamp(phi, m.min_angle, m.max_angle));
}
double PlanterRowUnit::lower_stop() const { return impl_->lower_joint->getPositionUpperLimit(0); }

double PlanterRowUnit::time() const { return impl_->world->getTime(); }
double PlanterRowUnit::time_step() const { return impl_->settings.time_step; }
std::uint64_t PlanterRowUnit::steps() const { return impl_->steps; }

Pose PlanterRowUnit::opener_pose() const {
  const Eigen::Isometry3d& t = impl_->shank->getWorldTransform();
  return {t.translation(), Eigen::Quaterniond(t.linear())};
}
Twist PlanterRowUnit::opener_twist() const {
  return {impl_->shank->getLinearVelocity(), impl_->shank->getAngularVelocity()};
}
Eigen::Vector3d PlanterRowUnit::opener_point(const Eigen::Vector3d& shank_coords) const {
  return impl_->shank->getWorldTransform() * shank_coords;
}
Eigen::Vector3d PlanterRowUnit::tip_position() const { return opener_point(impl_->model.tip); }
Eigen::Vector3d PlanterRowUnit::tip_velocity() const {
  return impl_->shank->getLinearVelocity(impl_->model.tip);
}
double PlanterRowUnit::tip_depth() const { return -tip_position().z(); }

double PlanterRowUnit::linkage_angle() const { return impl_->lower_joint->getPosition(0); }
double PlanterRowUnit::linkage_rate() const { return impl_->lower_joint->getVelocity(0); }
double PlanterRowUnit::opener_pitch() const {
  return impl_->lower_joint->getPosition(0) + impl_->shank_joint->getPosition(0);
}
double PlanterRowUnit::loop_closure_error() const {
  const Eigen::Vector3d by_upper = impl_->upper->getWorldTransform() *
                                   Eigen::Vector3d(-impl_->model.upper_link.length, 0.0, 0.0);
  const Eigen::Vector3d by_shank = impl_->shank->getWorldTransform() * impl_->model.upper_shank_pin;
  return (by_upper - by_shank).norm();
}

double PlanterRowUnit::spring_force() const { return impl_->spring_state().force; }
double PlanterRowUnit::spring_compression() const { return impl_->spring_state().compression; }
double PlanterRowUnit::spring_length() const {
  return impl_->model.spring.free_length - impl_->spring_state().compression;
}

double PlanterRowUnit::towing_force() const { return impl_->towing_force; }
double PlanterRowUnit::frame_position() const {
  return impl_->settings.start_x + impl_->tow->getPosition(0);
}
double PlanterRowUnit::frame_speed() const { return impl_->tow->getVelocity(0); }
Eigen::Vector3d PlanterRowUnit::gauge_wheel_force() const { return impl_->gauge_force; }

PlanterRowUnitState PlanterRowUnit::state() const {
  const Impl& m = *impl_;
  PlanterRowUnitState st;
  st.time = m.world->getTime();
  st.steps = m.steps;
  const Eigen::VectorXd q = m.skel->getPositions();
  const Eigen::VectorXd v = m.skel->getVelocities();
  st.positions.assign(q.data(), q.data() + q.size());
  st.velocities.assign(v.data(), v.data() + v.size());
  st.lower_stop = lower_stop();
  st.wrench = m.wrench;
  st.has_wrench = m.has_wrench;
  st.towing_force = m.towing_force;
  st.gauge_force = m.gauge_force;
  st.closure_impulse = m.closure->last_impulse();
  return st;
}

void PlanterRowUnit::set_state(const PlanterRowUnitState& st) {
  Impl& m = *impl_;
  const auto n = static_cast<std::size_t>(m.skel->getNumDofs());
  if (st.positions.size() != n || st.velocities.size() != n)
    throw std::invalid_argument(
        "PlanterRowUnit::set_state: " + std::to_string(st.positions.size()) + " positions and " +
        std::to_string(st.velocities.size()) + " velocities for a skeleton of " +
        std::to_string(n) + " DOFs");
  m.world->setTime(st.time);
  m.steps = st.steps;
  m.skel->setPositions(Eigen::Map<const Eigen::VectorXd>(st.positions.data(), n));
  m.skel->setVelocities(Eigen::Map<const Eigen::VectorXd>(st.velocities.data(), n));
  m.lower_joint->setPositionUpperLimit(0, st.lower_stop);
  m.wrench = st.wrench;
  m.has_wrench = st.has_wrench;
  m.towing_force = st.towing_force;
  m.gauge_force = st.gauge_force;
  m.closure->restore_impulse(st.closure_impulse);
}

const PlanterModel& PlanterRowUnit::model() const { return impl_->model; }
const PlanterSimSettings& PlanterRowUnit::settings() const { return impl_->settings; }

}  // namespace furrow::mbd
