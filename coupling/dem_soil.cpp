#include "coupling/dem_soil.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace furrow::coupling {

DemSoil::DemSoil(dem::Solver& solver, std::size_t body, const dem::Pose& mesh_in_opener)
    : solver_(solver), body_(body), mount_(mesh_in_opener) {
  if (body >= solver.meshes().body_count())
    throw std::out_of_range("DemSoil: the solver has no mesh body " + std::to_string(body));
  mount_.orientation.normalize();
}

dem::Pose DemSoil::mesh_pose(const mbd::Pose& opener) const {
  dem::Pose p;
  p.position = opener.position + opener.orientation * mount_.position;
  p.orientation = (opener.orientation * mount_.orientation).normalized();
  return p;
}

dem::Twist DemSoil::mesh_twist(const mbd::Pose& opener, const mbd::Twist& twist) const {
  dem::Twist t;
  t.linear = twist.linear + twist.angular.cross(opener.orientation * mount_.position);
  t.angular = twist.angular;
  return t;
}

IntervalWrench DemSoil::advance(const OpenerPath& path) {
  const double dt = solver_.settings().dt;
  const double n_real = path.duration / dt;
  const long n = std::lround(n_real);
  if (n < 1 || std::abs(n_real - static_cast<double>(n)) > 1e-6 * static_cast<double>(n)) {
    std::ostringstream os;
    os << "DemSoil: the coupling interval " << path.duration << " s is not a whole number of DEM "
       << "steps of " << dt << " s (" << n_real << ")";
    throw std::invalid_argument(os.str());
  }
  WrenchAccumulator acc(path.end.position);
  mbd::Pose opener;
  mbd::Twist opener_twist;
  for (long k = 1; k <= n; ++k) {
    path.at(path.duration * static_cast<double>(k) / static_cast<double>(n), opener, opener_twist);
    const dem::Pose mp = mesh_pose(opener);
    const dem::Twist mt = mesh_twist(opener, opener_twist);
    solver_.place_mesh(body_, mp, mt);
    solver_.step();
    const dem::Wrench& w = solver_.mesh_wrench(body_);
    acc.add(dt, w.force, w.torque, w.point, mt.point_velocity(mp, w.point), mt.angular);
  }
  return acc.result();
}

}  // namespace furrow::coupling
