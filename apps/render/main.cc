// render: one scene of a shard to a PNG still or an animated GIF (docs/rendering.md).
//
//   render --input data/shards/womd-000.h5 --scene 3 --output scene3.png
//   render --input data/shards/womd-000.h5 --scene 3 --output scene3.gif --width 600 --range-m 40
//   render --codes overtake.txt --procedural --output overtake.png      (codes -> map -> the model)
//   render --codes overtake.json --map-library LIB --output overtake.gif --generator baseline
//
// With --codes the trajectories come from the shipped model (data/models/default) when the build
// has the LibTorch layers, else from the codes-only baseline; --generator and --checkpoint choose.
//
// The format follows the output's extension (.png or .gif). Each input mode (today: a scene of a
// shard) is one function that produces the Scene to draw; the drawing is the library's.
#include <cstdio>
#include <string>

#include "common/cli.h"
#include "interacttraj/core/error.h"
#include "interacttraj/io/shard.h"
#include "interacttraj/pipeline/pipeline.h"
#include "interacttraj/viz/render.h"
#ifdef ITRAJ_HAVE_DECODER
#include "interacttraj/inference/decoder_generator.h"
#endif

namespace {

struct Flags {
  std::string input;
  std::string codes;
  std::string map_library;
  bool procedural = false;
#ifdef ITRAJ_HAVE_DECODER
  std::string generator = "decoder";
#else
  std::string generator = "baseline";
#endif
  std::string checkpoint;
  long long scene = 0;
  std::string output;
  int width = 900;
  int height = 0;  // 0: same as width
  double range_m = 0.0;
  int step = -1;
  bool labels = false;
  bool no_caption = false;
  int gif_stride = 1;
};

/// Mode "shard": scene `index` of the shard at `path`.
itraj::scene::Scene scene_from_shard(const std::string& path, long long index) {
  const itraj::io::ShardReader reader(path);
  ITRAJ_CHECK(index >= 0 && index < reader.num_scenes(),
              "--scene %lld is out of range: shard '%s' holds %lld scenes (valid: 0..%lld)", index, path.c_str(),
              static_cast<long long>(reader.num_scenes()), static_cast<long long>(reader.num_scenes()) - 1);
  return reader.read(index);
}

/// Mode "codes": the scene the codes of a file imply (map from the map code, procedural or from a
/// library; trajectories from the generator of --generator). Prints how well Psi of the drawn
/// scene agrees with the codes.
itraj::scene::Scene scene_from_codes(const Flags& f) {
  itraj::pipeline::PipelineOptions o;
  o.generator = f.generator;
  if (!f.checkpoint.empty()) o.generator_params["checkpoint"] = f.checkpoint;
  if (!f.map_library.empty()) {
    o.map_source = itraj::pipeline::MapSource::kLibrary;
    o.map_library = f.map_library;
  }
  const auto codes = itraj::pipeline::read_codes_file(f.codes, o.codes);
  auto r = itraj::pipeline::scene_from_codes(codes, o);
  const auto& a = r.agreement;
  std::printf(
      "render: %s; generator %s; %d vehicles; Psi of the drawn scene: types %d/%d, final regions %d/%d, "
      "map code %s\n",
      r.map_description.c_str(), r.generator.c_str(), a.rows, a.types_agree, a.rows, a.final_regions_agree,
      a.interaction_rows, a.map_agrees ? "equal" : "different");
  for (const auto& m : a.mismatches) std::printf("  %s\n", m.c_str());
  return std::move(r.scene);
}

itraj::viz::RenderOptions render_options(const Flags& f) {
  itraj::viz::RenderOptions o;
  o.width_px = f.width;
  o.height_px = f.height > 0 ? f.height : f.width;
  o.view_half_size_m = f.range_m;
  o.box_step = f.step;
  o.show_labels = f.labels;
  o.show_caption = !f.no_caption;
  o.gif_step_stride = f.gif_stride;
  o.validate();
  return o;
}

}  // namespace

int main(int argc, char** argv) {
#ifdef ITRAJ_HAVE_DECODER
  itraj::inference::register_decoder_generator();
#endif
  CLI::App app{
      "Render one scene of a shard, or the scene a codes file implies, to a PNG still (full trajectories, final boxes) "
      "or an "
      "animated GIF that plays the window in real time. The format follows --output's "
      "extension (.png or .gif)."};
  app.name("render");
  Flags f;
  auto* input = app.add_option("--input", f.input, "shard file (.h5) written by preprocess");
  auto* codes = app.add_option("--codes", f.codes,
                               "codes file (the prompt's answer format, or JSON), e.g. from "
                               "`interpret --format text`: draws the scene they imply");
  input->excludes(codes);
  auto* lib = app.add_option("--map-library", f.map_library,
                             "with --codes: take the nearest map of this library (build-map-library)");
  auto* proc =
      app.add_flag("--procedural", f.procedural, "with --codes: build the road from the map code (the default)");
  lib->excludes(proc)->needs(codes);
  proc->needs(codes);
  app.add_option("--generator", f.generator, "with --codes: decoder (the trained model) or baseline (codes only)")
      ->capture_default_str()
      ->needs(codes);
  app.add_option("--checkpoint", f.checkpoint,
                 "with --codes and the decoder: a checkpoint, run or model directory (default: data/models/default)")
      ->needs(codes);
  app.add_option("--scene", f.scene, "index of the scene in the shard")->capture_default_str();
  app.add_option("--output", f.output, "output image: FILE.png (still) or FILE.gif (animation)")->required();
  app.add_option("--width", f.width, "image width in pixels")->check(CLI::Range(16, 8192))->capture_default_str();
  app.add_option("--height", f.height, "image height in pixels (default: --width)")->check(CLI::Range(16, 8192));
  app.add_option("--range-m", f.range_m,
                 "half of the visible extent in metres, centred on the ego at step 0 "
                 "(default: fit the agents within 60 m)")
      ->check(CLI::Range(0.0, 1e5));
  app.add_option("--step", f.step, "PNG: step whose boxes are drawn (default: the last)")
      ->check(CLI::Range(0, 1000000));
  app.add_flag("--labels", f.labels, "write each agent's index next to it");
  app.add_flag("--no-caption", f.no_caption, "omit the caption panel");
  app.add_option("--gif-stride", f.gif_stride, "GIF: one frame every N steps (delay N * dt)")
      ->check(CLI::Range(1, 10000))
      ->capture_default_str();

  return itraj::apps::run(app, argc, argv, [&] {
    // Fail on a bad output name or bad sizes before reading anything.
    (void)itraj::viz::format_for_path(f.output);
    const itraj::viz::RenderOptions options = render_options(f);
    ITRAJ_CHECK(!f.input.empty() || !f.codes.empty(), "give --input SHARD or --codes FILE (see --help)");
    const itraj::scene::Scene scene = f.codes.empty() ? scene_from_shard(f.input, f.scene) : scene_from_codes(f);
    itraj::viz::render_file(scene, f.output, options);
    return 0;
  });
}
