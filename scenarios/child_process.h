// A child process started with posix_spawn (no fork: safe in an MPI rank and in a
// multithreaded parent), its stdout and stderr in a log file, stdin from /dev/null.
#pragma once

#include <sys/types.h>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace furrow::scenarios {

/// How a child ended: exit_code for a normal exit, or signal (exit_code -1) when killed.
struct ChildExit {
  int exit_code = -1;
  int signal = 0;
  [[nodiscard]] bool ok() const { return exit_code == 0; }
  [[nodiscard]] std::string describe() const;  ///< "exit code 2" / "killed by signal 9"
};

class ChildProcess {
 public:
  /// Starts argv[0] (a path, not searched in PATH) with argv, the parent's environment minus
  /// variables whose names start with one of `drop_prefixes`, plus `set_env` ("NAME=value",
  /// replacing any inherited one). Output goes to `log_path` (truncated). Throws
  /// std::runtime_error naming the program and the reason when it cannot be started.
  static ChildProcess spawn(const std::vector<std::string>& argv,
                            const std::filesystem::path& log_path,
                            const std::vector<std::string>& set_env = {},
                            const std::vector<std::string>& drop_prefixes = {});

  /// The exit status if the child has ended (reaps it), nullopt while it runs.
  std::optional<ChildExit> poll();
  /// Blocks until the child ends.
  ChildExit wait();
  [[nodiscard]] pid_t pid() const { return pid_; }

 private:
  explicit ChildProcess(pid_t pid) : pid_(pid) {}
  pid_t pid_;
};

}  // namespace furrow::scenarios
