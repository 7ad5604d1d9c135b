#include "monitor.hpp"

#include <unistd.h>

#include <array>
#include <cstdarg>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <system_error>

#include <poll.h>

#include "brake/proto/candump.hpp"
#include "brake/proto/codec.hpp"
#include "brake/proto/e2e.hpp"
#include "brake/proto/names.hpp"
#include "brake/socketcan/can_socket.hpp"
#include "input.hpp"

namespace brakectl {

namespace {

namespace bp = brake::proto;

[[gnu::format(printf, 2, 3)]] void append(std::string& out, const char* format, ...) {
  char line[256];
  va_list args;
  va_start(args, format);
  std::vsnprintf(line, sizeof line, format, args);
  va_end(args);
  out += line;
}

// The newest values of every message instance, and how often and how well it came.
class TrainView {
 public:
  void frame(const bp::CandumpLine& line) {
    const double t = line.timestamp_s.value_or(last_s_);
    last_s_ = t;
    ++frames_;
    bp::Decoded d;
    const auto error = (line.remote || line.error_frame) ? bp::FrameError::unknown_id : bp::unpack(line.frame, d);
    if (error == bp::FrameError::unknown_id) {
      ++unknown_;
      return;
    }
    auto& s = senders_[key(*d.message, d.instance)];
    s.times[s.count++ % s.times.size()] = t;
    if (error != bp::FrameError::none || !bp::accepted(s.counter.check(d.counter))) {
      ++s.e2e_errors;
      ++e2e_errors_;
      return;
    }
    s.values = d.values;
    s.seen = true;
  }

  double time() const { return last_s_; }

  std::string render() const {
    std::string out;
    append(out, "brake-gateway on the bus at %.2f s: %zu frames, %zu E2E errors, %zu unknown\n", last_s_, frames_, e2e_errors_,
        unknown_);
    if (const auto* g = values(bp::MessageKind::gateway_status, 0)) {
      namespace s = bp::gateway_status;
      append(out, "gateway: mode %s%s  beta_hat %+.3f (final %+.3f)  target %.2f  measured %.2f m/s^2  braking %s\n",
          name_of(bp::kGatewayModeNames, (*g)[s::mode]), (*g)[s::degraded] > 0 ? " (degraded)" : "", (*g)[s::beta_hat],
          (*g)[s::beta_hat_final], (*g)[s::target_decel], (*g)[s::measured_decel],
          (*g)[s::brake_active] > 0 ? "yes" : "no");
    } else {
      append(out, "gateway: no GatewayStatus\n");
    }
    if (const auto* h = values(bp::MessageKind::gateway_health, 0)) {
      namespace s = bp::gateway_health;
      std::string faults;
      for (const auto& bit : bp::kFaultBitNames)
        if (static_cast<unsigned>((*h)[s::fault_flags]) & (1u << bit.value)) faults += " " + std::string(bit.name);
      append(out, "faults:%s  (rejected %.0f, overruns %.0f, bus errors %.0f, dropped %.0f, restarts %.0f; 8-bit counters)\n",
          faults.empty() ? " none" : faults.c_str(), (*h)[s::rejected_frames], (*h)[s::overruns], (*h)[s::bus_errors],
          (*h)[s::tx_dropped], (*h)[s::restarts]);
    }
    if (const auto* c = values(bp::MessageKind::brake_command, 0)) {
      namespace s = bp::brake_command;
      append(out, "command: %s  service level %.0f %%  ATO target %.2f m/s^2%s\n", name_of(bp::kBrakeModeNames, (*c)[s::brake_mode]),
          (*c)[s::service_level], (*c)[s::ato_target_decel], (*c)[s::emergency_traction] > 0 ? "  emergency traction" : "");
    } else {
      append(out, "command: no BrakeCommand\n");
    }
    append(out, "car bogie  axle km/h     target  cylinder  load kPa  slide  backup   ED request/achieved/available kN\n");
    for (std::size_t b = 0; b < bp::kMaxBogies; ++b) {
      const auto* f = values(bp::MessageKind::bogie_feedback, b);
      if (!f) continue;
      const std::size_t car = b / bp::kBogiesPerCar;
      const auto* t = values(bp::MessageKind::car_target, car);
      const auto* ed = values(bp::MessageKind::ed_feedback, car);
      namespace s = bp::bogie_feedback;
      namespace ct = bp::car_target;
      namespace ef = bp::ed_feedback;
      char target[16] = "-";
      if (t)
        std::snprintf(target, sizeof target, "%.0f",
                      (*t)[b % 2 ? ct::bogie2_target_pressure : ct::bogie1_target_pressure] * 1e-3);
      append(out, "%3zu %5zu  %6.1f %6.1f  %6s  %8.0f  %8.0f  %s %s  %-6s",
          car + 1, b % bp::kBogiesPerCar + 1, (*f)[s::axle1_speed] * 3.6, (*f)[s::axle2_speed] * 3.6, target,
          (*f)[s::cylinder_pressure] * 1e-3, (*f)[s::load_pressure] * 1e-3, (*f)[s::axle1_slide] > 0 ? "S" : "-",
          (*f)[s::axle2_slide] > 0 ? "S" : "-", (*f)[s::backup_active] > 0 ? "BACKUP" : "-");
      if (b % bp::kBogiesPerCar == 0 && (ed || t))
        append(out, "   %5.1f/%5.1f/%5.1f", t ? (*t)[ct::ed_force_request] * 1e-3 : 0.0, ed ? (*ed)[ef::ed_force_achieved] * 1e-3 : 0.0,
            ed ? (*ed)[ef::ed_force_available] * 1e-3 : 0.0);
      out += "\n";
    }
    append(out, "senders (frames/s over the last 16, E2E errors):");
    for (const auto& [k, s] : senders_) {
      const auto n = std::min<std::size_t>(s.count, s.times.size());
      const double span = n > 1 ? s.times[(s.count - 1) % s.times.size()] - s.times[(s.count - n) % s.times.size()] : 0;
      append(out, " %s %.0f/%zu", k.c_str(), span > 0 ? static_cast<double>(n - 1) / span : 0.0, s.e2e_errors);
    }
    out += "\n";
    return out;
  }

 private:
  struct Sender {
    bp::CounterChecker counter;
    std::array<double, 16> times{};
    std::size_t count = 0, e2e_errors = 0;
    bool seen = false;
    std::array<double, bp::kMaxSignals> values{};
  };
  static std::string key(const bp::MessageSpec& m, std::size_t instance) { return bp::instance_name(m, instance); }
  template <std::size_t N>
  static const char* name_of(const std::array<bp::ValueName, N>& names, double value) {
    for (const auto& v : names)
      if (v.value == static_cast<int>(value)) return v.name.data();
    return "?";
  }
  const std::array<double, bp::kMaxSignals>* values(bp::MessageKind kind, std::size_t instance) const {
    const auto& m = bp::kCatalogue[static_cast<std::size_t>(kind)];
    const auto it = senders_.find(key(m, instance));
    return it != senders_.end() && it->second.seen ? &it->second.values : nullptr;
  }

  std::map<std::string, Sender> senders_;
  std::size_t frames_ = 0, e2e_errors_ = 0, unknown_ = 0;
  double last_s_ = 0;
};

class Screen {
 public:
  Screen() : ansi_(isatty(STDOUT_FILENO)) {}
  void show(const std::string& view) {
    if (ansi_) std::cout << "\x1b[H\x1b[2J" << view << std::flush;
    else std::cout << view << "\n" << std::flush;
  }

 private:
  bool ansi_;
};

}  // namespace

int monitor(const std::string& interface, const std::string& file, double every_s) {
  TrainView view;
  Screen screen;
  double shown_s = -1e300;
  auto show_if_due = [&] {
    if (view.time() - shown_s < every_s) return;
    shown_s = view.time();
    screen.show(view.render());
  };
  if (!interface.empty()) {
    std::unique_ptr<brake::socketcan::CanSocket> socket;
    try {
      socket = std::make_unique<brake::socketcan::CanSocket>(interface, std::span<const brake::socketcan::Filter>{});
    } catch (const std::system_error& e) {
      std::cerr << "brakectl: " << e.what() << "\n";
      return 2;
    }
    brake::socketcan::Received r;
    for (;;) {
      pollfd p{socket->native_handle(), POLLIN, 0};
      ::poll(&p, 1, static_cast<int>(every_s * 1000));
      while (socket->receive(r) == brake::socketcan::ReceiveResult::frame) {
        bp::CandumpLine line;
        line.timestamp_s = static_cast<double>(r.timestamp.tv_sec) + static_cast<double>(r.timestamp.tv_nsec) * 1e-9;
        line.interface = interface;
        line.frame = r.frame;
        view.frame(line);
      }
      show_if_due();
    }
  }
  std::ifstream storage;
  auto* input = open_input(file, storage);
  if (!input) return 2;
  std::string text, error;
  while (std::getline(*input, text)) {
    if (const auto line = bp::parse_candump_line(text, error)) {
      view.frame(*line);
      show_if_due();
    }
  }
  screen.show(view.render());
  return 0;
}

}  // namespace brakectl
