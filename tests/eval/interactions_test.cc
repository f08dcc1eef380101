// The yield rule from the codes and the merge rule from the labels (eval/breakdown.h;
// docs/evaluation.md, "Per-interaction breakdown"), on hand-written codes: detect_interactions
// reads only the codes, the agent_indices and the labels, so no trajectories are needed.
#include <gtest/gtest.h>

#include <algorithm>

#include "interacttraj/eval/breakdown.h"

namespace itraj::eval {
namespace {

using codes::InteractionCode;
using codes::MapCode;
using codes::VehicleCode;

// Three rows: the ego (agent 0), V2 (agent 1) and V3 (agent 2), every interaction sample set so
// that no follow / overtake / merge rule applies (V2 and V3 front right at 30-45 m throughout).
codes::ExtractedCodes three_rows(const MapCode& map) {
  codes::ExtractedCodes x;
  x.codes.map = map;
  x.codes.vehicles.push_back(VehicleCode::from_array({-1, 0, 0, 4, 4, 4, 4, 4, 4, 1}));
  x.codes.vehicles.push_back(VehicleCode::from_array({5, 2, 0, 4, 4, 4, 4, 4, 4, 1}));
  x.codes.vehicles.push_back(VehicleCode::from_array({5, 2, 0, 4, 4, 4, 4, 4, 4, 1}));
  x.codes.interactions.push_back(InteractionCode{});
  x.codes.interactions.push_back(InteractionCode::from_array({2, 2, 2, 2, 2, 5, 5, 5, 5, 5}));
  x.codes.interactions.push_back(InteractionCode::from_array({2, 2, 2, 2, 2, 5, 5, 5, 5, 5}));
  x.agent_indices = {0, 1, 2};
  return x;
}

scene::Scene three_agents() {
  scene::Scene s;
  s.num_steps = 50;
  s.agents.resize(3);
  return s;
}

bool has(const std::vector<Interaction>& v, InteractionType t, int32_t actor, int32_t other, bool label) {
  return std::any_of(v.begin(), v.end(), [&](const Interaction& i) {
    return i.type == t && i.actor == actor && i.other == other && i.from_label == label;
  });
}

}  // namespace

TEST(InteractionRules, YieldFromCodes) {
  // An intersection 15-30 m ahead (Map[4] = 1). The ego brakes to a standstill (speed bins 4, 3,
  // 1, 0, 0, 0: bin 0 after bin >= 1) while V2 crosses on the perpendicular road (direction 2) at
  // bin 4 (10-12.5 m/s >= the 2-bin / 5 m/s threshold): the ego yields to V2 (actor 0, other 1).
  // V3 is parallel like the ego, so it is not a crossing vehicle and does not count.
  codes::ExtractedCodes x = three_rows(MapCode::from_array({2, 1, 1, 1, 1, 1}));
  x.codes.vehicles[0].speed = {4, 3, 1, 0, 0, 0};
  x.codes.vehicles[1].direction = static_cast<int>(codes::Direction::kPerpendicularUp);
  const scene::Scene s = three_agents();
  const auto in = detect_interactions(s, x, codes::CodeOptions{});
  EXPECT_TRUE(has(in, InteractionType::kYield, 0, 1, false));
  EXPECT_FALSE(has(in, InteractionType::kYield, 0, 2, false));
  EXPECT_EQ(std::count_if(in.begin(), in.end(), [](const Interaction& i) { return i.type == InteractionType::kYield; }),
            1);

  // Each condition is needed:
  {  // no intersection ahead (Map[4] = -1, crossing lanes 0)
    codes::ExtractedCodes y = x;
    y.codes.map = MapCode::from_array({2, 1, 0, 0, -1, 1});
    EXPECT_FALSE(has(detect_interactions(s, y, codes::CodeOptions{}), InteractionType::kYield, 0, 1, false));
  }
  {  // the crossing vehicle only creeps (max bin 1 < 2)
    codes::ExtractedCodes y = x;
    y.codes.vehicles[1].speed = {1, 1, 1, 1, 1, 1};
    EXPECT_FALSE(has(detect_interactions(s, y, codes::CodeOptions{}), InteractionType::kYield, 0, 1, false));
  }
  {  // the ego was stopped from the start (bin 0 never follows a moving bin): waiting, not yielding
    codes::ExtractedCodes y = x;
    y.codes.vehicles[0].speed = {0, 0, 0, 0, 0, 0};
    EXPECT_FALSE(has(detect_interactions(s, y, codes::CodeOptions{}), InteractionType::kYield, 0, 1, false));
  }
  {  // the other way round: V2 (perpendicular) stops, the ego (parallel) moves at bin 4
    codes::ExtractedCodes y = x;
    y.codes.vehicles[0].speed = {4, 4, 4, 4, 4, 4};
    y.codes.vehicles[1].speed = {3, 2, 0, 0, 0, 0};
    const auto v = detect_interactions(s, y, codes::CodeOptions{});
    EXPECT_TRUE(has(v, InteractionType::kYield, 1, 0, false));
    EXPECT_FALSE(has(v, InteractionType::kYield, 0, 1, false));
  }
}

TEST(InteractionRules, MergeFromLabelsTagsBothAgents) {
  // A MERGING conflict (SSM) between agents 1 and 2: SSM does not say who merged, so both are
  // actors, each with the other as the one merged onto. A FOLLOWING conflict adds nothing, and a
  // conflict naming an agent that is not in the scene is ignored.
  const codes::ExtractedCodes x = three_rows(MapCode::from_array({2, 1, 0, 0, -1, 1}));
  scene::Scene s = three_agents();
  s.labels.conflicts.push_back({1, 2, scene::ConflictType::kMerging, 20, -1, 1.2, -1.0});
  s.labels.conflicts.push_back({0, 1, scene::ConflictType::kFollowing, 10, -1, 2.0, -1.0});
  s.labels.conflicts.push_back({0, 7, scene::ConflictType::kMerging, 10, -1, 2.0, -1.0});
  const auto in = detect_interactions(s, x, codes::CodeOptions{});
  EXPECT_TRUE(has(in, InteractionType::kMerge, 1, 2, true));
  EXPECT_TRUE(has(in, InteractionType::kMerge, 2, 1, true));
  EXPECT_EQ(std::count_if(in.begin(), in.end(), [](const Interaction& i) { return i.type == InteractionType::kMerge; }),
            2);
  EXPECT_TRUE(in.size() == 2u) << "no other rule applies to these codes";
}

}  // namespace itraj::eval
