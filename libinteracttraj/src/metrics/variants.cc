#include "interacttraj/metrics/variants.h"

#include "interacttraj/core/error.h"

namespace itraj::metrics {

namespace {

MetricOptions paper() {
  MetricOptions o;  // the defaults of every option struct are the paper's definitions
  o.name = "paper";
  return o;
}

MetricOptions reference() {
  MetricOptions o;
  o.name = "reference";
  // Agents: every typed agent valid at t0, truncated to 32 slots (reference section 1.3).
  o.agents.vehicles_only = false;
  o.agents.require_valid_at_step0 = true;
  o.agents.max_agents = 32;
  o.matching.mode = MatchMode::kHungarianInitialPosition;
  // traj[1:] in agent-local frames, Euclidean, mean over valid steps.
  o.displacement.frame = Frame::kAgentLocal;
  o.displacement.skip_first_step = true;
  o.matching.ade_cost = o.displacement;
  o.hausdorff.frame = Frame::kAgentLocal;
  o.hausdorff.skip_first_step = true;
  o.hausdorff.symmetric = false;
  o.hausdorff.outlier_cap_m = 10.0;
  o.hausdorff.bound_m = 100.0;
  o.collision.count = CollisionCount::kAgents;
  o.collision.iou_threshold = 0.15;  // the reference code's own constant (equal to our default today)
  o.reduction = Reduction::kReferenceBatches;
  o.reference_batch_size = 16;
  return o;
}

MetricOptions lctgen() {
  MetricOptions o = reference();
  o.name = "lctgen";
  o.collision.iou_threshold = kLctgenIouThreshold;
  return o;
}

MetricOptions appendix_literal() {
  MetricOptions o;
  o.name = "appendix_literal";
  o.displacement.squared = true;
  o.displacement.sum_over_steps = true;
  o.matching.ade_cost = o.displacement;
  o.hausdorff.squared = true;
  o.collision.quantifier = CollisionQuantifier::kAllSteps;
  return o;
}

struct Entry {
  const char* name;
  MetricOptions (*make)();
};
constexpr Entry kVariants[] = {
    {"paper", paper}, {"reference", reference}, {"lctgen", lctgen}, {"appendix_literal", appendix_literal}};

}  // namespace

std::vector<std::string> metric_variant_names() {
  std::vector<std::string> out;
  for (const Entry& e : kVariants) out.emplace_back(e.name);
  return out;
}

MetricOptions metric_variant(const std::string& name) {
  std::string known;
  for (const Entry& e : kVariants) {
    if (name == e.name) return e.make();
    known += known.empty() ? "" : ", ";
    known += e.name;
  }
  ITRAJ_FAIL("metrics: unknown metric variant '%s'; known variants: %s", name.c_str(), known.c_str());
}

}  // namespace itraj::metrics
