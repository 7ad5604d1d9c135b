#include "brake/proto/dbc.hpp"

#include <charconv>
#include <string_view>

#include "brake/proto/catalogue.hpp"
#include "brake/proto/names.hpp"

namespace brake::proto {
namespace {

std::string number(double v) {
  if (v == static_cast<double>(static_cast<long long>(v))) return std::to_string(static_cast<long long>(v));
  char buf[32];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, end);
}

// Who listens: the gateway reads inputs; bogie units and the traction unit of
// the car read its targets; status and health are for diagnosis.
std::string receivers(const MessageSpec& m, std::size_t instance) {
  switch (m.sender) {
    case Sender::tcms:
    case Sender::bogie_unit:
    case Sender::traction_unit: return "Gateway";
    case Sender::gateway:
      if (m.kind == MessageKind::car_target) {
        const auto car = std::to_string(instance + 1);
        return "Bogie_C" + car + "B1,Bogie_C" + car + "B2,Tcu_C" + car;
      }
      return "Vector__XXX";
  }
  return "Vector__XXX";
}

std::string fault_bits_comment() {
  std::string text = "Active faults, one bit each:";
  for (const auto& bit : kFaultBitNames) text += " bit " + std::to_string(bit.value) + " " + std::string(bit.name) + ";";
  return text;
}

}  // namespace

std::string make_dbc() {
  std::string out;
  out += "VERSION \"brake-gateway 1\"\n\n\n";
  out += "NS_ :\n\tNS_DESC_\n\tCM_\n\tBA_DEF_\n\tBA_\n\tVAL_\n\tBA_DEF_DEF_\n\n";
  out += "BS_:\n\n";
  out += "BU_: Gateway";
  for (std::size_t n = 1; n < kMaxGatewayNodes; ++n) out += " " + sender_node(spec(MessageKind::gateway_status), n);
  out += " Tcms";
  for (std::size_t b = 0; b < kMaxBogies; ++b) out += " " + sender_node(spec(MessageKind::bogie_feedback), b);
  for (std::size_t c = 0; c < kMaxCars; ++c) out += " " + sender_node(spec(MessageKind::ed_feedback), c);
  out += "\n\n";

  for (const auto& m : kCatalogue) {
    for (std::size_t i = 0; i < m.instances(); ++i) {
      const auto rx = receivers(m, i);
      out += "\nBO_ " + std::to_string(m.id(i)) + " " + instance_name(m, i) + ": " +
             std::to_string(kFrameLength) + " " + sender_node(m, i) + "\n";
      out += " SG_ E2E_CRC : 0|8@1+ (1,0) [0|255] \"\" " + rx + "\n";
      out += " SG_ E2E_Counter : 8|4@1+ (1,0) [0|15] \"\" " + rx + "\n";
      for (const auto& s : m.signals) {
        out += " SG_ " + std::string(s.name) + " : " + std::to_string(s.start_bit) + "|" +
               std::to_string(s.length) + "@1+ (" + number(s.factor) + "," + number(s.offset) + ") [" +
               number(s.minimum) + "|" + number(s.maximum) + "] \"" + std::string(s.unit) + "\" " + rx + "\n";
      }
    }
  }
  out += "\n\n";
  for (const auto& m : kCatalogue) {
    for (std::size_t i = 0; i < m.instances(); ++i) {
      const auto id = std::to_string(m.id(i));
      out += "CM_ BO_ " + id + " \"" + std::string(m.comment) + "\";\n";
      out += "CM_ SG_ " + id + " E2E_CRC \"CRC-8 SAE J1850 over the data ID (CAN ID, 2 bytes LE) and bytes 1..7\";\n";
      out += "CM_ SG_ " + id + " E2E_Counter \"Alive counter, +1 mod 16 per frame\";\n";
      for (const auto& s : m.signals) {
        const std::string comment = (m.kind == MessageKind::gateway_health && s.name == "fault_flags")
                                        ? fault_bits_comment()
                                        : std::string(s.comment);
        out += "CM_ SG_ " + id + " " + std::string(s.name) + " \"" + comment + "\";\n";
      }
    }
  }
  out += "BA_DEF_ BO_ \"GenMsgCycleTime\" INT 0 65535;\n";
  out += "BA_DEF_ BO_ \"GenMsgSendType\" STRING ;\n";
  out += "BA_DEF_DEF_ \"GenMsgCycleTime\" 10;\n";
  out += "BA_DEF_DEF_ \"GenMsgSendType\" \"Cyclic\";\n";
  for (const auto& m : kCatalogue)
    for (std::size_t i = 0; i < m.instances(); ++i)
      out += "BA_ \"GenMsgCycleTime\" BO_ " + std::to_string(m.id(i)) + " 10;\n";
  for (const auto& m : kCatalogue) {
    for (std::size_t i = 0; i < m.instances(); ++i) {
      for (const auto& s : m.signals) {
        if (s.values.empty()) continue;
        out += "VAL_ " + std::to_string(m.id(i)) + " " + std::string(s.name);
        for (const auto& v : s.values) out += " " + std::to_string(v.value) + " \"" + std::string(v.name) + "\"";
        out += " ;\n";
      }
    }
  }
  return out;
}

}  // namespace brake::proto
