// Command-line helpers shared by the benchmarks (bench/*.cc; not part of the library).
#pragma once

#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

namespace itraj::bench {

/// "1,2,4" -> {1, 2, 4}; empty items ("1,,2") are skipped.
inline std::vector<int> parse_int_list(const char* s) {
  std::vector<int> out;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, ',')) {
    if (!item.empty()) out.push_back(std::atoi(item.c_str()));
  }
  return out;
}

}  // namespace itraj::bench
