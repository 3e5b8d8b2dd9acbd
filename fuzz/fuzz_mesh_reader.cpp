// libFuzzer target for io::read_mesh: every input is read as an .stl file (binary or ASCII,
// as the reader decides) and as an .obj file. A clean mesh or an io::MeshError is the
// only acceptable outcome; any other exception escapes and libFuzzer reports it as a
// crash (uncaught exception → abort), as it does sanitizer findings and timeouts.
#include "fuzz/fuzz_temp_dir.h"
#include "io/mesh_reader.h"

#include <cstddef>
#include <cstdint>

namespace {

void read_as(const furrow::fuzz::ScratchDir& dir, const char* name, const std::uint8_t* data,
             std::size_t size, bool orient) {
  const std::string path = dir.write(name, data, size);
  furrow::io::MeshReadOptions options;
  options.unit = furrow::io::LengthUnit::millimetre;
  options.orient_outward = orient;
  try {
    const auto result = furrow::io::read_mesh(path, options);
    // A mesh that was accepted must be one: finite vertices, at least one triangle,
    // indices in range.
    const auto& m = result.mesh;
    if (m.triangles.empty()) __builtin_trap();
    for (const auto& v : m.vertices)
      if (!v.allFinite()) __builtin_trap();
    for (const auto& t : m.triangles)
      for (const auto v : t)
        if (static_cast<std::size_t>(v) >= m.vertices.size()) __builtin_trap();
  } catch (const furrow::io::MeshError&) {
    // the clear error the reader promises
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const furrow::fuzz::ScratchDir dir;
  // The first byte's low bit picks orient_outward so both paths are exercised.
  const bool orient = size > 0 && (data[0] & 1u) != 0;
  read_as(dir, "input.stl", data, size, orient);
  read_as(dir, "input.obj", data, size, orient);
  return 0;
}
