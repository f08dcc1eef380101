// Checks codes against the value ranges of the code book and the rules the paper's prompt gives
// the LLM ("the car should not change lanes to the left when it is in the far left lane", "if
// there is vehicle turning left or right, there must be an intersection ahead", "if the vehicle
// is stopping, its speed should be 0", the ego-row conventions, ...). Every violation is
// reported, not just the first. docs/codes.md lists the rules.
#pragma once

#include <string>
#include <vector>

#include "interacttraj/codes/code_book.h"
#include "interacttraj/codes/codes.h"

namespace itraj::codes {

struct Violation {
  /// The field, as the prompt names rows and dims: "V3[9]", "Map[5]", "I2[7]" (index into the
  /// 10-value [d0..d4, p0..p4] layout), "V3" (a whole row) or "codes" (the whole answer).
  std::string where;
  std::string rule;     ///< stable identifier, e.g. "lane_change_left_from_leftmost_lane"
  std::string message;  ///< one sentence: what was expected and what was found

  [[nodiscard]] std::string to_string() const { return where + ": " + message + " [" + rule + "]"; }
};

/// Every violation, in row order (map, then vehicles, then interactions); empty when the codes
/// obey every rule. allow_missing_samples as in ParseOptions.
[[nodiscard]] std::vector<Violation> validate_codes(const SceneCodes& codes, const CodeOptions& options = {},
                                                    bool allow_missing_samples = true);

/// The rule identifiers validate_codes can report (for docs and per-rule statistics).
[[nodiscard]] const std::vector<std::string>& validation_rules();

}  // namespace itraj::codes
