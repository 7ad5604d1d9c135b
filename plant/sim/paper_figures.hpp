#pragma once
// The paper's published figures, printed beside ours by brake-sim --all.
#include <array>
#include <optional>
#include <string_view>

namespace brake::plant {

// Every paper test, in the order of the paper's figures: brake-sim --all runs these.
inline constexpr std::array<std::string_view, 13> kPaperMatrix = {
    "table2-full-service-pneumatic", "table2-fast-blended", "friction-0.5", "friction-speed", "uphill-25",
    "ramp-varying", "load-aw3-reported-aw0-actual", "pressure-sensor-5pct", "ed-feedback-10pct", "combined",
    "antiskid-low-adhesion", "ato-1", "ato-2"};

struct PaperRow {
  std::string_view scenario;
  // Table 3: difference of average deceleration and max instantaneous
  // difference (m/s^2), deceleration control / non-deceleration control.
  // For the Table 2 rows the paper gives the average deceleration itself.
  double avg_decel, avg_nominal, max_decel, max_nominal;
  bool average_is_absolute;
  std::string_view test_kind;  // Table 4's "type of tests"; empty for the Table 2 rows
  double valve_rate;           // Table 4: increase of valve actions, decel over nominal, for this kind of test
};

inline constexpr PaperRow kPaperRows[] = {
    {"table2-full-service-pneumatic", -0.990911, -0.982719, -0.02601, 0.042848, true, "", 0},
    {"table2-fast-blended", -1.133771, -1.132026, -0.01701, -0.01838, true, "", 0},
    {"friction-0.5", -0.02343, 0.29539, 0.034695, 0.498566, false, "pad friction", 0.26},
    {"friction-speed", -0.04713, 0.05048, 0.042405, 0.229123, false, "pad friction", 0.26},
    {"uphill-25", 0.03656, 0.20393, -0.02743, 0.228948, false, "line ramp", 0.29},
    {"ramp-varying", -0.07623, 0.03648, 0.117281, 0.264435, false, "line ramp", 0.29},
    {"load-aw3-reported-aw0-actual", -0.0248, 0.18829, 0.119957, 0.35455, false, "vehicle load", 0.18},
    {"pressure-sensor-5pct", -0.09472, -0.13709, 0.080415, 0.114267, false, "cylinder pressure sensor error", 0.28},
    {"ed-feedback-10pct", -0.03343, -0.06117, -0.02323, -0.08865, false, "ED force feedback error", 0.36},
    {"combined", -0.06408, 0.13107, 0.113254, 0.385273, false, "combined uncertainties", 0.36},
};

inline std::optional<PaperRow> paper_row(std::string_view scenario) {
  for (const auto& r : kPaperRows)
    if (r.scenario == scenario) return r;
  return std::nullopt;
}

}  // namespace brake::plant
