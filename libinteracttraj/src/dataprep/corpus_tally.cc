#include "interacttraj/dataprep/corpus_tally.h"

namespace itraj::dataprep {

bool stops_after_moving(const scene::Agent& a) {
  bool moved = false;
  int slow = 0;
  for (const auto& st : a.states) {
    if (!st.valid) {
      slow = 0;
      continue;
    }
    if (st.speed_mps() >= kStopSpeedMps) {
      moved = true;
      slow = 0;
    } else if (moved && ++slow == kStopMinSteps) {
      return true;
    }
  }
  return false;
}

void CorpusTally::add(const scene::Scene& s) {
  ++windows;
  agents += static_cast<int64_t>(s.agents.size());
  for (const auto& a : s.agents) {
    if (!a.is_vehicle()) continue;
    ++vehicles;
    stops += stops_after_moving(a) ? 1 : 0;
  }
  const auto& L = s.labels;
  bool lc = !L.lane_changes.empty(), merge = false, cross = false, ego = false;
  lane_changes += static_cast<int64_t>(L.lane_changes.size());
  for (const auto& l : L.lane_changes) ego = ego || l.agent == s.ego_index;
  for (const auto& p : L.junction_passages) {
    using scene::TurnDirection;
    if (p.direction == TurnDirection::kStraight) continue;
    ++turns;
    if (p.direction == TurnDirection::kLeft || p.direction == TurnDirection::kPartlyLeft) ++turns_left;
    if (p.direction == TurnDirection::kRight || p.direction == TurnDirection::kPartlyRight) ++turns_right;
    if (p.direction == TurnDirection::kTurnaround) ++turnarounds;
  }
  follows += static_cast<int64_t>(L.follows.size());
  for (const auto& c : L.conflicts) {
    using scene::ConflictType;
    const bool with_ego = c.agent_a == s.ego_index || c.agent_b == s.ego_index;
    if (c.type == ConflictType::kMerging) {
      ++merging;
      merge = true;
      ego = ego || with_ego;
    } else if (c.type == ConflictType::kCrossing) {
      ++crossing;
      cross = true;
      ego = ego || with_ego;
    } else if (c.type == ConflictType::kFollowing) {
      ++ssm_following;
    }
  }
  with_lane_change += lc;
  with_merge += merge;
  with_crossing += cross;
  interactive += lc || merge || cross;
  interactive_ego += ego;
}

}  // namespace itraj::dataprep
