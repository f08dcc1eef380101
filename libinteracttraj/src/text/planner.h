// The planner (internal to the text module): a parsed Description -> a kinematic sketch and a map
// code, applying the prompt's rules and filling what the text leaves open from a seed.
#pragma once

#include <string>
#include <vector>

#include "description.h"
#include "interacttraj/codes/code_book.h"
#include "interacttraj/codes/codes.h"
#include "interacttraj/codes/validate.h"
#include "interacttraj/text/interpreter.h"
#include "sketch.h"

namespace itraj::text::detail {

struct Plan {
  codes::MapCode map;
  std::vector<SketchVehicle> vehicles;  ///< [0] the ego
  std::vector<codes::TrajectoryType> types;
  std::vector<std::string> labels;
  std::vector<std::string> notes;
  int junction_arms = 0;
  std::vector<codes::Violation> impossible;  ///< requests a rule forbids (repaired; see notes)
};

[[nodiscard]] Plan plan_scene(const Description& d, const codes::CodeOptions& options,
                              const InterpretOptions& interpret);

}  // namespace itraj::text::detail
