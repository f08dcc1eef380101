// What a corpus of windows holds (the counts behind apps/corpus-report and docs/datasets.md).
//
// Definitions, per window (labels are those stored with the window, scene/scene.h):
//   lane changes   LaneChangeLabel count;  turns: JunctionPassageLabel with direction != straight
//                  (left / right include the partly-left / partly-right ones)
//   stops          vehicles that stop (stops_after_moving), at most one per vehicle and window
//   following      FollowLabel count;  merging / crossing / SSM following: ConflictLabel by type
//   interactive    >= 1 lane change or merging or crossing conflict among the window's agents
//                  (a window holds only labels whose agents are in it, so every label involves
//                  the ego or one of its vehicles); "ego" counts those with the ego in one.
#pragma once

#include <cstdint>

#include "interacttraj/scene/scene.h"

namespace itraj::dataprep {

/// A stop: the speed stays below kStopSpeedMps for kStopMinSteps consecutive valid steps after
/// the vehicle has moved at kStopSpeedMps or more (an invalid step restarts the count). This is
/// the corpus statistic; Psi's trajectory type kStop (codes/extractor.h) has its own rule.
inline constexpr double kStopSpeedMps = 0.5;
inline constexpr int kStopMinSteps = 10;  ///< 1 s at 10 Hz
[[nodiscard]] bool stops_after_moving(const scene::Agent& agent);

/// Counts over the windows add()ed (see the definitions above).
struct CorpusTally {
  int64_t windows = 0;
  int64_t vehicles = 0, agents = 0;  ///< summed over the windows
  int64_t lane_changes = 0, turns = 0, turns_left = 0, turns_right = 0, turnarounds = 0, stops = 0;
  int64_t follows = 0, merging = 0, crossing = 0, ssm_following = 0;
  int64_t with_lane_change = 0, with_merge = 0, with_crossing = 0;  ///< windows with >= 1
  int64_t interactive = 0, interactive_ego = 0;                     ///< windows

  void add(const scene::Scene& window);
};

}  // namespace itraj::dataprep
