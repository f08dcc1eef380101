// libFuzzer target for the YAML training-config loader (config/train_config.h; yaml-cpp inside).
// The first input byte picks what the rest is:
//   byte % 2 == 0: a config file's text, parsed with parse_train_config (what load_train_config
//                  does after reading the file);
//   byte % 2 == 1: up to 8 "section.key=value" overrides, one per line (as from `--set`), applied
//                  to the default config as printed by to_yaml.
// itraj::Error is the documented answer to bad input and is swallowed, but it must name the file
// (every message starts with "fuzz.yaml"): the loader reports file, line and key. Anything else (a
// crash, an ASan report, another exception such as a YAML::Exception, an error that does not name
// the file) is a finding. A config that parses must print (to_yaml) and parse back equal to
// itself without throwing, and validate must accept it.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <optional>
#include <string>
#include <vector>

#include "interacttraj/config/train_config.h"
#include "interacttraj/core/error.h"

namespace {

constexpr const char* kWhere = "fuzz.yaml";

[[noreturn]] void finding(const char* what, const std::string& detail) {
  std::fprintf(stderr, "train_config_fuzz: %s: %s\n", what, detail.c_str());
  std::abort();
}

void check_round_trip(const itraj::config::TrainConfig& c) {
  const std::string yaml = itraj::config::to_yaml(c);
  try {
    itraj::config::validate(c, kWhere);
    const itraj::config::TrainConfig back = itraj::config::parse_train_config(yaml, kWhere);
    if (back != c) finding("parse_train_config(to_yaml(c)) != c", yaml);
  } catch (const std::exception& e) {
    finding("the round trip threw", std::string(e.what()) + "\n" + yaml);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const std::string rest(reinterpret_cast<const char*>(data + 1), size - 1);
  std::string text = rest;
  std::vector<std::string> overrides;
  if (data[0] % 2 == 1) {
    static const std::string defaults = itraj::config::to_yaml(itraj::config::TrainConfig{});
    text = defaults;
    size_t b = 0;
    while (b <= rest.size() && overrides.size() < 8) {
      const size_t e = rest.find('\n', b);
      overrides.push_back(rest.substr(b, e == std::string::npos ? std::string::npos : e - b));
      if (e == std::string::npos) break;
      b = e + 1;
    }
  }
  std::optional<itraj::config::TrainConfig> c;
  try {
    c = itraj::config::parse_train_config(text, kWhere, overrides);
  } catch (const itraj::Error& e) {
    if (std::string(e.what()).rfind(kWhere, 0) != 0) finding("an error that does not name the file", e.what());
    return 0;
  }
  check_round_trip(*c);
  return 0;
}
