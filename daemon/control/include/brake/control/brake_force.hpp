#pragma once
// Eq. (3) of the paper for one bogie and its inverse: the one place where
// cylinder pressure and pneumatic braking force are converted.
#include "brake/control/train_config.hpp"

namespace brake::control {

// Braking force of one bogie at cylinder pressure p with pad friction f.
double bogie_force_n(const BrakeEquipment& e, double friction, double pressure_pa) noexcept;
// The pressure of the return spring: below it a cylinder gives no force.
double spring_pressure_pa(const BrakeEquipment& e) noexcept;
// The pressure that gives `force_n` on one bogie; 0 for no force.
double bogie_pressure_pa(const BrakeEquipment& e, double friction, double force_n) noexcept;

}  // namespace brake::control
