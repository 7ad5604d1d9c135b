#pragma once
// Deceleration against time as an SVG a person can open, like the paper's figures.
#include <string>
#include <vector>

#include "brake/plant/lockstep.hpp"

namespace brake::plant {

struct PlotSeries {
  std::string label;
  const std::vector<TracePoint>* trace;
};

std::string deceleration_svg(const std::string& title, const std::vector<PlotSeries>& series);

}  // namespace brake::plant
