// codes: the codes (Psi) of the scenes of a shard, in the prompt's answer format or as JSON
// (docs/codes.md).
//
//   codes --input data/shards/womd-000.h5 --scene 3               # one scene, prompt format
//   codes --input data/shards/womd-000.h5 --scene 3 --format json # one scene, a JSON object
//   codes --input data/shards/womd-000.h5 --format json           # every scene, JSON Lines
//
// With --scene the output is exactly what codes::parse_text / parse_json read back. Without it,
// text output puts a "Scene i ..." line before each scene's blocks, and JSON output is one line
// per scene: {"scene": i, "scenario_id": "...", "window_start": k, "codes": {...}}.
// --check adds the validator's violations (stderr; exit status 3 when there are any).
#include <cstdio>
#include <string>

#include "common/cli.h"
#include "interacttraj/codes/extractor.h"
#include "interacttraj/codes/text_format.h"
#include "interacttraj/codes/validate.h"
#include "interacttraj/core/error.h"
#include "interacttraj/core/json_string.h"
#include "interacttraj/core/progress.h"
#include "interacttraj/io/shard.h"

namespace {

struct Flags {
  std::string input;
  long long scene = -1;
  std::string format = "text";
  bool check = false;
  itraj::codes::CodeOptions options;  // the code book's defaults (the paper's setup)
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Print the map, vehicle and interaction codes (Psi) of the scenes of a shard, in the "
      "answer format of the paper's prompt or as JSON."};
  app.name("codes");
  Flags f;
  app.add_option("--input", f.input, "shard file (.h5) written by preprocess")->required();
  app.add_option("--scene", f.scene, "index of one scene (default: every scene)")->check(CLI::NonNegativeNumber);
  app.add_option("--format", f.format, "text (the prompt's answer format) or json")
      ->check(CLI::IsMember({"text", "json"}));
  app.add_flag("--check", f.check, "also report violations of the prompt's rules (stderr; exit 3 if any)");
  app.add_option("--regions", f.options.num_regions, "number of regions around the ego (ablation: 4, 8)")
      ->capture_default_str();
  app.add_option("--gap-m", f.options.interaction_distance_gap_m,
                 "interaction distance bin width in metres (ablation: 10, 20)")
      ->capture_default_str();
  return itraj::apps::run(app, argc, argv, [&] {
    const itraj::codes::CodeOptions& options = f.options;
    options.validate();
    const itraj::io::ShardReader reader(f.input);
    const long long n = reader.num_scenes();
    long long first = 0, last = n;
    if (f.scene >= 0) {
      ITRAJ_CHECK(f.scene < n, "--scene %lld is out of range: shard '%s' holds %lld scenes (valid: 0..%lld)", f.scene,
                  f.input.c_str(), n, n - 1);
      first = f.scene;
      last = f.scene + 1;
    }
    const bool one = f.scene >= 0;
    const bool json = f.format == "json";
    long long violations = 0;
    itraj::ProgressBar bar("codes", one ? 0 : n, "scene");
    for (long long i = first; i < last; ++i) {
      const itraj::scene::Scene s = reader.read(i);
      const itraj::codes::SceneCodes c = itraj::codes::extract_codes(s, options);
      const std::string& sid = s.provenance.scenario_id;
      if (json && one) {
        std::printf("%s\n", itraj::codes::to_json(c).c_str());
      } else if (json) {
        std::printf("{\"scene\": %lld, \"scenario_id\": %s, \"window_start\": %d, \"codes\": %s}\n", i,
                    itraj::json_quote(sid).c_str(), s.provenance.window_start, itraj::codes::to_json(c, true).c_str());
      } else {
        if (!one)
          std::printf("Scene %lld (scenario %s, window start %d):\n", i, sid.c_str(), s.provenance.window_start);
        std::printf("%s%s", itraj::codes::to_text(c).c_str(), one ? "" : "\n");
      }
      if (f.check) {
        for (const auto& v : itraj::codes::validate_codes(c, options)) {
          std::fprintf(stderr, "scene %lld (%s): %s\n", i, sid.c_str(), v.to_string().c_str());
          ++violations;
        }
      }
      bar.add();
    }
    bar.finish();
    if (f.check && violations > 0) {
      std::fprintf(stderr, "codes: %lld violation(s) of the prompt's rules\n", violations);
      return 3;
    }
    return 0;
  });
}
