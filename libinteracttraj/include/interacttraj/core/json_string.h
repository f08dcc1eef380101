// A string as a JSON string literal, for the few places that write JSON by hand (line-oriented
// outputs whose layout nlohmann::json would not keep).
#pragma once

#include <string>

namespace itraj {

/// `s` in double quotes with '"' and '\\' escaped, '\n' as \n and the other control characters
/// below 0x20 as \u00XX. Other bytes (UTF-8 included) are copied as they are.
[[nodiscard]] std::string json_quote(const std::string& s);

}  // namespace itraj
