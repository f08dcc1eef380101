// The evaluation loop (eval/evaluate.h; docs/evaluation.md).
#include "interacttraj/eval/evaluate.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <filesystem>
#include <memory>
#include <map>
#include <mutex>
#include <set>
#include <thread>
#include <unordered_set>

#include "interacttraj/codes/extractor.h"
#include "interacttraj/core/error.h"
#include "interacttraj/core/progress.h"
#include "interacttraj/io/shard.h"
#include "interacttraj/io/unreadable_scenes.h"

namespace itraj::eval {

namespace fs = std::filesystem;

namespace {

constexpr size_t kMaxFailuresKept = 20;

metrics::MetricOptions primary_options(const std::string& variant) {
  metrics::MetricOptions m = metrics::metric_variant(variant);
  m.matching.mode = metrics::MatchMode::kById;
  return m;
}

metrics::MetricOptions hungarian_options(const std::string& variant) {
  metrics::MetricOptions m = metrics::metric_variant(variant);
  m.matching.mode = metrics::MatchMode::kHungarianInitialPosition;
  return m;
}

// Throws when the generated scene holds a value the metrics cannot use: a non-finite x, y,
// heading, vx or vy in a valid state, or a box size that is not finite and > 0 (the collision
// rate and the size MMD read it; a zero box never collides). One NaN would otherwise turn the
// scene's ADE and then the split's means into NaN without any failure being counted.
void check_generated(const scene::Scene& gen, const std::string& sid, const std::string& generator) {
  for (size_t i = 0; i < gen.agents.size(); ++i) {
    const scene::Agent& a = gen.agents[i];
    ITRAJ_CHECK(std::isfinite(a.length_m) && std::isfinite(a.width_m) && a.length_m > 0 && a.width_m > 0,
                "scenario '%s': generator '%s' returned agent %zu with box length_m %g width_m %g "
                "(finite and > 0 expected)",
                sid.c_str(), generator.c_str(), i, a.length_m, a.width_m);
    for (size_t t = 0; t < a.states.size(); ++t) {
      const scene::AgentState& st = a.states[t];
      if (!st.valid) continue;
      double value = 0.0;
      const char* field = scene::first_non_finite_field(st, &value);
      ITRAJ_CHECK(field == nullptr,
                  "scenario '%s': generator '%s' returned a non-finite %s (%g) for agent %zu at step %zu", sid.c_str(),
                  generator.c_str(), field, value, i, t);
    }
  }
}

}  // namespace

void SceneEvaluator::Group::merge(const Group& o) {
  ade.merge(o.ade);
  fde.merge(o.fde);
  hd.merge(o.hd);
  scenes += o.scenes;
}

SceneEvaluator::SceneEvaluator(EvaluatorOptions options)
    : options_(std::move(options)), suite_(primary_options(options_.variant)) {
  options_.codes.validate();
  if (options_.hungarian) hungarian_.emplace(hungarian_options(options_.variant));
  for (int t = 0; t < codes::kNumTrajectoryTypes; ++t) {
    per_type_[codes::to_string(static_cast<codes::TrajectoryType>(t))];
  }
  for (int t = 0; t < kNumInteractionTypes; ++t) per_interaction_[to_string(static_cast<InteractionType>(t))];
  for (const auto& f : consistency_fields()) consistency_.fields[f];
}

void SceneEvaluator::add(const scene::Scene& real, generate::Generator& generator, int64_t scene_index) {
  const std::string& sid = real.provenance.scenario_id;
  const codes::ExtractedCodes psi = codes::extract_codes_detailed(real, options_.codes);
  scene::Scene gen = generator.generate(psi.codes, real.map, &real);
  ITRAJ_CHECK(gen.agents.size() == psi.codes.vehicles.size(),
              "scenario '%s': generator '%s' returned %zu agents for %zu code rows (one per row expected)", sid.c_str(),
              generator.name().c_str(), gen.agents.size(), psi.codes.vehicles.size());
  ITRAJ_CHECK(gen.num_steps == real.num_steps && gen.dt_s == real.dt_s,
              "scenario '%s': generator '%s' returned %d steps of %g s, the real scene has %d of %g s", sid.c_str(),
              generator.name().c_str(), gen.num_steps, gen.dt_s, real.num_steps, real.dt_s);
  check_generated(gen, sid, generator.name());

  // Match by code row: generated agent i gets the id of real agent agent_indices[i]. Real ids
  // must then be unique; when they are not, a copy of the real scene is relabelled with indices.
  bool unique_ids = true;
  {
    std::unordered_set<int64_t> seen;
    for (const auto& a : real.agents) unique_ids = unique_ids && seen.insert(a.id).second;
  }
  std::unique_ptr<scene::Scene> relabelled;
  if (!unique_ids) {
    relabelled = std::make_unique<scene::Scene>(real);
    for (size_t i = 0; i < relabelled->agents.size(); ++i) relabelled->agents[i].id = static_cast<int64_t>(i);
  }
  const scene::Scene& ref = relabelled ? *relabelled : real;
  for (size_t i = 0; i < gen.agents.size(); ++i) {
    gen.agents[i].id = ref.agents[static_cast<size_t>(psi.agent_indices[i])].id;
  }

  // Psi of the generated scene first: it is the last thing that may throw.
  const codes::ExtractedCodes psi_gen = codes::extract_codes_detailed(gen, options_.codes);

  // Breakdown keys.
  const std::vector<Interaction> inter = detect_interactions(real, psi, options_.codes, options_.interactions);
  const std::vector<std::string> labels = label_types(real);
  metrics::SceneKeys keys;
  std::set<std::string> present;
  for (const Interaction& i : inter) present.insert(to_string(i.type));
  for (const auto& p : present) keys.groups.push_back("interaction:" + p);

  const metrics::SceneResult& r = suite_.add(ref, gen, keys, scene_index);
  if (hungarian_) (void)hungarian_->add(ref, gen, {}, scene_index);

  // Row of each real agent.
  std::vector<int> row_of(real.agents.size(), -1);
  for (size_t row = 0; row < psi.agent_indices.size(); ++row)
    row_of[static_cast<size_t>(psi.agent_indices[row])] = static_cast<int>(row);
  std::set<std::string> type_seen, label_seen;
  for (size_t row = 0; row < psi.agent_indices.size(); ++row) {
    type_seen.insert(codes::to_string(static_cast<codes::TrajectoryType>(psi.codes.vehicles[row].type)));
    const auto& l = labels[static_cast<size_t>(psi.agent_indices[row])];
    if (!l.empty()) label_seen.insert(l);
  }
  for (const auto& t : type_seen) ++per_type_[t].scenes;
  for (const auto& l : label_seen) ++per_type_label_[l].scenes;
  for (const auto& p : present) ++per_interaction_[p].scenes;
  for (const metrics::AgentResult& a : r.agents) {
    if (a.real_source < 0 || static_cast<size_t>(a.real_source) >= real.agents.size()) continue;
    auto add_to = [&](Group& g) {
      g.ade.add(a.ade);
      g.fde.add(a.fde);
      if (a.hd) g.hd.add(*a.hd);
    };
    const int row = row_of[static_cast<size_t>(a.real_source)];
    if (row >= 0) {
      add_to(per_type_[codes::to_string(
          static_cast<codes::TrajectoryType>(psi.codes.vehicles[static_cast<size_t>(row)].type))]);
    }
    const std::string& l = labels[static_cast<size_t>(a.real_source)];
    if (!l.empty()) add_to(per_type_label_[l]);
    std::set<std::string> tagged;
    for (const Interaction& i : inter) {
      if (i.actor == a.real_source) tagged.insert(to_string(i.type));
    }
    for (const auto& t : tagged) add_to(per_interaction_[t]);
  }

  add_consistency(psi.codes, psi_gen, &consistency_);
  for (const auto& [k, v] : generator.last_counters()) counters_[k] += v;
  if (generator_name_.empty()) generator_name_ = generator.name();
}

void SceneEvaluator::add_failure(const std::string& message) {
  ++failed_;
  if (failures_.size() < kMaxFailuresKept) failures_.push_back(message);
}

void SceneEvaluator::merge(const SceneEvaluator& o) {
  suite_.merge(o.suite_);
  if (hungarian_ && o.hungarian_) hungarian_->merge(*o.hungarian_);
  for (const auto& [k, g] : o.per_type_) per_type_[k].merge(g);
  for (const auto& [k, g] : o.per_type_label_) per_type_label_[k].merge(g);
  for (const auto& [k, g] : o.per_interaction_) per_interaction_[k].merge(g);
  consistency_.merge(o.consistency_);
  for (const auto& [k, v] : o.counters_) counters_[k] += v;
  failed_ += o.failed_;
  for (const auto& f : o.failures_) {
    if (failures_.size() < kMaxFailuresKept) failures_.push_back(f);
  }
  if (generator_name_.empty()) generator_name_ = o.generator_name_;
}

EvaluationResult SceneEvaluator::result() const {
  EvaluationResult out;
  out.generator = generator_name_;
  out.variant = options_.variant;
  out.metrics = suite_.results();
  if (hungarian_) out.hungarian = hungarian_->results();
  auto summary = [](const Group& g) {
    GroupSummary s;
    s.ade = g.ade.mean();
    s.fde = g.fde.mean();
    s.hd = g.hd.mean();
    s.n_agents = g.ade.count;
    s.n_scenes = g.scenes;
    return s;
  };
  for (const auto& [k, g] : per_type_) out.per_type[k] = summary(g);
  for (const auto& [k, g] : per_type_label_) out.per_type_label[k] = summary(g);
  for (const auto& [k, g] : per_interaction_) {
    GroupSummary s = summary(g);
    const auto it = out.metrics.scene_groups.find("interaction:" + k);
    if (it != out.metrics.scene_groups.end()) s.scene = it->second;
    out.per_interaction[k] = s;
  }
  out.consistency = consistency_;
  out.generator_counters = counters_;
  out.n_scenes = suite_.num_scenes();
  out.n_failed = failed_;
  out.failures = failures_;
  return out;
}

// ---- Data and the loop -------------------------------------------------------------------------

std::vector<std::string> resolve_shards(const std::string& data, const std::string& split) {
  ITRAJ_CHECK(!data.empty(), "evaluate: no data path given (--data DIR)");
  std::error_code ec;
  ITRAJ_CHECK(fs::exists(data, ec), "evaluate: data path '%s' does not exist", data.c_str());
  std::string path = data;
  if (!split.empty()) {
    ITRAJ_CHECK(fs::is_directory(data, ec), "evaluate: --split '%s' needs a directory, but '%s' is a file",
                split.c_str(), data.c_str());
    path = (fs::path(data) / split).string();
    if (!fs::is_directory(path, ec)) {
      std::vector<std::string> splits;
      for (const auto& e : fs::directory_iterator(data, ec)) {
        if (e.is_directory()) splits.push_back(e.path().filename().string());
      }
      std::sort(splits.begin(), splits.end());
      std::string list;
      for (const auto& s : splits) list += (list.empty() ? "" : ", ") + s;
      ITRAJ_FAIL("evaluate: split directory '%s' does not exist; splits in '%s': %s", path.c_str(), data.c_str(),
                 list.empty() ? "(none)" : list.c_str());
    }
  }
  std::vector<std::string> shards = io::list_shards(path);
  ITRAJ_CHECK(!shards.empty(), "evaluate: '%s' holds no shard (*.h5) files", path.c_str());
  return shards;
}

EvaluationResult evaluate(const EvaluateOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  ITRAJ_CHECK(o.threads >= 1 && o.threads <= 256, "evaluate: threads must be in [1, 256], found %d", o.threads);
  ITRAJ_CHECK(o.max_scenes >= 0, "evaluate: max_scenes must be >= 0, found %lld", static_cast<long long>(o.max_scenes));
  ITRAJ_CHECK(o.every >= 1, "evaluate: every must be >= 1, found %lld", static_cast<long long>(o.every));
  ITRAJ_CHECK(o.on_bad_shard == "error" || o.on_bad_shard == "skip",
              "evaluate: on_bad_shard must be 'error' or 'skip', found '%s'", o.on_bad_shard.c_str());
  (void)metrics::metric_variant(o.evaluator.variant);  // unknown variant: the error lists the names
  generate::GeneratorConfig gconfig;
  gconfig.codes = o.evaluator.codes;
  gconfig.params = o.generator_params;
  (void)generate::make_generator(o.generator, gconfig);  // unknown generator: fail before reading

  DataInfo info;
  info.path = o.data;
  info.split = o.split;
  info.shards = resolve_shards(o.data, o.split);
  std::vector<std::unique_ptr<io::ShardReader>> readers;
  std::vector<std::pair<int, int64_t>> items;  // (shard, scene)
  std::set<std::string> sources;
  int64_t seen = 0;  // scenes of all shards so far, in shard order
  for (size_t i = 0; i < info.shards.size(); ++i) {
    try {
      readers.push_back(std::make_unique<io::ShardReader>(info.shards[i]));
    } catch (const Error& e) {
      if (o.on_bad_shard != "skip") {
        ITRAJ_FAIL("evaluate: cannot read shard %s: %s (--on-bad-shard skip evaluates the other shards)",
                   info.shards[i].c_str(), e.what());
      }
      readers.push_back(nullptr);
      info.skipped.push_back({info.shards[i], e.what()});
      continue;
    }
    const auto& r = *readers.back();
    if (!r.info().source.empty()) sources.insert(r.info().source);
    if (info.converter_version.empty()) info.converter_version = r.info().converter_version;
    info.scenes_available += r.num_scenes();
    for (int64_t j = 0; j < r.num_scenes(); ++j, ++seen) {
      if (seen % o.every != 0) continue;
      if (o.max_scenes > 0 && static_cast<int64_t>(items.size()) >= o.max_scenes) break;
      items.push_back({static_cast<int>(i), j});
    }
  }
  info.sources.assign(sources.begin(), sources.end());

  const int workers = std::max(1, std::min<int>(o.threads, static_cast<int>(std::max<size_t>(1, items.size()))));
  std::vector<SceneEvaluator> evaluators;
  std::vector<std::unique_ptr<generate::Generator>> generators;
  for (int w = 0; w < workers; ++w) {
    evaluators.emplace_back(o.evaluator);
    generators.push_back(generate::make_generator(o.generator, gconfig));
  }
  std::mutex read_mu;
  io::UnreadableScenes unreadable;  // under read_mu
  std::atomic<size_t> next{0};
  std::exception_ptr fatal;
  std::mutex fatal_mu;
  std::unique_ptr<ProgressBar> bar;
  if (o.progress) bar = std::make_unique<ProgressBar>("evaluate", static_cast<int64_t>(items.size()), "scene");

  auto work = [&](int w) {
    try {
      for (;;) {
        const size_t k = next.fetch_add(1);
        if (k >= items.size()) break;
        const auto [shard, index] = items[k];
        const std::string where = info.shards[static_cast<size_t>(shard)] + " scene " + std::to_string(index);
        scene::Scene s;
        try {
          std::lock_guard<std::mutex> lock(read_mu);
          s = readers[static_cast<size_t>(shard)]->read(index);
        } catch (const Error& e) {
          // The shard is damaged (a checksum mismatch, a corrupt layout): the whole evaluation
          // stops, or with skip the shard's unreadable scenes are left out and it is listed.
          if (o.on_bad_shard != "skip") {
            ITRAJ_FAIL("evaluate: cannot read %s: %s (--on-bad-shard skip evaluates the rest)", where.c_str(),
                       e.what());
          }
          std::lock_guard<std::mutex> lock(read_mu);
          unreadable.add(info.shards[static_cast<size_t>(shard)], index, e.what());
          if (bar) bar->add();
          continue;
        }
        try {
          evaluators[static_cast<size_t>(w)].add(s, *generators[static_cast<size_t>(w)], static_cast<int64_t>(k));
        } catch (const Error& e) {
          evaluators[static_cast<size_t>(w)].add_failure(where + ": " + e.what());
        }
        if (bar) bar->add();
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(fatal_mu);
      if (!fatal) fatal = std::current_exception();
      next.store(items.size());
    }
  };
  if (workers == 1) {
    work(0);
  } else {
    std::vector<std::thread> threads;
    for (int w = 0; w < workers; ++w) threads.emplace_back(work, w);
    for (auto& t : threads) t.join();
  }
  if (bar) bar->finish();
  if (fatal) std::rethrow_exception(fatal);
  for (auto& [shard, what] : unreadable.summaries()) info.skipped.push_back({std::move(shard), std::move(what)});
  for (int w = 1; w < workers; ++w) evaluators[0].merge(evaluators[static_cast<size_t>(w)]);
  EvaluationResult out = evaluators[0].result();
  if (out.generator.empty()) out.generator = o.generator;
  out.data = std::move(info);
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace itraj::eval
