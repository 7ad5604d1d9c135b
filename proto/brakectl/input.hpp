#pragma once
// brakectl's text input: FILE, or stdin for '-' or none.
#include <fstream>
#include <iostream>
#include <string>

namespace brakectl {

// The stream to read, or nullptr (after saying so on stderr) when FILE cannot be opened.
inline std::istream* open_input(const std::string& file, std::ifstream& storage) {
  if (file.empty() || file == "-") return &std::cin;
  storage.open(file);
  if (storage) return &storage;
  std::cerr << "brakectl: cannot open " << file << "\n";
  return nullptr;
}

}  // namespace brakectl
