#include "scenarios/child_process.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

extern char** environ;

namespace furrow::scenarios {

namespace {

ChildExit decode(int status) {
  ChildExit e;
  if (WIFEXITED(status)) {
    e.exit_code = WEXITSTATUS(status);
  } else if (WIFSIGNALED(status)) {
    e.signal = WTERMSIG(status);
  }
  return e;
}

bool name_is(const std::string& entry, const std::string& name_eq) {
  return entry.compare(0, name_eq.size(), name_eq) == 0;
}

}  // namespace

std::string ChildExit::describe() const {
  if (exit_code >= 0) return "exit code " + std::to_string(exit_code);
  if (signal != 0) return "killed by signal " + std::to_string(signal);
  return "ended abnormally";
}

ChildProcess ChildProcess::spawn(const std::vector<std::string>& argv,
                                 const std::filesystem::path& log_path,
                                 const std::vector<std::string>& set_env,
                                 const std::vector<std::string>& drop_prefixes) {
  if (argv.empty()) throw std::invalid_argument("ChildProcess::spawn: empty argv");
  std::vector<std::string> env;
  for (char** e = environ; e != nullptr && *e != nullptr; ++e) {
    const std::string entry(*e);
    bool keep = true;
    for (const std::string& p : drop_prefixes) keep = keep && !name_is(entry, p);
    for (const std::string& s : set_env)
      keep = keep && !name_is(entry, s.substr(0, s.find('=') + 1));
    if (keep) env.push_back(entry);
  }
  env.insert(env.end(), set_env.begin(), set_env.end());

  std::vector<char*> cargv, cenv;
  for (const std::string& a : argv) cargv.push_back(const_cast<char*>(a.c_str()));
  cargv.push_back(nullptr);
  for (const std::string& a : env) cenv.push_back(const_cast<char*>(a.c_str()));
  cenv.push_back(nullptr);

  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  const std::string log = log_path.string();
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, argv[0].c_str(), &fa, nullptr, cargv.data(), cenv.data());
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0)
    throw std::runtime_error("cannot start '" + argv[0] + "' (output to " + log +
                             "): " + std::strerror(rc));
  return ChildProcess(pid);
}

std::optional<ChildExit> ChildProcess::poll() {
  int status = 0;
  const pid_t r = ::waitpid(pid_, &status, WNOHANG);
  if (r == 0) return std::nullopt;
  if (r < 0)
    throw std::runtime_error("waitpid(" + std::to_string(pid_) + "): " + std::strerror(errno));
  return decode(status);
}

ChildExit ChildProcess::wait() {
  int status = 0;
  pid_t r = 0;
  do {
    r = ::waitpid(pid_, &status, 0);
  } while (r < 0 && errno == EINTR);
  if (r < 0)
    throw std::runtime_error("waitpid(" + std::to_string(pid_) + "): " + std::strerror(errno));
  return decode(status);
}

}  // namespace furrow::scenarios
