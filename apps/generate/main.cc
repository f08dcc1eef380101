// generate: a description or a codes file -> scenes from the trained decoder (or the baseline).
//
//   generate --text "A truck ahead of the ego slows down and stops." --output out/truck
//   generate --codes request.txt --samples 4 --seed 7 --output out/req --fcd out/req/fcd.xml
//   generate --text "..." --generator baseline --output out/b
//   generate --input data/sumo/test/x.h5 --scene 12 --output out/recon   (a real window rebuilt)
//
// --input SHARD --scene K takes Psi's codes of a real window and the window's own map (the
// reconstruction the model is trained for) and also writes real.png / real.gif, the real window,
// and overlay.png, the generated scene with the real trajectories dashed on top.
//
// Per sample k (DIR/sample-k/): codes.txt (the request), scene.json (ScenarioNet's scenario
// description, docs/data-format.md), scene.png, scene.gif, drawn_codes.txt (Psi of the scene)
// and consistency.json (Psi of the scene against the request, per field). One sample takes the
// mixtures' modes; --samples K > 1 draws K samples, one after the other from one stream seeded
// with S (the same S gives the same K scenes).
// Exit status: 0 done; 1 bad flags; 2 bad input (a missing or mismatched model, bad codes, ...).
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "common/cli.h"
#include "interacttraj/codes/extractor.h"
#include "interacttraj/codes/text_format.h"
#include "interacttraj/core/error.h"
#include "interacttraj/inference/decoder_generator.h"
#include "interacttraj/io/scene_export.h"
#include "interacttraj/io/shard.h"
#include "interacttraj/pipeline/pipeline.h"
#include "interacttraj/viz/render.h"

int main(int argc, char** argv) {
  itraj::inference::register_decoder_generator();
  CLI::App app{
      "Turns a description (--text) or a codes file (--codes) into scenes drawn by the trained decoder "
      "(default model: data/models/default) or the codes-only baseline.",
      "generate"};
  std::string text, codes_file, checkpoint, output, fcd, generator = "decoder";
  int samples = 1, threads = 1;
  uint64_t seed = 0;
  auto* t = app.add_option("--text", text, "a description of the scene");
  auto* c = app.add_option("--codes", codes_file, "a codes file (the prompt's answer format or JSON)");
  std::string input;
  long long scene_index = 0;
  auto* in =
      app.add_option("--input", input, "a shard: rebuild one of its real windows from Psi's codes, on its own map");
  app.add_option("--scene", scene_index, "with --input: the window's index in the shard")->needs(in);
  t->excludes(c);
  in->excludes(t)->excludes(c);
  app.add_option("--checkpoint", checkpoint, "a checkpoint, run or model directory (default: the shipped model)");
  app.add_option("--generator", generator, "decoder or baseline")->capture_default_str();
  app.add_option("--samples", samples, "scenes to draw (> 1 samples the mixtures)")->check(CLI::Range(1, 1000));
  app.add_option("--seed", seed, "seed of the first sample");
  app.add_option("--threads", threads, "intra-op threads")->check(CLI::Range(1, 256));
  bool no_constrain = false;
  app.add_flag("--no-constrain", no_constrain,
               "decoder: choose start segments among all segments (the paper's plain decoding) instead of those that "
               "agree with each row's region, distance and direction");
  app.add_option("--output", output, "output directory")->required();
  app.add_option("--fcd", fcd, "also write sample 0 as SUMO fcd-export XML to this file");
  return itraj::apps::run(app, argc, argv, [&] {
    namespace fs = std::filesystem;
    ITRAJ_CHECK(!text.empty() || !codes_file.empty() || !input.empty(), "generate: give --text, --codes or --input");
    itraj::pipeline::PipelineOptions o;
    o.generator = generator;
    if (generator == "decoder") {
      if (!checkpoint.empty()) o.generator_params["checkpoint"] = checkpoint;
      o.generator_params["threads"] = std::to_string(threads);
      if (no_constrain) o.generator_params["constrain"] = "0";
    }
    itraj::codes::SceneCodes request;
    itraj::scene::Scene real;
    if (!input.empty()) {
      const itraj::io::ShardReader reader(input);
      ITRAJ_CHECK(scene_index >= 0 && scene_index < reader.num_scenes(),
                  "generate: --scene %lld is out of range: shard '%s' holds %lld scenes", scene_index, input.c_str(),
                  static_cast<long long>(reader.num_scenes()));
      real = reader.read(scene_index);
      request = itraj::codes::extract_codes(real, o.codes);
    } else if (!codes_file.empty()) {
      request = itraj::pipeline::read_codes_file(codes_file, o.codes);
    } else {
      request = itraj::pipeline::scene_from_text(text,
                                                 [&] {
                                                   itraj::pipeline::PipelineOptions b = o;
                                                   b.generator = "baseline";
                                                   b.generator_params.clear();
                                                   return b;
                                                 }())
                    .interpretation.codes;
    }
    if (generator == "decoder") {
      o.generator_params["sample"] = samples > 1 ? "1" : "0";
      o.generator_params["seed"] = std::to_string(seed);
    }
    // The generator (and the model) is made once; K samples are K draws from its seeded stream.
    itraj::generate::GeneratorConfig gc;
    gc.codes = o.codes;
    gc.params = o.generator_params;
    o.instance = itraj::generate::make_generator(generator, gc);
    fs::create_directories(output);
    if (!input.empty()) {
      itraj::viz::render_file(real, (fs::path(output) / "real.png").string());
      itraj::viz::render_file(real, (fs::path(output) / "real.gif").string());
    }
    for (int k = 0; k < samples; ++k) {
      itraj::pipeline::CodesToScene r;
      if (input.empty()) {
        r = itraj::pipeline::scene_from_codes(request, o);
      } else {
        // The real window's own map and Psi's codes of it; row i of the request is agent i.
        r.requested = request;
        r.generator = o.instance->name();
        r.map_description = "the real window's map (" + input + " scene " + std::to_string(scene_index) + ")";
        r.scene = o.instance->generate(request, real.map, &real);
        const itraj::codes::ExtractedCodes drawn = itraj::codes::extract_codes_detailed(r.scene, o.codes);
        r.drawn = drawn.codes;
        r.agreement = itraj::pipeline::compare_generated(request, drawn);
      }
      const fs::path dir = fs::path(output) / ("sample-" + std::to_string(k));
      fs::create_directories(dir);
      itraj::io::write_text_file((dir / "codes.txt").string(), itraj::codes::to_text(request));
      itraj::io::write_text_file((dir / "drawn_codes.txt").string(), itraj::codes::to_text(r.drawn));
      itraj::io::write_text_file((dir / "scene.json").string(), itraj::io::scene_to_scenario_json(r.scene));
      itraj::viz::render_file(r.scene, (dir / "scene.png").string());
      itraj::viz::render_file(r.scene, (dir / "scene.gif").string());
      if (!input.empty()) itraj::viz::render_file(r.scene, (dir / "overlay.png").string(), {}, &real);
      const auto& a = r.agreement;
      nlohmann::json m = {{"generator", r.generator},
                          {"map", r.map_description},
                          {"rows", a.rows},
                          {"trajectory_type_agree", a.types_agree},
                          {"interaction_rows", a.interaction_rows},
                          {"final_region_agree", a.final_regions_agree},
                          {"speed_samples", a.speed_samples},
                          {"speeds_within_one", a.speeds_within_one},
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
