#include "scenarios/mesh_spec.h"

#include "dem/mesh_topology.h"
#include "io/mesh_reader.h"

#include <cmath>
#include <filesystem>
#include <numbers>

namespace furrow::scenarios {

namespace {
namespace fs = std::filesystem;
constexpr double kDeg = std::numbers::pi / 180.0;

dem::Vec3 vec(const std::array<double, 3>& a) { return {a[0], a[1], a[2]}; }
}  // namespace

void read_mesh_shape(const ConfigMap& m, const std::string& scenario_path,
                     const std::vector<std::string>& materials, MeshSpec& s) {
  if (m.has("file") == m.has("generator"))
    m.fail("exactly one of 'file' and 'generator' is needed",
           "file: <path to .stl/.obj> or generator: {type: opener, ...}");
  if (m.has("file")) {
    const ConfigValue file = m.at("file", "a path to an STL or OBJ file");
    fs::path p(file.string());
    if (p.is_relative()) p = fs::path(scenario_path).parent_path() / p;
    p = fs::absolute(p).lexically_normal();
    std::error_code ec;
    if (!fs::is_regular_file(p, ec))
      file.fail("mesh file not found (looked for '" + p.string() + "')",
                "a path to an STL or OBJ file, relative to the scenario file's directory");
    s.file = p.string();
    file.record(YAML::Node(s.file));  // absolute: the resolved config runs from anywhere
    s.unit = m.choice("unit", {"m", "mm"});
  } else {
    // The opener generator (scenarios/mesh_generators.h), its key dimensions as inputs.
    const ConfigMap g = m.map("generator", {"type", "tip_width_mm", "shank_thickness_mm",
                                            "shank_chord_mm", "tip_height_mm", "working_height_mm",
                                            "entry_angle_deg", "shank_rake_deg", "edge_angle_deg"});
    g.choice("type", {"opener"});
    s.generated_opener = true;
    OpenerSettings& o = s.opener;
    const Range len = Range::open_closed(0.0, 5000.0);
    const Range ang = Range::open(0.0, 180.0);
    o.tip_width = g.number("tip_width_mm", len, o.tip_width * 1000) / 1000;
    o.shank_thickness = g.number("shank_thickness_mm", len, o.shank_thickness * 1000) / 1000;
    o.shank_chord = g.number("shank_chord_mm", len, o.shank_chord * 1000) / 1000;
    o.tip_height = g.number("tip_height_mm", len, o.tip_height * 1000) / 1000;
    o.working_height = g.number("working_height_mm", len, o.working_height * 1000) / 1000;
    o.entry_angle_deg = g.number("entry_angle_deg", ang, o.entry_angle_deg);
    o.shank_rake_deg = g.number("shank_rake_deg", ang, o.shank_rake_deg);
    o.edge_angle_deg = g.number("edge_angle_deg", ang, o.edge_angle_deg);
  }
  s.material = m.one_of("material", materials);
  s.sides = m.choice("sides", {"auto", "one", "two"}, "auto");
  s.orient_outward = m.boolean("orient_outward", false);
  s.triangle_forces = m.boolean("triangle_forces", false);
}

std::vector<MeshSpec> read_mesh_specs(const ConfigMap& root, const std::string& scenario_path,
                                      const std::vector<std::string>& materials) {
  std::vector<MeshSpec> out;
  if (!root.has("meshes")) return out;
  const auto list = root.list("meshes", 0);
  for (std::size_t i = 0; i < list.size(); ++i) {
    const ConfigMap m = list[i].map(
        {"name", "file", "generator", "unit", "material", "sides", "orient_outward", "position_m",
         "rotation_axis", "rotation_deg", "reference_point_m", "motion", "triangle_forces"});
    MeshSpec s;
    s.key_path = "meshes[" + std::to_string(i) + "]";
    s.name = m.string("name");
    for (const MeshSpec& other : out)
      if (other.name == s.name)
        m.at("name", "").fail("duplicate mesh name", "a name no other mesh has");
    read_mesh_shape(m, scenario_path, materials, s);
    s.position = m.numbers<3>("position_m", Range::any(), std::array<double, 3>{0, 0, 0});
    s.rotation_axis = m.numbers<3>("rotation_axis", Range::any(), std::array<double, 3>{0, 0, 1});
    if (!(vec(s.rotation_axis).norm() > 0))
      m.at("rotation_axis", "").fail("zero axis", "a non-zero vector");
    s.rotation_angle = m.number("rotation_deg", Range::closed(-360, 360), 0.0) * kDeg;
    s.reference_point =
        m.numbers<3>("reference_point_m", Range::any(), std::array<double, 3>{0, 0, 0});
    if (m.has("motion")) {
      for (const ConfigValue& seg : m.list("motion", 1)) {
        const ConfigMap g =
            seg.map({"duration_s", "velocity_mps", "angular_velocity_dps", "pivot_m"});
        MotionSegmentSpec ms;
        ms.duration = g.number("duration_s", Range::above(0.0));
        ms.velocity = g.numbers<3>("velocity_mps", Range::any(), std::array<double, 3>{0, 0, 0});
        ms.angular_velocity =
            g.numbers<3>("angular_velocity_dps", Range::any(), std::array<double, 3>{0, 0, 0});
        for (double& w : ms.angular_velocity) w *= kDeg;
        ms.pivot = g.numbers<3>("pivot_m", Range::any(), std::array<double, 3>{0, 0, 0});
        s.motion.push_back(ms);
      }
    }
    out.push_back(s);
  }
  return out;
}

std::vector<dem::MeshBodySettings> build_mesh_bodies(const std::vector<MeshSpec>& specs,
                                                     const dem::MaterialTable& materials,
                                                     const std::string& scenario_path,
                                                     std::vector<std::string>& warnings) {
  std::vector<dem::MeshBodySettings> bodies;
  for (const MeshSpec& s : specs) {
    io::MeshReadResult r;
    if (s.generated_opener) {
      try {
        r.mesh = make_opener(s.opener);
      } catch (const std::exception& e) {  // inconsistent dimensions, named by the generator
        throw ConfigError(scenario_path + ": " + s.key_path + ".generator: " + e.what(),
                          scenario_path, 0, 0, s.key_path + ".generator");
      }
      r.report.topology = dem::analyse_mesh(r.mesh);
    } else {
      io::MeshReadOptions opt;
      opt.unit = io::parse_length_unit(s.unit, scenario_path + ": " + s.key_path + ".unit");
      opt.orient_outward = s.orient_outward;
      try {
        r = io::read_mesh(s.file, opt);
      } catch (const std::exception& e) {
        throw ConfigError(scenario_path + ": " + s.key_path + ".file: " + e.what(), scenario_path,
                          0, 0, s.key_path + ".file");
      }
    }
    for (const std::string& w : r.report.warnings) warnings.push_back(s.key_path + ": " + w);
    const bool closed = r.report.topology.closed_outward();
    if (s.sides == "one" && !closed)
      throw ConfigError(scenario_path + ": " + s.key_path + ".sides: 'one' needs a closed mesh " +
                            "with outward normals, and '" +
                            (s.file.empty() ? std::string("the generated mesh") : s.file) +
                            "' is not one (" + std::to_string(r.report.topology.boundary_edges) +
                            " boundary edges, signed volume " +
                            format_number(r.report.topology.signed_volume) +
                            " m³); use 'two' or 'auto', or orient_outward: true",
                        scenario_path, 0, 0, s.key_path + ".sides");
    dem::MeshBodySettings b;
    b.name = s.name;
    b.mesh = std::make_shared<const dem::TriangleMesh>(std::move(r.mesh));
    b.material = materials.index_of(s.material);
    b.two_sided = s.sides == "two" || (s.sides == "auto" && !closed);
    b.reference_point_body = vec(s.reference_point);
    b.pose.position = vec(s.position);
    b.pose.orientation =
        dem::Quat(Eigen::AngleAxisd(s.rotation_angle, vec(s.rotation_axis).normalized()));
    if (!s.motion.empty()) {
      b.has_motion = true;
      for (const MotionSegmentSpec& ms : s.motion)
        b.motion.segments.push_back(
            {ms.duration, vec(ms.velocity), vec(ms.angular_velocity), vec(ms.pivot)});
    }
    bodies.push_back(std::move(b));
  }
  return bodies;
}

}  // namespace furrow::scenarios
