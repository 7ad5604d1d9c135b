#include "gateway_service.hpp"

#include <algorithm>
#include <cinttypes>
#include <cstdio>
#include <cstring>

#include "brake/proto/busload.hpp"
#include "brake/proto/catalogue.hpp"
#include "brake/proto/dtc.hpp"
#include "brake/proto/uds.hpp"
#include "brake/runtime/alloc_counter.hpp"

namespace brake::gatewayd {
namespace {

namespace bp = brake::proto;
using socketcan::ReceiveResult;
using socketcan::SendResult;

// Kernel filters: only the protocol's frames reach the socket, one filter per
// message family: the train's inputs, and another gateway's (hot standby, or
// a foreign master). The kernel never loops the socket's own frames back.
std::vector<socketcan::Filter> input_filters() {
  std::vector<socketcan::Filter> filters;
  for (const auto& m : bp::kCatalogue) {
    std::uint32_t mask = 0x700;
    if (m.addressing == bp::Addressing::single) mask = 0x7FF;
    if (m.addressing == bp::Addressing::per_node) mask = 0x7FF & ~((bp::kMaxGatewayNodes - 1) * bp::kNodeIdStride);
    filters.push_back(socketcan::Filter::standard(m.base_id, mask));
  }
  return filters;
}

// "command_stale speed_stale", or "none" without faults; no heap.
std::array<char, 256> fault_text(std::uint16_t flags) {
  std::array<char, 256> out{};
  std::size_t n = 0;
  for (const auto& bit : bp::kFaultBitNames) {
    if (!(flags & (1u << bit.value))) continue;
    const int w = std::snprintf(out.data() + n, out.size() - n, "%s%.*s", n ? " " : "",
                                static_cast<int>(bit.name.size()), bit.name.data());
    if (w < 0 || static_cast<std::size_t>(w) >= out.size() - n) break;
    n += static_cast<std::size_t>(w);
  }
  if (n == 0) std::snprintf(out.data(), out.size(), "none");
  return out;
}

}  // namespace

GatewayService::GatewayService(boost::asio::io_context& io, const config::GatewayConfig& config, spdlog::logger& log,
                               const std::string& state_directory)
    : config_(config),
      log_(log),
      gateway_(config.control, config.timeouts, config.redundancy),
      channel_(io, config.interface, input_filters(), socketcan::error_all),
      timer_(io, std::chrono::nanoseconds(std::llround(config.control.control.period_s * 1e9))),
      period_s_(config.control.control.period_s) {
  start_uds();
  if (state_directory.empty()) {
    log_.info("fault memory in RAM only: no state directory (--state-dir or systemd's STATE_DIRECTORY)");
    fault_memory_.begin_cycle({});
    return;
  }
  fault_store_.emplace(state_directory);
  auto loaded = fault_store_->load();
  if (!loaded.problem.empty())
    log_.error("fault memory {} not used: {}; starting with an empty one", fault_store_->path(), loaded.problem);
  if (loaded.skipped)
    log_.warn("fault memory {}: {} records with codes this version does not know, dropped", fault_store_->path(),
              loaded.skipped);
  fault_memory_.begin_cycle(loaded.image);
  std::size_t stored = 0, confirmed = 0;
  for (const auto& r : fault_memory_.image().records) {
    stored += r.occurrences > 0;
    confirmed += (r.status & diagnostics::status_bit::confirmed) != 0;
  }
  log_.info("fault memory {}: operation cycle {}, {} DTCs stored, {} confirmed", fault_store_->path(),
            fault_memory_.image().operation_cycle, stored, confirmed);
  fault_writer_.emplace(*fault_store_, std::chrono::milliseconds(1000));
  fault_writer_->publish(fault_memory_.image());  // the new cycle's status bits
  if (!config.recorder.enabled) return;
  diagnostics::BusRecorderConfig rc;
  // The ring holds twice the gateway's own periodic frame set for the window:
  // room for the other nodes on the bus.
  const auto& train = config.control.train;
  const auto frames = bp::periodic_busload(train.car_count, train.motor_count(), period_s_, 1e6).total.frames_per_period;
  rc.max_frame_rate = std::max(1000.0, 2.0 * static_cast<double>(frames) / period_s_);
  rc.before_s = config.recorder.before_s;
  rc.after_s = config.recorder.after_s;
  rc.max_files = static_cast<std::size_t>(config.recorder.max_files);
  rc.max_bytes = static_cast<std::uintmax_t>(config.recorder.max_total_mib * 1024 * 1024);
  recorder_.emplace(config.interface, state_directory + "/recordings", rc);
  log_.info("event recorder: {} s before and {} s after each DTC onset or emergency, into {}", rc.before_s,
            rc.after_s, recorder_->directory());
}

void GatewayService::start_uds() {
  const auto& u = config_.uds;
  if (!u.enabled) return;
  std::vector<std::uint8_t> secret;
  if (u.secret_file.empty()) {
    log_.warn("UDS without SecurityAccess: no uds.secret_file, so the fault memory cannot be cleared");
  } else if (auto s = config::read_secret_file(u.secret_file); !s.problem.empty()) {
    log_.error("UDS SecurityAccess unavailable: {}; the fault memory cannot be cleared", s.problem);
  } else {
    secret = std::move(s.bytes);
  }
  const auto& train = config_.control.train;
  diagnostics::UdsIdentity id;
  id.software_version = BRAKE_VERSION;
  id.configuration_crc = config_.file_crc32;
  id.cars = static_cast<std::uint8_t>(train.car_count);
  id.bogies = static_cast<std::uint8_t>(train.bogie_count());
  for (std::size_t c = 0; c < train.car_count; ++c) {
    if (train.cars[c].motor) id.motor_cars_mask = static_cast<std::uint16_t>(id.motor_cars_mask | 1u << c);
    id.tare_mass_kg += train.cars[c].tare_mass_kg;
    id.aw3_mass_kg += train.cars[c].tare_mass_kg + train.cars[c].aw3_payload_kg;
  }
  id.control_mode = static_cast<std::uint8_t>(config_.control.control.mode);
  id.period_s = period_s_;
  const auto padding = u.padding < 0 ? std::nullopt : std::optional<std::uint8_t>(static_cast<std::uint8_t>(u.padding));
  uds_.emplace(diagnostics::UdsServiceConfig{config_.interface, u.request_id, u.response_id, u.session_timeout_s, padding},
               id, std::move(secret));
}

long GatewayService::loop_allocations() const noexcept {
  return ready_ ? runtime::heap_allocations - allocations_at_ready_ : 0;
}

void GatewayService::start() {
  channel_.start([this](const socketcan::Received& r, ReceiveResult result) { on_receive(r, result); });
  timer_.start([this](const runtime::Tick& tick) { on_period(tick); });
}

void GatewayService::on_receive(const socketcan::Received& r, ReceiveResult result) {
  const double now = runtime::monotonic_s();
  switch (result) {
    case ReceiveResult::frame: gateway_.receive(r.frame, now); break;
    case ReceiveResult::error_frame: {
      const bool bus_off = r.error_class & socketcan::error_bus_off;
      gateway_.health().bus_error(bus_off, r.error_class & socketcan::error_restarted, now);
      unsigned long held = 0;
      if (bus_off || bus_error_log_.allow(now, held))
        log_.warn("CAN error frame on {}: class 0x{:03x}{} ({} error frames so far, {} not logged)",
                  channel_.interface(), r.error_class, bus_off ? ", bus-off" : "",
                  gateway_.health().counters().bus_errors, held);
      break;
    }
    case ReceiveResult::network_down: interface_lost(); break;
    case ReceiveResult::error:
    case ReceiveResult::none: break;
  }
}

void GatewayService::interface_lost() {
  if (!channel_.up()) return;
  channel_.mark_down();
  gateway_.health().interface_down();
  log_.error("CAN interface {} is down; control continues, outputs are held back until it is up", channel_.interface());
}

void GatewayService::send(std::span<const proto::Frame> frames, double now_s) {
  // With a partner, outputs later than a takeover time (the process was
  // stopped between its step and its sends) may follow its takeover: they
  // would be a second master's. They are dropped; the next period's come at
  // once. A single gateway sends them: they are the newest there are, and
  // dropping them would skip E2E counters that the bogie units check.
  const bool drop_late = config_.redundancy.enabled;
  const double stale_after_s = config_.redundancy.takeover_periods * period_s_;
  for (const auto& frame : frames) {
    if (const double late_s = drop_late ? runtime::monotonic_s() - now_s : 0.0; late_s > stale_after_s) {
      unsigned long held = 0;
      if (stale_log_.allow(now_s, held))
        log_.warn("outputs of a period {} ms late not sent ({} such periods not logged)", std::lround(late_s * 1e3),
                  held);
      return;
    }
    switch (channel_.send(frame)) {
      case SendResult::sent: break;
      case SendResult::queue_full: {
        // Dropped, not queued: the next period's target replaces it.
        gateway_.health().tx_dropped(now_s);
        unsigned long held = 0;
        if (tx_log_.allow(now_s, held))
          log_.warn("transmit queue of {} full: frame 0x{:03x} dropped ({} dropped so far)", channel_.interface(),
                    frame.id, gateway_.health().counters().tx_dropped);
        break;
      }
      case SendResult::network_down: interface_lost(); return;
      case SendResult::error: {
        unsigned long held = 0;
        if (tx_log_.allow(now_s, held))
          log_.warn("send on {} failed: {}", channel_.interface(), std::strerror(channel_.last_errno()));
        break;
      }
    }
  }
}

void GatewayService::on_period(const runtime::Tick& tick) {
  const double now = tick.woke_s();
  ++periods_;
  const auto latency_ns = tick.latency_ns();
  worst_latency_ns_ = std::max(worst_latency_ns_, latency_ns);
  late_periods_ += static_cast<double>(latency_ns) * 1e-9 > 0.5 * period_s_;
  if (tick.expirations > 1) gateway_.health().overrun(tick.expirations - 1, now);
  if (!channel_.up() && channel_.try_reopen(now)) {
    gateway_.health().interface_up(true);
    log_.info("CAN interface {} is up again; socket reopened", channel_.interface());
  }
  channel_.drain();  // the newest inputs, also those the async read has not reached yet
  const auto frames = gateway_.step(now);
  if (channel_.up()) send(frames, now);
  record_faults(now);
  report(now);
  if (!ready_) {
    ready_ = true;
    allocations_at_ready_ = runtime::heap_allocations;
    last_watchdog_s_ = now;
    log_.info("running on {}: mode {}, period {} ms, {} cars", channel_.interface(),
              mode_name(config_.control.control.mode), std::lround(period_s_ * 1e3), config_.control.train.car_count);
    notifier_.ready(status_text_.data());
  }
}

void GatewayService::report(double now_s) {
  const auto flags = gateway_.fault_flags();
  const auto& counters = gateway_.health().counters();
  const auto& status = gateway_.outputs().status;

  // Onsets are remembered, so a fault that comes and goes between two log
  // lines the limit lets through is still reported.
  const auto risen = static_cast<std::uint16_t>(flags & ~previous_flags_);
  previous_flags_ = flags;
  if (risen) {
    risen_since_log_ = static_cast<std::uint16_t>(risen_since_log_ | risen);
    ++onsets_since_log_;
  }
  unsigned long held = 0;
  if ((flags != logged_flags_ || risen_since_log_) && fault_log_.allow(now_s, held)) {
    if (flags)
      log_.warn("faults: {} (mode {}{})", fault_text(flags).data(), mode_name(status.mode),
                status.degraded ? ", degraded" : "");
    else log_.info("faults cleared (mode {})", mode_name(status.mode));
    if (const auto gone = static_cast<std::uint16_t>(risen_since_log_ & ~flags)) {
      log_.warn("faults that came and went since the last report: {} ({} onsets)", fault_text(gone).data(),
                onsets_since_log_);
    }
    logged_flags_ = flags;
    risen_since_log_ = 0;
    onsets_since_log_ = 0;
  }
  // What supervision finds is logged once, at its onset, with what it found.
  if (risen & bp::fault_decel_shortfall)
    log_.error("deceleration shortfall: {:+.2f} m/s^2 against the target of {:.2f} over {:.1f} s: the train brakes "
               "less than commanded", status.decel_error_mps2, status.target_decel_mps2,
               config_.control.supervision.decel_time_s);
  if (risen & bp::fault_decel_excess)
    log_.warn("deceleration excess: {:+.2f} m/s^2 against the target of {:.2f} over {:.1f} s", status.decel_error_mps2,
              status.target_decel_mps2, config_.control.supervision.decel_time_s);
  if (risen & bp::fault_load_implausible)
    log_.warn("load reading implausible: the closed loop brakes as if the train weighed {:.0f} t, its air springs "
              "say {:.0f} t (or its pads are that much weaker)",
              status.load_ratio * status.nominal_mass_kg * 1e-3, status.nominal_mass_kg * 1e-3);
  if (const auto failed = static_cast<std::uint16_t>(status.failed_bogies & ~logged_failed_bogies_)) {
    for (std::size_t b = 0; b < control::kMaxBogies; ++b)
      if (failed & (1u << b))
        log_.error("bogie {} (car {} bogie {}, BogieFeedback 0x{:03X}) does not follow its target: failed until "
                   "the next release, its share goes to the others",
                   b + 1, b / control::kBogiesPerCar + 1, b % control::kBogiesPerCar + 1, 0x200 + b);
  }
  logged_failed_bogies_ = status.failed_bogies;

  report_redundancy();

  const auto& rejected = gateway_.inputs().rejections();
  if (rejected.total() != logged_rejections_ && rejection_log_.allow(now_s, held)) {
    log_.warn("rejected input frames: {} (length {}, crc {}, out of range {}, counter {}, unexpected sender {})",
              rejected.total(), rejected[gateway::Rejection::length], rejected[gateway::Rejection::crc],
              rejected[gateway::Rejection::out_of_range], rejected[gateway::Rejection::counter],
              rejected[gateway::Rejection::unexpected_sender]);
    logged_rejections_ = rejected.total();
  }

  report_diagnostics();
  if (now_s - last_status_s_ >= 1.0 || !ready_) {
    last_status_s_ = now_s;
    const auto& redundancy = gateway_.redundancy();
    std::snprintf(status_text_.data(), status_text_.size(),
                  "mode=%s%s%s%s faults=%s decel_error=%+.2f rejected=%" PRIu64 " overruns=%" PRIu64
                  " bus_errors=%" PRIu64,
                  mode_name(status.mode).data(), status.degraded ? "(degraded)" : "",
                  redundancy.config().enabled ? " role=" : "",
                  redundancy.config().enabled ? gateway::to_string(redundancy.role()) : "", fault_text(flags).data(),
                  status.decel_error_mps2, rejected.total(), counters.overruns, counters.bus_errors);
    if (ready_) notifier_.status(status_text_.data());
  }

  // The watchdog is fed only while the loop keeps its period: at least 90 % of
  // the periods since the last ping ran (overruns collapse missed periods into one).
  const auto interval = notifier_.watchdog_interval();
  if (interval.count() > 0 && ready_) {
    const double elapsed = now_s - last_watchdog_s_;
    if (elapsed >= 0.5 * static_cast<double>(interval.count()) * 1e-6) {
      const double expected = elapsed / period_s_;
      if (static_cast<double>(periods_ - periods_at_watchdog_) >= 0.9 * expected) notifier_.watchdog();
      else log_.error("loop missed its period: watchdog not fed");
      last_watchdog_s_ = now_s;
      periods_at_watchdog_ = periods_;
    }
  }
}

void GatewayService::report_redundancy() {
  const auto& r = gateway_.redundancy();
  if (r.role() != logged_role_) {
    const auto& c = r.config();
    if (r.took_over())
      log_.warn("hot standby: node {} took over as master (no frame of the master for {} periods)", c.node,
                c.takeover_periods);
    else if (r.role() == gateway::Role::standby && logged_role_ == gateway::Role::master)
      log_.warn("hot standby: node {} yields to the other master and is standby", c.node);
    else if (r.role() != gateway::Role::single)
      log_.info("hot standby: node {} (priority {}) is {}", c.node, c.priority, gateway::to_string(r.role()));
    logged_role_ = r.role();
  }
  if (r.foreign_master() && !logged_foreign_)
    log_.error("foreign master: a CarTarget or gateway frame on the bus that no configured partner sent ({} so far)",
               r.foreign_count());
  logged_foreign_ = r.foreign_master();
}

void GatewayService::record_faults(double now_s) {
  const auto& train = config_.control.train;
  const auto& inputs = gateway_.inputs().last_snapshot();
  const auto& out = gateway_.outputs();
  const auto active =
      diagnostics::active_dtcs(gateway_.fault_flags(), gateway_.redundancy().foreign_master(), inputs, out.status, train);
  const auto snapshot =
      diagnostics::snapshot_of(inputs, out, static_cast<std::uint8_t>(gateway::wire_mode(out.status.mode)), train);
  const double wall = runtime::wall_s();
  if (fault_memory_.update(active, snapshot, {now_s, wall})) publish_faults();
  serve_diagnostics(snapshot);
  if (recorder_) {
    static constexpr auto kShortfall = bp::dtc_index(bp::dtc_spec("decel_shortfall"), 0);
    const auto onsets = active & ~previous_dtcs_;
    const bool emergency = out.emergency && !previous_emergency_;
    if (onsets[kShortfall]) recorder_->trigger(diagnostics::RecordingTrigger::decel_shortfall, wall);
    else if (emergency) recorder_->trigger(diagnostics::RecordingTrigger::emergency, wall);
    else if (onsets.any()) recorder_->trigger(diagnostics::RecordingTrigger::dtc_onset, wall);
  }
  previous_dtcs_ = active;
  previous_emergency_ = out.emergency;
}

void GatewayService::publish_faults() {
  if (fault_writer_) fault_writer_->publish(fault_memory_.image());
  if (uds_) uds_->publish(fault_memory_.image());
}

void GatewayService::serve_diagnostics(const diagnostics::Snapshot& snapshot) {
  if (!uds_) return;
  if (const auto clear = uds_->clear_pending()) {
    if (clear->dtc) fault_memory_.clear(*clear->dtc);
    else fault_memory_.clear();
    publish_faults();
    uds_->cleared();
    unlogged_clear_ = clear;
  }
  const auto& c = gateway_.health().counters();
  diagnostics::LiveValues live;
  live.train = snapshot;
  live.fault_flags = gateway_.fault_flags();
  live.periods = periods_;
  live.overruns = c.overruns;
  live.late_periods = late_periods_;
  live.worst_latency_s = worst_latency_s();
  live.rejected_frames = gateway_.inputs().rejections().total();
  live.bus_errors = c.bus_errors;
  live.tx_dropped = c.tx_dropped;
  uds_->publish(live);
}

void GatewayService::report_diagnostics() {
  if (uds_) {
    if (const int err = uds_->last_error(); err != logged_uds_error_ && (err || uds_->open())) {
      const auto& u = uds_->config();
      if (err) log_.error("UDS unavailable on {}: {} (is the can-isotp module available?); retried every second",
                          u.interface, std::strerror(err));
      else log_.info("UDS on {}: requests on 0x{:03X}, responses on 0x{:03X}", u.interface, u.request_id,
                     u.response_id);
      logged_uds_error_ = err;
    }
    if (const auto n = uds_->unlocks(); n != logged_unlocks_) {
      log_.warn("UDS SecurityAccess: a tester sent the right key and may clear the fault memory");
      logged_unlocks_ = n;
    }
    if (const auto n = uds_->lockouts(); n != logged_lockouts_) {
      log_.warn("UDS SecurityAccess: {} wrong keys in a row; no seed for {:.0f} s", bp::uds::kMaxKeyAttempts,
                bp::uds::kLockoutS);
      logged_lockouts_ = n;
    }
    if (unlogged_clear_) {
      if (unlogged_clear_->dtc)
        log_.warn("fault memory: DTC {} ({}) cleared by a UDS tester",
                  bp::dtc_text(bp::dtc_at(*unlogged_clear_->dtc).code),
                  bp::kDtcSpecs[bp::dtc_at(*unlogged_clear_->dtc).spec].name);
      else log_.warn("fault memory: every DTC cleared by a UDS tester");
      unlogged_clear_.reset();
    }
  }
  if (recorder_) {
    if (const auto n = recorder_->written(); n != logged_recordings_) {
      log_.info("event recording {} written to {} (trigger {})", n, recorder_->directory(),
                diagnostics::trigger_name(recorder_->last_trigger()));
      logged_recordings_ = n;
    }
    if (const int err = recorder_->last_error(); err != logged_recorder_error_) {
      if (err) log_.error("event recorder: {}", std::strerror(err));
      logged_recorder_error_ = err;
    }
  }
  if (!fault_writer_) return;
  const int err = fault_writer_->last_error();
  if (err == logged_store_error_) return;
  if (err) log_.error("fault memory {} not saved: {}; the last saved file stays, saving is retried", fault_store_->path(),
                      std::strerror(err));
  else log_.info("fault memory {} saved again", fault_store_->path());
  logged_store_error_ = err;
}

void GatewayService::stop() {
  timer_.stop();
  notifier_.stopping();
  if (channel_.up()) channel_.send(gateway_.offline_status());
}

}  // namespace brake::gatewayd
