#include "brake/config/gateway_config.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <boost/crc.hpp>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "brake/proto/catalogue.hpp"
#include "brake/proto/uds.hpp"

namespace brake::config {
namespace {

constexpr double kKmh = 1 / 3.6;

// Plain numbers, each read into one member: the tables are both the parser
// and, with the keys read one by one below, the schema.
template <class Struct>
struct NumberKey {
  const char* key;
  double Struct::*member;
};
constexpr NumberKey<control::ControlConfig> kControlNumbers[] = {
    {"control.lambda_per_s", &control::ControlConfig::lambda_per_s},
    {"control.delay_s", &control::ControlConfig::delay_s},
    {"control.dead_zone_mps2", &control::ControlConfig::dead_zone_mps2},
    {"control.beta_limit_mps2", &control::ControlConfig::beta_limit_mps2},
    {"control.beta_rate_mps3", &control::ControlConfig::beta_rate_mps3},
    {"control.slide_hold_s", &control::ControlConfig::slide_hold_s},
    {"control.slide_confirm_s", &control::ControlConfig::slide_confirm_s},
    {"control.slide_slip_mps", &control::ControlConfig::slide_slip_mps},
    {"control.slide_slip_ratio", &control::ControlConfig::slide_slip_ratio},
    {"control.ride_through_s", &control::ControlConfig::ride_through_s},
    {"control.adaptive_lambda_per_s", &control::ControlConfig::adaptive_lambda_per_s},
    {"control.adaptive_min_delay_s", &control::ControlConfig::adaptive_min_delay_s},
    {"control.adaptive_settled_sd_mps2", &control::ControlConfig::adaptive_settled_sd_mps2},
    {"control.adaptive_dead_zone_mps2", &control::ControlConfig::adaptive_dead_zone_mps2},
    {"control.adaptive_inner_dead_zone_mps2", &control::ControlConfig::adaptive_inner_dead_zone_mps2},
    {"control.adaptive_inner_time_s", &control::ControlConfig::adaptive_inner_time_s},
    {"control.adaptive_rate_mps3", &control::ControlConfig::adaptive_rate_mps3},
    {"control.adaptive_slide_recovery_mps3", &control::ControlConfig::adaptive_slide_recovery_mps3},
    {"control.adaptive_creep_lookback_s", &control::ControlConfig::adaptive_creep_lookback_s},
    {"control.adaptive_creep_release_s", &control::ControlConfig::adaptive_creep_release_s},
    {"control.adaptive_ed_lag_s", &control::ControlConfig::adaptive_ed_lag_s},
    {"control.adaptive_ep_lead_s", &control::ControlConfig::adaptive_ep_lead_s},
    {"control.adaptive_trim_limit_mps2", &control::ControlConfig::adaptive_trim_limit_mps2},
    {"control.adaptive_trim_time_s", &control::ControlConfig::adaptive_trim_time_s},
    {"control.pi_kp", &control::ControlConfig::pi_kp},
    {"control.pi_ki", &control::ControlConfig::pi_ki},
    {"control.pi_limit_mps2", &control::ControlConfig::pi_limit_mps2},
    {"control.measured_decel_tau_s", &control::ControlConfig::measured_decel_tau_s},
    {"control.reference_decel_limit_mps2", &control::ControlConfig::reference_decel_limit_mps2},
    {"control.reference_accel_limit_mps2", &control::ControlConfig::reference_accel_limit_mps2}};
constexpr NumberKey<control::BrakeEquipment> kBrakeNumbers[] = {
    {"brake.cylinder_area_m2", &control::BrakeEquipment::cylinder_area_m2},
    {"brake.spring_force_n", &control::BrakeEquipment::spring_force_n},
    {"brake.brake_ratio", &control::BrakeEquipment::brake_ratio},
    {"brake.efficiency", &control::BrakeEquipment::efficiency},
    {"brake.preset_friction_motor", &control::BrakeEquipment::preset_friction_motor},
    {"brake.preset_friction_trailer", &control::BrakeEquipment::preset_friction_trailer}};
constexpr NumberKey<control::SupervisionConfig> kSupervisionNumbers[] = {
    {"supervision.decel_margin_ratio", &control::SupervisionConfig::decel_margin_ratio},
    {"supervision.decel_margin_min_mps2", &control::SupervisionConfig::decel_margin_min_mps2},
    {"supervision.decel_margin_mps2", &control::SupervisionConfig::decel_margin_mps2},
    {"supervision.decel_time_s", &control::SupervisionConfig::decel_time_s},
    {"supervision.decel_from_s", &control::SupervisionConfig::decel_from_s},
    {"supervision.bogie_time_s", &control::SupervisionConfig::bogie_time_s},
    {"supervision.cylinder_dead_time_s", &control::SupervisionConfig::cylinder_dead_time_s},
    {"supervision.cylinder_tau_s", &control::SupervisionConfig::cylinder_tau_s},
    {"supervision.load_margin", &control::SupervisionConfig::load_margin},
    {"supervision.load_time_s", &control::SupervisionConfig::load_time_s},
    {"supervision.load_limit_margin", &control::SupervisionConfig::load_limit_margin}};
constexpr NumberKey<control::TrainConfig> kTrainNumbers[] = {
    {"curves.fast_decel_mps2", &control::TrainConfig::fast_decel_mps2},
    {"curves.emergency_decel_mps2", &control::TrainConfig::emergency_decel_mps2},
    {"limits.jerk_limit_mps3", &control::TrainConfig::jerk_limit_mps3},
    {"limits.design_adhesion", &control::TrainConfig::design_adhesion}};

// The schema: every key the file may have.
const std::vector<std::string>& known_keys() {
  static const std::vector<std::string> keys = [] {
    std::vector<std::string> k = {
        "can.interface",
        "realtime.priority", "realtime.cpu", "realtime.lock_memory",
        "recorder.enabled", "recorder.before_s", "recorder.after_s", "recorder.max_files", "recorder.max_total_mib",
        "uds.enabled", "uds.request_id", "uds.response_id", "uds.session_timeout_s", "uds.padding", "uds.secret_file",
        "redundancy.enabled", "redundancy.node", "redundancy.priority", "redundancy.takeover_periods",
        "redundancy.listen_ms",
        "timeouts.command_ms", "timeouts.feedback_ms", "timeouts.ed_ms",
        "control.mode", "control.period_ms", "control.slide_rule",
        "train.cars[].motor", "train.cars[].tare_mass_kg", "train.cars[].aw3_payload_kg",
        "train.cars[].rotating_mass_factor",
        "brake.cylinders_per_bogie",
        "load.air_spring_aw0_kpa", "load.air_spring_aw3_kpa",
        "curves.full_service", "curves.ed_capability",
        "limits.max_cylinder_pressure_kpa", "limits.pressure_rate_limit_kpa_per_s",
        "supervision.min_speed_kmh", "supervision.bogie_band_kpa",
        "holding.speed_kmh", "holding.pressure_fraction", "holding.release_time_s", "holding.rollback_kmh"};
    for (const auto& n : kControlNumbers) k.emplace_back(n.key);
    for (const auto& n : kBrakeNumbers) k.emplace_back(n.key);
    for (const auto& n : kTrainNumbers) k.emplace_back(n.key);
    for (const auto& n : kSupervisionNumbers) k.emplace_back(n.key);
    return k;
  }();
  return keys;
}

// Curves are written in km/h (and kN), as brake engineers read them.
control::Curve curve(const Reader& r, const std::string& key, const control::Curve& fallback, double y_scale,
                     double y_hi) {
  auto points = r.pairs(key, 0, 0, y_hi);
  if (points.empty()) {
    if (r.find(key)) r.fail(key, "at least one point");
    return fallback;
  }
  for (auto& p : points) p = {p.x * kKmh, p.y * y_scale};
  control::Curve c;
  c.assign(points);  // pairs() checked the count and order
  return c;
}

}  // namespace

GatewayConfig parse_gateway_config(std::string_view toml_text, const std::string& file_name) {
  const toml::table root = parse_toml(toml_text, file_name);
  const Reader r(root, file_name);
  r.only_known_keys(known_keys());
  GatewayConfig g;
  g.interface = r.text("can.interface", g.interface);
  if (g.interface.empty() || g.interface.size() >= 16 || g.interface.find('/') != std::string::npos)
    r.fail("can.interface", "a network interface name (at most 15 characters)");

  g.realtime.priority = static_cast<int>(r.integer("realtime.priority", g.realtime.priority, 0, 99));
  g.realtime.cpu = static_cast<int>(r.integer("realtime.cpu", g.realtime.cpu, -1, 1023));
  g.realtime.lock_memory = r.boolean("realtime.lock_memory", g.realtime.lock_memory);
  g.recorder.enabled = r.boolean("recorder.enabled", g.recorder.enabled);
  g.recorder.before_s = r.number("recorder.before_s", g.recorder.before_s, 1, 120);
  g.recorder.after_s = r.number("recorder.after_s", g.recorder.after_s, 1, 120);
  g.recorder.max_files = static_cast<int>(r.integer("recorder.max_files", g.recorder.max_files, 1, 1000));
  g.recorder.max_total_mib = r.number("recorder.max_total_mib", g.recorder.max_total_mib, 1, 100000);

  g.uds.enabled = r.boolean("uds.enabled", g.uds.enabled);
  auto uds_id = [&](const char* key, std::uint32_t fallback) {
    const auto id = static_cast<std::uint32_t>(r.integer(key, fallback, 0, 0x7FF));
    if (const auto a = proto::find_address(id, false))
      r.fail(key, "an ID the brake protocol uses (" + std::string(a->message->name) + ")");
    return id;
  };
  g.uds.request_id = uds_id("uds.request_id", g.uds.request_id);
  g.uds.response_id = uds_id("uds.response_id", g.uds.response_id);
  if (g.uds.request_id == g.uds.response_id) {
    const bool response_given = r.find("uds.response_id");
    r.fail(response_given ? "uds.response_id" : "uds.request_id",
           response_given ? "the same ID as uds.request_id" : "the same ID as uds.response_id");
  }
  g.uds.session_timeout_s = r.number("uds.session_timeout_s", g.uds.session_timeout_s, 1, 60);
  g.uds.padding = static_cast<int>(r.integer("uds.padding", g.uds.padding, -1, 0xFF));
  g.uds.secret_file = r.text("uds.secret_file", g.uds.secret_file);

  auto& red = g.redundancy;
  red.enabled = r.boolean("redundancy.enabled", red.enabled);
  red.node = static_cast<std::uint8_t>(r.integer("redundancy.node", red.node, 0, static_cast<std::int64_t>(proto::kMaxGatewayNodes) - 1));
  red.priority = static_cast<std::uint8_t>(r.integer("redundancy.priority", red.priority, 1, 15));
  // Two at least: one period of silence cannot tell a dead master from this unit's own dead bus.
  red.takeover_periods = static_cast<unsigned>(r.integer("redundancy.takeover_periods", red.takeover_periods, 2, 50));
  red.listen_s = static_cast<double>(r.integer("redundancy.listen_ms", std::lround(red.listen_s * 1e3), 10, 10000)) * 1e-3;

  auto& k = g.control.control;
  if (r.find("control.mode")) {
    const auto mode = control::mode_from_name(r.text("control.mode", ""));
    if (!mode) r.fail("control.mode", "expected " + control::mode_list());
    k.mode = *mode;
  }
  k.period_s = static_cast<double>(r.integer("control.period_ms", 10, 1, 100)) * 1e-3;
  auto timeout = [&](const char* key, double fallback_s) {
    const double s = static_cast<double>(r.integer(key, std::lround(fallback_s * 1e3), 1, 10000)) * 1e-3;
    if (s < k.period_s) r.fail(key, "shorter than one control period");
    return s;
  };
  g.timeouts.command_s = timeout("timeouts.command_ms", g.timeouts.command_s);
  g.timeouts.feedback_s = timeout("timeouts.feedback_ms", g.timeouts.feedback_s);
  g.timeouts.ed_s = timeout("timeouts.ed_ms", g.timeouts.ed_s);
  // The partner's absence is judged on its frames of the last takeover time: at least two of them.
  if (red.enabled && red.listen_s < 2 * red.takeover_periods * k.period_s)
    r.fail("redundancy.listen_ms", "shorter than two takeover times");

  // Ranges here only keep values finite and sane; control::validate() below has the engineering limits.
  auto num = [&](const std::string& key, double fallback) { return r.number(key, fallback, -1e9, 1e9); };
  for (const auto& n : kControlNumbers) k.*n.member = num(n.key, k.*n.member);
  constexpr control::SlideRule kSlideRules[] = {control::SlideRule::hold, control::SlideRule::rise_or_hold};
  k.slide_rule = kSlideRules[r.choice("control.slide_rule", 0, {"hold", "rise_or_hold"})];

  auto& t = g.control.train;
  if (const auto cars = r.array_size("train.cars"); cars > 0) {
    if (cars > control::kMaxCars) r.fail("train.cars", "1 to 8 cars");
    t.car_count = cars;
    for (std::size_t i = 0; i < cars; ++i) {
      const std::string car = "train.cars[" + std::to_string(i) + "].";
      if (!r.find(car + "motor")) r.fail("train.cars", "car " + std::to_string(i + 1) + " needs motor = true|false");
      const bool motor = r.boolean(car + "motor", false);
      t.cars[i] = {.motor = motor,
                   .tare_mass_kg = num(car + "tare_mass_kg", 35000),
                   .aw3_payload_kg = num(car + "aw3_payload_kg", 10000),
                   .rotating_mass_factor = num(car + "rotating_mass_factor", motor ? 0.10 : 0.06)};
    }
  }
  auto& b = t.brake;
  b.cylinders_per_bogie = static_cast<int>(r.integer("brake.cylinders_per_bogie", b.cylinders_per_bogie, 1, 8));
  for (const auto& n : kBrakeNumbers) b.*n.member = num(n.key, b.*n.member);
  for (const auto& n : kTrainNumbers) t.*n.member = num(n.key, t.*n.member);
  t.load.air_spring_aw0_pa = num("load.air_spring_aw0_kpa", t.load.air_spring_aw0_pa * 1e-3) * 1e3;
  t.load.air_spring_aw3_pa = num("load.air_spring_aw3_kpa", t.load.air_spring_aw3_pa * 1e-3) * 1e3;
  t.full_service_decel = curve(r, "curves.full_service", t.full_service_decel, 1, 2.0);
  t.ed_capability_per_motor_car = curve(r, "curves.ed_capability", t.ed_capability_per_motor_car, 1e3, 400);
  t.max_cylinder_pressure_pa = num("limits.max_cylinder_pressure_kpa", t.max_cylinder_pressure_pa * 1e-3) * 1e3;
  t.pressure_rate_limit_pa_per_s =
      num("limits.pressure_rate_limit_kpa_per_s", t.pressure_rate_limit_pa_per_s * 1e-3) * 1e3;

  auto& v = g.control.supervision;
  for (const auto& n : kSupervisionNumbers) v.*n.member = num(n.key, v.*n.member);
  v.min_speed_mps = num("supervision.min_speed_kmh", v.min_speed_mps * 3.6) * kKmh;
  v.bogie_band_pa = num("supervision.bogie_band_kpa", v.bogie_band_pa * 1e-3) * 1e3;
  auto& h = g.control.holding;
  h.speed_mps = num("holding.speed_kmh", h.speed_mps * 3.6) * kKmh;
  h.pressure_fraction = num("holding.pressure_fraction", h.pressure_fraction);
  h.release_time_s = num("holding.release_time_s", h.release_time_s);
  h.rollback_mps = num("holding.rollback_kmh", h.rollback_mps * 3.6) * kKmh;

  const auto errors = control::validate(g.control);
  if (!errors.empty()) {
    const auto& e = errors.front();
    const auto colon = e.find(": ");
    r.fail(e.substr(0, colon), e.substr(colon + 2));  // at the key's line when the file has it
  }
  return g;
}

GatewayConfig load_gateway_config(const std::filesystem::path& file) {
  const auto text = read_file(file);
  auto g = parse_gateway_config(text, file.string());
  boost::crc_32_type crc;
  crc.process_bytes(text.data(), text.size());
  g.file_crc32 = crc.checksum();
  return g;
}

Secret read_secret_file(const std::filesystem::path& file) {
  struct stat st{};
  const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW);
  if (fd < 0) return {{}, file.string() + ": " + std::strerror(errno)};
  Secret s;
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) s.problem = file.string() + ": not a regular file";
  else if (st.st_mode & 077) {
    char mode[8];
    std::snprintf(mode, sizeof mode, "%04o", static_cast<unsigned>(st.st_mode & 07777));
    s.problem = file.string() + ": mode " + mode + ", others may read it (chmod 600)";
  } else if (st.st_size > 4096) s.problem = file.string() + ": longer than 4096 bytes";
  if (s.problem.empty()) {
    std::array<std::uint8_t, 4096> buffer{};
    const ssize_t n = ::read(fd, buffer.data(), buffer.size());
    if (n < 0) s.problem = file.string() + ": " + std::strerror(errno);
    else {
      auto end = static_cast<std::size_t>(n);
      while (end > 0 && std::isspace(buffer[end - 1])) --end;
      s.bytes.assign(buffer.begin(), buffer.begin() + static_cast<std::ptrdiff_t>(end));
      if (s.bytes.size() < proto::uds::kMinSecretBytes)
        s.problem = file.string() + ": shorter than " + std::to_string(proto::uds::kMinSecretBytes) + " bytes";
    }
  }
  ::close(fd);
  if (!s.problem.empty()) s.bytes.clear();
  return s;
}

}  // namespace brake::config
