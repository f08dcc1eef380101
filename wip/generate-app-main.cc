// generate: a description or a codes file -> scenes from the trained decoder (or the baseline).
//
//   generate --text "A truck ahead of the ego slows down and stops." --output out/truck
//   generate --codes request.txt --samples 4 --seed 7 --output out/req --fcd out/req/fcd.xml
//   generate --text "..." --generator baseline --output out/b
//
// Per sample k (DIR/sample-k/): codes.txt (the request), scene.json (ScenarioNet's scenario
// description, docs/data-format.md), scene.png, scene.gif, drawn_codes.txt (Psi of the scene)
// and consistency.json (Psi of the scene against the request, per field). One sample takes the
// mixtures' modes; --samples K > 1 draws K samples with seeds S, S+1, ...
// Exit status: 0 done; 1 bad flags; 2 bad input (a missing or mismatched model, bad codes, ...).
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "common/cli.h"
#include "interacttraj/codes/text_format.h"
#include "interacttraj/core/error.h"
#include "interacttraj/inference/decoder_generator.h"
#include "interacttraj/io/scene_export.h"
#include "interacttraj/pipeline/pipeline.h"
#include "interacttraj/viz/render.h"

int main(int argc, char** argv) {
  itraj::inference::register_decoder_generator();
  CLI::App app{"Turns a description (--text) or a codes file (--codes) into scenes drawn by the trained decoder "
               "(default model: data/models/default) or the codes-only baseline.",
               "generate"};
  std::string text, codes_file, checkpoint, output, fcd, generator = "decoder";
  int samples = 1, threads = 1;
  uint64_t seed = 0;
  auto* t = app.add_option("--text", text, "a description of the scene");
  auto* c = app.add_option("--codes", codes_file, "a codes file (the prompt's answer format or JSON)");
  t->excludes(c);
  app.add_option("--checkpoint", checkpoint, "a checkpoint, run or model directory (default: the shipped model)");
  app.add_option("--generator", generator, "decoder or baseline")->capture_default_str();
  app.add_option("--samples", samples, "scenes to draw (> 1 samples the mixtures)")->check(CLI::Range(1, 1000));
  app.add_option("--seed", seed, "seed of the first sample");
  app.add_option("--threads", threads, "intra-op threads")->check(CLI::Range(1, 256));
  app.add_option("--output", output, "output directory")->required();
  app.add_option("--fcd", fcd, "also write sample 0 as SUMO fcd-export XML to this file");
  return itraj::apps::run(app, argc, argv, [&] {
    namespace fs = std::filesystem;
    ITRAJ_CHECK(!text.empty() || !codes_file.empty(), "generate: give --text or --codes");
    itraj::pipeline::PipelineOptions o;
    o.generator = generator;
    if (generator == "decoder") {
      if (!checkpoint.empty()) o.generator_params["checkpoint"] = checkpoint;
      o.generator_params["threads"] = std::to_string(threads);
    }
    itraj::codes::SceneCodes request;
    if (!codes_file.empty()) {
      request = itraj::pipeline::read_codes_file(codes_file, o.codes);
    } else {
      request = itraj::pipeline::scene_from_text(text, [&] {
                  itraj::pipeline::PipelineOptions b = o;
                  b.generator = "baseline";
                  b.generator_params.clear();
                  return b;
                }()).interpretation.codes;
    }
    fs::create_directories(output);
    for (int k = 0; k < samples; ++k) {
      if (generator == "decoder") {
        o.generator_params["sample"] = samples > 1 ? "1" : "0";
        o.generator_params["seed"] = std::to_string(seed + static_cast<uint64_t>(k));
      }
      const itraj::pipeline::CodesToScene r = itraj::pipeline::scene_from_codes(request, o);
      const fs::path dir = fs::path(output) / ("sample-" + std::to_string(k));
      fs::create_directories(dir);
      itraj::io::write_text_file((dir / "codes.txt").string(), itraj::codes::to_text(request));
      itraj::io::write_text_file((dir / "drawn_codes.txt").string(), itraj::codes::to_text(r.drawn));
      itraj::io::write_text_file((dir / "scene.json").string(), itraj::io::scene_to_scenario_json(r.scene));
      itraj::viz::render_file(r.scene, (dir / "scene.png").string());
      itraj::viz::render_file(r.scene, (dir / "scene.gif").string());
      const auto& a = r.agreement;
      nlohmann::json m = {{"generator", r.generator},
                          {"map", r.map_description},
                          {"rows", a.rows},
                          {"trajectory_type_agree", a.types_agree},
                          {"interaction_rows", a.interaction_rows},
                          {"final_region_agree", a.final_regions_agree},
                          {"map_agrees", a.map_agrees},
                          {"mismatches", a.mismatches}};
      itraj::io::write_text_file((dir / "consistency.json").string(), m.dump(2) + "\n");
      if (k == 0 && !fcd.empty()) itraj::io::write_text_file(fcd, itraj::io::scene_to_fcd_xml(r.scene));
      std::printf("generate: sample %d -> %s (%s; types %d/%d, final regions %d/%d)\n", k, dir.c_str(),
                  r.generator.c_str(), a.types_agree, a.rows, a.final_regions_agree, a.interaction_rows);
    }
    return 0;
  });
}
