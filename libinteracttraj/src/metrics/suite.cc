#include "interacttraj/metrics/suite.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "interacttraj/core/error.h"

namespace itraj::metrics {

namespace {
const char* slot_name(int slot) {
  static const char* const kNames[] = {kMade, kMinAde, kMfde, kMinFde, kHd, kScr, kScrReal};
  return kNames[slot];
}
}  // namespace

void MetricSuite::SceneStats::merge(const SceneStats& o) {
  for (size_t i = 0; i < slots.size(); ++i) slots[i].merge(o.slots[i]);
  scenes += o.scenes;
  for (const auto& [k, acc] : o.extra) extra[k].merge(acc);
}

void MetricSuite::AgentStats::merge(const AgentStats& o) {
  ade.merge(o.ade);
  fde.merge(o.fde);
  hd.merge(o.hd);
}

MetricSuite::MetricSuite(MetricOptions options) : options_(std::move(options)) {
  ITRAJ_CHECK(options_.reference_batch_size >= 1, "MetricSuite: reference_batch_size must be >= 1, found %d",
              options_.reference_batch_size);
  ITRAJ_CHECK(std::isfinite(options_.collision.iou_threshold) && options_.collision.iou_threshold >= 0 &&
                  options_.collision.iou_threshold < 1,
              "MetricSuite: collision.iou_threshold must be in [0, 1), found %g", options_.collision.iou_threshold);
}

const SceneResult& MetricSuite::add(const scene::Scene& real, const scene::Scene& generated, const SceneKeys& keys,
                                    int64_t scene_index) {
  ITRAJ_CHECK(real.num_steps == generated.num_steps,
              "metrics: real scene '%s' has %d steps, generated scene has %d: they must share the time grid",
              real.provenance.scenario_id.c_str(), real.num_steps, generated.num_steps);
  ITRAJ_CHECK(std::abs(real.dt_s - generated.dt_s) <= 1e-9,
              "metrics: real scene '%s' has dt %g s, generated scene %g s: they must share the time grid",
              real.provenance.scenario_id.c_str(), real.dt_s, generated.dt_s);
  scene::extract_trajectories(real, options_.agents, &real_set_);
  scene::extract_trajectories(generated, options_.agents, &generated_set_);
  return add(real_set_, generated_set_, keys, scene_index);
}

const SceneResult& MetricSuite::add(const scene::TrajectorySet& real, const scene::TrajectorySet& gen,
                                    const SceneKeys& keys, int64_t scene_index) {
  ITRAJ_CHECK(real.num_steps == gen.num_steps,
              "metrics: real trajectories have %d steps, generated %d: they must share the time grid", real.num_steps,
              gen.num_steps);
  // Shapes, finite values in valid states and box sizes, before anything is accumulated: one NaN
  // would otherwise make this scene's figures NaN and, through the running means, every total.
  // One linear pass over A x T states, small next to the matching and the collision test.
  real.validate("metrics: real trajectories");
  gen.validate("metrics: generated trajectories");
  const int64_t index = scene_index >= 0 ? scene_index : next_index_++;
  const int64_t batch = index / options_.reference_batch_size;

  SceneResult& s = last_;
  s.num_real = real.num_agents;
  s.num_generated = gen.num_agents;
  s.agents.clear();
  s.ade_mean = s.ade_min = s.fde_mean = s.fde_min = s.hd_mean = std::nullopt;

  match_agents(real, gen, options_.matching, &matches_, &match_ws_);
  s.num_matched = static_cast<int>(matches_.size());
  double ade_sum = 0, fde_sum = 0, hd_sum = 0;
  double ade_min = std::numeric_limits<double>::infinity(), fde_min = ade_min;
  int hd_n = 0;
  for (const AgentMatch& m : matches_) {
    const scene::TrajectoryView rv = real.view(m.real), gv = gen.view(m.generated);
    const AgentDisplacement d = displacement(rv, gv, options_.displacement);
    if (!d.scored()) continue;
    AgentResult a;
    a.real_row = m.real;
    a.generated_row = m.generated;
    a.real_source = real.source[static_cast<size_t>(m.real)];
    a.generated_source = gen.source[static_cast<size_t>(m.generated)];
    a.ade = d.ade;
    a.fde = d.fde;
    a.num_steps = d.num_steps;
    a.hd = hausdorff(rv, gv, options_.hausdorff);
    s.agents.push_back(a);
    ade_sum += d.ade;
    fde_sum += d.fde;
    ade_min = std::min(ade_min, d.ade);
    fde_min = std::min(fde_min, d.fde);
    if (a.hd) {
      hd_sum += *a.hd;
      ++hd_n;
    }
  }
  const double n_scored = static_cast<double>(s.agents.size());
  if (!s.agents.empty()) {
    s.ade_mean = ade_sum / n_scored;
    s.fde_mean = fde_sum / n_scored;
    s.ade_min = ade_min;
    s.fde_min = fde_min;
  }
  if (hd_n > 0) s.hd_mean = hd_sum / hd_n;

  s.scr = collisions(gen, options_.collision, &collision_ws_).rate;
  s.scr_real = collisions(real, options_.collision, &collision_ws_).rate;
  for (int f = 0; f < kNumInitialFeatures; ++f) {
    s.mmd[static_cast<size_t>(f)] =
        options_.compute_mmd
            ? initial_state_mmd(real, gen, kAllInitialFeatures[static_cast<size_t>(f)], options_.mmd, &mmd_scratch_)
            : std::nullopt;
  }

  // Accumulate.
  ++num_scenes_;
  matched_ += s.num_matched;
  unmatched_real_ += s.num_real - s.num_matched;
  unmatched_generated_ += s.num_generated - s.num_matched;
  accumulate(&total_);
  for (const std::string& g : keys.groups) accumulate(&scene_groups_[g]);
  if (options_.reduction == Reduction::kReferenceBatches) {
    batched_ade_.add_scene(batch);
    batched_fde_.add_scene(batch);
    batched_hd_.add_scene(batch);
    for (const AgentResult& a : s.agents) {
      batched_ade_.add(batch, a.ade);
      batched_fde_.add(batch, a.fde);
      if (a.hd) batched_hd_.add(batch, *a.hd);
    }
  }
  if (!keys.agent_groups.empty()) {
    for (const AgentResult& a : s.agents) {
      const int key_index = a.real_source >= 0 ? a.real_source : a.real_row;
      if (key_index >= static_cast<int>(keys.agent_groups.size())) continue;
      const std::string& k = keys.agent_groups[static_cast<size_t>(key_index)];
      if (k.empty()) continue;
      AgentStats& st = agent_groups_[k];
      st.ade.add(a.ade);
      st.fde.add(a.fde);
      if (a.hd) st.hd.add(*a.hd);
    }
  }
  return s;
}

void MetricSuite::accumulate(SceneStats* st) const {
  const SceneResult& s = last_;
  ++st->scenes;
  auto put = [&](int slot, const std::optional<double>& v) {
    if (v) st->slots[static_cast<size_t>(slot)].add(*v);
  };
  put(kSlotMade, s.ade_mean);
  put(kSlotMinAde, s.ade_min);
  put(kSlotMfde, s.fde_mean);
  put(kSlotMinFde, s.fde_min);
  put(kSlotHd, s.hd_mean);
  put(kSlotScr, s.scr);
  put(kSlotScrReal, s.scr_real);
  for (int f = 0; f < kNumInitialFeatures; ++f) put(kSlotMmd0 + f, s.mmd[static_cast<size_t>(f)]);
}

void MetricSuite::add_value(const std::string& name, double value, const std::vector<std::string>& groups) {
  ITRAJ_CHECK(std::isfinite(value), "metrics: add_value('%s'): expected a finite value, found %g", name.c_str(), value);
  total_.extra[name].add(value);
  for (const std::string& g : groups) scene_groups_[g].extra[name].add(value);
}

void MetricSuite::merge(const MetricSuite& o) {
  ITRAJ_CHECK(o.options_.name == options_.name && o.options_.reduction == options_.reduction &&
                  o.options_.reference_batch_size == options_.reference_batch_size,
              "MetricSuite::merge: suites differ (variant '%s' vs '%s', batch size %d vs %d)", options_.name.c_str(),
              o.options_.name.c_str(), options_.reference_batch_size, o.options_.reference_batch_size);
  total_.merge(o.total_);
  for (const auto& [k, st] : o.scene_groups_) scene_groups_[k].merge(st);
  for (const auto& [k, st] : o.agent_groups_) agent_groups_[k].merge(st);
  batched_ade_.merge(o.batched_ade_);
  batched_fde_.merge(o.batched_fde_);
  batched_hd_.merge(o.batched_hd_);
  num_scenes_ += o.num_scenes_;
  matched_ += o.matched_;
  unmatched_real_ += o.unmatched_real_;
  unmatched_generated_ += o.unmatched_generated_;
}

void MetricSuite::write(const SceneStats& st, std::map<std::string, double>* out) {
  for (int slot = 0; slot < kSlotMmd0; ++slot) (*out)[slot_name(slot)] = st.slots[static_cast<size_t>(slot)].mean();
  for (int f = 0; f < kNumInitialFeatures; ++f) {
    (*out)[std::string("MMD_") + to_string(kAllInitialFeatures[static_cast<size_t>(f)])] =
        st.slots[static_cast<size_t>(kSlotMmd0 + f)].mean();
  }
  (*out)[kNumScenes] = static_cast<double>(st.scenes);
  for (const auto& [k, acc] : st.extra) (*out)[k] = acc.mean();
}

MetricResults MetricSuite::results() const {
  MetricResults r;
  r.variant = options_.name;
  write(total_, &r.values);
  if (options_.reduction == Reduction::kReferenceBatches) {
    r.values[kMade] = batched_ade_.weighted_mean_of_means();
    r.values[kMinAde] = batched_ade_.weighted_mean_of_mins();
    r.values[kMfde] = batched_fde_.weighted_mean_of_means();
    r.values[kMinFde] = batched_fde_.weighted_mean_of_mins();
    r.values[kHd] = batched_hd_.weighted_mean_of_means();
  }
  r.values[kNumMatched] = static_cast<double>(matched_);
  r.values[kNumUnmatchedReal] = static_cast<double>(unmatched_real_);
  r.values[kNumUnmatchedGenerated] = static_cast<double>(unmatched_generated_);
  for (const auto& [k, st] : scene_groups_) write(st, &r.scene_groups[k]);
  for (const auto& [k, st] : agent_groups_) {
    auto& g = r.agent_groups[k];
    g["ADE"] = st.ade.mean();
    g["FDE"] = st.fde.mean();
    g["HD"] = st.hd.mean();
    g["n_agents"] = static_cast<double>(st.ade.count);
  }
  return r;
}

}  // namespace itraj::metrics
