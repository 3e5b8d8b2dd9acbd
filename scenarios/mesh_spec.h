// The `meshes:` section every scenario kind shares: rigid triangulated bodies read from
// STL or OBJ files, placed, given a material and optionally a prescribed motion. Parsed
// against the schema (docs/scenario-schema.md, "meshes"), then loaded into the DEM's
// MeshBodySettings by build_mesh_bodies().
#pragma once

#include "dem/material.h"
#include "dem/mesh_body.h"
#include "scenarios/config_reader.h"
#include "scenarios/mesh_generators.h"

#include <array>
#include <string>
#include <vector>

namespace furrow::scenarios {

/// One segment of a prescribed motion (dem::MotionSegment in input units resolved).
struct MotionSegmentSpec {
  double duration = 0.0;                     ///< s, > 0
  std::array<double, 3> velocity{};          ///< m/s, world frame, of the pivot
  std::array<double, 3> angular_velocity{};  ///< rad/s, world frame (input: deg/s)
  std::array<double, 3> pivot{};             ///< m, body frame
};

struct MeshSpec {
  std::string name;
  std::string file;                  ///< resolved path of the STL/OBJ file; empty with a generator
  std::string unit;                  ///< "m" or "mm": the file's length unit
  bool generated_opener = false;     ///< `generator: {type: opener, …}` instead of a file
  OpenerSettings opener;             ///< SI units; used when generated_opener
  std::string material;              ///< a material of the scenario's material set
  std::string sides = "auto";        ///< "auto" (closed: one-sided, open: two-sided), "one", "two"
  bool orient_outward = false;       ///< flip a closed mesh whose normals point inward
  std::array<double, 3> position{};  ///< m, world frame: where the body origin goes
  std::array<double, 3> rotation_axis{0, 0, 1};  ///< unit after normalisation
  double rotation_angle = 0.0;                   ///< rad (input: deg), about rotation_axis
  std::array<double, 3> reference_point{};       ///< m, body frame (the wrench's torque point)
  std::vector<MotionSegmentSpec> motion;         ///< empty: the body stays where it is
  bool triangle_forces = false;                  ///< write per-triangle force and pressure
  std::string key_path;                          ///< "meshes[i]", for messages
};

/// The keys of one mesh that describe its shape and surface, not where it is: exactly one
/// of file (+ unit) and generator; material, sides, orient_outward, triangle_forces. Fills
/// those fields of `s`. Used by read_mesh_specs and by scenarios whose mesh is placed by
/// the coupling (the furrow opener).
void read_mesh_shape(const ConfigMap& m, const std::string& scenario_path,
                     const std::vector<std::string>& materials, MeshSpec& s);

/// Reads the optional list `meshes` of `root`. File paths are relative to the scenario
/// file's directory; `materials` are the names allowed. Throws ConfigError.
std::vector<MeshSpec> read_mesh_specs(const ConfigMap& root, const std::string& scenario_path,
                                      const std::vector<std::string>& materials);

/// Loads each spec's file (io::read_mesh) and builds the body. Mesh-file problems become
/// ConfigErrors naming the scenario file and the key; the reader's warnings (open or
/// non-manifold mesh, dropped triangles, …) are appended to `warnings`.
std::vector<dem::MeshBodySettings> build_mesh_bodies(const std::vector<MeshSpec>& specs,
                                                     const dem::MaterialTable& materials,
                                                     const std::string& scenario_path,
                                                     std::vector<std::string>& warnings);

}  // namespace furrow::scenarios
