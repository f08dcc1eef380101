// The planner: Planner::run and plan_scene (the phases are in planner_<phase>.cc).
#include "planner.h"

#include <algorithm>
#include <cmath>
#include <functional>

#include "interacttraj/core/error.h"
#include "planner_state.h"

namespace itraj::text::detail {

Plan Planner::run() {
  vehicles();
  interactions();
  directions();
  roles();
  road();
  speeds_and_positions();
  return build();
}

void Planner::impossible(const std::string& where, const std::string& rule, const std::string& message) {
  st_.impossible.push_back({where, rule, message});
}

Plan plan_scene(const Description& d, const codes::CodeOptions& options, const InterpretOptions& interpret) {
  Planner p(d, options, interpret);
  return p.run();
}

}  // namespace itraj::text::detail
