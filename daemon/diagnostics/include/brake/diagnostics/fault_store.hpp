#pragma once
// The fault memory on disk, in the service's state directory: read once at
// start, written whole and atomically (a temporary file, fsync, rename, fsync
// of the directory), so that a crash or power loss leaves the last complete
// file. A file that cannot be trusted is moved aside as NAME.rejected and the
// gateway starts with an empty memory.
#include <string>

#include "brake/diagnostics/fault_memory_file.hpp"

namespace brake::diagnostics {

class FaultStore {
 public:
  static constexpr const char* kFileName = "fault-memory.bin";

  explicit FaultStore(std::string directory);

  struct Loaded {
    FaultImage image;
    bool found = false;
    std::string problem;  // why the file was refused (it is then NAME.rejected), or a read error
    std::size_t skipped = 0;
  };
  Loaded load();
  // 0, or the errno of the step that failed; the previous file is then intact.
  // No allocation: the buffer is the store's own.
  int save(const FaultImage& image) noexcept;
  const std::string& path() const noexcept { return path_; }

 private:
  std::string directory_, path_, temporary_;
  FaultFileBuffer buffer_{};
};

}  // namespace brake::diagnostics
