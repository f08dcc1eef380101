// libFuzzer target for the codes parsers (codes/text_format.h): any input either parses or
// throws itraj::Error; nothing crashes, hangs or reads out of bounds. A parsed value must print
// and parse back to itself (text and JSON), and the validator must accept any parsed value
// without throwing. Only the parse of the fuzz input may throw: an exception or a mismatch in
// the round trip of a parsed value is a finding and aborts (the two parsers must accept the same
// code sets, and each printer's output must parse back).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <optional>
#include <string>

#include "interacttraj/codes/text_format.h"
#include "interacttraj/codes/validate.h"
#include "interacttraj/core/error.h"

namespace {

[[noreturn]] void finding(const char* what, const std::string& detail) {
  std::fprintf(stderr, "codes_parse_fuzz: %s: %s\n", what, detail.c_str());
  std::abort();
}

void check_round_trip(const itraj::codes::SceneCodes& c, const char* parsed_by) {
  using namespace itraj::codes;
  const std::string text = to_text(c);
  const std::string json = to_json(c);
  const std::string compact = to_json(c, true);
  try {
    if (parse_text(text) != c) finding(parsed_by, "parse_text(to_text(c)) != c\n" + text);
    if (parse_json(json) != c) finding(parsed_by, "parse_json(to_json(c)) != c\n" + json);
    if (parse_json(compact) != c) finding(parsed_by, "parse_json(to_json(c, true)) != c\n" + compact);
    (void)validate_codes(c);
  } catch (const std::exception& e) {
    finding(parsed_by, std::string("the round trip threw: ") + e.what() + "\ntext:\n" + text + "JSON: " + compact);
  }
}

// The parse of the fuzz input: itraj::Error is the documented answer to bad input.
template <typename Parse>
std::optional<itraj::codes::SceneCodes> parse_input(Parse parse) {
  try {
    return parse();
  } catch (const itraj::Error&) {
    return std::nullopt;
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  if (const auto c = parse_input([&] { return itraj::codes::parse_text(text); })) check_round_trip(*c, "parse_text");
  if (const auto c = parse_input([&] { return itraj::codes::parse_json(text); })) check_round_trip(*c, "parse_json");
  return 0;
}
