// Planner phase 2. Interactions: the missing partner of each is the ego (or a vehicle added for it)
// (planner_state.h).
#include "planner.h"

#include <algorithm>
#include <cmath>
#include <functional>

#include "interacttraj/core/error.h"
#include "planner_state.h"

namespace itraj::text::detail {

void Planner::interactions() {
  const int n = static_cast<int>(st_.vehicles.size());
  for (InteractionMention im : st_.text.interactions) {
    if (im.actor >= n || im.other >= n) continue;
    if (im.other == im.actor) im.other = -1;
    // "is passed by cross traffic": a vehicle on the crossing road passes in front, it does not overtake.
    const Heading h = st_.vehicles[static_cast<size_t>(im.actor)].e.heading;
    if (im.kind == Interaction::kOvertake &&
        (h == Heading::kCrossing || h == Heading::kCrossFromLeft || h == Heading::kCrossFromRight)) {
      im.kind = Interaction::kCross;
      note(format("'%s' by %s, on the crossing road: it crosses in front", im.phrase.c_str(), label(im.actor).c_str()));
    }
    const bool onto_road = im.kind == Interaction::kMerge && im.other < 0 && im.side == -1;
    if (im.other < 0 && !onto_road) {
      if (im.actor != kEgo) {
        im.other = kEgo;
      } else if (im.kind == Interaction::kMerge && im.other < 0) {
        // "the ego merges": a lane change into the next lane, with nobody named.
      } else {
        // The ego overtakes / follows / yields to someone unnamed: the most recent other
        // vehicle that has no interaction yet, else a new one.
        int pick = -1;
        // "stuck behind a learner ...; it overtakes": the vehicle it follows is the one it overtakes.
        if (im.kind == Interaction::kOvertake) {
          for (const auto& x : st_.interactions)
            if (x.kind == Interaction::kFollow && x.actor == im.actor && x.other > 0) pick = x.other;
          for (const auto& x : st_.text.interactions)
            if (pick < 0 && x.kind == Interaction::kFollow && x.actor == im.actor && x.other > 0 && x.other < n)
              pick = x.other;
        }
        for (int i = n - 1; i >= 1 && pick < 0; --i) {
          bool busy = false;
          for (const auto& x : st_.interactions) busy = busy || x.actor == i || x.other == i;
          if (!busy) {
            pick = i;
            break;
          }
        }
        if (pick < 0) {
          pick = add_vehicle(std::string("vehicle (added: the ego's ") + to_string(im.kind) + " needs a partner)");
          note(format("'%s' names no other vehicle; added one", im.phrase.c_str()));
        }
        im.other = pick;
      }
    }
    // "we were overtaken": the partner acts on the vehicle named.
    if (im.no_agent && im.other >= 0) std::swap(im.actor, im.other);
    st_.interactions.push_back(im);
  }
  // "lets the motorcycle merge": the merge carries the geometry; the yield makes the yielding
  // vehicle slow down.
  for (auto& im : st_.interactions) {
    if (im.kind != Interaction::kYield) continue;
    for (const auto& x : st_.interactions) {
      if ((x.kind == Interaction::kMerge || x.kind == Interaction::kCutIn) && x.actor == im.other &&
          (x.other == im.actor || x.other < 0)) {
        im.kind = Interaction::kYield;
        im.behind = true;  // marks "yield to a merging vehicle"
      }
    }
  }
  // "A taxi overtakes me and then cuts in front of me": one overtake that ends with a lane change into
  // the overtaken vehicle's lane (the cut-in is its second half).
  for (size_t a = 0; a < st_.interactions.size(); ++a) {
    const InteractionMention& ov = st_.interactions[a];
    if (ov.kind != Interaction::kOvertake || ov.actor == kEgo) continue;
    for (size_t b = 0; b < st_.interactions.size(); ++b) {
      const InteractionMention& ci = st_.interactions[b];
      if (b == a || (ci.kind != Interaction::kCutIn && ci.kind != Interaction::kMerge) || ci.actor != ov.actor ||
          ci.other != ov.other || ci.behind) {
        continue;
      }
      st_.vehicles[static_cast<size_t>(ov.actor)].e.returns_to_lane = true;
      note(format("'%s' after '%s': the overtake ends in front of %s, in its lane", ci.phrase.c_str(),
                  ov.phrase.c_str(), label(ov.other).c_str()));
      st_.interactions.erase(st_.interactions.begin() + static_cast<long>(b));
      if (b < a) --a;
      break;
    }
  }
  // Several vehicles following (or queueing behind) the same one form a chain.
  for (size_t a = 0; a < st_.interactions.size(); ++a) {
    if (st_.interactions[a].kind != Interaction::kFollow) continue;
    for (size_t b = a + 1; b < st_.interactions.size(); ++b) {
      if (st_.interactions[b].kind == Interaction::kFollow && st_.interactions[b].other == st_.interactions[a].other &&
          st_.vehicles[static_cast<size_t>(st_.interactions[b].actor)].e.group >= 0 &&
          st_.vehicles[static_cast<size_t>(st_.interactions[b].actor)].e.group ==
              st_.vehicles[static_cast<size_t>(st_.interactions[a].actor)].e.group) {
        st_.interactions[b].other = st_.interactions[a].actor;
      }
    }
  }
}

}  // namespace itraj::text::detail
