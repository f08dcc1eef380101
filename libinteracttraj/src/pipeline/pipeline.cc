#include "interacttraj/pipeline/pipeline.h"

#include "interacttraj/generate/generator.h"

#include <cstdlib>
#include <fstream>
#include <iterator>
#include <memory>

#include "interacttraj/codes/extractor.h"
#include "interacttraj/codes/text_format.h"
#include "interacttraj/core/error.h"
#include "interacttraj/mapgen/library.h"

namespace itraj::pipeline {

void PipelineOptions::validate() const {
  codes.validate();
  ITRAJ_CHECK(map_source != MapSource::kLibrary || !map_library.empty(),
              "pipeline: map source 'library' needs a library directory (--map-library LIB)");
  build.validate();
  baseline.validate();
}

Agreement compare_codes(const codes::SceneCodes& requested, const codes::SceneCodes& drawn) {
  Agreement a;
  a.map_agrees = requested.map == drawn.map;
  if (!a.map_agrees) {
    const auto r = requested.map.to_array(), d = drawn.map.to_array();
    for (int k = 0; k < codes::kMapCodeLength; ++k) {
      if (r[k] != d[k]) {
        a.mismatches.push_back(itraj::format("Map[%d]: asked %d, drawn %d", k, r[k], d[k]));
      }
    }
  }
  const size_t n = std::min(requested.vehicles.size(), drawn.vehicles.size());
  a.rows = static_cast<int>(n);
  for (size_t i = 0; i < n; ++i) {
    const int rt = requested.vehicles[i].type, dt = drawn.vehicles[i].type;
    if (rt == dt) {
      a.types_agree += 1;
    } else {
      a.mismatches.push_back(itraj::format(
          "V%zu type: asked %s, drawn %s", i + 1, codes::to_string(static_cast<codes::TrajectoryType>(rt)),
          dt >= 0 ? codes::to_string(static_cast<codes::TrajectoryType>(dt)) : "none"));
    }
    for (int k = 0; k < codes::kNumSpeedSamples; ++k) {
      const int rs = requested.vehicles[i].speed[k], ds = drawn.vehicles[i].speed[k];
      if (rs == codes::kMissing) continue;
      a.speed_samples += 1;
      if (ds != codes::kMissing && std::abs(rs - ds) <= 1) a.speeds_within_one += 1;
    }
    if (i == 0 || i >= requested.interactions.size() || i >= drawn.interactions.size()) continue;
    const int rp = requested.interactions[i].region[codes::kNumSamples - 1];
    if (rp == codes::kMissing) continue;
    a.interaction_rows += 1;
    const int dp = drawn.interactions[i].region[codes::kNumSamples - 1];
    if (rp == dp) {
      a.final_regions_agree += 1;
    } else {
      a.mismatches.push_back(itraj::format("I%zu final region: asked %d, drawn %d", i + 1, rp, dp));
    }
  }
  if (requested.vehicles.size() != drawn.vehicles.size()) {
    a.mismatches.push_back(
        itraj::format("rows: asked %zu vehicles, Psi finds %zu", requested.vehicles.size(), drawn.vehicles.size()));
  }
  return a;
}

CodesToScene scene_from_codes(const codes::SceneCodes& requested, const PipelineOptions& options, int junction_arms) {
  options.validate();
  ITRAJ_CHECK(!requested.vehicles.empty(), "pipeline: the codes have no vehicle row");
  CodesToScene out;
  out.requested = requested;
  scene::Map map;
  if (options.map_source == MapSource::kProcedural) {
    mapgen::BuildOptions b = options.build;
    if (junction_arms == 3 && requested.map.has_intersection() && b.junction == mapgen::JunctionShape::kFourWay) {
      // A T-junction: the crossing road on the side that has lanes flowing away from the ego's
      // road... both directions exist on a two-way crossing road, so the text's "T" means the
      // ego's road ends at it.
      b.junction = mapgen::JunctionShape::kTeeEnd;
      if (!mapgen::why_not_buildable(requested.map, options.codes, b).empty()) {
        b.junction = mapgen::JunctionShape::kTeeLeft;
      }
    }
    const std::string why = mapgen::why_not_buildable(requested.map, options.codes, b);
    ITRAJ_CHECK(why.empty(), "pipeline: cannot build a road for map code [%d, %d, %d, %d, %d, %d]: %s",
                requested.map.same_direction_lanes, requested.map.opposite_lanes, requested.map.perpendicular_up_lanes,
                requested.map.perpendicular_down_lanes, requested.map.intersection_distance, requested.map.ego_lane,
                why.c_str());
    map = mapgen::build_map(requested.map, options.codes, b);
    out.map_description = std::string("procedural ") +
                          (requested.map.has_intersection() ? mapgen::to_string(b.junction) : "straight road");
  } else {
    const mapgen::MapLibrary library(options.map_library);
    mapgen::RetrievedMap r = library.nearest(requested.map);
    map = std::move(r.map);
    out.map_description = itraj::format("library '%s' entry %lld (distance %.2f)", options.map_library.c_str(),
                                        static_cast<long long>(r.index), r.distance);
  }
  out.generator = options.instance ? options.instance->name() : options.generator;
  if (options.instance) {
    out.scene = options.instance->generate(requested, map, nullptr);
  } else if (options.generator == "baseline" && options.generator_params.empty()) {
    out.scene = generate::generate_baseline(requested, map, options.codes, options.baseline, &out.baseline);
  } else {
    generate::GeneratorConfig gc;
    gc.codes = options.codes;
    gc.params = options.generator_params;
    const std::unique_ptr<generate::Generator> g = generate::make_generator(options.generator, gc);
    out.scene = g->generate(requested, map, nullptr);
  }
  out.scene.provenance.source = "generated";
  out.scene.provenance.scenario_id = "codes";
  const codes::ExtractedCodes drawn = codes::extract_codes_detailed(out.scene, options.codes);
  out.drawn = drawn.codes;
  out.map_code = drawn.codes.map;
  out.agreement = compare_generated(requested, drawn);
  return out;
}

Agreement compare_generated(const codes::SceneCodes& requested, const codes::ExtractedCodes& drawn) {
  // Psi orders rows by distance at step 0, which can differ from the requested order when two
  // vehicles land at similar distances: compare request row i with the row of generated agent i.
  codes::SceneCodes aligned;
  aligned.map = drawn.codes.map;
  for (size_t i = 0; i < requested.vehicles.size(); ++i) {
    codes::VehicleCode v;
    v.type = -1;  // not found by Psi (not valid at step 0)
    codes::InteractionCode c;
    c.region.fill(codes::kMissing);
    c.distance.fill(codes::kMissing);
    for (size_t k = 0; k < drawn.agent_indices.size(); ++k) {
      if (drawn.agent_indices[k] != static_cast<int32_t>(i)) continue;
      v = drawn.codes.vehicles[k];
      c = drawn.codes.interactions[k];
    }
    aligned.vehicles.push_back(v);
    aligned.interactions.push_back(c);
  }
  return compare_codes(requested, aligned);
}

TextToScene scene_from_text(const std::string& description, const PipelineOptions& options,
                            const text::Interpreter& interpreter) {
  TextToScene out;
  if (interpreter) {
    out.interpretation = interpreter(description);
  } else {
    out.interpretation = text::interpret_offline(description, options.codes, options.interpret);
  }
  out.generated = scene_from_codes(out.interpretation.codes, options, out.interpretation.junction_arms);
  out.generated.scene.provenance.scenario_id = description.substr(0, 80);
  return out;
}

codes::SceneCodes read_codes_file(const std::string& path, const codes::CodeOptions& options) {
  std::ifstream f(path);
  ITRAJ_CHECK(f.good(), "codes file '%s' cannot be opened", path.c_str());
  const std::string body((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  const size_t first = body.find_first_not_of(" \t\r\n");
  ITRAJ_CHECK(first != std::string::npos, "codes file '%s' is empty", path.c_str());
  try {
    return body[first] == '{' ? codes::parse_json(body, options) : codes::parse_text(body, options);
  } catch (const Error& e) {
    ITRAJ_FAIL("codes file '%s': %s", path.c_str(), e.what());
  }
}

}  // namespace itraj::pipeline
