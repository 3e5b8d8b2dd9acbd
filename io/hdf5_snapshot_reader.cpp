#include "io/hdf5_snapshot_reader.h"

#include "io/hdf5_handle.h"

#include <hdf5.h>

#include <array>
#include <cstdio>
#include <stdexcept>
#include <vector>

namespace furrow::io {
namespace {

using detail::Handle;
using detail::QuietHdf5Errors;

struct Reader {
  std::filesystem::path path;
  Handle file;

  explicit Reader(const std::filesystem::path& p) : path(p) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(p, ec))
      throw std::runtime_error("HDF5 file '" + p.string() + "' does not exist");
    file = Handle(H5Fopen(p.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
    if (!file.valid()) fail("opening the file");
  }

  [[noreturn]] void fail(const std::string& what) const {
    std::string detail = detail::last_hdf5_error();
    throw std::runtime_error("HDF5 file '" + path.string() + "': " + what +
                             (detail.empty() ? "" : " (" + detail + ")"));
  }

  std::string read_string(const std::string& name) const {
    Handle dset(H5Dopen2(file.get(), name.c_str(), H5P_DEFAULT), H5Dclose);
    if (!dset.valid()) fail("no dataset '" + name + "'");
    Handle type(H5Dget_type(dset.get()), H5Tclose);
    Handle mem(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(mem.get(), H5T_VARIABLE);
    H5Tset_cset(mem.get(), H5T_CSET_UTF8);
    char* text = nullptr;
    if (H5Dread(dset.get(), mem.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, &text) < 0)
      fail("reading string dataset '" + name + "'");
    std::string out = text != nullptr ? text : "";
    Handle space(H5Dget_space(dset.get()), H5Sclose);
    H5Dvlen_reclaim(mem.get(), space.get(), H5P_DEFAULT, &text);
    return out;
  }

  // Reads an N×cols (cols 0: 1-D of N) dataset into `out` as `mem_type`; returns N.
  template <class T>
  std::size_t read_array(const std::string& name, hsize_t cols, hid_t mem_type,
                         std::vector<T>& out) const {
    Handle dset(H5Dopen2(file.get(), name.c_str(), H5P_DEFAULT), H5Dclose);
    if (!dset.valid()) fail("no dataset '" + name + "'");
    Handle space(H5Dget_space(dset.get()), H5Sclose);
    const int rank = H5Sget_simple_extent_ndims(space.get());
    std::array<hsize_t, 2> dims{0, 0};
    if (rank != (cols == 0 ? 1 : 2) ||
        H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr) < 0 ||
        (cols != 0 && dims[1] != cols))
      fail("dataset '" + name + "' has the wrong shape (expected " +
           (cols == 0 ? std::string("a 1-D array") : std::to_string(cols) + " columns") + ")");
    out.resize(dims[0] * (cols == 0 ? 1 : cols));
    if (!out.empty() &&
        H5Dread(dset.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0)
      fail("reading dataset '" + name + "'");
    return dims[0];
  }

  std::vector<std::string> snapshot_names() const {
    Handle group(H5Gopen2(file.get(), "/snapshots", H5P_DEFAULT), H5Gclose);
    if (!group.valid()) fail("no group '/snapshots'");
    H5G_info_t info;
    if (H5Gget_info(group.get(), &info) < 0) fail("reading group '/snapshots'");
    std::vector<std::string> names;
    for (hsize_t k = 0; k < info.nlinks; ++k) {
      char buf[64];
      if (H5Lget_name_by_idx(group.get(), ".", H5_INDEX_NAME, H5_ITER_INC, k, buf, sizeof buf,
                             H5P_DEFAULT) < 0)
        fail("listing '/snapshots'");
      names.emplace_back(buf);
    }
    return names;
  }
};

std::vector<dem::Vec3> unpack_vec3(const std::vector<double>& v) {
  std::vector<dem::Vec3> out(v.size() / 3);
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = {v[3 * i], v[3 * i + 1], v[3 * i + 2]};
  return out;
}

}  // namespace

std::string read_hdf5_config(const std::filesystem::path& path) {
  const QuietHdf5Errors quiet;
  return Reader(path).read_string("/config");
}

std::size_t read_hdf5_snapshot_count(const std::filesystem::path& path) {
  const QuietHdf5Errors quiet;
  return Reader(path).snapshot_names().size();
}

dem::ParticleState read_hdf5_snapshot(const std::filesystem::path& path, std::size_t index,
                                      double* time_s) {
  const QuietHdf5Errors quiet;
  const Reader r(path);
  const std::vector<std::string> names = r.snapshot_names();
  if (index >= names.size())
    throw std::runtime_error("HDF5 file '" + path.string() + "': no snapshot " +
                             std::to_string(index) + " (it has " + std::to_string(names.size()) +
                             ")");
  const std::string g = "/snapshots/" + names[index];
  if (time_s != nullptr) {
    Handle group(H5Gopen2(r.file.get(), g.c_str(), H5P_DEFAULT), H5Gclose);
    Handle attr(H5Aopen(group.get(), "time", H5P_DEFAULT), H5Aclose);
    if (!attr.valid() || H5Aread(attr.get(), H5T_NATIVE_DOUBLE, time_s) < 0)
      r.fail("no time attribute on '" + g + "'");
  }
  dem::ParticleState s;
  std::vector<double> buf;
  const std::size_t n = r.read_array(g + "/position", 3, H5T_NATIVE_DOUBLE, buf);
  s.position = unpack_vec3(buf);
  auto vec3 = [&](const char* name, std::vector<dem::Vec3>& out) {
    if (r.read_array(g + "/" + name, 3, H5T_NATIVE_DOUBLE, buf) != n)
      r.fail(std::string("dataset '") + g + "/" + name + "' has a different length");
    out = unpack_vec3(buf);
  };
  vec3("velocity", s.velocity);
  vec3("angular_velocity", s.angular_velocity);
  if (r.read_array(g + "/orientation", 4, H5T_NATIVE_DOUBLE, buf) != n)
    r.fail("dataset '" + g + "/orientation' has a different length");
  s.orientation.resize(n);
  for (std::size_t i = 0; i < n; ++i)
    s.orientation[i] = dem::Quat(buf[4 * i], buf[4 * i + 1], buf[4 * i + 2], buf[4 * i + 3]);
  auto scalars = [&](const char* name, auto& out, hid_t type) {
    if (r.read_array(g + "/" + name, 0, type, out) != n)
      r.fail(std::string("dataset '") + g + "/" + name + "' has a different length");
  };
  scalars("radius", s.radius, H5T_NATIVE_DOUBLE);
  scalars("mass", s.mass, H5T_NATIVE_DOUBLE);
  scalars("material", s.material, H5T_NATIVE_UINT16);
  scalars("id", s.id, H5T_NATIVE_UINT32);
  s.force.assign(n, dem::Vec3::Zero());
  s.torque.assign(n, dem::Vec3::Zero());
  s.inv_mass.resize(n);
  s.inv_inertia.resize(n);
  std::uint32_t next = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!(s.mass[i] > 0.0) || !(s.radius[i] > 0.0))
      r.fail("particle " + std::to_string(i) + " of '" + g + "' has a non-positive mass or radius");
    s.inv_mass[i] = 1.0 / s.mass[i];
    s.inv_inertia[i] = 1.0 / (0.4 * s.mass[i] * s.radius[i] * s.radius[i]);  // solid sphere
    next = std::max(next, s.id[i] + 1);
  }
  s.next_id_ = next;
  s.check_consistent();
  return s;
}

}  // namespace furrow::io
