#include "brake/diagnostics/fault_store.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <vector>

namespace brake::diagnostics {

namespace {

int write_all(int fd, const std::uint8_t* data, std::size_t size) noexcept {
  while (size > 0) {
    const auto n = ::write(fd, data, size);
    if (n < 0) {
      if (errno == EINTR) continue;
      return errno;
    }
    data += n;
    size -= static_cast<std::size_t>(n);
  }
  return 0;
}

}  // namespace

FaultStore::FaultStore(std::string directory)
    : directory_(std::move(directory)), path_(directory_ + "/" + kFileName), temporary_(path_ + ".tmp") {}

FaultStore::Loaded FaultStore::load() {
  Loaded loaded;
  const int fd = ::open(path_.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    if (errno != ENOENT) loaded.problem = std::string("cannot read it: ") + std::strerror(errno);
    return loaded;
  }
  loaded.found = true;
  std::vector<std::uint8_t> bytes;
  std::uint8_t chunk[4096];
  ssize_t n;
  // One byte more than a valid file can have: a longer one is refused as padded.
  while ((n = ::read(fd, chunk, sizeof chunk)) > 0 && bytes.size() <= kFaultFileMaxBytes)
    bytes.insert(bytes.end(), chunk, chunk + n);
  const int read_errno = n < 0 ? errno : 0;
  ::close(fd);
  if (read_errno) {
    loaded.problem = std::string("cannot read it: ") + std::strerror(read_errno);
    return loaded;
  }
  auto read = decode_fault_file(bytes);
  if (!read.error.empty()) {
    loaded.problem = read.error;
    const auto rejected = path_ + ".rejected";
    if (::rename(path_.c_str(), rejected.c_str()) != 0)
      loaded.problem += std::string("; could not move it aside: ") + std::strerror(errno);
    return loaded;
  }
  loaded.image = read.image;
  loaded.skipped = read.skipped;
  return loaded;
}

int FaultStore::save(const FaultImage& image) noexcept {
  const auto size = encode_fault_file(image, buffer_);
  const int fd = ::open(temporary_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0640);
  if (fd < 0) return errno;
  int err = write_all(fd, buffer_.data(), size);
  if (!err && ::fsync(fd) != 0) err = errno;
  if (::close(fd) != 0 && !err) err = errno;
  if (!err && ::rename(temporary_.c_str(), path_.c_str()) != 0) err = errno;
  if (err) {
    ::unlink(temporary_.c_str());
    return err;
  }
  // The rename itself is durable only once the directory is.
  const int dir = ::open(directory_.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir < 0) return errno;
  if (::fsync(dir) != 0) err = errno;
  ::close(dir);
  return err;
}

}  // namespace brake::diagnostics
