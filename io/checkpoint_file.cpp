#include "io/checkpoint_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>

namespace furrow::io {

namespace fs = std::filesystem;

namespace {

constexpr char kMagic[8] = {'F', 'U', 'R', 'R', 'O', 'W', 'C', 'K'};

std::uint64_t fnv1a(const std::byte* p, std::size_t n, std::uint64_t h = 14695981039346656037ull) {
  for (std::size_t k = 0; k < n; ++k) {
    h ^= static_cast<std::uint64_t>(p[k]);
    h *= 1099511628211ull;
  }
  return h;
}

class Out {
 public:
  template <class T>
  void put(const T& v) {
    const auto* p = reinterpret_cast<const std::byte*>(&v);
    bytes.insert(bytes.end(), p, p + sizeof(T));
  }
  void put_bytes(const std::byte* p, std::size_t n) { bytes.insert(bytes.end(), p, p + n); }
  void put_string(const std::string& s) {
    put(static_cast<std::uint64_t>(s.size()));
    put_bytes(reinterpret_cast<const std::byte*>(s.data()), s.size());
  }
  std::vector<std::byte> bytes;
};

class In {
 public:
  In(const std::vector<std::byte>& b, const fs::path& p) : bytes_(b), path_(p) {}
  template <class T>
  T get(const char* what) {
    need(sizeof(T), what);
    T v;
    std::memcpy(&v, bytes_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  std::string get_string(const char* what) {
    const auto n = get<std::uint64_t>(what);
    need(n, what);
    std::string s(reinterpret_cast<const char*>(bytes_.data() + pos_), n);
    pos_ += n;
    return s;
  }
  void get_bytes(std::vector<std::byte>& out, std::uint64_t n, const char* what) {
    need(n, what);
    out.assign(bytes_.begin() + static_cast<std::ptrdiff_t>(pos_),
               bytes_.begin() + static_cast<std::ptrdiff_t>(pos_ + n));
    pos_ += n;
  }

 private:
  void need(std::uint64_t n, const char* what) const {
    if (n > bytes_.size() - pos_)
      throw CheckpointError("checkpoint '" + path_.string() + "' is truncated (reading " + what +
                            ")");
  }
  const std::vector<std::byte>& bytes_;
  const fs::path& path_;
  std::size_t pos_ = 0;
};

[[noreturn]] void io_fail(const fs::path& p, const std::string& what) {
  throw std::runtime_error("checkpoint '" + p.string() + "': " + what + ": " +
                           std::strerror(errno));
}

// Fault injection for the crash-during-write test (tests/scenarios/test_furrow_resume.cpp):
// FURROW_FAULT_CHECKPOINT_WRITE=k makes the k-th checkpoint this process writes die by
// SIGKILL halfway through its temporary file, as a power cut or a killed job would.
bool fault_now() {
  static int count = 0;
  static const char* env = std::getenv("FURROW_FAULT_CHECKPOINT_WRITE");
  if (env == nullptr) return false;
  return ++count == std::atoi(env);
}

}  // namespace

fs::path checkpoint_path(const fs::path& dir, std::uint64_t step) {
  std::ostringstream name;
  name << "ckpt_";
  name.width(12);
  name.fill('0');
  name << step << ".fck";
  return dir / name.str();
}

void write_checkpoint(const fs::path& path, const Checkpoint& cp) {
  Out o;
  o.put_bytes(reinterpret_cast<const std::byte*>(kMagic), sizeof(kMagic));
  o.put(cp.header.format_version);
  o.put_string(cp.header.code_version);
  o.put_string(cp.header.kind);
  o.put_string(cp.header.resolved_config);
  o.put(cp.header.time);
  o.put(cp.header.step);
  o.put(static_cast<std::uint64_t>(cp.state.size()));
  for (const auto& [name, blob] : cp.state) {
    o.put_string(name);
    o.put(blob.element_size);
    o.put(static_cast<std::uint64_t>(blob.bytes.size()));
    o.put_bytes(blob.bytes.data(), blob.bytes.size());
  }
  o.put(fnv1a(o.bytes.data(), o.bytes.size()));

  if (path.has_parent_path()) fs::create_directories(path.parent_path());
  const fs::path tmp = path.string() + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) io_fail(tmp, "cannot create");
  const bool fault = fault_now();
  std::size_t total = fault ? o.bytes.size() / 2 : o.bytes.size();
  for (std::size_t done = 0; done < total;) {
    const ssize_t w = ::write(fd, o.bytes.data() + done, total - done);
    if (w < 0) {
      if (errno == EINTR) continue;
      ::close(fd);
      io_fail(tmp, "write failed");
    }
    done += static_cast<std::size_t>(w);
  }
  if (fault) {
    ::fsync(fd);
    std::raise(SIGKILL);
  }
  if (::fsync(fd) != 0) {
    ::close(fd);
    io_fail(tmp, "fsync failed");
  }
  if (::close(fd) != 0) io_fail(tmp, "close failed");
  if (std::rename(tmp.c_str(), path.c_str()) != 0) io_fail(path, "rename failed");
  // The rename itself must survive a crash: sync the directory entry.
  const fs::path dir = path.has_parent_path() ? path.parent_path() : fs::path(".");
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

Checkpoint read_checkpoint(const fs::path& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw CheckpointError("checkpoint '" + path.string() + "' cannot be opened");
  std::vector<char> raw((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  std::vector<std::byte> bytes(raw.size());
  std::memcpy(bytes.data(), raw.data(), raw.size());
  if (bytes.size() < sizeof(kMagic) + sizeof(std::uint32_t) + sizeof(std::uint64_t) ||
      std::memcmp(bytes.data(), kMagic, sizeof(kMagic)) != 0)
    throw CheckpointError("checkpoint '" + path.string() +
                          "' is not a furrowsim checkpoint (no FURROWCK header)");
  In in(bytes, path);
  std::vector<std::byte> skip;
  in.get_bytes(skip, sizeof(kMagic), "the header");
  Checkpoint cp;
  cp.header.format_version = in.get<std::uint32_t>("the format version");
  if (cp.header.format_version != kCheckpointFormatVersion)
    throw CheckpointError("checkpoint '" + path.string() + "' has format version " +
                          std::to_string(cp.header.format_version) + "; this furrowsim reads " +
                          "version " + std::to_string(kCheckpointFormatVersion) +
                          " only: rerun the case from the start, or resume with the version "
                          "that wrote it");
  // The checksum covers everything before its own 8 bytes.
  std::uint64_t stored = 0;
  std::memcpy(&stored, bytes.data() + bytes.size() - sizeof(stored), sizeof(stored));
  if (fnv1a(bytes.data(), bytes.size() - sizeof(stored)) != stored)
    throw CheckpointError("checkpoint '" + path.string() +
                          "' is corrupt or incomplete (checksum mismatch)");
  cp.header.code_version = in.get_string("the code version");
  cp.header.kind = in.get_string("the run kind");
  cp.header.resolved_config = in.get_string("the configuration");
  cp.header.time = in.get<double>("the time");
  cp.header.step = in.get<std::uint64_t>("the step");
  const auto n = in.get<std::uint64_t>("the blob count");
  for (std::uint64_t k = 0; k < n; ++k) {
    std::string name = in.get_string("a blob name");
    dem::ArchiveBlob b;
    b.element_size = in.get<std::uint32_t>("a blob");
    in.get_bytes(b.bytes, in.get<std::uint64_t>("a blob"), "a blob");
    cp.state.emplace(std::move(name), std::move(b));
  }
  return cp;
}

std::vector<fs::path> list_checkpoints(const fs::path& dir) {
  std::vector<fs::path> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string n = e.path().filename().string();
    if (n.size() == 21 && n.rfind("ckpt_", 0) == 0 && e.path().extension() == ".fck")
      out.push_back(e.path());
  }
  std::sort(out.begin(), out.end(), [](const fs::path& a, const fs::path& b) {
    return a.filename().string() > b.filename().string();  // zero-padded steps: newest first
  });
  return out;
}

}  // namespace furrow::io
