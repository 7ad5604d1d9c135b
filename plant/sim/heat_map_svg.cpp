#include "heat_map_svg.hpp"

#include <algorithm>
#include <cstdio>

namespace brake::plant {
namespace {

constexpr double kEnvelope = 0.12;  // paper Table 3: decel's largest instantaneous difference
constexpr double kRed = 0.5;

// Green up to the envelope, then yellow to red: the hue falls from 120 to 0.
double hue(double value) {
  if (value <= kEnvelope) return 120 - 40 * value / kEnvelope;
  return 60 * (1 - std::min(1.0, (value - kEnvelope) / (kRed - kEnvelope)));
}

std::string escaped(const std::string& text) {
  std::string out;
  for (const char c : text) {
    if (c == '<') out += "&lt;";
    else if (c == '>') out += "&gt;";
    else if (c == '&') out += "&amp;";
    else if (c == '\'') out += "&apos;";
    else out += c;
  }
  return out;
}

}  // namespace

std::string heat_map_svg(const std::string& title, const HeatMap& map) {
  constexpr double kCellW = 56, kCellH = 26, kLeft = 90, kTop = 70, kBottom = 60, kGap = 40;
  const double panel_w = kCellW * static_cast<double>(map.x_values.size());
  const double panel_h = kCellH * static_cast<double>(map.y_values.size());
  const double width = kLeft + static_cast<double>(map.modes.size()) * (panel_w + kGap);
  const double height = kTop + panel_h + kBottom;
  std::string svg;
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "<svg xmlns='http://www.w3.org/2000/svg' width='%.0f' height='%.0f' font-family='sans-serif' "
                "font-size='11'>\n<rect width='100%%' height='100%%' fill='white'/>\n"
                "<text x='10' y='20' font-size='14'>%s</text>\n"
                "<text x='10' y='38'>worst |max instantaneous deceleration difference| (m/s²), green within the "
                "paper's %.2f, red from %.1f</text>\n",
                width, height, escaped(title).c_str(), kEnvelope, kRed);
  svg += buf;
  for (std::size_t m = 0; m < map.modes.size(); ++m) {
    const double x0 = kLeft + static_cast<double>(m) * (panel_w + kGap);
    std::snprintf(buf, sizeof buf, "<text x='%.1f' y='%.1f' text-anchor='middle' font-size='13'>%s</text>\n",
                  x0 + panel_w / 2, kTop - 12, std::string(control::mode_name(map.modes[m])).c_str());
    svg += buf;
    for (std::size_t yi = 0; yi < map.y_values.size(); ++yi) {
      // The first y value at the bottom, as on an axis.
      const double y = kTop + panel_h - kCellH * static_cast<double>(yi + 1);
      if (m == 0) {
        std::snprintf(buf, sizeof buf, "<text x='%.1f' y='%.1f' text-anchor='end'>%s</text>\n", kLeft - 6,
                      y + kCellH / 2 + 4, escaped(map.y_values[yi]).c_str());
        svg += buf;
      }
      for (std::size_t xi = 0; xi < map.x_values.size(); ++xi) {
        const double v = map.cells[m][yi][xi];
        const double x = x0 + kCellW * static_cast<double>(xi);
        std::snprintf(buf, sizeof buf,
                      "<rect x='%.1f' y='%.1f' width='%.1f' height='%.1f' fill='hsl(%.0f,75%%,55%%)' "
                      "stroke='white'/><text x='%.1f' y='%.1f' text-anchor='middle'>%.3f</text>\n",
                      x, y, kCellW, kCellH, hue(v), x + kCellW / 2, y + kCellH / 2 + 4, v);
        svg += buf;
      }
    }
    for (std::size_t xi = 0; xi < map.x_values.size(); ++xi) {
      std::snprintf(buf, sizeof buf, "<text x='%.1f' y='%.1f' text-anchor='middle'>%s</text>\n",
                    x0 + kCellW * (static_cast<double>(xi) + 0.5), kTop + panel_h + 16,
                    escaped(map.x_values[xi]).c_str());
      svg += buf;
    }
    std::snprintf(buf, sizeof buf, "<text x='%.1f' y='%.1f' text-anchor='middle'>%s</text>\n", x0 + panel_w / 2,
                  kTop + panel_h + 36, escaped(map.x_key).c_str());
    svg += buf;
  }
  std::snprintf(buf, sizeof buf, "<text transform='translate(14 %.1f) rotate(-90)' text-anchor='middle'>%s</text>\n",
                kTop + panel_h / 2, escaped(map.y_key).c_str());
  svg += buf;
  svg += "</svg>\n";
  return svg;
}

}  // namespace brake::plant
