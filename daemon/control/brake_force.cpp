#include "brake/control/brake_force.hpp"

#include <algorithm>

namespace brake::control {

double bogie_force_n(const BrakeEquipment& e, double friction, double pressure_pa) noexcept {
  const double per_cylinder = std::max(0.0, pressure_pa * e.cylinder_area_m2 - e.spring_force_n);
  return e.cylinders_per_bogie * per_cylinder * e.brake_ratio * e.efficiency * friction;
}

double spring_pressure_pa(const BrakeEquipment& e) noexcept { return e.spring_force_n / e.cylinder_area_m2; }

double bogie_pressure_pa(const BrakeEquipment& e, double friction, double force_n) noexcept {
  if (!(force_n > 0)) return 0.0;
  const double k = e.cylinders_per_bogie * e.brake_ratio * e.efficiency * friction;
  return (force_n / k + e.spring_force_n) / e.cylinder_area_m2;
}

}  // namespace brake::control
