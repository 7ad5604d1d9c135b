#include "brake/proto/catalogue.hpp"

#include <array>
#include <charconv>

namespace brake::proto {

namespace {

// The message of every standard ID, from the catalogue at compile time: one
// load per received frame. 0 is not ours, else the catalogue index + 1.
constexpr std::size_t kStandardIds = 0x800;
constexpr std::array<std::uint8_t, kStandardIds> kMessageOfId = [] {
  std::array<std::uint8_t, kStandardIds> table{};
  for (std::size_t k = 0; k < kCatalogue.size(); ++k)
    for (std::size_t i = 0; i < kCatalogue[k].instances(); ++i) table[kCatalogue[k].id(i)] = static_cast<std::uint8_t>(k + 1);
  return table;
}();

static_assert([] {
  std::size_t claimed = 0, ids = 0;
  for (const auto& m : kCatalogue) ids += m.instances();
  for (auto k : kMessageOfId) claimed += k != 0;
  return claimed == ids;
}(), "two messages claim the same CAN ID");

}  // namespace

std::optional<Address> find_address(std::uint32_t id, bool extended) noexcept {
  if (extended || id >= kStandardIds || kMessageOfId[id] == 0) return std::nullopt;
  const auto& m = kCatalogue[kMessageOfId[id] - 1];
  return Address{&m, static_cast<std::uint8_t>((id - m.base_id) / m.stride())};
}

const MessageSpec* find_message(std::string_view name) noexcept {
  for (const auto& m : kCatalogue)
    if (m.name == name) return &m;
  return nullptr;
}

namespace {

// Writes "<prefix>", "<prefix>_C<car>" or "<prefix>_C<car>B<bogie>" (1-based),
// or "<prefix>_N<node>" for gateway nodes from 1 (node 0 is the plain name, as
// a single gateway's frames always were).
std::size_t addressed_name(std::string_view prefix, Addressing addressing, std::size_t instance,
                           std::span<char> out) noexcept {
  std::size_t n = 0;
  auto put = [&](std::string_view s) {
    for (char c : s)
      if (n < out.size()) out[n++] = c;
  };
  auto put_number = [&](std::size_t v) {
    char buf[4];
    auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
    put(std::string_view(buf, static_cast<std::size_t>(end - buf)));
  };
  put(prefix);
  switch (addressing) {
    case Addressing::single: break;
    case Addressing::per_car:
      put("_C");
      put_number(instance + 1);
      break;
    case Addressing::per_bogie:
      put("_C");
      put_number(instance / kBogiesPerCar + 1);
      put("B");
      put_number(instance % kBogiesPerCar + 1);
      break;
    case Addressing::per_node:
      if (instance == 0) break;
      put("_N");
      put_number(instance);
      break;
  }
  return n;
}

}  // namespace

std::size_t instance_name(const MessageSpec& message, std::size_t instance, std::span<char> out) noexcept {
  return addressed_name(message.name, message.addressing, instance, out);
}

std::size_t sender_node(const MessageSpec& message, std::size_t instance, std::span<char> out) noexcept {
  switch (message.sender) {
    case Sender::tcms: return addressed_name("Tcms", Addressing::single, 0, out);
    case Sender::gateway:
      return addressed_name("Gateway", message.addressing == Addressing::per_node ? Addressing::per_node
                                                                                  : Addressing::single,
                            instance, out);
    case Sender::bogie_unit: return addressed_name("Bogie", message.addressing, instance, out);
    case Sender::traction_unit: return addressed_name("Tcu", message.addressing, instance, out);
  }
  return 0;
}

std::optional<Address> find_instance(std::string_view name) noexcept {
  for (const auto& m : kCatalogue) {
    for (std::size_t i = 0; i < m.instances(); ++i) {
      char buf[48];
      const auto n = instance_name(m, i, buf);
      if (std::string_view(buf, n) == name) return Address{&m, static_cast<std::uint8_t>(i)};
    }
  }
  return std::nullopt;
}

std::optional<std::size_t> find_signal(const MessageSpec& message, std::string_view name) noexcept {
  for (std::size_t i = 0; i < message.signals.size(); ++i)
    if (message.signals[i].name == name) return i;
  return std::nullopt;
}

}  // namespace brake::proto
