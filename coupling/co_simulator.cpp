#include "coupling/co_simulator.h"

#include <Eigen/Geometry>

namespace furrow::coupling {

CoSimulator::CoSimulator(mbd::PlanterRowUnit& machine, SoilSide& soil)
    : machine_(machine), soil_(soil) {
  last_.mean.reference_point = machine.opener_pose().position;
}

void CoSimulator::step() {
  OpenerPath path;
  path.start = machine_.opener_pose();
  path.start_twist = machine_.opener_twist();
  path.duration = machine_.time_step();

  applied_ = last_.mean;
  machine_.set_opener_wrench(applied_);
  machine_.step();

  path.end = machine_.opener_pose();
  path.end_twist = machine_.opener_twist();
  // The machine's side of the interface work: the held wrench over the opener's motion in
  // this step (the force acts at a point fixed on the opener, which translates with it).
  const Eigen::AngleAxisd turn(path.end.orientation * path.start.orientation.conjugate());
  energy_.machine_side += applied_.force.dot(path.end.position - path.start.position) +
                          applied_.torque.dot(turn.angle() * turn.axis());

  last_ = soil_.advance(path);
  energy_.soil_side += last_.work;
  ++steps_;
}

namespace {

// The machine's state as blobs under "mbd/", one list for both directions.
template <class Self, class V>
void machine_fields(Self& st, V& v) {
  v("time", st.time);
  v("steps", st.steps);
  v("positions", st.positions);
  v("velocities", st.velocities);
  v("lower_stop", st.lower_stop);
  v("wrench", st.wrench);
  v("has_wrench", st.has_wrench);
  v("towing_force", st.towing_force);
  v("gauge_force", st.gauge_force);
  v("closure_impulse", st.closure_impulse);
}

}  // namespace

void CoSimulator::save_state(dem::StateArchive& archive) const {
  dem::ArchiveWriter c(archive, "coupling/");
  state_fields(*this, c);
  const mbd::PlanterRowUnitState m = machine_.state();
  dem::ArchiveWriter w(archive, "mbd/");
  machine_fields(m, w);
  soil_.save_state(archive);
}

void CoSimulator::restore_state(const dem::StateArchive& archive) {
  const dem::ArchiveReader c(archive, "coupling/");
  state_fields(*this, c);
  mbd::PlanterRowUnitState m;
  const dem::ArchiveReader r(archive, "mbd/");
  machine_fields(m, r);
  machine_.set_state(m);
  soil_.restore_state(archive);
}

}  // namespace furrow::coupling
