// brakectl: the diagnosis tool of the brake gateway's CAN protocol.
//   brakectl decode [FILE] [--json] [--strict]   candump output -> signals
//   brakectl encode MESSAGE SIGNAL=VALUE... [--counter N]
//   brakectl dbc
//   brakectl busload --cars N [--motor-cars M] --period-ms P --bitrate BPS
#include <CLI/CLI.hpp>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "brake/proto/busload.hpp"
#include "brake/proto/candump.hpp"
#include "brake/proto/catalogue.hpp"
#include "brake/proto/codec.hpp"
#include "brake/proto/dbc.hpp"
#include "brake/proto/e2e.hpp"
#include "brake/proto/names.hpp"
#include "brake/proto/dtc.hpp"
#include "brake/proto/uds.hpp"
#include "events.hpp"
#include "input.hpp"
#include "fault_report.hpp"
#include "monitor.hpp"
#include "uds_tester.hpp"

namespace bp = brake::proto;

namespace {

std::string value_text(const bp::SignalSpec& s, double value) {
  for (const auto& v : s.values)
    if (v.value == static_cast<int>(value)) return std::string(v.name) + "(" + std::to_string(v.value) + ")";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", value);
  return s.unit.empty() ? std::string(buf) : std::string(buf) + " " + std::string(s.unit);
}

struct DecodeStats {
  std::size_t frames = 0, decoded = 0, unknown = 0, e2e_errors = 0, malformed = 0;
};

class Decoder {
 public:
  Decoder(bool json) : json_(json) {}

  void line(std::string_view text, std::size_t number) {
    std::string error;
    auto parsed = bp::parse_candump_line(text, error);
    if (!parsed) {
      if (!error.empty()) {
        ++stats_.malformed;
        std::cerr << "brakectl: line " << number << ": " << error << "\n";
      }
      return;
    }
    ++stats_.frames;
    frame(*parsed);
  }

  const DecodeStats& stats() const { return stats_; }

 private:
  void frame(const bp::CandumpLine& line) {
    nlohmann::json j;
    std::string text;
    if (line.timestamp_s) {
      char buf[32];
      std::snprintf(buf, sizeof buf, "(%.6f) ", *line.timestamp_s);
      text += buf;
      j["timestamp"] = *line.timestamp_s;
    }
    text += line.interface + " " + bp::format_cansend(line.frame);
    j["interface"] = line.interface;
    j["frame"] = bp::format_cansend(line.frame);
    bp::Decoded decoded;
    const auto error = (line.remote || line.error_frame) ? bp::FrameError::unknown_id : bp::unpack(line.frame, decoded);
    if (error == bp::FrameError::unknown_id) {
      ++stats_.unknown;
      text += line.error_frame ? " error-frame" : (line.remote ? " remote-request" : " unknown");
      j["message"] = nullptr;
      j["error_frame"] = line.error_frame;
      emit(text, j);
      return;
    }
    const auto& m = *decoded.message;
    text += " " + bp::instance_name(m, decoded.instance) + " from " + bp::sender_node(m, decoded.instance);
    j["message"] = bp::instance_name(m, decoded.instance);
    j["sender"] = bp::sender_node(m, decoded.instance);
    std::string e2e(bp::to_string(error));
    if (error == bp::FrameError::none) {
      const auto verdict = checkers_[static_cast<std::size_t>(m.kind)][decoded.instance].check(decoded.counter);
      e2e = bp::accepted(verdict) ? "ok" : std::string(bp::to_string(verdict));
      if (!bp::accepted(verdict)) ++stats_.e2e_errors;
      else ++stats_.decoded;
      j["counter"] = decoded.counter;
      text += " counter=" + std::to_string(decoded.counter);
      auto& signals = j["signals"];
      for (std::size_t i = 0; i < m.signals.size(); ++i) {
        const auto& s = m.signals[i];
        text += " " + std::string(s.name) + "=" + value_text(s, decoded.values[i]);
        signals[std::string(s.name)] = {{"value", decoded.values[i]}, {"unit", s.unit}};
      }
    } else {
      ++stats_.e2e_errors;
      if (error == bp::FrameError::out_of_range) e2e += "(" + std::string(m.signals[decoded.bad_signal].name) + ")";
    }
    text += " e2e=" + e2e;
    j["e2e"] = e2e;
    emit(text, j);
  }

  void emit(const std::string& text, const nlohmann::json& j) {
    if (json_) std::cout << j.dump() << "\n";
    else std::cout << text << "\n";
  }

  bool json_;
  DecodeStats stats_;
  std::array<std::array<bp::CounterChecker, bp::kMaxBogies>, bp::kMessageKinds> checkers_{};
};

int decode(const std::string& file, bool json, bool strict) {
  std::ifstream storage;
  auto* input = brakectl::open_input(file, storage);
  if (!input) return 2;
  Decoder decoder(json);
  std::string text;
  for (std::size_t number = 1; std::getline(*input, text); ++number) decoder.line(text, number);
  const auto& s = decoder.stats();
  std::cerr << "brakectl: frames=" << s.frames << " decoded=" << s.decoded << " unknown=" << s.unknown
            << " e2e_errors=" << s.e2e_errors << " malformed=" << s.malformed << "\n";
  return (strict && (s.e2e_errors || s.malformed)) ? 1 : 0;
}

int encode(const std::string& message, const std::vector<std::string>& assignments, unsigned counter) {
  const auto address = bp::find_instance(message);
  if (!address) {
    std::cerr << "brakectl: unknown message '" << message << "'\n";
    return 2;
  }
  const auto& m = *address->message;
  std::array<double, bp::kMaxSignals> values{};
  for (std::size_t i = 0; i < m.signals.size(); ++i)
    values[i] = std::clamp(0.0, m.signals[i].minimum, m.signals[i].maximum);
  for (const auto& a : assignments) {
    const auto eq = a.find('=');
    if (eq == std::string::npos) {
      std::cerr << "brakectl: expected SIGNAL=VALUE, got '" << a << "'\n";
      return 2;
    }
    const auto name = a.substr(0, eq);
    const auto index = bp::find_signal(m, name);
    if (!index) {
      std::cerr << "brakectl: message " << m.name << " has no signal '" << name << "'\n";
      return 2;
    }
    const auto& s = m.signals[*index];
    double value = 0;
    bool named = false;
    for (const auto& v : s.values)
      if (v.name == a.substr(eq + 1)) value = v.value, named = true;
    if (!named) {
      try {
        std::size_t used = 0;
        value = std::stod(a.substr(eq + 1), &used);
        if (used != a.size() - eq - 1) throw std::invalid_argument("trailing");
      } catch (const std::exception&) {
        std::cerr << "brakectl: " << name << ": '" << a.substr(eq + 1) << "' is not a number\n";
        return 2;
      }
    }
    if (!(value >= s.minimum && value <= s.maximum)) {
      std::cerr << "brakectl: " << name << "=" << value << " out of range [" << s.minimum << ", " << s.maximum
                << "] " << s.unit << "\n";
      return 2;
    }
    values[*index] = value;
  }
  bp::Frame frame;
  const auto result = bp::pack(m, address->instance, static_cast<std::uint8_t>(counter),
                               std::span(values.data(), m.signals.size()), frame);
  if (!result.ok) {
    std::cerr << "brakectl: cannot pack " << m.signals[result.bad_signal].name << "\n";
    return 2;
  }
  std::cout << bp::format_cansend(frame) << "\n";
  return 0;
}

int busload(std::size_t cars, std::size_t motor_cars, double period_ms, double bitrate) {
  const auto b = bp::periodic_busload(cars, motor_cars, period_ms / 1000.0, bitrate);
  auto row = [](const char* name, const bp::Direction& d) {
    std::printf("%-13s %3zu frames/period %9.0f bit/s %6.2f %%\n", name, d.frames_per_period, d.bits_per_second,
                100.0 * d.load);
  };
  std::printf("worst case (canframelen -w), %zu cars (%zu motor), period %.3g ms, %.0f bit/s\n", cars, motor_cars,
              period_ms, bitrate);
  row("to gateway", b.to_gateway);
  row("from gateway", b.from_gateway);
  row("total", b.total);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"brakectl: decode, encode and describe the brake gateway's CAN protocol", "brakectl"};
  app.set_version_flag("--version", BRAKE_VERSION);
  app.require_subcommand(1);

  auto* dec = app.add_subcommand("decode", "Decode candump output (screen or -L log format) from FILE or stdin");
  std::string file;
  bool json = false, strict = false;
  dec->add_option("file", file, "candump output; '-' or none for stdin");
  dec->add_flag("--json", json, "One JSON object per frame");
  dec->add_flag("--strict", strict, "Exit 1 when any frame fails E2E or any line is malformed");

  auto* enc = app.add_subcommand("encode", "Print a frame in cansend syntax with counter and CRC filled in");
  std::string message;
  std::vector<std::string> assignments;
  unsigned counter = 0;
  enc->add_option("message", message, "Message instance, e.g. BrakeCommand or BogieFeedback_C1B2")->required();
  enc->add_option("signals", assignments, "SIGNAL=VALUE in SI units (enums by name or number)");
  enc->add_option("--counter", counter, "Alive counter 0..15")->check(CLI::Range(0u, 15u));

  app.add_subcommand("dbc", "Print the DBC generated from the catalogue");
  app.add_subcommand("dtc-table", "Print every diagnostic trouble code: code, name, sender, meaning, action");
  app.add_subcommand("did-table", "Print every UDS data identifier: number, name, length, meaning");
  auto* dtc = app.add_subcommand("dtc", "Print the DTCs stored in a fault memory file, with status and snapshot");
  std::string fault_file = "/var/lib/brake-gateway/fault-memory.bin";
  dtc->add_option("file", fault_file, "The gateway's fault memory")->capture_default_str();
  dtc->add_flag("--json", json, "One JSON object per DTC");
  auto* mon = app.add_subcommand("monitor", "A live view of the train as the bus shows it (interface or candump -L)");
  std::string monitor_interface;
  double every_s = 0.25;
  mon->add_option("--interface", monitor_interface, "Read this CAN interface (default: candump -L from FILE or stdin)");
  mon->add_option("file", file, "candump -L output; '-' or none for stdin");
  mon->add_option("--every", every_s, "Seconds of bus time between views")->check(CLI::Range(0.01, 60.0));
  auto* events = app.add_subcommand("events", "List the event recordings (candump -L files) with trigger and time");
  std::string events_dir = "/var/lib/brake-gateway/recordings";
  events->add_option("dir", events_dir, "Where brake-gatewayd writes them")->capture_default_str();

  auto* uds = app.add_subcommand("uds", "A UDS tester for brake-gatewayd over ISO-TP: session, read, dtc, clear, send");
  uds->require_subcommand(1);
  brakectl::UdsTarget target;
  uds->add_option("--interface", target.interface, "CAN interface")->required();
  uds->add_option("--request-id", target.request_id, "CAN ID the gateway listens on (uds.request_id)")
      ->capture_default_str()->check(CLI::Range(0u, 0x7FFu));
  uds->add_option("--response-id", target.response_id, "CAN ID the gateway answers on (uds.response_id)")
      ->capture_default_str()->check(CLI::Range(0u, 0x7FFu));
  uds->add_option("--timeout-ms", target.timeout_ms, "How long to wait for each answer")
      ->capture_default_str()->check(CLI::Range(10, 60000));
  uds->add_option("--padding", target.padding, "Pad request frames to 8 bytes with this byte; -1: no padding")
      ->capture_default_str()->check(CLI::Range(-1, 0xFF));
  auto* uds_session = uds->add_subcommand("session", "DiagnosticSessionControl: default or extended");
  std::string session = "default";
  uds_session->add_option("session", session)->check(CLI::IsMember({"default", "extended"}))->capture_default_str();
  auto* uds_read = uds->add_subcommand("read", "ReadDataByIdentifier: every DID, or those named\n" + bp::uds::did_table());
  std::vector<std::string> dids;
  uds_read->add_option("did", dids, "DID names or hex numbers");
  auto* uds_dtc = uds->add_subcommand("dtc", "ReadDTCInformation: the DTCs matching a status mask, with snapshots");
  unsigned mask = 0x2D;
  uds_dtc->add_option("--mask", mask, "Status mask (0x2D: failed, pending, confirmed or failed since clear)")
      ->check(CLI::Range(1u, 0xFFu));
  uds_dtc->add_flag("--json", json, "One JSON object per DTC");
  auto* uds_clear = uds->add_subcommand("clear", "Unlock with the secret, then ClearDiagnosticInformation");
  std::string secret_file, clear_code;
  uds_clear->add_option("--secret-file", secret_file, "The gateway's uds.secret_file (mode 0600)")->required();
  uds_clear->add_option("dtc", clear_code, "One DTC (U1100-87), or all (the default)");
  auto* uds_send = uds->add_subcommand("send", "One raw request in hex bytes; prints the raw response");
  std::vector<std::string> raw;
  uds_send->add_option("bytes", raw, "e.g. 22 F1 95")->required();

  auto* bus = app.add_subcommand("busload", "Worst-case bus load of the periodic frame set");
  std::size_t cars = 2, motor_cars = 0;
  double period_ms = 10, bitrate = 500000;
  bus->add_option("--cars", cars, "Cars in the train")->check(CLI::Range(std::size_t{1}, bp::kMaxCars));
  bus->add_option("--motor-cars", motor_cars, "Motor cars (default: all, the worst case)");
  bus->add_option("--period-ms", period_ms, "Control period")->check(CLI::PositiveNumber);
  bus->add_option("--bitrate", bitrate, "Bus bitrate in bit/s")->check(CLI::PositiveNumber);

  CLI11_PARSE(app, argc, argv);
  if (*dec) return decode(file, json, strict);
  if (*enc) return encode(message, assignments, counter);
  if (app.got_subcommand("dbc")) {
    std::cout << bp::make_dbc();
    return 0;
  }
  if (app.got_subcommand("dtc-table")) {
    std::cout << bp::dtc_table();
    return 0;
  }
  if (app.got_subcommand("did-table")) {
    std::cout << bp::uds::did_table();
    return 0;
  }
  if (*dtc) return brakectl::print_fault_memory(fault_file, json);
  if (*events) return brakectl::list_events(events_dir);
  if (*mon) return brakectl::monitor(monitor_interface, file, every_s);
  if (*uds_session) return brakectl::uds_session(target, session);
  if (*uds_read) return brakectl::uds_read(target, dids);
  if (*uds_dtc) return brakectl::uds_dtc(target, static_cast<std::uint8_t>(mask), json);
  if (*uds_clear) return brakectl::uds_clear(target, secret_file, clear_code);
  if (*uds_send) return brakectl::uds_send(target, raw);
  if (motor_cars == 0 || motor_cars > cars) motor_cars = cars;
  return busload(cars, motor_cars, period_ms, bitrate);
}
