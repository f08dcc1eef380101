// libFuzzer target for the codes parsers (codes/text_format.h): any input either parses or
// throws itraj::Error; nothing crashes, hangs or reads out of bounds. A parsed value must print
// and parse back to itself (text and JSON), and the validator must accept any parsed value
// without throwing.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "interacttraj/codes/text_format.h"
#include "interacttraj/codes/validate.h"
#include "interacttraj/core/error.h"

namespace {

void check_round_trip(const itraj::codes::SceneCodes& c) {
  if (itraj::codes::parse_text(itraj::codes::to_text(c)) != c) std::abort();
  if (itraj::codes::parse_json(itraj::codes::to_json(c)) != c) std::abort();
  if (itraj::codes::parse_json(itraj::codes::to_json(c, true)) != c) std::abort();
  (void)itraj::codes::validate_codes(c);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    check_round_trip(itraj::codes::parse_text(text));
  } catch (const itraj::Error&) {
  }
  try {
    check_round_trip(itraj::codes::parse_json(text));
  } catch (const itraj::Error&) {
  }
  return 0;
}
