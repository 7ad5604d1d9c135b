// Collects scripts/bench's measurements into one JSON object (one key per
// figure) and prints them as the README's table.
//   bench_report --cycle FILE... --latency FILE [--latency-loaded FILE] --daemon FILE --machine TEXT [--out FILE]
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

namespace {

nlohmann::json read_json(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file + ": cannot open");
  return nlohmann::json::parse(in);
}

double to_ns(double value, const std::string& unit) {
  if (unit == "us") return value * 1e3;
  if (unit == "ms") return value * 1e6;
  if (unit == "s") return value * 1e9;
  return value;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"bench_report: scripts/bench's figures as one JSON object and a table"};
  std::vector<std::string> cycle_files;
  std::string latency_file, daemon_file, machine, out_file;
  app.add_option("--cycle", cycle_files, "cycle_bench --benchmark_out JSON (one or more)")->required();
  app.add_option("--latency", latency_file, "latency_vs_cyclictest output")->required();
  std::string loaded_file;
  app.add_option("--latency-loaded", loaded_file, "latency_vs_cyclictest output under stress-ng");
  app.add_option("--daemon", daemon_file, "key=value lines of the daemon run")->required();
  app.add_option("--machine", machine, "Where this ran");
  app.add_option("--out", out_file, "Write the JSON here");
  CLI11_PARSE(app, argc, argv);
  try {
    nlohmann::json r;
    r["machine"] = machine;
    // The fastest of Google Benchmark's repetitions: on a shared host, other
    // guests only ever add time, and the median still moved by 1.6x between
    // runs here.
    std::map<std::string, nlohmann::json> fastest;
    for (const auto& file : cycle_files) {
      const auto results = read_json(file);  // named: a range-for over read_json(file)[...] would dangle
      for (const auto& b : results["benchmarks"]) {
        if (b.value("run_type", "") != "iteration") continue;
        const auto name = b["run_name"].get<std::string>();
        if (!fastest.count(name) || b["real_time"].get<double>() < fastest[name]["real_time"].get<double>())
          fastest[name] = b;
      }
    }
    auto ns = [&](const std::string& name) {
      const auto& b = fastest.at(name);
      return to_ns(b["real_time"].get<double>(), b["time_unit"].get<std::string>());
    };
    r["codec_frame_set_2car_ns"] = ns("BM_CodecFrameSet/2");
    r["codec_frame_set_8car_ns"] = ns("BM_CodecFrameSet/8");
    r["control_step_2car_ns"] = ns("BM_ControlStep/2");
    r["control_step_8car_ns"] = ns("BM_ControlStep/8");
    // Linear in cars: a least-squares line through the cycle's cost for 1..8
    // cars, its slope (the cost of one more car) and how well it fits (R^2).
    constexpr int kCars = 8;
    double sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0;
    for (int cars = 1; cars <= kCars; ++cars) {
      const double y = ns("BM_GatewayCycle/" + std::to_string(cars));
      r["cycle_" + std::to_string(cars) + "car_ns"] = y;
      sx += cars, sy += y, sxx += cars * cars, sxy += cars * y, syy += y * y;
    }
    const double n = kCars, cov = sxy - sx * sy / n, var_x = sxx - sx * sx / n, var_y = syy - sy * sy / n;
    r["cycle_ns_per_added_car"] = cov / var_x;
    r["cycle_linear_fit_r2"] = var_y > 0 ? cov * cov / (var_x * var_y) : 1.0;
    r["plant_step_2car_ns"] = ns("BM_PlantStep/2");
    r["plant_step_8car_ns"] = ns("BM_PlantStep/8");
    // One of brake-sim's 10 ms periods for the paper's 2-car train, from its
    // parts: the gateway's cycle, the train side's frames through the codec
    // (encoding the inputs, decoding the outputs: about one frame set) and ten
    // 1 ms plant steps. 10,000x real time leaves 1 us for all of it.
    const double period_ns = ns("BM_GatewayCycle/2") + ns("BM_CodecFrameSet/2") + 10 * ns("BM_PlantStep/2");
    r["sim_period_from_parts_ns"] = period_ns;
    r["sim_realtime_factor_from_parts"] = 10e6 / period_ns;
    auto matrix = [&](const std::string& name, const std::string& suffix) {
      const auto run = name + "/iterations:3/real_time";
      const auto& b = fastest.at(run);
      r["matrix_wall_s" + suffix] = ns(run) * 1e-9;
      r["sim_realtime_factor" + suffix] = b["simulated_s_per_s"].get<double>();
      r["sim_threads" + suffix] = b["threads"].get<double>();
    };
    matrix("BM_PaperMatrixOneThread", "");
    matrix("BM_PaperMatrixAllCores", "_all_cores");
    // What a campaign adds per run: the matrix's runs through the campaign
    // machinery against run_matrix, one thread each, in the same run.
    auto runs_per_s = [&](const std::string& name) { return fastest.at(name)["runs_per_s"].get<double>(); };
    if (fastest.count("BM_PaperMatrixAsCampaignOneThread/iterations:3/real_time")) {
      r["matrix_runs_per_s_per_core"] = runs_per_s("BM_PaperMatrixOneThread/iterations:3/real_time");
      r["campaign_runs_per_s_per_core"] = runs_per_s("BM_PaperMatrixAsCampaignOneThread/iterations:3/real_time");
      r["campaign_over_matrix_runs_per_s"] = r["campaign_runs_per_s_per_core"].get<double>() /
                                             r["matrix_runs_per_s_per_core"].get<double>();
    }
    if (fastest.count("BM_TenThousandRunCampaign/iterations:1/real_time")) {
      const auto& b = fastest.at("BM_TenThousandRunCampaign/iterations:1/real_time");
      r["campaign_10000_runs_wall_s"] = ns("BM_TenThousandRunCampaign/iterations:1/real_time") * 1e-9;
      r["campaign_10000_runs_threads"] = b["threads"].get<double>();
    }

    auto latency = [&](const std::string& file, const std::string& prefix) {
      const auto l = read_json(file);
      for (const char* who : {"ours", "cyclictest", "clock_nanosleep_here"})
        for (const char* k : {"p50_us", "p99_us", "max_us", "cycles"}) r[prefix + who + "_" + k] = l[who][k];
      for (const char* k : {"period_us", "p99_ratio", "p99_ratio_ours_to_clock_nanosleep_here",
                            "p99_ratio_clock_nanosleep_here_to_cyclictest"})
        r[prefix + k] = l[k];
    };
    latency(latency_file, "latency_");
    if (!loaded_file.empty()) latency(loaded_file, "latency_loaded_");

    std::ifstream daemon(daemon_file);
    std::string line;
    while (std::getline(daemon, line)) {
      const auto eq = line.find('=');
      if (eq != std::string::npos) r["daemon_" + line.substr(0, eq)] = std::stod(line.substr(eq + 1));
    }
    if (r.contains("daemon_allocations") && r.contains("daemon_periods") && r["daemon_periods"].get<double>() > 0)
      r["daemon_allocations_per_cycle"] = r["daemon_allocations"].get<double>() / r["daemon_periods"].get<double>();

    if (!out_file.empty()) std::ofstream(out_file) << r.dump(2) << "\n";
    std::printf("| figure | value | goal |\n|---|---|---|\n");
    auto row = [&](const char* what, const std::string& key, const char* unit, const char* goal, double scale = 1) {
      if (!r.contains(key)) return;
      std::printf("| %s | %.4g %s | %s |\n", what, r[key].get<double>() * scale, unit, goal);
    };
    row("codec, one period's frames, 2 cars", "codec_frame_set_2car_ns", "µs", "", 1e-3);
    row("codec, one period's frames, 8 cars", "codec_frame_set_8car_ns", "µs", "", 1e-3);
    row("control step, 2 cars", "control_step_2car_ns", "µs", "", 1e-3);
    row("control step, 8 cars", "control_step_8car_ns", "µs", "", 1e-3);
    for (int cars : {1, 2, 4, 8})
      row(("whole cycle, " + std::to_string(cars) + " car(s)").c_str(), "cycle_" + std::to_string(cars) + "car_ns", "µs",
          cars == 8 ? "≤ 5 µs" : "", 1e-3);
    row("whole cycle, cost of one more car (line through 1..8 cars)", "cycle_ns_per_added_car", "µs", "", 1e-3);
    row("whole cycle, R² of that line", "cycle_linear_fit_r2", "", "≈ 1 (linear)");
    row("wakeup latency p50, ours", "latency_ours_p50_us", "µs", "");
    row("wakeup latency p50, cyclictest", "latency_cyclictest_p50_us", "µs", "");
    row("wakeup latency p99, ours", "latency_ours_p99_us", "µs", "");
    row("wakeup latency p99, cyclictest", "latency_cyclictest_p99_us", "µs", "");
    row("wakeup latency max, ours", "latency_ours_max_us", "µs", "");
    row("wakeup latency max, cyclictest", "latency_cyclictest_max_us", "µs", "");
    row("wakeup latency p50, cyclictest's loop in our process", "latency_clock_nanosleep_here_p50_us", "µs", "");
    row("wakeup latency p99, cyclictest's loop in our process", "latency_clock_nanosleep_here_p99_us", "µs", "");
    row("p99 ours / cyclictest", "latency_p99_ratio", "", "≤ 1.2");
    row("p99 ours / cyclictest's loop in our process", "latency_p99_ratio_ours_to_clock_nanosleep_here", "", "");
    row("control: p99 cyclictest's loop in our process / cyclictest", "latency_p99_ratio_clock_nanosleep_here_to_cyclictest",
        "", "");
    row("under stress-ng: wakeup latency p99, ours", "latency_loaded_ours_p99_us", "µs", "");
    row("under stress-ng: wakeup latency p99, cyclictest", "latency_loaded_cyclictest_p99_us", "µs", "");
    row("under stress-ng: wakeup latency max, ours", "latency_loaded_ours_max_us", "µs", "");
    row("under stress-ng: wakeup latency max, cyclictest", "latency_loaded_cyclictest_max_us", "µs", "");
    row("under stress-ng: p99 ours / cyclictest", "latency_loaded_p99_ratio", "", "≤ 1.2");
    row("under stress-ng: control, p99 cyclictest's loop in our process / cyclictest",
        "latency_loaded_p99_ratio_clock_nanosleep_here_to_cyclictest", "", "");
    row("train model, one 1 ms step, 2 cars", "plant_step_2car_ns", "µs", "", 1e-3);
    row("train model, one 1 ms step, 8 cars", "plant_step_8car_ns", "µs", "", 1e-3);
    row("brake-sim's 10 ms period from its parts (2 cars: cycle + codec + 10 steps)", "sim_period_from_parts_ns", "µs",
        "≤ 1 µs for 10,000×", 1e-3);
    row("brake-sim, simulated s per wall s those parts allow", "sim_realtime_factor_from_parts", "", "");
    row("brake-sim, simulated s per wall s, one thread", "sim_realtime_factor", "", "≥ 10,000");
    row("brake-sim --all, simulated s per wall s, every core", "sim_realtime_factor_all_cores", "", "≥ 10,000");
    row("brake-sim --all, whole paper matrix, every core", "matrix_wall_s_all_cores", "s", "< 2 s");
    row("the matrix's runs as a campaign, runs per second, one thread", "campaign_runs_per_s_per_core", "", "");
    row("the same through run_matrix, runs per second, one thread", "matrix_runs_per_s_per_core", "", "");
    row("campaign / run_matrix, runs per second", "campaign_over_matrix_runs_per_s", "", "≥ 0.95");
    row("a 10,000-run campaign of 140 km/h stops (fleet), every core", "campaign_10000_runs_wall_s", "s", "< 60 s");
    row("daemon peak RSS after start-up", "daemon_hwm_kib", "MiB", "≤ 16 MiB", 1.0 / 1024);
    row("daemon heap allocations per cycle", "daemon_allocations_per_cycle", "", "0");
    std::printf("\nmachine: %s\n", machine.c_str());
  } catch (const std::exception& e) {
    std::cerr << "bench_report: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
