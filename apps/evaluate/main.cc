// evaluate: Psi(real) -> codes -> generator -> metrics over the scenes of a split
// (docs/evaluation.md).
//
//   evaluate --split test                      # the shipped model (data/models/default) on data/sumo
//   evaluate --generator baseline --data data/sumo --split test --output metrics.json
//   evaluate --checkpoint runs/sumo --split test   # another trained decoder
//   evaluate --data data/womd/validation/womd-000.h5 --max-scenes 100 --variant reference
//
// Prints a table on stdout and writes the JSON (keys in docs/evaluation.md) to --output.
// Exit status: 0 every scene evaluated, 3 some scenes failed or some shards were skipped with
// --on-bad-shard skip (listed in the JSON and the table),
// 1 bad flags, 2 bad input (unknown generator or variant, missing data, ...).
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "common/cli.h"
#include "interacttraj/core/error.h"
#include "interacttraj/eval/evaluate.h"
#include "interacttraj/generate/generator.h"
#include "interacttraj/metrics/variants.h"
#ifdef ITRAJ_HAVE_DECODER
#include "interacttraj/inference/decoder_generator.h"
#endif

int main(int argc, char** argv) {
#ifdef ITRAJ_HAVE_DECODER
  itraj::inference::register_decoder_generator();
#endif
  CLI::App app{
      "Evaluate a generator: for every scene, Psi(real) -> codes -> generator(codes, real map), "
      "then ADE/FDE/HD/SCR/MMD against the real scene, per-type and per-interaction "
      "breakdowns and code consistency.",
      "evaluate"};
  itraj::eval::EvaluateOptions o;
#ifdef ITRAJ_HAVE_DECODER
  o.generator = "decoder";  // the shipped model (data/models/default) unless --checkpoint names another
#endif
  std::string output;
  std::vector<std::string> params;
  bool quiet = false, no_progress = false;
  app.add_option(
         "--generator", o.generator,
         "generator name (registered: " +
             [] {
               std::string s;
               for (const auto& n : itraj::generate::generator_names()) s += (s.empty() ? "" : ", ") + n;
               return s;
             }() +
             ")")
      ->capture_default_str();
  o.data = "data/sumo";
  app.add_option("--data", o.data,
                 "dataset directory (with --split), a directory of shards, or one shard; default: "
                 "the SUMO corpus data/sumo (made by scripts/make-sumo-corpus.sh --scale full data/sumo)")
      ->capture_default_str();
  app.add_option("--split", o.split, "split subdirectory of --data, e.g. test");
  app.add_option("--output", output, "write the metrics JSON here");
  app.add_option("--variant", o.evaluator.variant, "metric variant: paper, reference, lctgen, appendix_literal")
      ->capture_default_str();
  app.add_option("--on-bad-shard", o.on_bad_shard,
                 "a shard that cannot be read: error (stop, naming it) or skip (leave it out, list it in the output "
                 "and the JSON's \"skipped\", exit 3)")
      ->check(CLI::IsMember({"error", "skip"}))
      ->capture_default_str();
  app.add_option("--every", o.every, "evaluate only every N-th scene in shard order (a subset spread over all shards)")
      ->check(CLI::PositiveNumber);
  app.add_option("--max-scenes", o.max_scenes, "evaluate only the first N scenes (0: all)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--threads", o.threads, "worker threads")->check(CLI::Range(1, 256))->capture_default_str();
  app.add_flag("--hungarian", o.evaluator.hungarian,
               "also report figures with Hungarian matching on initial positions");
  app.add_option("--regions", o.evaluator.codes.num_regions, "regions around the ego (paper: 6; ablation 4, 8)")
      ->capture_default_str();
  app.add_option("--gap-m", o.evaluator.codes.interaction_distance_gap_m,
                 "interaction distance bin width in metres (paper: 15; ablation 10, 20)")
      ->capture_default_str();
  app.add_option("--param", params, "generator parameter KEY=VALUE (repeatable)");
  std::string checkpoint;
  app.add_option("--checkpoint", checkpoint,
                 "the decoder's checkpoint, run or model directory (= --param checkpoint=DIR)");
  app.add_flag("--quiet", quiet, "do not print the table");
  app.add_flag("--no-progress", no_progress, "no progress bar");

  return itraj::apps::run(app, argc, argv, [&] {
    for (const auto& p : params) {
      const auto eq = p.find('=');
      ITRAJ_CHECK(eq != std::string::npos && eq > 0, "--param '%s': expected KEY=VALUE", p.c_str());
      o.generator_params[p.substr(0, eq)] = p.substr(eq + 1);
    }
    if (!checkpoint.empty()) o.generator_params["checkpoint"] = checkpoint;
    if (o.data == "data/sumo" && !std::filesystem::exists(o.data)) {
      ITRAJ_FAIL(
          "evaluate: the default data directory data/sumo does not exist; make it with "
          "scripts/make-sumo-corpus.sh --scale full data/sumo, or name one with --data");
    }
    o.progress = !no_progress;
    const itraj::eval::EvaluationResult r = itraj::eval::evaluate(o);
    if (!quiet) std::printf("%s", itraj::eval::format_table(r).c_str());
    if (!output.empty()) {
      std::ofstream f(output);
      ITRAJ_CHECK(f.good(), "cannot open --output '%s' for writing", output.c_str());
      f << itraj::eval::to_json(r);
      f.close();
      ITRAJ_CHECK(f.good(), "writing --output '%s' failed", output.c_str());
      if (!quiet) std::printf("\nmetrics written to %s\n", output.c_str());
    }
    for (const auto& k : r.data.skipped) {
      std::fprintf(stderr, "evaluate: skipped shard %s: %s\n", k.file.c_str(), k.reason.c_str());
    }
    return r.n_failed > 0 || !r.data.skipped.empty() ? 3 : 0;
  });
}
