#include "dem/mesh_scene.h"

#include <stdexcept>

namespace furrow::dem {

MeshScene::MeshScene(std::vector<MeshBodySettings> bodies) : bodies_(std::move(bodies)) {
  if (bodies_.size() > 65535) throw std::invalid_argument("at most 65,535 mesh bodies");
  tri_offset_.push_back(0);
  vertex_offset_.push_back(0);
  for (std::size_t b = 0; b < bodies_.size(); ++b) {
    const MeshBodySettings& s = bodies_[b];
    if (!s.mesh || s.mesh->triangles.empty())
      throw std::invalid_argument("mesh body '" + s.name + "' has no triangles");
    for (const Vec3& v : s.mesh->vertices)
      if (!v.allFinite())
        throw std::invalid_argument("mesh body '" + s.name + "' has a non-finite vertex");
    const auto nv = static_cast<std::uint32_t>(s.mesh->vertices.size());
    for (std::size_t ti = 0; ti < s.mesh->triangles.size(); ++ti) {
      const auto& t = s.mesh->triangles[ti];
      for (auto k : t)
        if (k >= nv)
          throw std::invalid_argument("mesh body '" + s.name + "': vertex index out of range");
      // A repeated vertex or zero area has no closest point (0/0); readers drop these.
      const Vec3& a = s.mesh->vertices[t[0]];
      const double area2 = (s.mesh->vertices[t[1]] - a).cross(s.mesh->vertices[t[2]] - a).norm();
      if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2] || !(area2 > 0.0))
        throw std::invalid_argument("mesh body '" + s.name + "': triangle " + std::to_string(ti) +
                                    " is degenerate (repeated vertex or zero area)");
      tri_vertex_.push_back(
          {t[0] + vertex_offset_[b], t[1] + vertex_offset_[b], t[2] + vertex_offset_[b]});
      tri_body_.push_back(static_cast<std::uint16_t>(b));
    }
    tri_offset_.push_back(static_cast<std::uint32_t>(tri_vertex_.size()));
    vertex_offset_.push_back(vertex_offset_[b] + nv);
    pose_.push_back(s.pose);
    twist_.push_back(s.twist);
    driven_.push_back(s.has_motion);
    placed_.push_back(false);
    if (s.has_motion) s.motion.evaluate(s.pose, 0.0, pose_[b], twist_[b]);
  }
  world_vertex_.resize(vertex_offset_.back());
  tri_normal_.resize(tri_vertex_.size());
  for (std::size_t b = 0; b < bodies_.size(); ++b) update_world(b);
}

void MeshScene::update_world(std::size_t b) {
  const auto& verts = bodies_[b].mesh->vertices;
  const Pose& p = pose_[b];
  const Eigen::Matrix3d r = p.orientation.toRotationMatrix();
  for (std::size_t k = 0; k < verts.size(); ++k)
    world_vertex_[vertex_offset_[b] + k] = p.position + r * verts[k];
  for (std::uint32_t g = tri_offset_[b]; g < tri_offset_[b + 1]; ++g) {
    const auto& t = tri_vertex_[g];
    const Vec3 n = (world_vertex_[t[1]] - world_vertex_[t[0]])
                       .cross(world_vertex_[t[2]] - world_vertex_[t[0]]);
    const double len = n.norm();
    tri_normal_[g] = len > 0 ? Vec3(n / len) : Vec3::Zero();  // degenerate: no facing test
  }
  ++version_;
}

void MeshScene::set_state(std::size_t b, const Pose& pose, const Twist& twist) {
  pose_.at(b) = pose;
  pose_[b].orientation.normalize();
  twist_[b] = twist;
  driven_[b] = false;
  placed_[b] = false;
  update_world(b);
}

void MeshScene::place(std::size_t b, const Pose& pose, const Twist& twist) {
  set_state(b, pose, twist);
  placed_[b] = true;  // after set_state, which clears it
}

void MeshScene::advance(double t, double dt) {
  for (std::size_t b = 0; b < bodies_.size(); ++b) {
    if (placed_[b]) {
      placed_[b] = false;  // already at its end-of-step pose
      continue;
    }
    if (driven_[b]) {
      const Pose before = pose_[b];
      bodies_[b].motion.evaluate(bodies_[b].pose, t + dt, pose_[b], twist_[b]);
      if (pose_[b].position == before.position &&
          pose_[b].orientation.coeffs() == before.orientation.coeffs())
        continue;  // at rest (between or after its segments): the geometry stands
    } else {
      const Twist& w = twist_[b];
      if (w.linear.squaredNorm() == 0.0 && w.angular.squaredNorm() == 0.0) continue;
      pose_[b].position += dt * w.linear;
      pose_[b].orientation =
          (rotation_vector_to_quat(dt * w.angular) * pose_[b].orientation).normalized();
    }
    update_world(b);
  }
}

double MeshScene::max_vertex_speed() const {
  double vmax = 0.0;
  for (std::size_t b = 0; b < bodies_.size(); ++b)
    for (std::uint32_t k = vertex_offset_[b]; k < vertex_offset_[b + 1]; ++k)
      vmax = std::max(vmax, point_velocity(b, world_vertex_[k]).norm());
  return vmax;
}

}  // namespace furrow::dem
