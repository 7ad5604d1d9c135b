#include "events.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <vector>

#include "brake/proto/candump.hpp"

namespace brakectl {

namespace fs = std::filesystem;

int list_events(const std::string& directory) {
  std::error_code ec;
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(directory, ec))
    if (e.path().extension() == ".log") files.push_back(e.path());
  if (ec) {
    std::cerr << "brakectl: cannot read " << directory << ": " << ec.message() << "\n";
    return 1;
  }
  std::sort(files.begin(), files.end());  // the names start with their UTC time
  std::printf("%-20s %-10s %8s %8s  %s\n", "trigger time (UTC)", "trigger", "seconds", "frames", "file");
  for (const auto& path : files) {
    // YYYYMMDDTHHMMSSZ-TRIGGER.log
    const auto stem = path.stem().string();
    const auto dash = stem.find('-');
    std::string when = stem.substr(0, dash), why = dash == std::string::npos ? "?" : stem.substr(dash + 1);
    if (when.size() == 16)
      when = when.substr(0, 4) + "-" + when.substr(4, 2) + "-" + when.substr(6, 5) + ":" + when.substr(11, 2) + ":" +
             when.substr(13);
    std::ifstream in(path);
    std::string line, error;
    std::size_t frames = 0;
    double first = 0, last = 0;
    while (std::getline(in, line)) {
      const auto parsed = brake::proto::parse_candump_line(line, error);
      if (!parsed || !parsed->timestamp_s) continue;
      if (frames++ == 0) first = *parsed->timestamp_s;
      last = *parsed->timestamp_s;
    }
    std::printf("%-20s %-10s %8.1f %8zu  %s\n", when.c_str(), why.c_str(), last - first, frames, path.c_str());
  }
  return 0;
}

}  // namespace brakectl
