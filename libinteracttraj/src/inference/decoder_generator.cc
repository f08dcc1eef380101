// The decoder as a generator (inference/decoder_generator.h).
#include "interacttraj/inference/decoder_generator.h"

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <mutex>

#include "interacttraj/core/error.h"
#include "interacttraj/model/generate.h"
#include "interacttraj/tensor/batch.h"
#include "interacttraj/tensor/sample.h"
#include "interacttraj/train/checkpoint.h"
#include "interacttraj/train/trainer.h"

#ifndef ITRAJ_SOURCE_DIR
#define ITRAJ_SOURCE_DIR "."
#endif

namespace itraj::inference {

std::string default_model_dir() {
  if (const char* env = std::getenv("ITRAJ_MODEL_DIR"); env != nullptr && *env != '\0') return env;
  return (std::filesystem::path(ITRAJ_SOURCE_DIR) / "data" / "models" / "default").string();
}

struct DecoderGenerator::Impl {
  std::string dir;
  config::TrainConfig config;
  train::CheckpointMeta meta;
  model::Decoder decoder{nullptr};
  tensor::SampleOptions sample;
  DecoderGeneratorOptions options;
  torch::Generator gen = at::detail::createCPUGenerator(0);
  int64_t off_segments = 0;
  std::map<std::string, int64_t> counters;  ///< of the last generate_batch (last_counters)
};

namespace {
using Clock = std::chrono::steady_clock;
int64_t micros_since(Clock::time_point t0) {
  return std::chrono::duration_cast<std::chrono::microseconds>(Clock::now() - t0).count();
}
}  // namespace

DecoderGenerator::DecoderGenerator(const DecoderGeneratorOptions& options, const codes::CodeOptions& codes)
    : impl_(std::make_unique<Impl>()) {
  impl_->options = options;
  const std::string path = options.checkpoint.empty() ? default_model_dir() : options.checkpoint;
  ITRAJ_CHECK(std::filesystem::exists(path),
              "decoder: the model %s does not exist (train one with scripts/train-default-model.sh, or name a "
              "checkpoint with checkpoint=DIR)",
              path.c_str());
  impl_->dir = train::resolve_checkpoint(path);
  impl_->decoder = train::load_decoder(impl_->dir, &impl_->config, &impl_->meta, &codes);
  impl_->sample = train::sample_options(impl_->config.data, impl_->meta.num_steps);
  impl_->gen = at::detail::createCPUGenerator(options.seed);
  train::set_threads(std::max(1, options.threads));
}

DecoderGenerator::~DecoderGenerator() = default;

const std::string& DecoderGenerator::checkpoint_dir() const { return impl_->dir; }

std::map<std::string, int64_t> DecoderGenerator::last_counters() const { return impl_->counters; }

std::vector<scene::Scene> DecoderGenerator::generate_batch(const std::vector<codes::SceneCodes>& all_codes,
                                                           const std::vector<const scene::Map*>& maps) {
  ITRAJ_CHECK(all_codes.size() == maps.size() && !all_codes.empty(), "decoder: %zu code sets for %zu maps",
              all_codes.size(), maps.size());
  const int T = impl_->meta.num_steps;
  const Clock::time_point t_prepare = Clock::now();
  std::vector<tensor::WindowSample> samples(all_codes.size());
  for (size_t b = 0; b < all_codes.size(); ++b) {
    const codes::SceneCodes& c = all_codes[b];
    ITRAJ_CHECK(c.num_vehicles() >= 1 && static_cast<int>(c.interactions.size()) == c.num_vehicles(),
                "decoder: scene %zu has %d vehicle rows and %zu interaction rows (both are needed, ego first)", b,
                c.num_vehicles(), c.interactions.size());
    ITRAJ_CHECK(c.num_vehicles() <= impl_->meta.model.max_vehicles,
                "decoder: scene %zu has %d vehicle rows, the model takes at most %lld", b, c.num_vehicles(),
                static_cast<long long>(impl_->meta.model.max_vehicles));
    scene::Scene map_scene;
    map_scene.num_steps = 1;
    map_scene.map = *maps[b];
    scene::Agent ego;
    ego.type = scene::AgentType::kVehicle;
    scene::AgentState s0;
    s0.valid = true;
    ego.states = {s0};
    map_scene.agents = {ego};
    map_scene.frame = scene::FrameKind::kEgoAtWindowStart;
    tensor::WindowSample& s = samples[b];
    tensor::build_segments(map_scene, impl_->sample, &s);
    ITRAJ_CHECK(s.num_segments > 0, "decoder: the map of scene %zu has no lane within %g m of the ego", b,
                impl_->sample.range_m);
    const int n = c.num_vehicles();
    s.num_vehicles = n;
    s.num_future = T - 1;
    for (int i = 0; i < n; ++i) {
      const auto vc = c.vehicles[i].to_array();
      const auto ic = c.interactions[i].to_array();
      s.vehicle_code.insert(s.vehicle_code.end(), vc.begin(), vc.end());
      s.interaction_code.insert(s.interaction_code.end(), ic.begin(), ic.end());
      ITRAJ_CHECK(c.vehicles[i].type >= 0 && c.vehicles[i].type < codes::kNumTrajectoryTypes,
                  "decoder: scene %zu row %d: trajectory type %d is not in 0..5", b, i, c.vehicles[i].type);
      s.type.push_back(c.vehicles[i].type);
    }
  }
  std::vector<const tensor::WindowSample*> ptrs;
  for (const auto& s : samples) ptrs.push_back(&s);
  const tensor::DecoderInput in = tensor::collate_input(ptrs, impl_->sample.range_m);
  const int64_t prepare_us = micros_since(t_prepare);
  torch::NoGradGuard no_grad;
  const Clock::time_point t_forward = Clock::now();
  const model::DecoderOutput out = impl_->decoder(in);
  const int64_t forward_us = micros_since(t_forward);
  const Clock::time_point t_post = Clock::now();
  model::DecodeOptions dopt;
  dopt.sample = impl_->options.sample;
  if (impl_->options.constrain_start) dopt.constrain_start = &impl_->config.codes;
  const model::DecodedAgents a = model::decode_agents(out, in, dopt, impl_->gen);
  const auto pos = a.position.to(torch::kFloat64).contiguous();
  const auto head = a.heading.to(torch::kFloat64).contiguous();
  const auto vel = a.velocity.to(torch::kFloat64).contiguous();
  const auto box = a.box.to(torch::kFloat64).contiguous();
  std::vector<scene::Scene> result;
  for (size_t b = 0; b < samples.size(); ++b) {
    scene::Scene sc;
    sc.dt_s = 0.1;
    sc.num_steps = T;
    sc.map = *maps[b];
    sc.frame = scene::FrameKind::kEgoAtWindowStart;
    sc.provenance.source = "generated";
    sc.provenance.scenario_id = "decoder";
    sc.ego_index = 0;
    for (int i = 0; i < samples[b].num_vehicles; ++i) {
      scene::Agent ag;
      ag.id = i;
      ag.type = scene::AgentType::kVehicle;
      ag.length_m = box[b][i][0].item<double>();
      ag.width_m = box[b][i][1].item<double>();
      ag.height_m = 1.5;
      const double* p = pos[b][i].data_ptr<double>();
      const double* h = head[b][i].data_ptr<double>();
      const double* v = vel[b][i].data_ptr<double>();
      for (int t = 0; t < T; ++t) {
        scene::AgentState st;
        st.x_m = p[2 * t];
        st.y_m = p[2 * t + 1];
        st.heading_rad = geometry::wrap_angle(h[t]);
        st.vx_mps = v[2 * t];
        st.vy_mps = v[2 * t + 1];
        st.valid = true;
        ag.states.push_back(st);
      }
      sc.agents.push_back(std::move(ag));
    }
    result.push_back(std::move(sc));
  }
  impl_->counters = {{"scenes", static_cast<int64_t>(result.size())},
                     {"segments", static_cast<int64_t>(in.segments.size(1))},
                     {"prepare_us", prepare_us},
                     {"forward_us", forward_us},
                     {"postprocess_us", micros_since(t_post)}};
  return result;
}

scene::Scene DecoderGenerator::generate(const codes::SceneCodes& codes, const scene::Map& map,
                                        const scene::Scene* real_for_context) {
  if (real_for_context != nullptr) {
    ITRAJ_CHECK(real_for_context->num_steps == impl_->meta.num_steps,
                "decoder: the real window has %d steps, the model generates %d", real_for_context->num_steps,
                impl_->meta.num_steps);
  }
  scene::Scene s = generate_batch({codes}, {&map}).front();
  if (real_for_context != nullptr) {
    s.dt_s = real_for_context->dt_s;
    s.provenance.scenario_id = real_for_context->provenance.scenario_id;
    s.provenance.window_start = real_for_context->provenance.window_start;
  }
  return s;
}

void register_decoder_generator() {
  static std::once_flag once;
  std::call_once(once, [] {
    generate::register_generator(
        "decoder",
        "the trained code-to-trajectory decoder (params: checkpoint=DIR, sample=0|1, seed=N, threads=N, constrain=0|1)",
        [](const generate::GeneratorConfig& cfg) -> std::unique_ptr<generate::Generator> {
          DecoderGeneratorOptions o;
          for (const auto& [k, v] : cfg.params) {
            if (k == "checkpoint") {
              o.checkpoint = v;
            } else if (k == "sample") {
              ITRAJ_CHECK(v == "0" || v == "1", "decoder: parameter sample must be 0 or 1, found '%s'", v.c_str());
              o.sample = v == "1";
            } else if (k == "seed") {
              o.seed = std::strtoull(v.c_str(), nullptr, 10);
            } else if (k == "constrain") {
              ITRAJ_CHECK(v == "0" || v == "1", "decoder: parameter constrain must be 0 or 1, found '%s'", v.c_str());
              o.constrain_start = v == "1";
            } else if (k == "threads") {
              o.threads = std::atoi(v.c_str());
              ITRAJ_CHECK(o.threads >= 1, "decoder: parameter threads must be >= 1, found '%s'", v.c_str());
            } else {
              ITRAJ_FAIL("decoder: unknown parameter '%s' (known: checkpoint, sample, seed, threads, constrain)",
                         k.c_str());
            }
          }
          return std::make_unique<DecoderGenerator>(o, cfg.codes);
        });
  });
}

}  // namespace itraj::inference
