#pragma once
// std::string forms of the catalogue's names, for tools (brakectl, DBC); the
// hot path uses the span-based functions of catalogue.hpp.
#include <string>

#include "brake/proto/catalogue.hpp"

namespace brake::proto {

inline std::string instance_name(const MessageSpec& m, std::size_t instance) {
  char buf[48];
  return std::string(buf, instance_name(m, instance, std::span(buf)));
}

inline std::string sender_node(const MessageSpec& m, std::size_t instance) {
  char buf[32];
  return std::string(buf, sender_node(m, instance, std::span(buf)));
}

}  // namespace brake::proto
