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

}  // namespace furrow::coupling
