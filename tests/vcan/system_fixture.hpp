#pragma once
// What the vcan system tests share: the processes under test, a recorder of
// every frame on the bus, decoding. Run inside tests/vm/run-in-vm.
#include <gtest/gtest.h>
#include <poll.h>
#include <sys/socket.h>
#include <time.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <thread>

#include "brake/proto/candump.hpp"
#include "brake/proto/codec.hpp"
#include "brake/socketcan/can_socket.hpp"
#include "process.hpp"

namespace brake::test {

namespace bp = brake::proto;
namespace bs = brake::socketcan;
using namespace std::chrono_literals;


inline constexpr const char* kIface = "vcan0";
inline const std::string kConfig = BRAKE_SOURCE_DIR "/systemd/brake-gateway.toml";

inline std::string tmp(const std::string& name) { return "/tmp/system-test-" + name; }

// A counter in full, from the daemon's exit line ("..., rejected frames 517,
// ..."): the wire's counters wrap at 256, so 512 reads as 0 there.
inline std::uint64_t exit_count(const std::string& log, const std::string& name) {
  const auto at = log.rfind(name + " ");
  return at == std::string::npos ? 0 : std::stoull(log.substr(at + name.size() + 1));
}

inline void run(const std::string& command) { ASSERT_EQ(std::system(command.c_str()), 0) << command; }

inline Process gatewayd(const std::string& mode, const std::string& name, std::vector<std::string> env = {}) {
  return Process({BRAKE_GATEWAYD, "--config", kConfig, "--interface", kIface, "--mode", mode}, tmp(name),
                 std::move(env));
}

inline Process plant(const std::string& scenario, const std::string& name) {
  return Process({BRAKE_PLANT, "--interface", kIface, "--scenario", scenario, "--scenario-dir",
                  BRAKE_SOURCE_DIR "/plant/scenarios", "--json"},
                 tmp(name));
}
// The train as a real-time model, below the gateway's 80, as on a test bench:
// for tests that load the VM, so that what starves is not the physics.
inline Process realtime_plant(const std::string& scenario, const std::string& name) {
  return Process({"chrt", "-f", "70", BRAKE_PLANT, "--interface", kIface, "--scenario", scenario, "--scenario-dir",
                  BRAKE_SOURCE_DIR "/plant/scenarios", "--json"},
                 tmp(name));
}

// friction-0.5 from 60 km/h: the fault tests need a brake application, not the whole stop from 140.
inline std::string short_scenario() {
  const auto file = tmp("friction-0.5-60kmh.toml");
  std::ofstream(file) << "name = \"friction-0.5-60kmh\"\n[train]\nload = \"AW3\"\ninitial_speed_kmh = 60\n"
                         "[friction]\nconstant = 0.5\n[command]\nmode = \"service\"\nlevel = 100\n";
  return file;
}

// brake-gatewayd in decel mode, then brake-plant braking from 60 km/h; returns
// once the brake has been on for `braking`.
struct Braking {
  Process gateway;
  Process train;
};
inline Braking start_braking(const std::string& name, std::chrono::milliseconds braking) {
  auto gw = gatewayd("decel", "gatewayd-" + name);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  auto train = plant(short_scenario(), "plant-" + name);
  std::this_thread::sleep_for(braking);
  return {std::move(gw), std::move(train)};
}

struct Seen {
  double time_s;
  bp::Frame frame;
};

// Now, on the clock of the kernel's receive times (CLOCK_REALTIME): when the
// test acts, as against what the recorder has read so far, which lags on a
// busy guest.
inline double bus_time_now_s() {
  timespec t{};
  clock_gettime(CLOCK_REALTIME, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// Every frame on the bus (or those that pass `filters`), with its kernel
// receive time. 4 MiB of receive buffer: a recorder starved by a busy guest
// must not drop frames, which would look like silences of the units.
class BusRecorder {
 public:
  explicit BusRecorder(std::vector<bs::Filter> filters = {}) : socket_(kIface, filters, 0) {
    const int bytes = 4 << 20;
    setsockopt(socket_.native_handle(), SOL_SOCKET, SO_RCVBUFFORCE, &bytes, sizeof bytes);
    thread_ = std::thread([this] { loop(); });
  }
  ~BusRecorder() {
    stop_ = true;
    thread_.join();
  }
  std::vector<Seen> frames() const {
    std::lock_guard lock(mutex_);
    return frames_;
  }
  std::size_t size() const {
    std::lock_guard lock(mutex_);
    return frames_.size();
  }

 private:
  void loop() {
    while (!stop_) {
      pollfd p{socket_.native_handle(), POLLIN, 0};
      if (poll(&p, 1, 50) <= 0) continue;
      bs::Received r;
      while (socket_.receive(r) == bs::ReceiveResult::frame) {
        std::lock_guard lock(mutex_);
        frames_.push_back({static_cast<double>(r.timestamp.tv_sec) + 1e-9 * static_cast<double>(r.timestamp.tv_nsec),
                           r.frame});
      }
    }
  }
  bs::CanSocket socket_;
  mutable std::mutex mutex_;
  std::vector<Seen> frames_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

inline std::optional<bp::Decoded> decode(const bp::Frame& f) {
  bp::Decoded d;
  if (bp::unpack(f, d) != bp::FrameError::none) return std::nullopt;
  return d;
}

inline bool from_train(const bp::Frame& f) {
  const auto a = bp::find_address(f.id, f.extended);
  return a && a->message->sender != bp::Sender::gateway;
}

// Waits until `predicate(frames)` holds or `timeout` passes.
template <class Predicate>
bool wait_for(const BusRecorder& bus, Predicate predicate, std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    if (predicate(bus.frames())) return true;
    std::this_thread::sleep_for(20ms);
  }
  return false;
}

// Counting the frames with `id` sent after `after_s`, the number of the first
// one for which `predicate(decoded)` holds; 0 when none does.
template <class Predicate>
int nth_frame_until(const std::vector<Seen>& frames, double after_s, std::uint32_t id, Predicate predicate) {
  int n = 0;
  for (const auto& s : frames) {
    if (s.time_s <= after_s || s.frame.id != id) continue;
    ++n;
    const auto d = decode(s.frame);
    if (d && predicate(*d)) return n;
  }
  return 0;
}

// How many frames with this ID decode cleanly.
inline std::size_t decoded_count(const BusRecorder& bus, std::uint32_t id) {
  std::size_t n = 0;
  for (const auto& s : bus.frames()) n += s.frame.id == id && decode(s.frame).has_value();
  return n;
}

inline nlohmann::json last_json_line(const std::string& text) {
  const auto end = text.find_last_not_of('\n');
  const auto start = text.rfind('\n', end);
  return nlohmann::json::parse(text.substr(start == std::string::npos ? 0 : start + 1, end + 1));
}

class System : public ::testing::Test {
 protected:
  void SetUp() override { run(std::string("ip link set ") + kIface + " up"); }
};

}  // namespace brake::test
