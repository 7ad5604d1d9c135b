#pragma once
// The one form of a socket set-up error, for every socket kind of this
// component: std::system_error "CAN interface 'IF': WHAT".
#include <string>
#include <system_error>

namespace brake::socketcan {

[[noreturn]] inline void fail(const std::string& interface, const std::string& what, int err) {
  throw std::system_error(err, std::generic_category(), "CAN interface '" + interface + "': " + what);
}

}  // namespace brake::socketcan
