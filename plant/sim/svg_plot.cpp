#include "svg_plot.hpp"

#include <algorithm>
#include <cstdio>

namespace brake::plant {

std::string deceleration_svg(const std::string& title, const std::vector<PlotSeries>& series) {
  constexpr double W = 900, H = 480, L = 70, R = 170, T = 40, B = 50;
  double t_max = 1;
  for (const auto& s : series)
    if (!s.trace->empty()) t_max = std::max(t_max, s.trace->back().time_s);
  const double a_max = 2.0;
  auto x = [&](double t) { return L + (W - L - R) * t / t_max; };
  auto y = [&](double a) { return T + (H - T - B) * (1 - a / a_max); };
  std::string svg;
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "<svg xmlns='http://www.w3.org/2000/svg' width='%.0f' height='%.0f' font-family='sans-serif' "
                "font-size='12'>\n<rect width='100%%' height='100%%' fill='white'/>\n",
                W, H);
  svg += buf;
  svg += "<text x='" + std::to_string(int(L)) + "' y='24' font-size='15'>" + title + "</text>\n";
  for (double a = 0; a <= a_max + 1e-9; a += 0.2) {
    std::snprintf(buf, sizeof buf,
                  "<line x1='%.1f' y1='%.1f' x2='%.1f' y2='%.1f' stroke='#ddd'/><text x='%.1f' y='%.1f' "
                  "text-anchor='end'>%.1f</text>\n",
                  L, y(a), W - R, y(a), L - 6, y(a) + 4, a);
    svg += buf;
  }
  const double tick = t_max > 60 ? 10 : 5;
  for (double t = 0; t <= t_max + 1e-9; t += tick) {
    std::snprintf(buf, sizeof buf,
                  "<line x1='%.1f' y1='%.1f' x2='%.1f' y2='%.1f' stroke='#eee'/><text x='%.1f' y='%.1f' "
                  "text-anchor='middle'>%.0f</text>\n",
                  x(t), T, x(t), H - B, x(t), H - B + 16, t);
    svg += buf;
  }
  std::snprintf(buf, sizeof buf,
                "<text x='%.1f' y='%.1f' text-anchor='middle'>time since brake initiation (s)</text>\n"
                "<text transform='translate(18 %.1f) rotate(-90)' text-anchor='middle'>deceleration (m/s²)</text>\n",
                (L + W - R) / 2, H - 12, (T + H - B) / 2);
  svg += buf;
  const char* colours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd"};
  auto polyline = [&](const std::vector<TracePoint>& trace, bool target, const char* colour, const char* dash) {
    svg += "<polyline fill='none' stroke='" + std::string(colour) + "' stroke-width='1.4' stroke-dasharray='" + dash +
           "' points='";
    for (std::size_t i = 0; i < trace.size(); i += 5) {
      std::snprintf(buf, sizeof buf, "%.1f,%.1f ", x(trace[i].time_s),
                    y(std::clamp(target ? trace[i].target_decel_mps2 : trace[i].decel_mps2, 0.0, a_max)));
      svg += buf;
    }
    svg += "'/>\n";
  };
  if (!series.empty()) polyline(*series.front().trace, true, "black", "6 4");
  for (std::size_t i = 0; i < series.size(); ++i) polyline(*series[i].trace, false, colours[i % 4], "none");
  double ly = T + 10;
  auto legend = [&](const std::string& label, const char* colour, const char* dash) {
    std::snprintf(buf, sizeof buf,
                  "<line x1='%.1f' y1='%.1f' x2='%.1f' y2='%.1f' stroke='%s' stroke-width='2' "
                  "stroke-dasharray='%s'/><text x='%.1f' y='%.1f'>",
                  W - R + 12, ly, W - R + 40, ly, colour, dash, W - R + 46, ly + 4);
    svg += buf + label + "</text>\n";
    ly += 20;
  };
  legend("target", "black", "6 4");
  for (std::size_t i = 0; i < series.size(); ++i) legend(series[i].label, colours[i % 4], "none");
  svg += "</svg>\n";
  return svg;
}

}  // namespace brake::plant
