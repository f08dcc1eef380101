// The text -> codes -> map -> trajectories chain, as apps and C++ users call it.
//
//   pipeline::PipelineOptions o;                      // offline interpreter, procedural map, baseline
//   pipeline::TextToScene r = pipeline::scene_from_text("the red car overtakes the truck", o);
//   viz::render_png(r.generated.scene, "scene.png");
//
// Frame of every scene here: FrameKind::kEgoAtWindowStart (the ego at the origin heading +x at
// step 0), the frame the codes assume. Units: SI.
//
// The trajectories come from the generator named in PipelineOptions::generator: the codes-only
// baseline (generate/baseline.h) or the trained decoder ("decoder", registered by the apps that
// link the LibTorch layers).
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "interacttraj/codes/code_book.h"
#include "interacttraj/codes/codes.h"
#include "interacttraj/codes/extractor.h"
#include "interacttraj/generate/baseline.h"
#include "interacttraj/generate/generator.h"
#include "interacttraj/mapgen/builder.h"
#include "interacttraj/scene/scene.h"
#include "interacttraj/text/interpreter.h"

namespace itraj::pipeline {

enum class MapSource : int8_t {
  kProcedural = 0,  ///< mapgen::build_map from the map code (the default; needs no data)
  kLibrary = 1,     ///< mapgen::MapLibrary::nearest from a library built by build-map-library
};

struct PipelineOptions {
  codes::CodeOptions codes;          ///< the code book (bins, regions, ...)
  text::InterpretOptions interpret;  ///< the offline interpreter's seed and defaults
  MapSource map_source = MapSource::kProcedural;
  std::string map_library;     ///< directory of a map library (kLibrary)
  mapgen::BuildOptions build;  ///< procedural map knobs (the junction shape is chosen
                               ///< from the text's "T-junction" when it says so)
  generate::BaselineOptions baseline;
  /// The generator that draws the trajectories, by registry name (generate/generator.h):
  /// "baseline" (always there) or "decoder" (registered by apps built with the LibTorch layers,
  /// inference/decoder_generator.h), with its parameters (e.g. checkpoint=DIR).
  std::string generator = "baseline";
  std::map<std::string, std::string> generator_params;
  /// A generator made once (generate::make_generator) and reused by every call, e.g. a decoder
  /// whose model should be loaded only once. When set, `generator` and `generator_params` are
  /// not used to make one (CodesToScene::generator still reports instance->name()).
  std::shared_ptr<generate::Generator> instance;
  /// Throws itraj::Error naming the bad option (e.g. kLibrary without a library path).
  void validate() const;
};

/// How well the drawn scene matches what was asked: Psi of the generated scene against the
/// requested codes, on the rows both have.
struct Agreement {
  int rows = 0;                         ///< code rows compared (the ego included)
  int types_agree = 0;                  ///< vehicle dim 9 (trajectory type)
  int interaction_rows = 0;             ///< non-ego rows with a requested final region
  int final_regions_agree = 0;          ///< interaction p4 (region at the last sample)
  int speed_samples = 0;                ///< requested speed bins (vehicle dims 3..8, rows both have) that are set
  int speeds_within_one = 0;            ///< ... of which Psi's bin of the drawn scene is within one bin
  bool map_agrees = false;              ///< the map code of the drawn map equals the requested one
  std::vector<std::string> mismatches;  ///< one line per disagreement ("V2 type: asked left-turn, drawn straight")
};

struct CodesToScene {
  codes::SceneCodes requested;  ///< the codes the scene was drawn from
  codes::MapCode map_code;      ///< Psi's map code of the map used
  std::string map_description;  ///< "procedural four-way, ..." or "library entry 12 (...)"
  scene::Scene scene;           ///< the generated window (map + trajectories)
  codes::SceneCodes drawn;      ///< Psi of `scene` (Psi's row order: nearest first)
  /// Request row i against Psi's row of generated agent i (the baseline draws row i as agent i).
  Agreement agreement;
  generate::BaselineReport baseline;  ///< filled when the generator is the baseline
  std::string generator;              ///< the generator's name
};

/// Map for the codes (procedural or retrieved), then the baseline's trajectories on it.
/// junction_arms: 3 asks for a T-junction when the code has an intersection (text's hint), else 0.
/// Throws itraj::Error when the map code cannot be built (the reason names the field).
[[nodiscard]] CodesToScene scene_from_codes(const codes::SceneCodes& codes, const PipelineOptions& options,
                                            int junction_arms = 0);

struct TextToScene {
  text::InterpretResult interpretation;
  CodesToScene generated;
};

/// Description -> codes -> scene_from_codes. The codes come from `interpreter` when it is set, e.g.
/// the LLM with its repair round (llm::make_interpreter(client, options.codes), llm/interpreter.h,
/// built by the caller so that the pipeline does not need the llm module), else from the offline
/// interpreter with options.codes and options.interpret.
[[nodiscard]] TextToScene scene_from_text(const std::string& description, const PipelineOptions& options,
                                          const text::Interpreter& interpreter = nullptr);

/// The agreement of `drawn` (Psi of a generated scene) with `requested`.
[[nodiscard]] Agreement compare_codes(const codes::SceneCodes& requested, const codes::SceneCodes& drawn);

/// The agreement of Psi of a generated scene with `requested`, where generated agent i was drawn
/// from request row i: request row i is compared with Psi's row of agent i (Psi orders rows by
/// distance, which may differ from the request's order).
[[nodiscard]] Agreement compare_generated(const codes::SceneCodes& requested, const codes::ExtractedCodes& drawn);
/// Reads codes from a file: the prompt's answer format or JSON (detected by the first
/// non-blank character '{'). Errors name the file and line.
[[nodiscard]] codes::SceneCodes read_codes_file(const std::string& path, const codes::CodeOptions& options = {});

}  // namespace itraj::pipeline
