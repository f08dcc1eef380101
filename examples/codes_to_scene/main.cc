// codes_to_scene MODEL_DIR CODES_FILE OUT_JSON
//
// Loads a trained decoder (e.g. data/models/default), reads a codes file (the prompt's answer
// format or JSON, docs/codes.md), draws the map for its map code, generates the trajectories with
// the decoder (the mixtures' modes) and writes the scene as ScenarioNet-style scene.json
// (docs/data-format.md). Prints one line per vehicle: its code type and where it starts and ends,
// in metres in the ego frame at the window start (+x along the ego's heading).
#include <cstdio>
#include <exception>

#include <interacttraj/core/error.h>
#include <interacttraj/inference/decoder_generator.h>
#include <interacttraj/io/scene_export.h>
#include <interacttraj/pipeline/pipeline.h>

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: %s MODEL_DIR CODES_FILE OUT_JSON\n", argv[0]);
    return 1;
  }
  try {
    itraj::inference::register_decoder_generator();
    itraj::pipeline::PipelineOptions options;
    options.generator = "decoder";
    options.generator_params["checkpoint"] = argv[1];
    const itraj::codes::SceneCodes request = itraj::pipeline::read_codes_file(argv[2], options.codes);
    const itraj::pipeline::CodesToScene r = itraj::pipeline::scene_from_codes(request, options);
    itraj::io::write_text_file(argv[3], itraj::io::scene_to_scenario_json(r.scene));
    std::printf("codes_to_scene: %zu vehicles, %d steps of %.2f s, generator %s, types agree %d/%d\n",
                r.scene.agents.size(), r.scene.num_steps, r.scene.dt_s, r.generator.c_str(), r.agreement.types_agree,
                r.agreement.rows);
    for (size_t i = 0; i < r.scene.agents.size(); ++i) {
      const auto& s = r.scene.agents[i].states;
      if (s.empty()) continue;
      std::printf("  V%zu: (%.1f, %.1f) m -> (%.1f, %.1f) m\n", i + 1, s.front().x_m, s.front().y_m, s.back().x_m,
                  s.back().y_m);
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "codes_to_scene: error: %s\n", e.what());
    return 2;
  }
}
