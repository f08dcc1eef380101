// What the evaluator groups its figures by, and the code-consistency check (docs/evaluation.md
// states every rule and its reasons).
//
//   * label_types():        the trajectory type of each agent from SUMO's labels;
//   * detect_interactions(): overtake / merge / yield / follow pairs from Psi's codes and labels;
//   * Consistency:          Psi(generated scene) against the codes it was generated from.
//
// Agent indices are indices into Scene::agents; rows are code rows (codes/extractor.h).
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "interacttraj/codes/code_book.h"
#include "interacttraj/codes/codes.h"
#include "interacttraj/codes/extractor.h"
#include "interacttraj/scene/scene.h"

namespace itraj::eval {

// ---- Trajectory types from labels -------------------------------------------------------------

/// True when the scene carries simulator labels (provenance.source "sumo" or any label present);
/// only then does "no label" mean "no manoeuvre".
[[nodiscard]] bool has_labels(const scene::Scene& s);

/// Label type of every agent (indexed by Scene::agents), "" for all when !has_labels(s). Names
/// (the first rule that applies wins):
///   1. a junction passage that lasts >= min_passage_s inside the window: "roundabout" when its
///      junction is a roundabout node (SUMO's dir there is the merge into / out of the ring), else
///      by SUMO's dir: l "left-turn", r "right-turn", t "turnaround", L "partly-left", R "partly-right";
///   2. a lane-change label inside the window: "left-change-lane" / "right-change-lane";
///   3. a junction passage with dir s (>= min_passage_s): "straight";
///   4. otherwise "no-label".
[[nodiscard]] std::vector<std::string> label_types(const scene::Scene& s, double min_passage_s = 1.0);

// ---- Interactions --------------------------------------------------------------------------------

enum class InteractionType : int8_t { kOvertake = 0, kMerge = 1, kYield = 2, kFollow = 3 };
inline constexpr int kNumInteractionTypes = 4;
/// "overtake", "merge", "yield", "follow".
[[nodiscard]] const char* to_string(InteractionType t);

struct Interaction {
  InteractionType type = InteractionType::kFollow;
  int32_t actor = -1;  ///< the agent doing it (the overtaker, merger, yielder, follower)
  int32_t other = -1;  ///< the agent it is done to
  bool from_label = false;
};

/// Tunables of the rules (defaults in docs/evaluation.md).
struct InteractionOptions {
  double follow_max_distance_m = 30.0;   ///< follow: every interaction distance bin below this
  double follow_min_duration_s = 2.0;    ///< follow label: at least this long inside the window
  double merge_max_distance_m = 30.0;    ///< merge: final distance bin below this
  int yield_min_crossing_speed_bin = 2;  ///< yield: the crossing vehicle reaches this speed bin
};

/// Interactions of a real scene: the codes rules between the ego and each other row (Psi's codes
/// of `s`, with their agent_indices) plus the label rules between any two agents. Sorted by
/// (type, actor, other, from_label); duplicates removed.
[[nodiscard]] std::vector<Interaction> detect_interactions(const scene::Scene& s, const codes::ExtractedCodes& psi,
                                                           const codes::CodeOptions& options,
                                                           const InteractionOptions& rules = {});

// ---- Code consistency ------------------------------------------------------------------------------

/// Exact-agreement counts of one field.
struct FieldAgreement {
  int64_t agree = 0;
  int64_t total = 0;
  void merge(const FieldAgreement& o) {
    agree += o.agree;
    total += o.total;
  }
  /// agree / total; NaN when total == 0.
  [[nodiscard]] double fraction() const;
};

/// Field names (stable JSON keys): map_same_direction_lanes, map_opposite_lanes,
/// map_perpendicular_up_lanes, map_perpendicular_down_lanes, map_intersection_distance,
/// map_ego_lane, vehicle_region, vehicle_distance, vehicle_direction, vehicle_speed, vehicle_type,
/// interaction_distance, interaction_region.
[[nodiscard]] const std::vector<std::string>& consistency_fields();

/// Counts pooled over elements: each map dim once per scene; region, distance and direction once
/// per non-ego row; speed 6 samples and type once per row (the ego included); interaction
/// distance and region 5 samples per non-ego row. kMissing must match kMissing.
struct Consistency {
  std::map<std::string, FieldAgreement> fields;
  void merge(const Consistency& o);
  /// Every field pooled.
  [[nodiscard]] FieldAgreement overall() const;
};

/// Adds the agreement of `target` (the codes a scene was generated from; row r = generated agent
/// r) with `of_generated` (Psi of that generated scene). A target row whose agent has no Psi row
/// counts as disagreeing in every field.
void add_consistency(const codes::SceneCodes& target, const codes::ExtractedCodes& of_generated, Consistency* out);

}  // namespace itraj::eval
