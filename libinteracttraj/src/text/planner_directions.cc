// Planner phase 3. Directions: oncoming, crossing, compass (planner_state.h).
#include "planner.h"

#include <algorithm>
#include <cmath>
#include <functional>

#include "interacttraj/core/error.h"
#include "planner_state.h"

namespace itraj::text::detail {

void Planner::directions() {
  const auto& egoc = st_.vehicles[0].e.compass_rad;
  for (size_t i = 1; i < st_.vehicles.size(); ++i) {
    PlannedVehicle& v = st_.vehicles[i];
    Heading h = v.e.heading;
    if (v.e.compass_rad) {
      if (egoc) {
        v.dir = codes::direction_of(*v.e.compass_rad - *egoc);
        if (v.dir == Direction::kPerpendicularUp)
          h = Heading::kCrossFromRight;
        else if (v.dir == Direction::kPerpendicularDown)
          h = Heading::kCrossFromLeft;
        else if (v.dir == Direction::kParallelOpposite)
          h = Heading::kOpposite;
        else
          h = Heading::kSame;
      } else {
        note(format("%s: a compass heading but none for the ego; ignored", v.e.label.c_str()));
      }
    }
    if (h == Heading::kUnknown && v.e.opposite_lane) h = Heading::kOpposite;
    bool merges = false;
    for (const auto& im : st_.interactions) {
      merges = merges || ((im.kind == Interaction::kMerge || im.kind == Interaction::kCutIn) &&
                          (im.actor == static_cast<int>(i) || im.other == static_cast<int>(i)));
    }
    // "a car coming from the left at the junction": from a side, at an intersection, with no
    // lane or heading of its own: on the crossing road.
    if (h == Heading::kUnknown && v.e.side_from != 0 && !merges && !v.e.lane_offset && !v.e.beside_unknown_side &&
        (st_.text.map.intersection || v.e.at_intersection || is_turn(v.e.maneuver)) && !st_.text.map.highway &&
        st_.text.map.ramp_side == 0) {
      h = Heading::kCrossing;
      note(format("%s comes from the %s at the intersection: on the crossing road", v.e.label.c_str(),
                  v.e.side_from > 0 ? "left" : "right"));
    }
    // Crossing traffic placed "on the right" / "one from each side": the side it comes from.
    if (h == Heading::kCrossing && v.e.side_from == 0) {
      if (v.e.side_hint != 0)
        v.e.side_from = v.e.side_hint;
      else if (rel_left(v.e.rel))
        v.e.side_from = 1;
      else if (rel_right(v.e.rel))
        v.e.side_from = -1;
      if (v.e.side_from != 0 && (rel_left(v.e.rel) || rel_right(v.e.rel))) v.e.rel = Rel::kNone;
    }
    // A yield partner with no heading: crossing at an intersection, unless it merges or follows.
    if (h == Heading::kUnknown) {
      for (const auto& im : st_.interactions) {
        // (Not one that comes up from behind: "moves over to let the ambulance behind it by".)
        const bool from_behind = v.e.rel == Rel::kBehind || v.e.rel == Rel::kBackLeft || v.e.rel == Rel::kBackRight;
        if (im.kind == Interaction::kYield && im.other == static_cast<int>(i) && !im.behind && !from_behind)
          h = Heading::kCrossing;
        if (im.kind == Interaction::kYield && im.actor == static_cast<int>(i) && im.other == kEgo && !im.behind &&
            (st_.text.map.intersection || v.e.at_intersection)) {
          h = Heading::kCrossing;
        }
        if (im.kind == Interaction::kCross && im.actor == static_cast<int>(i)) h = Heading::kCrossing;
      }
    }
    switch (h) {
      case Heading::kOpposite:
        v.dir = Direction::kParallelOpposite;
        break;
      case Heading::kCrossFromLeft:
        v.dir = Direction::kPerpendicularDown;
        v.side = 1;
        break;
      case Heading::kCrossFromRight:
        v.dir = Direction::kPerpendicularUp;
        v.side = -1;
        break;
      case Heading::kCrossing:
        // "struck on its right side by a car crossing": a crossing vehicle that hits the ego on one side
        // comes from that side.
        if (v.e.side_from == 0) {
          for (const auto& im : st_.interactions)
            if (im.kind == Interaction::kRearEnd && im.actor == static_cast<int>(i) && im.other == kEgo && im.side != 0)
              v.e.side_from = im.side;
        }
        v.side = v.e.side_from != 0 ? v.e.side_from : 1;
        if (v.e.side_from == 0)
          note(format("%s crosses; the text does not say from which side: from the left", v.e.label.c_str()));
        v.dir = v.side > 0 ? Direction::kPerpendicularDown : Direction::kPerpendicularUp;
        break;
      default:
        v.dir = Direction::kParallelSame;
    }
  }
}

}  // namespace itraj::text::detail
