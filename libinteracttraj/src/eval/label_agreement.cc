#include "interacttraj/eval/label_agreement.h"

#include <cmath>
#include <limits>

#include "interacttraj/core/error.h"
#include "interacttraj/geometry/vec2.h"

namespace itraj::eval {

namespace {
const char* class_name(int c) {
  if (c == kUnlabelled) return "unlabelled";
  if (c == kRoundabout) return "roundabout (not scored)";
  return codes::to_string(static_cast<codes::TrajectoryType>(c));
}
}  // namespace

std::vector<int> label_classes(const scene::Scene& w, const codes::ExtractedCodes& extracted,
                               const LabelAgreementOptions& o) {
  const int32_t T = w.num_steps;
  const int32_t margin = static_cast<int32_t>(std::lround(o.edge_margin_s / w.dt_s));
  const int32_t min_passage = static_cast<int32_t>(std::lround(o.min_passage_s / w.dt_s));
  std::vector<int> out;
  for (int32_t agent : extracted.agent_indices) {
    const scene::Agent& a = w.agents[static_cast<size_t>(agent)];
    bool all_valid = true, stationary = true;
    for (const auto& s : a.states) {
      all_valid = all_valid && s.valid;
      if (s.valid && s.speed_mps() >= o.stationary_speed_mps) stationary = false;
    }
    int lane_changes = 0, lc_inside = 0, lc_dir = 0;
    for (const auto& l : w.labels.lane_changes) {
      if (l.agent != agent) continue;
      ++lane_changes;
      if (l.step >= margin && l.step <= T - 1 - margin) {
        ++lc_inside;
        lc_dir = static_cast<int>(l.direction);
      }
    }
    int passages = 0, inside = 0;
    bool roundabout = false;
    int32_t enter = -1, exit = -1;
    scene::TurnDirection dir = scene::TurnDirection::kStraight;
    for (const auto& p : w.labels.junction_passages) {
      if (p.agent != agent) continue;
      ++passages;
      if (p.roundabout && p.exit_step >= 0 && p.enter_step <= T - 1) roundabout = true;
      if (p.enter_step >= 0 && p.exit_step <= T - 1 && p.exit_step - p.enter_step + 1 >= min_passage) {
        ++inside;
        dir = p.direction;
        enter = p.enter_step;
        exit = p.exit_step;
      }
    }
    // SUMO's `dir` describes the movement through the junction only; it is the window's
    // manoeuvre when the vehicle drives straight outside the junction. On a roundabout ring or a
    // curved road (normal edges, no label) the heading also turns outside the junction.
    if (inside == 1) {
      double outside_turn = 0.0;
      for (size_t t = 1; t < a.states.size(); ++t) {
        const auto& s0 = a.states[t - 1];
        const auto& s1 = a.states[t];
        const auto step = static_cast<int32_t>(t);
        if (!s0.valid || !s1.valid || (step > enter && step <= exit)) continue;
        outside_turn += geometry::wrap_angle(s1.heading_rad - s0.heading_rad);
      }
      if (std::fabs(outside_turn) > o.max_outside_turn_rad) inside = -1;  // not scored
    }
    int c = kUnlabelled;
    if (all_valid && stationary && lane_changes == 0) {
      c = static_cast<int>(codes::TrajectoryType::kStop);
    } else if (!all_valid) {
      c = kUnlabelled;
    } else if (roundabout) {
      c = kRoundabout;
    } else if (passages == 1 && inside == 1 && dir == scene::TurnDirection::kLeft) {
      c = static_cast<int>(codes::TrajectoryType::kLeftTurn);
    } else if (passages == 1 && inside == 1 && dir == scene::TurnDirection::kRight) {
      c = static_cast<int>(codes::TrajectoryType::kRightTurn);
    } else if (lane_changes == 1 && lc_inside == 1 &&
               (passages == 0 || (inside == passages && dir == scene::TurnDirection::kStraight))) {
      c = static_cast<int>(lc_dir > 0 ? codes::TrajectoryType::kLeftLaneChange
                                      : codes::TrajectoryType::kRightLaneChange);
    } else if (lane_changes == 0 && passages == 1 && inside == 1 && dir == scene::TurnDirection::kStraight) {
      c = static_cast<int>(codes::TrajectoryType::kStraight);
    }
    out.push_back(c);
  }
  return out;
}

void ConfusionMatrix::add(int label_class, int psi_type) {
  ITRAJ_ASSERT(label_class >= 0 && label_class < kNumLabelClasses);
  if (psi_type < 0 || psi_type >= codes::kNumTrajectoryTypes) return;
  counts[static_cast<size_t>(label_class)][static_cast<size_t>(psi_type)] += 1;
}

void ConfusionMatrix::merge(const ConfusionMatrix& o) {
  for (int i = 0; i < kNumLabelClasses; ++i) {
    for (int j = 0; j < codes::kNumTrajectoryTypes; ++j) counts[i][j] += o.counts[i][j];
  }
  windows += o.windows;
}

int64_t ConfusionMatrix::row_total(int c) const {
  int64_t n = 0;
  for (int64_t v : counts[static_cast<size_t>(c)]) n += v;
  return n;
}

double ConfusionMatrix::agreement(int c) const {
  const int64_t n = row_total(c);
  if (n == 0 || c == kUnlabelled || c == kRoundabout) return std::numeric_limits<double>::quiet_NaN();
  return static_cast<double>(counts[static_cast<size_t>(c)][static_cast<size_t>(c)]) / static_cast<double>(n);
}

std::string ConfusionMatrix::to_markdown() const {
  std::string s = "| SUMO label \\ Psi type |";
  for (int j = 0; j < codes::kNumTrajectoryTypes; ++j) s += std::string(" ") + class_name(j) + " |";
  s += " total | agreement |\n|---|";
  for (int j = 0; j < codes::kNumTrajectoryTypes + 2; ++j) s += "---|";
  s += "\n";
  for (int i = 0; i < kNumLabelClasses; ++i) {
    s += std::string("| ") + class_name(i) + " |";
    for (int j = 0; j < codes::kNumTrajectoryTypes; ++j) {
      s += itraj::format(" %lld |", static_cast<long long>(counts[i][j]));
    }
    const double a = agreement(i);
    s += itraj::format(" %lld | %s |\n", static_cast<long long>(row_total(i)),
                       std::isnan(a) ? "–" : itraj::format("%.1f%%", 100.0 * a).c_str());
  }
  return s;
}

void add_label_agreement(const scene::Scene& window, const codes::CodeOptions& codes,
                         const LabelAgreementOptions& options, ConfusionMatrix* matrix) {
  const codes::ExtractedCodes x = codes::extract_codes_detailed(window, codes);
  const std::vector<int> classes = label_classes(window, x, options);
  for (size_t r = 0; r < classes.size(); ++r) matrix->add(classes[r], x.codes.vehicles[r].type);
  matrix->windows += 1;
}

}  // namespace itraj::eval
