#include "brake/gateway/input_image.hpp"

namespace brake::gateway {
namespace {

namespace bp = brake::proto;

control::Demand demand(double brake_mode) noexcept {
  switch (static_cast<bp::BrakeMode>(brake_mode)) {
    case bp::BrakeMode::release: return control::Demand::release;
    case bp::BrakeMode::service: return control::Demand::service;
    case bp::BrakeMode::fast: return control::Demand::fast;
    case bp::BrakeMode::emergency: return control::Demand::emergency;
    case bp::BrakeMode::ato: return control::Demand::ato;
  }
  return control::Demand::emergency;  // unpack's range check keeps this unreachable
}

}  // namespace

const char* to_string(Rejection r) noexcept {
  switch (r) {
    case Rejection::length: return "length";
    case Rejection::crc: return "crc";
    case Rejection::out_of_range: return "out_of_range";
    case Rejection::counter: return "counter";
    case Rejection::unexpected_sender: return "unexpected_sender";
    case Rejection::count: break;
  }
  return "?";
}

std::uint64_t RejectionCounts::total() const noexcept {
  std::uint64_t n = 0;
  for (auto c : by_reason) n += c;
  return n;
}

InputImage::InputImage(const control::TrainConfig& train, const Timeouts& timeouts) noexcept
    : train_(&train) {
  command_.timeout_s = timeouts.command_s;
  for (auto& b : bogies_) b.timeout_s = timeouts.feedback_s;
  for (auto& e : ed_) e.timeout_s = timeouts.ed_s;
}

bool InputImage::reject(Rejection r) noexcept {
  ++rejections_.by_reason[static_cast<std::size_t>(r)];
  return false;
}

bool InputImage::count_failed(bp::FrameError error) noexcept {
  switch (error) {
    case bp::FrameError::none:
    case bp::FrameError::unknown_id: return false;
    case bp::FrameError::length: reject(Rejection::length); break;
    case bp::FrameError::crc: reject(Rejection::crc); break;
    case bp::FrameError::out_of_range: reject(Rejection::out_of_range); break;
  }
  return true;
}

bool InputImage::receive(const proto::Frame& frame, double now_s) noexcept {
  const auto address = bp::find_address(frame.id, frame.extended);
  if (!address || address->message->sender == bp::Sender::gateway) return false;
  bp::Decoded d;
  if (const auto error = bp::unpack(frame, d); error != bp::FrameError::none) {
    count_failed(error);
    return false;
  }
  Sender* sender = &command_;
  switch (d.message->kind) {
    case bp::MessageKind::bogie_feedback:
      if (d.instance >= train_->bogie_count()) return reject(Rejection::unexpected_sender);
      sender = &bogies_[d.instance];
      break;
    case bp::MessageKind::ed_feedback:
      if (d.instance >= train_->car_count || !train_->cars[d.instance].motor)
        return reject(Rejection::unexpected_sender);
      sender = &ed_[d.instance];
      break;
    default: break;
  }
  // A sender silent past its timeout restarts its counter sequence.
  if (!sender->fresh(now_s)) sender->counter.reset();
  if (!bp::accepted(sender->counter.check(d.counter))) return reject(Rejection::counter);
  sender->last_s = last_accepted_s_ = now_s;
  store(d);
  return true;
}

void InputImage::store(const proto::Decoded& d) noexcept {
  const auto& v = d.values;
  switch (d.message->kind) {
    case bp::MessageKind::brake_command: {
      namespace s = bp::brake_command;
      auto& c = inputs_.command;
      c.demand = demand(v[s::brake_mode]);
      c.service_level = v[s::service_level] / 100.0;
      c.ato_target_mps2 = v[s::ato_target_decel];
      c.emergency_traction = v[s::emergency_traction] != 0;
      c.traction_request = v[s::traction_request] != 0;
      break;
    }
    case bp::MessageKind::bogie_feedback: {
      namespace s = bp::bogie_feedback;
      auto& b = inputs_.bogies[d.instance];
      b.axle_speed_mps = {v[s::axle1_speed], v[s::axle2_speed]};
      b.sliding = {v[s::axle1_slide] != 0, v[s::axle2_slide] != 0};
      b.cylinder_pressure_pa = v[s::cylinder_pressure];
      b.load_pressure_pa = v[s::load_pressure];
      b.backup_active = v[s::backup_active] != 0;
      break;
    }
    case bp::MessageKind::ed_feedback: {
      namespace s = bp::ed_feedback;
      auto& e = inputs_.ed[d.instance];
      e.achieved_n = v[s::ed_force_achieved];
      e.available_n = v[s::ed_force_available];
      e.fault = v[s::ed_fault] != 0;
      e.tractive_n = v[s::tractive_effort];
      break;
    }
    default: break;
  }
}

const control::Inputs& InputImage::snapshot(double now_s) noexcept {
  inputs_.command.valid = command_.fresh(now_s);
  for (std::size_t b = 0; b < train_->bogie_count(); ++b) {
    auto& bogie = inputs_.bogies[b];
    bogie.speed_valid = bogie.pressure_valid = bogie.load_valid = bogies_[b].fresh(now_s);
  }
  for (std::size_t c = 0; c < train_->car_count; ++c) inputs_.ed[c].valid = ed_[c].fresh(now_s);
  return inputs_;
}

}  // namespace brake::gateway
