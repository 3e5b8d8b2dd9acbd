// Shared helpers for the io tests: a self-deleting temporary directory, a small particle
// state with distinct values in every field, and a fork-based "process dies" runner.
#pragma once

#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <string>
#include <system_error>

#include "dem/particle_state.h"
#include "support/temp_dir.h"

namespace furrow::io::test {

using furrow::test::TempDir;

// Filled field by field (not via add_sphere) so the io tests do not depend on the core's
// particle_state.cpp. `salt` shifts every value so two snapshots differ.
inline dem::ParticleState make_state(std::size_t n, double salt = 0.0) {
  dem::ParticleState s;
  for (std::size_t i = 0; i < n; ++i) {
    const double k = static_cast<double>(i) + salt;
    s.position.emplace_back(0.1 * k, -0.2 * k + 1.0 / 3.0, 1e-3 * k * k);
    s.velocity.emplace_back(1.5 + k, -k, 0.25 * k);
    s.angular_velocity.emplace_back(10.0 * k, 0.5, -3.0 - k);
    s.force.emplace_back(-9.81 * (k + 1.0), 1e-12 * k, 2.0);
    s.torque.emplace_back(0.0, 0.0, k);
    s.radius.push_back(0.005 + 1e-4 * k);
    s.mass.push_back(0.0013 + 1e-5 * k);
    s.inv_mass.push_back(1.0 / s.mass.back());
    s.inv_inertia.push_back(1.0);
    s.orientation.emplace_back(Eigen::AngleAxisd(0.1 * k, dem::Vec3::UnitZ()));
    s.material.push_back(static_cast<std::uint16_t>(i % 3 + 7));
    s.id.push_back(static_cast<std::uint32_t>(1000 + 3 * i));
  }
  return s;
}

// Runs `body` in a forked child that then ends with _exit(0), skipping atexit handlers
// (HDF5 closes its files in one), i.e. the way a killed process leaves its files. Objects
// under test must be leaked by `body` (new without delete): locals would be destroyed
// when it returns. Returns the child's exit status (0 if `body` returned, 1 if it threw).
inline int run_in_dying_child(const std::function<void()>& body) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    try {
      body();
    } catch (...) {
      ::_exit(1);
    }
    ::_exit(0);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

inline std::string read_file(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace furrow::io::test
