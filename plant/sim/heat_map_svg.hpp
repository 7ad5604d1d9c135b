#pragma once
// A campaign's heat map as SVG: one panel per mode, a cell per pair of grid
// values, coloured by the worst |max instantaneous difference| from green
// (inside the paper's 0.12 m/s^2) through yellow to red (0.5 and beyond), with its value.
#include <string>

#include "brake/plant/campaign_summary.hpp"

namespace brake::plant {

std::string heat_map_svg(const std::string& title, const HeatMap& map);

}  // namespace brake::plant
