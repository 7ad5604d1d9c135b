#include "brake/diagnostics/bus_recorder.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <memory>
#include <system_error>
#include <vector>

#include "brake/diagnostics/utc_text.hpp"
#include "brake/proto/candump.hpp"
#include "brake/runtime/periodic_timer.hpp"
#include "brake/socketcan/can_socket.hpp"

namespace brake::diagnostics {

namespace {

namespace fs = std::filesystem;

// Whole, durable, or not at all: a reader never sees half a recording.
int write_file(const std::string& path, const std::string& text) {
  const auto tmp = path + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0640);
  if (fd < 0) return errno;
  int err = 0;
  for (std::size_t done = 0; done < text.size() && !err;) {
    const auto n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno != EINTR) err = errno;
    if (n > 0) done += static_cast<std::size_t>(n);
  }
  if (!err && ::fsync(fd) != 0) err = errno;
  if (::close(fd) != 0 && !err) err = errno;
  if (!err && ::rename(tmp.c_str(), path.c_str()) != 0) err = errno;
  if (err) ::unlink(tmp.c_str());
  return err;
}

}  // namespace

BusRecorder::BusRecorder(std::string interface, std::string directory, const BusRecorderConfig& config)
    : interface_(std::move(interface)),
      directory_(std::move(directory)),
      config_(config),
      recorder_(static_cast<std::size_t>(std::ceil((config.before_s + config.after_s + 2) * config.max_frame_rate)),
                config.before_s, config.after_s) {
  thread_ = std::thread([this] { run(); });
}

BusRecorder::~BusRecorder() {
  stop_.store(true);
  thread_.join();
}

void BusRecorder::trigger(RecordingTrigger why, double wall_s) noexcept {
  trigger_s_.store(wall_s, std::memory_order_relaxed);
  pending_.store(why, std::memory_order_release);
}

void BusRecorder::run() {
  std::unique_ptr<socketcan::CanSocket> socket;
  double next_open_s = 0;
  for (;;) {
    const bool stopping = stop_.load();
    const double now = runtime::wall_s();
    if (!socket && now >= next_open_s) {
      try {
        socket = std::make_unique<socketcan::CanSocket>(interface_, std::span<const socketcan::Filter>{},
                                                        socketcan::error_all);
      } catch (const std::system_error& e) {
        last_error_.store(e.code().value(), std::memory_order_relaxed);
        next_open_s = now + 1.0;
      }
    }
    if (socket) {
      pollfd p{socket->native_handle(), POLLIN, 0};
      ::poll(&p, 1, 50);
      socketcan::Received r;
      for (;;) {
        const auto result = socket->receive(r);
        if (result == socketcan::ReceiveResult::frame || result == socketcan::ReceiveResult::error_frame) {
          RecordedFrame f;
          f.time_s = static_cast<double>(r.timestamp.tv_sec) + static_cast<double>(r.timestamp.tv_nsec) * 1e-9;
          f.frame = r.frame;
          f.error_frame = result == socketcan::ReceiveResult::error_frame;
          if (f.error_frame) f.frame.id = r.error_class;
          recorder_.add(f);
          continue;
        }
        if (result == socketcan::ReceiveResult::network_down || result == socketcan::ReceiveResult::error) {
          socket.reset();  // reopened within a second
          next_open_s = now + 1.0;
        }
        break;
      }
    } else {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    if (const auto why = pending_.exchange(RecordingTrigger::none, std::memory_order_acquire);
        why != RecordingTrigger::none)
      recorder_.trigger(why, trigger_s_.load(std::memory_order_relaxed));
    if (recorder_.window() && (stopping || recorder_.complete(runtime::wall_s()))) write_recording();
    if (stopping) return;
  }
}

void BusRecorder::write_recording() {
  const auto window = *recorder_.window();
  std::string text;
  text.reserve(recorder_.size() * 40);
  recorder_.take([&](const RecordedFrame& f) {
    text += proto::format_candump_log(f.time_s, interface_, f.frame, f.error_frame);
    text += '\n';
  });
  const auto path = directory_ + "/" + utc_text(window.trigger_s, true) + "-" + trigger_name(window.why) + ".log";
  // Made here, not at start: a full or read-only disk costs recordings, never the start.
  std::error_code ec;
  fs::create_directories(directory_, ec);
  const int err = ec ? ec.value() : write_file(path, text);
  last_error_.store(err, std::memory_order_relaxed);
  if (err) return;
  last_why_.store(window.why, std::memory_order_relaxed);
  written_.fetch_add(1, std::memory_order_relaxed);
  prune();
}

void BusRecorder::prune() const {
  std::vector<std::pair<std::string, std::uintmax_t>> files;  // names sort by time
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(directory_, ec))
    if (e.path().extension() == ".log") files.emplace_back(e.path().string(), e.file_size(ec));
  std::sort(files.begin(), files.end());
  std::uintmax_t total = 0;
  for (const auto& f : files) total += f.second;
  // The newest stays, however large.
  for (std::size_t i = 0; i + 1 < files.size() && (files.size() - i > config_.max_files || total > config_.max_bytes);
       ++i) {
    fs::remove(files[i].first, ec);
    total -= files[i].second;
  }
}

}  // namespace brake::diagnostics
