#include "io/vtk_output.h"

#include "io/xml_escape.h"

#include <array>
#include <bit>
#include <charconv>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <string_view>
#include <system_error>
#include <type_traits>

namespace furrow::io {
namespace {

static_assert(std::endian::native == std::endian::little,
              "VtpSeries writes raw host-order data and declares it LittleEndian");

template <typename T>
constexpr const char* vtk_type_name() {
  if constexpr (std::is_same_v<T, double>) return "Float64";
  if constexpr (std::is_same_v<T, std::uint32_t>) return "UInt32";
  if constexpr (std::is_same_v<T, std::uint16_t>) return "UInt16";
  if constexpr (std::is_same_v<T, std::int64_t>) return "Int64";
}

std::string shortest(double value) {
  std::array<char, 32> buf{};
  const auto result = std::to_chars(buf.data(), buf.data() + buf.size(), value);
  return {buf.data(), result.ptr};
}

// Collects the appended-data section and the matching <DataArray> elements.
class AppendedWriter {
 public:
  template <typename T>
  void add(std::string& xml, std::string_view indent, std::string_view name,
           const std::vector<T>& values, int components) {
    const std::uint64_t bytes = values.size() * sizeof(T);
    xml += indent;
    xml += "<DataArray type=\"";
    xml += vtk_type_name<T>();
    xml += "\" Name=\"";
    xml += name;
    // NumberOfTuples matters for FieldData, where there is no point count to go by.
    const std::size_t tuples = values.size() / static_cast<std::size_t>(components);
    xml += "\" NumberOfComponents=\"" + std::to_string(components) + "\" NumberOfTuples=\"" +
           std::to_string(tuples) + "\" format=\"appended\" offset=\"" +
           std::to_string(data_.size()) + "\"/>\n";
    data_.append(reinterpret_cast<const char*>(&bytes), sizeof(bytes));
    if (bytes > 0) data_.append(reinterpret_cast<const char*>(values.data()), bytes);
  }
  [[nodiscard]] const std::string& data() const { return data_; }

 private:
  std::string data_;
};

// Closes the piece and the document, appending the binary blocks.
void close_polydata(std::string& xml, const AppendedWriter& blocks) {
  xml += "    </Piece>\n";
  xml += "  </PolyData>\n";
  xml += "  <AppendedData encoding=\"raw\">\n   _";
  xml += blocks.data();
  xml += "\n  </AppendedData>\n</VTKFile>\n";
}

std::vector<double> pack_vec3(const std::vector<dem::Vec3>& v) {
  std::vector<double> out;
  out.reserve(3 * v.size());
  for (const auto& x : v) out.insert(out.end(), {x.x(), x.y(), x.z()});
  return out;
}

// Writes `content` to `path` via a temporary sibling and a rename, so readers see either
// the old file or the complete new one.
void write_file_atomically(const std::filesystem::path& path, std::string_view content) {
  std::filesystem::path tmp = path;
  tmp += ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("VTK output: cannot open '" + tmp.string() + "'");
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.close();
    if (!out) throw std::runtime_error("VTK output: cannot write '" + tmp.string() + "'");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    throw std::runtime_error("VTK output: cannot rename '" + tmp.string() + "' to '" +
                             path.string() + "': " + ec.message());
  }
}

}  // namespace

VtpSeries::VtpSeries(std::filesystem::path directory, std::string basename)
    : directory_(std::move(directory)), basename_(std::move(basename)) {
  if (basename_.empty() || basename_.find('/') != std::string::npos) {
    throw std::invalid_argument("VtpSeries: invalid basename '" + basename_ + "'");
  }
  std::error_code ec;
  std::filesystem::create_directories(directory_, ec);
  if (ec) {
    throw std::runtime_error("VTK output: cannot create directory '" + directory_.string() +
                             "': " + ec.message());
  }
}

std::filesystem::path VtpSeries::pvd_path() const { return directory_ / (basename_ + ".pvd"); }

std::vector<double> VtpSeries::times() const {
  std::vector<double> t;
  for (const auto& e : entries_) t.push_back(e.first);
  return t;
}

VtpSeries VtpSeries::resume(std::filesystem::path directory, std::string basename,
                            const std::vector<double>& times) {
  VtpSeries s(std::move(directory), std::move(basename));
  for (double t : times) {
    const std::string name = s.next_file_name();
    if (!std::filesystem::exists(s.directory_ / name))
      throw std::runtime_error("VTK output: cannot resume, '" + (s.directory_ / name).string() +
                               "' of the checkpoint is missing");
    s.entries_.emplace_back(t, name);
  }
  s.write_pvd();
  return s;
}

std::filesystem::path VtpSeries::write(double time_s, const dem::ParticleState& state) {
  state.check_consistent();
  const std::size_t n = state.size();

  std::vector<std::int64_t> connectivity(n);
  std::vector<std::int64_t> offsets(n);
  for (std::size_t i = 0; i < n; ++i) {
    connectivity[i] = static_cast<std::int64_t>(i);
    offsets[i] = static_cast<std::int64_t>(i + 1);
  }
  const std::string count = std::to_string(n);

  AppendedWriter blocks;
  std::string xml;
  xml += "<?xml version=\"1.0\"?>\n";
  xml +=
      "<!-- furrowsim particles. Binary encoding: appended raw, little-endian, UInt64 "
      "block headers. -->\n";
  xml +=
      "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" "
      "header_type=\"UInt64\">\n";
  xml += "  <PolyData>\n";
  xml += "    <FieldData>\n";
  blocks.add(xml, "      ", "TimeValue", std::vector<double>{time_s}, 1);
  xml += "    </FieldData>\n";
  xml += "    <Piece NumberOfPoints=\"" + count + "\" NumberOfVerts=\"" + count +
         "\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n";
  xml += "      <PointData Scalars=\"radius\" Vectors=\"velocity\">\n";
  const std::string_view in = "        ";
  blocks.add(xml, in, "radius", state.radius, 1);
  blocks.add(xml, in, "mass", state.mass, 1);
  blocks.add(xml, in, "velocity", pack_vec3(state.velocity), 3);
  blocks.add(xml, in, "angular_velocity", pack_vec3(state.angular_velocity), 3);
  blocks.add(xml, in, "force", pack_vec3(state.force), 3);
  blocks.add(xml, in, "id", state.id, 1);
  blocks.add(xml, in, "material", state.material, 1);
  xml += "      </PointData>\n";
  xml += "      <Points>\n";
  blocks.add(xml, in, "Points", pack_vec3(state.position), 3);
  xml += "      </Points>\n";
  xml += "      <Verts>\n";
  blocks.add(xml, in, "connectivity", connectivity, 1);
  blocks.add(xml, in, "offsets", offsets, 1);
  xml += "      </Verts>\n";
  close_polydata(xml, blocks);
  return commit(time_s, xml);
}

std::string VtpSeries::next_file_name() const {
  std::array<char, 32> counter{};
  std::snprintf(counter.data(), counter.size(), "_%06zu.vtp", entries_.size());
  return basename_ + counter.data();
}

std::filesystem::path VtpSeries::commit(double time_s, const std::string& xml) {
  const std::string file_name = next_file_name();
  const std::filesystem::path vtp = directory_ / file_name;
  write_file_atomically(vtp, xml);
  entries_.emplace_back(time_s, file_name);
  write_pvd();
  return vtp;
}

std::filesystem::path VtpSeries::write_mesh(
    double time_s, const std::vector<dem::Vec3>& vertices,
    const std::vector<std::array<std::uint32_t, 3>>& triangles,
    const std::vector<dem::Vec3>& triangle_force) {
  const std::size_t nt = triangles.size();
  if (!triangle_force.empty() && triangle_force.size() != nt)
    throw std::invalid_argument("VtpSeries::write_mesh: " + std::to_string(triangle_force.size()) +
                                " triangle forces for " + std::to_string(nt) + " triangles");
  std::vector<std::int64_t> connectivity;
  connectivity.reserve(3 * nt);
  std::vector<std::int64_t> offsets(nt);
  for (std::size_t t = 0; t < nt; ++t) {
    for (auto k : triangles[t]) connectivity.push_back(static_cast<std::int64_t>(k));
    offsets[t] = static_cast<std::int64_t>(3 * (t + 1));
  }
  AppendedWriter blocks;
  std::string xml;
  xml += "<?xml version=\"1.0\"?>\n";
  xml +=
      "<!-- furrowsim mesh body. Binary encoding: appended raw, little-endian, UInt64 "
      "block headers. -->\n";
  xml +=
      "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" "
      "header_type=\"UInt64\">\n";
  xml += "  <PolyData>\n";
  xml += "    <FieldData>\n";
  blocks.add(xml, "      ", "TimeValue", std::vector<double>{time_s}, 1);
  xml += "    </FieldData>\n";
  xml += "    <Piece NumberOfPoints=\"" + std::to_string(vertices.size()) +
         "\" NumberOfVerts=\"0\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"" +
         std::to_string(nt) + "\">\n";
  const std::string_view in = "        ";
  if (!triangle_force.empty()) {
    std::vector<double> pressure(nt, 0.0);
    for (std::size_t t = 0; t < nt; ++t) {
      const auto& v = triangles[t];
      const dem::Vec3 n2 = (vertices[v[1]] - vertices[v[0]]).cross(vertices[v[2]] - vertices[v[0]]);
      const double area2 = n2.norm();  // twice the area
      // Pressure: the force pressing into the face (against its normal) per area.
      if (area2 > 0) pressure[t] = -2.0 * triangle_force[t].dot(n2 / area2) / area2;
    }
    xml += "      <CellData Scalars=\"pressure\" Vectors=\"force\">\n";
    blocks.add(xml, in, "force", pack_vec3(triangle_force), 3);
    blocks.add(xml, in, "pressure", pressure, 1);
    xml += "      </CellData>\n";
  }
  xml += "      <Points>\n";
  blocks.add(xml, in, "Points", pack_vec3(vertices), 3);
  xml += "      </Points>\n";
  xml += "      <Polys>\n";
  blocks.add(xml, in, "connectivity", connectivity, 1);
  blocks.add(xml, in, "offsets", offsets, 1);
  xml += "      </Polys>\n";
  close_polydata(xml, blocks);
  return commit(time_s, xml);
}

void VtpSeries::write_pvd() const {
  std::string xml;
  xml += "<?xml version=\"1.0\"?>\n";
  xml += "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n";
  xml += "  <Collection>\n";
  for (const auto& [time_s, file_name] : entries_) {
    xml += "    <DataSet timestep=\"" + shortest(time_s) + "\" group=\"\" part=\"0\" file=\"" +
           xml_escape(file_name) + "\"/>\n";
  }
  xml += "  </Collection>\n</VTKFile>\n";
  write_file_atomically(pvd_path(), xml);
}

}  // namespace furrow::io
