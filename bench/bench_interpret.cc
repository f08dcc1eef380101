// Text -> codes -> map -> baseline -> picture, per description: latency of each stage and the
// agreement of Psi(drawn scene) with the requested codes (trajectory types; final interaction
// regions). Runs the description suite of tests/text/descriptions.json (or any JSON file with
// {"cases": [{"name", "text"}, ...]}), single-threaded, offline interpreter, procedural maps.
//
//   build/bin/bench_interpret [--suite tests/text/descriptions.json] [--repeat N] [--seeds K]
//   build/bin/bench_interpret --blind tests/text/blind/set1.json [--seeds K] [--quiet]
//
// --blind runs a blind suite instead (text/blind_suite.h): every case's predicates under seeds
// 0..K-1 (default 5), the pass rate overall and by category, and every failure with its text, the
// failed predicates and the codes produced (--quiet: the table only). Exit status 0 when it ran
// (whatever the pass rate), 2 when the suite cannot be read.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "interacttraj/codes/extractor.h"
#include "interacttraj/pipeline/pipeline.h"
#include "interacttraj/text/blind_suite.h"
#include "interacttraj/text/interpreter.h"
#include "interacttraj/viz/render.h"
#include "bench_args.h"

using namespace itraj;
using Clock = std::chrono::steady_clock;

namespace {
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }
}  // namespace

int main(int argc, char** argv) {
  std::string suite = "tests/text/descriptions.json";
  std::string blind;
  int repeat = 3, seeds = 5;
  bool verbose = false, quiet = false;
  itraj::bench::Args args("bench_interpret", argc, argv);
  for (; args.more(); args.step()) {
    if (args.is("--suite"))
      suite = args.value();
    else if (args.is("--blind"))
      blind = args.value();
    else if (args.is("--quiet"))
      quiet = true;
    else if (args.is("--repeat"))
      repeat = args.int_value(1);
    else if (args.is("--seeds"))
      seeds = args.int_value(1);
    else if (args.is("--verbose"))
      verbose = true;
    else if (args.is("--help")) {
      std::printf(
          "usage: bench_interpret [--suite FILE.json] [--repeat N] [--seeds K] [--verbose]\n"
          "       bench_interpret --blind FILE.json [--seeds K] [--quiet]\n");
      return 0;
    } else {
      args.unknown("see --help");
    }
  }
  if (!blind.empty()) {
    try {
      const auto cases = text::load_blind_suite(blind);
      const auto results = text::run_blind_suite(cases, seeds);
      std::printf("%s: %zu cases\n%s", blind.c_str(), cases.size(), text::blind_report(results, seeds, !quiet).c_str());
    } catch (const std::exception& e) {
      std::fprintf(stderr, "bench_interpret: %s\n", e.what());
      return 2;
    }
    return 0;
  }
  std::ifstream f(suite);
  if (!f) {
    std::fprintf(stderr, "bench_interpret: cannot open '%s'\n", suite.c_str());
    return 2;
  }
  const nlohmann::json j = nlohmann::json::parse(f);
  std::vector<std::pair<std::string, std::string>> cases;
  for (const auto& c : j.at("cases")) cases.emplace_back(c.at("name"), c.at("text"));

  double t_interpret = 0, t_map = 0, t_render = 0;
  int64_t runs = 0, rows = 0, types = 0, inter_rows = 0, regions = 0, maps = 0, scenes = 0;
  int64_t failures = 0;
  for (int seed = 0; seed < seeds; ++seed) {
    for (const auto& [name, text] : cases) {
      pipeline::PipelineOptions o;
      o.interpret.seed = static_cast<uint64_t>(seed);
      for (int r = 0; r < repeat; ++r) {
        try {
          auto t0 = Clock::now();
          const text::InterpretResult ir = text::interpret_offline(text, o.codes, o.interpret);
          t_interpret += since(t0);
          t0 = Clock::now();
          const pipeline::CodesToScene cs = pipeline::scene_from_codes(ir.codes, o, ir.junction_arms);
          t_map += since(t0);
          t0 = Clock::now();
          viz::RenderOptions ro;
          ro.width_px = ro.height_px = 600;
          const auto png = viz::render_png_bytes(cs.scene, ro);
          t_render += since(t0);
          runs += 1;
          if (r == 0) {
            const auto& a = cs.agreement;
            rows += a.rows;
            types += a.types_agree;
            inter_rows += a.interaction_rows;
            regions += a.final_regions_agree;
            maps += a.map_agrees ? 1 : 0;
            scenes += 1;
            if (verbose && !a.mismatches.empty()) {
              std::printf("%s (seed %d):", name.c_str(), seed);
              for (const auto& m : a.mismatches) std::printf(" [%s]", m.c_str());
              std::printf("\n");
            }
          }
        } catch (const std::exception& e) {
          failures += 1;
          if (verbose) std::printf("%s (seed %d): error: %s\n", name.c_str(), seed, e.what());
          break;
        }
      }
    }
  }
  std::printf("suite: %zu descriptions x %d seeds = %lld scenes (%lld failed)\n", cases.size(), seeds,
              static_cast<long long>(scenes), static_cast<long long>(failures));
  std::printf(
      "agreement of Psi(drawn) with the request: types %lld/%lld (%.1f%%), final regions "
      "%lld/%lld (%.1f%%), map codes %lld/%lld (%.1f%%)\n",
      static_cast<long long>(types), static_cast<long long>(rows), 100.0 * types / std::max<int64_t>(1, rows),
      static_cast<long long>(regions), static_cast<long long>(inter_rows),
      100.0 * regions / std::max<int64_t>(1, inter_rows), static_cast<long long>(maps), static_cast<long long>(scenes),
      100.0 * maps / std::max<int64_t>(1, scenes));
  std::printf(
      "latency per description (mean of %lld runs): interpret %.3f ms, map + baseline + Psi "
      "%.3f ms, render 600x600 PNG %.1f ms\n",
      static_cast<long long>(runs), 1e3 * t_interpret / runs, 1e3 * t_map / runs, 1e3 * t_render / runs);
  return failures == 0 ? 0 : 3;
}
