// Text -> scene with the trained decoder: latency of each stage and controllability.
//
//   build/bin/bench_generate [--suite tests/text/descriptions.json] [--checkpoint DIR] [--seeds K]
//                            [--threads N] [--batch B] [--no-constrain] [--verbose]
//
// For every description of the suite (a JSON file {"cases": [{"text": ...}, ...]}: the
// interpreter's description suite, or a blind set) and every interpreter seed 0..K-1 (default 3):
// the offline interpreter (text -> codes), the map for the map code (procedural), the decoder
// (inference/decoder_generator.h: segments + collate, forward pass, post-processing into a scene)
// and Psi's check of the drawn scene against the request (pipeline::compare_codes). The same codes
// go through the codes-only baseline in the same run. Printed: mean milliseconds per stage, the
// forward pass alone, the forward pass per scene when B scenes share one pass (generate_batch),
// and the shares of generated scenes whose Psi gives back the requested trajectory type (per
// vehicle row), final interaction region (per non-ego row that asks one) and speed bins within one
// (per requested bin). Single process; the model is loaded once.
// Exit status: 0 when it ran, 2 when the suite or the model cannot be read.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "interacttraj/inference/decoder_generator.h"
#include "interacttraj/mapgen/builder.h"
#include "interacttraj/pipeline/pipeline.h"
#include "interacttraj/text/interpreter.h"
#include "bench_args.h"

using namespace itraj;
using Clock = std::chrono::steady_clock;

namespace {
double since_ms(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

struct Tally {
  int64_t scenes = 0, failed = 0, rows = 0, types = 0, inter_rows = 0, regions = 0, speed_samples = 0, speeds = 0;
  double ms_total = 0;  // scene_from_codes: map + generator + Psi check
  void add(const pipeline::Agreement& a) {
    scenes += 1;
    rows += a.rows;
    types += a.types_agree;
    inter_rows += a.interaction_rows;
    regions += a.final_regions_agree;
    speed_samples += a.speed_samples;
    speeds += a.speeds_within_one;
  }
  void print(const char* name) const {
    auto pct = [](int64_t a, int64_t b) { return 100.0 * static_cast<double>(a) / std::max<int64_t>(1, b); };
    std::printf(
        "%-9s scenes %lld (%lld failed): type %.1f%% (%lld/%lld), final region %.1f%% (%lld/%lld), "
        "speed bins within one %.1f%% (%lld/%lld)\n",
        name, static_cast<long long>(scenes), static_cast<long long>(failed), pct(types, rows),
        static_cast<long long>(types), static_cast<long long>(rows), pct(regions, inter_rows),
        static_cast<long long>(regions), static_cast<long long>(inter_rows), pct(speeds, speed_samples),
        static_cast<long long>(speeds), static_cast<long long>(speed_samples));
  }
};
}  // namespace

int main(int argc, char** argv) {
  std::string suite = "tests/text/descriptions.json", checkpoint;
  int seeds = 3, threads = 1, batch = 16;
  bool verbose = false, constrain = true;
  itraj::bench::Args args("bench_generate", argc, argv);
  for (; args.more(); args.step()) {
    if (args.is("--suite"))
      suite = args.value();
    else if (args.is("--checkpoint"))
      checkpoint = args.value();
    else if (args.is("--seeds"))
      seeds = args.int_value(1);
    else if (args.is("--threads"))
      threads = args.int_value(1);
    else if (args.is("--batch"))
      batch = args.int_value(1);
    else if (args.is("--verbose"))
      verbose = true;
    else if (args.is("--no-constrain"))
      constrain = false;
    else if (args.is("--help")) {
      std::printf(
          "usage: bench_generate [--suite FILE.json] [--checkpoint DIR] [--seeds K] [--threads N] "
          "[--batch B] [--no-constrain] [--verbose]\n");
      return 0;
    } else {
      args.unknown("see --help");
    }
  }
  std::vector<std::string> texts;
  try {
    std::ifstream f(suite);
    if (!f) throw std::runtime_error("cannot open '" + suite + "'");
    const nlohmann::json j = nlohmann::json::parse(f);
    for (const auto& c : j.at("cases")) texts.push_back(c.at("text").get<std::string>());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_generate: %s: %s\n", suite.c_str(), e.what());
    return 2;
  }
  pipeline::PipelineOptions base;
  std::shared_ptr<inference::DecoderGenerator> decoder;
  try {
    inference::DecoderGeneratorOptions dopt;
    dopt.checkpoint = checkpoint;
    dopt.threads = threads;
    dopt.constrain_start = constrain;
    decoder = std::make_shared<inference::DecoderGenerator>(dopt, base.codes);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_generate: %s\n", e.what());
    return 2;
  }
  std::printf("model %s (%s start segments), %d intra-op thread(s); suite %s: %zu descriptions x %d seeds\n",
              decoder->checkpoint_dir().c_str(), constrain ? "code-consistent" : "unconstrained", threads,
              suite.c_str(), texts.size(), seeds);

  Tally dec, bl;
  double ms_interpret = 0, ms_prepare = 0, ms_forward = 0, ms_post = 0;
  int64_t interpreted = 0;
  std::vector<codes::SceneCodes> batch_codes;
  std::vector<scene::Map> batch_maps;
  for (int seed = 0; seed < seeds; ++seed) {
    for (const std::string& text : texts) {
      pipeline::PipelineOptions o = base;
      o.interpret.seed = static_cast<uint64_t>(seed);
      text::InterpretResult ir;
      try {
        const Clock::time_point t0 = Clock::now();
        ir = text::interpret_offline(text, o.codes, o.interpret);
        ms_interpret += since_ms(t0);
        interpreted += 1;
      } catch (const std::exception& e) {
        dec.failed += 1;
        bl.failed += 1;
        if (verbose) std::printf("interpret failed: %s: %s\n", text.c_str(), e.what());
        continue;
      }
      try {
        o.instance = decoder;
        const Clock::time_point t0 = Clock::now();
        const pipeline::CodesToScene r = pipeline::scene_from_codes(ir.codes, o, ir.junction_arms);
        dec.ms_total += since_ms(t0);
        const auto c = decoder->last_counters();
        ms_prepare += c.at("prepare_us") * 1e-3;
        ms_forward += c.at("forward_us") * 1e-3;
        ms_post += c.at("postprocess_us") * 1e-3;
        dec.add(r.agreement);
        if (verbose && !r.agreement.mismatches.empty()) {
          std::printf("decoder (seed %d) %s:", seed, text.c_str());
          for (const auto& m : r.agreement.mismatches) std::printf(" [%s]", m.c_str());
          std::printf("\n");
        }
        if (static_cast<int>(batch_codes.size()) < batch) {
          batch_codes.push_back(ir.codes);
          batch_maps.push_back(r.scene.map);
        }
      } catch (const std::exception& e) {
        dec.failed += 1;
        if (verbose) std::printf("decoder failed: %s: %s\n", text.c_str(), e.what());
      }
      try {
        o.instance.reset();
        o.generator = "baseline";
        const Clock::time_point t0 = Clock::now();
        const pipeline::CodesToScene r = pipeline::scene_from_codes(ir.codes, o, ir.junction_arms);
        bl.ms_total += since_ms(t0);
        bl.add(r.agreement);
      } catch (const std::exception& e) {
        bl.failed += 1;
        if (verbose) std::printf("baseline failed: %s: %s\n", text.c_str(), e.what());
      }
    }
  }
  const double n = static_cast<double>(std::max<int64_t>(1, dec.scenes));
  std::printf("controllability (Psi of the generated scene against the request):\n");
  dec.print("decoder");
  bl.print("baseline");
  std::printf(
      "latency per description, decoder (mean of %lld): interpret %.3f ms; map + decoder + Psi check "
      "%.2f ms, of which segments + collate %.2f ms, forward pass %.2f ms, post-processing %.2f ms, "
      "map + Psi check + compare %.2f ms; text -> checked scene %.2f ms\n",
      static_cast<long long>(dec.scenes), ms_interpret / std::max<int64_t>(1, interpreted), dec.ms_total / n,
      ms_prepare / n, ms_forward / n, ms_post / n, (dec.ms_total - ms_prepare - ms_forward - ms_post) / n,
      ms_interpret / std::max<int64_t>(1, interpreted) + dec.ms_total / n);
  std::printf("latency per description, baseline (mean of %lld): map + baseline + Psi check %.2f ms\n",
              static_cast<long long>(bl.scenes), bl.ms_total / std::max<int64_t>(1, bl.scenes));
  if (batch_codes.size() > 1) {
    std::vector<const scene::Map*> maps;
    for (const auto& m : batch_maps) maps.push_back(&m);
    double best = 1e30;
    for (int rep = 0; rep < 3; ++rep) {
      (void)decoder->generate_batch(batch_codes, maps);
      best = std::min(best, decoder->last_counters().at("forward_us") * 1e-3);
    }
    std::printf("forward pass of %zu scenes in one batch: %.2f ms (%.2f ms a scene; best of 3)\n", batch_codes.size(),
                best, best / static_cast<double>(batch_codes.size()));
  }
  return 0;
}
