// Checkpoint files: a run's whole state (dem::StateArchive) with what identifies the run,
// written so that a crash at any moment leaves the previous checkpoint intact.
//
// Format (version kCheckpointFormatVersion), little or big endian as the machine that wrote
// it (a checkpoint continues a run on the same kind of machine; results go to HDF5):
//   magic "FURROWCK", u32 format version, then length-prefixed (u64) strings: code version,
//   run kind, resolved configuration; f64 simulated time (s); u64 step; u64 blob count;
//   per blob: name string, u32 element size (B), u64 byte count, bytes; and last a u64
//   FNV-1a checksum of everything before it. A file that is short, has another magic or
//   version, or whose checksum differs is refused with the reason.
//
// Writing: to "<name>.tmp" in the same directory, fsync, rename over the final name, fsync
// the directory. Readers never see a partial file under a final name.
#pragma once

#include "dem/state_archive.h"

#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace furrow::io {

inline constexpr std::uint32_t kCheckpointFormatVersion = 1;

/// A checkpoint that cannot be used: unreadable, truncated, corrupt, or of another format
/// version or run. what() names the file and the reason.
class CheckpointError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct CheckpointHeader {
  std::uint32_t format_version = kCheckpointFormatVersion;
  std::string code_version;     ///< furrowsim version that wrote it
  std::string kind;             ///< scenario kind, e.g. "furrow"
  std::string resolved_config;  ///< the run's full resolved YAML
  double time = 0.0;            ///< s, simulated time of the state
  std::uint64_t step = 0;       ///< coupling (or solver) steps taken
};

struct Checkpoint {
  CheckpointHeader header;
  dem::StateArchive state;
};

/// Writes `cp` to `path` atomically (see above); creates the directory. Throws
/// std::runtime_error naming the file on any I/O failure (the old file, if any, is intact).
void write_checkpoint(const std::filesystem::path& path, const Checkpoint& cp);

/// Reads and verifies a checkpoint; CheckpointError on any problem.
[[nodiscard]] Checkpoint read_checkpoint(const std::filesystem::path& path);

/// The checkpoint files in `dir` ("ckpt_<step>.fck"), newest (highest step) first.
[[nodiscard]] std::vector<std::filesystem::path> list_checkpoints(const std::filesystem::path& dir);

/// File name of the checkpoint at `step` in `dir`.
[[nodiscard]] std::filesystem::path checkpoint_path(const std::filesystem::path& dir,
                                                    std::uint64_t step);

}  // namespace furrow::io
