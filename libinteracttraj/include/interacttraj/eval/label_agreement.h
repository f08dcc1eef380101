// Agreement of Psi's trajectory types with the simulator's own labels (SUMO), as a confusion
// matrix: rows = the label class SUMO's outputs give a vehicle in a window, columns = Psi's type.
//
// Label class of a vehicle row (Psi row, i.e. a vehicle valid at step 0), first rule that applies:
//   * stop:      valid at every step, SUMO's speed (the state's velocity) below
//                stationary_speed_mps at every step, and no lane-change label (SUMO's continuous
//                lane changes move a queued vehicle sideways at zero speed);
//   * roundabout: any junction passage through a roundabout node (JunctionPassageLabel::roundabout)
//                overlapping the window. SUMO's dir there is the merge into or out of the ring ('r'
//                at every entry and exit), not the vehicle's manoeuvre, and a whole traversal does
//                not fit in a 5 s window (the corpus rings: 30 m radius, 8.33 m/s, a quarter ring
//                alone takes 5.7 s). Its own row, reported, never scored;
//   * left-turn / right-turn: one junction passage with SUMO dir l / r lying wholly inside the
//                window (enter_step >= 0, exit_step <= T - 1), lasting >= min_passage_s, with the
//                vehicle's net heading change OUTSIDE the passage below max_outside_turn_rad
//                (SUMO's dir describes the junction movement only: on a roundabout ring or a
//                curved road the window's manoeuvre is something else, so it is not scored);
//   * left-change-lane / right-change-lane: exactly one lane-change label, at a step at least
//                edge_margin_s from both ends of the window, and no turning junction passage;
//   * straight:  one junction passage with dir s wholly inside the window (same conditions) and
//                no lane change;
//   * unlabelled: anything else (no label, several, a label at the window's edge, a turnaround,
//                partly-left/right, a vehicle not valid throughout). Reported, never scored.
// Frames: any (labels and Psi are frame-free). Rows are Psi's rows (codes/extractor.h).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "interacttraj/codes/code_book.h"
#include "interacttraj/codes/extractor.h"
#include "interacttraj/scene/scene.h"

namespace itraj::eval {

struct LabelAgreementOptions {
  double edge_margin_s = 1.5;          ///< lane-change labels this close to a window end: unlabelled
  double min_passage_s = 1.0;          ///< shorter junction passages: unlabelled
  double stationary_speed_mps = 0.1;   ///< SUMO speed below this at every step: a stop
  double max_outside_turn_rad = 0.35;  ///< 20 deg: heading change allowed outside the junction
};

/// Label classes 0..5 use codes::TrajectoryType's numbering; 6 is "unlabelled", 7 "roundabout"
/// (neither is scored).
inline constexpr int kUnlabelled = 6;
inline constexpr int kRoundabout = 7;
inline constexpr int kNumLabelClasses = 8;

/// Label class of each Psi row of `window` (size = extracted.agent_indices.size()).
[[nodiscard]] std::vector<int> label_classes(const scene::Scene& window, const codes::ExtractedCodes& extracted,
                                             const LabelAgreementOptions& options = {});

struct ConfusionMatrix {
  /// counts[label class][Psi type]
  std::array<std::array<int64_t, codes::kNumTrajectoryTypes>, kNumLabelClasses> counts{};
  int64_t windows = 0;
  void add(int label_class, int psi_type);
  void merge(const ConfusionMatrix& o);
  /// Fraction of rows of `label_class` where Psi agrees; NaN when the row is empty or the class
  /// is not scored (unlabelled, roundabout).
  [[nodiscard]] double agreement(int label_class) const;
  [[nodiscard]] int64_t row_total(int label_class) const;
  /// A Markdown table (rows: label classes with their totals and agreement; columns: Psi types).
  [[nodiscard]] std::string to_markdown() const;
};

/// Psi on `window` and the label classes of its rows, added to `matrix`.
void add_label_agreement(const scene::Scene& window, const codes::CodeOptions& codes,
                         const LabelAgreementOptions& options, ConfusionMatrix* matrix);

}  // namespace itraj::eval
