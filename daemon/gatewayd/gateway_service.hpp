#pragma once
// brake-gatewayd's shell around the pure gateway period: the CAN channel,
// the periodic loop, fault reporting to the log and to systemd.
#include <boost/asio/io_context.hpp>
#include <cstdint>
#include <optional>
#include <string>
#include <span>

#include <spdlog/logger.h>

#include "brake/config/gateway_config.hpp"
#include "brake/diagnostics/fault_memory.hpp"
#include "brake/diagnostics/bus_recorder.hpp"
#include "brake/diagnostics/fault_writer.hpp"
#include "brake/diagnostics/uds_service.hpp"
#include "brake/gateway/gateway.hpp"
#include "brake/runtime/can_channel.hpp"
#include "brake/runtime/logging.hpp"
#include "brake/runtime/notify.hpp"
#include "brake/runtime/periodic_timer.hpp"

namespace brake::gatewayd {

class GatewayService {
 public:
  // Opens the CAN interface: throws std::system_error naming it when it cannot.
  // The fault memory is kept in `state_directory` (none: in memory only); its
  // writer thread starts here, before the caller raises this thread to SCHED_FIFO.
  GatewayService(boost::asio::io_context& io, const config::GatewayConfig& config, spdlog::logger& log,
                 const std::string& state_directory);

  void start();
  // Sends the offline status frame and stops the loop.
  void stop();
  // Counters for the last log line.
  std::uint64_t periods() const noexcept { return periods_; }
  long loop_allocations() const noexcept;
  const gateway::HealthCounters& counters() const noexcept { return gateway_.health().counters(); }
  std::uint64_t rejected_frames() const noexcept { return gateway_.inputs().rejections().total(); }
  // The loop's wake-up latency: the worst since start, and the periods woken later than half a period.
  double worst_latency_s() const noexcept { return static_cast<double>(worst_latency_ns_) * 1e-9; }
  std::uint64_t late_periods() const noexcept { return late_periods_; }

 private:
  void on_receive(const socketcan::Received& received, socketcan::ReceiveResult result);
  void on_period(const runtime::Tick& tick);
  void send(std::span<const proto::Frame> frames, double now_s);
  void interface_lost();
  void report(double now_s);
  void record_faults(double now_s);
  void report_diagnostics();
  void report_redundancy();
  void start_uds();
  void publish_faults();
  void serve_diagnostics(const diagnostics::Snapshot& snapshot);

  const config::GatewayConfig& config_;
  spdlog::logger& log_;
  gateway::Gateway gateway_;
  runtime::CanChannel channel_;
  runtime::PeriodicTimer timer_;
  runtime::Notifier notifier_;
  double period_s_;
  std::uint64_t periods_ = 0;
  std::int64_t worst_latency_ns_ = 0;
  std::uint64_t late_periods_ = 0;
  bool ready_ = false;
  long allocations_at_ready_ = 0;
  // Fault reporting.
  std::uint16_t logged_flags_ = 0, previous_flags_ = 0, risen_since_log_ = 0;
  unsigned long onsets_since_log_ = 0;
  std::uint64_t logged_rejections_ = 0;
  runtime::LogLimit fault_log_{1.0}, rejection_log_, bus_error_log_, tx_log_, stale_log_;
  double last_status_s_ = -1e300;
  double last_watchdog_s_ = 0;
  std::uint64_t periods_at_watchdog_ = 0;
  std::array<char, 384> status_text_{};
  std::uint16_t logged_failed_bogies_ = 0;
  gateway::Role logged_role_ = gateway::Role::single;
  bool logged_foreign_ = false;
  // The fault memory, and where it is kept.
  diagnostics::FaultMemory fault_memory_;
  std::optional<diagnostics::FaultStore> fault_store_;
  std::optional<diagnostics::FaultWriter> fault_writer_;
  int logged_store_error_ = 0;
  // The event recorder: triggered by DTC onsets and an emergency demand.
  std::optional<diagnostics::BusRecorder> recorder_;
  diagnostics::ActiveDtcs previous_dtcs_;
  bool previous_emergency_ = false;
  std::uint64_t logged_recordings_ = 0;
  int logged_recorder_error_ = 0;
  // The UDS server, and what it did that the log has not said yet.
  std::optional<diagnostics::UdsService> uds_;
  int logged_uds_error_ = -1;
  std::uint64_t logged_unlocks_ = 0, logged_lockouts_ = 0;
  std::optional<diagnostics::ClearRequest> unlogged_clear_;
};

}  // namespace brake::gatewayd
