// The decoder behind the generator interface (inference/decoder_generator.h), with the shipped
// model (data/models/default): a generated scene is valid and on its map, modes are deterministic
// and samples seeded, a batch equals the scenes one by one, the pipeline finds it by name, and a
// missing model, another code book or another checkpoint schema is a clear error.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "interacttraj/codes/extractor.h"
#include "interacttraj/core/error.h"
#include "interacttraj/geometry/polyline.h"
#include "interacttraj/inference/decoder_generator.h"
#include "interacttraj/mapgen/builder.h"
#include "interacttraj/pipeline/pipeline.h"
#include "interacttraj/text/interpreter.h"
#include "test_util/paths.h"

namespace itraj::inference {
namespace {

namespace fs = std::filesystem;

struct Request {
  codes::SceneCodes codes;
  scene::Map map;
};

Request request(const std::string& text) {
  Request r;
  const codes::CodeOptions o;
  r.codes = text::interpret_offline(text, o).codes;
  r.map = mapgen::build_map(r.codes.map, o);
  return r;
}

const char* kFollow = "A car ahead of the ego in the same lane slows down, and a truck behind the ego follows it.";
const char* kTurn = "At the intersection the ego turns left while an oncoming car goes straight.";
const char* kMerge = "On a highway with three lanes, a car on the right changes into the ego's lane ahead of it.";

double nearest_lane_m(const scene::Map& map, double x, double y) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& lane : map.lanes) {
    const auto p = geometry::project_onto(lane.centerline, scene::Vec2{x, y});
    if (p) best = std::min(best, p->distance_m);
  }
  return best;
}

double max_state_difference(const scene::Scene& a, const scene::Scene& b) {
  EXPECT_EQ(a.agents.size(), b.agents.size());
  double d = 0;
  for (size_t i = 0; i < std::min(a.agents.size(), b.agents.size()); ++i) {
    for (size_t t = 0; t < a.agents[i].states.size() && t < b.agents[i].states.size(); ++t) {
      d = std::max(d, std::hypot(a.agents[i].states[t].x_m - b.agents[i].states[t].x_m,
                                 a.agents[i].states[t].y_m - b.agents[i].states[t].y_m));
    }
  }
  return d;
}

DecoderGeneratorOptions shipped(bool sample = false, uint64_t seed = 0) {
  DecoderGeneratorOptions o;
  o.checkpoint = default_model_dir();
  o.sample = sample;
  o.seed = seed;
  return o;
}

TEST(DecoderGenerator, ShippedModelExists) {
  ASSERT_TRUE(fs::exists(fs::path(default_model_dir()) / "model.pt")) << default_model_dir();
  ASSERT_TRUE(fs::exists(fs::path(default_model_dir()) / "state.json"));
  ASSERT_TRUE(fs::exists(fs::path(default_model_dir()) / "README.md")) << "the model card";
  EXPECT_LE(fs::file_size(fs::path(default_model_dir()) / "model.pt"), 16u * 1024 * 1024);
}

TEST(DecoderGenerator, GeneratedSceneIsValidAndOnItsMap) {
  DecoderGenerator g(shipped(), codes::CodeOptions{});
  for (const char* text : {kFollow, kTurn, kMerge}) {
    SCOPED_TRACE(text);
    const Request r = request(text);
    ASSERT_GE(r.codes.num_vehicles(), 2);
    const scene::Scene s = g.generate(r.codes, r.map, nullptr);
    EXPECT_NO_THROW(scene::validate(s, "generated"));
    ASSERT_EQ(static_cast<int>(s.agents.size()), r.codes.num_vehicles()) << "one agent per code row";
    EXPECT_EQ(s.frame, scene::FrameKind::kEgoAtWindowStart);
    EXPECT_GT(s.num_steps, 10);
    for (size_t i = 0; i < s.agents.size(); ++i) {
      const scene::Agent& a = s.agents[i];
      ASSERT_EQ(static_cast<int>(a.states.size()), s.num_steps);
      EXPECT_GT(a.length_m, 1.0);
      EXPECT_LT(a.length_m, 25.0);
      EXPECT_GT(a.width_m, 0.5);
      EXPECT_LT(a.width_m, 4.0);
      for (const auto& st : a.states) {
        ASSERT_TRUE(st.valid);
        ASSERT_TRUE(std::isfinite(st.x_m) && std::isfinite(st.y_m) && std::isfinite(st.heading_rad) &&
                    std::isfinite(st.vx_mps) && std::isfinite(st.vy_mps));
        EXPECT_LT(std::hypot(st.x_m, st.y_m), 250.0);
      }
      // On the map: each vehicle starts on (near the centreline of) a lane of the map it was given.
      EXPECT_LT(nearest_lane_m(r.map, a.states[0].x_m, a.states[0].y_m), 4.0) << "vehicle " << i;
    }
    // Psi finds every generated vehicle at step 0.
    EXPECT_EQ(codes::extract_codes(s, codes::CodeOptions{}).num_vehicles(), r.codes.num_vehicles());
    const auto c = g.last_counters();
    EXPECT_EQ(c.at("scenes"), 1);
    EXPECT_GT(c.at("segments"), 0);
    EXPECT_GE(c.at("forward_us"), 0);
  }
}

TEST(DecoderGenerator, ModesAreDeterministicSamplesAreSeeded) {
  const Request r = request(kTurn);
  DecoderGenerator modes(shipped(), codes::CodeOptions{});
  EXPECT_EQ(max_state_difference(modes.generate(r.codes, r.map, nullptr), modes.generate(r.codes, r.map, nullptr)),
            0.0);
  DecoderGenerator a(shipped(true, 7), codes::CodeOptions{}), b(shipped(true, 7), codes::CodeOptions{}),
      c(shipped(true, 8), codes::CodeOptions{});
  const scene::Scene sa = a.generate(r.codes, r.map, nullptr);
  EXPECT_EQ(max_state_difference(sa, b.generate(r.codes, r.map, nullptr)), 0.0) << "same seed, same scene";
  EXPECT_GT(max_state_difference(sa, c.generate(r.codes, r.map, nullptr)), 1e-3) << "another seed, another scene";
  EXPECT_GT(max_state_difference(sa, a.generate(r.codes, r.map, nullptr)), 1e-3) << "the stream moves on";
}

TEST(DecoderGenerator, ABatchEqualsTheScenesOneByOne) {
  DecoderGenerator g(shipped(), codes::CodeOptions{});
  std::vector<Request> rs = {request(kFollow), request(kTurn), request(kMerge)};
  std::vector<codes::SceneCodes> cs;
  std::vector<const scene::Map*> maps;
  for (const auto& r : rs) {
    cs.push_back(r.codes);
    maps.push_back(&r.map);
  }
  // The three differ in vehicle count and lane count, so the batch pads both.
  const std::vector<scene::Scene> batch = g.generate_batch(cs, maps);
  ASSERT_EQ(batch.size(), 3u);
  EXPECT_EQ(g.last_counters().at("scenes"), 3);
  for (size_t k = 0; k < rs.size(); ++k) {
    const scene::Scene one = g.generate(rs[k].codes, rs[k].map, nullptr);
    EXPECT_LT(max_state_difference(one, batch[k]), 1e-3) << "scene " << k;
  }
}

TEST(DecoderGenerator, ThePipelineFindsItByName) {
  register_decoder_generator();
  pipeline::PipelineOptions o;
  o.generator = "decoder";
  o.generator_params["checkpoint"] = default_model_dir();
  const Request r = request(kFollow);
  const pipeline::CodesToScene out = pipeline::scene_from_codes(r.codes, o);
  EXPECT_EQ(out.generator, "decoder");
  EXPECT_EQ(out.agreement.rows, r.codes.num_vehicles());
  EXPECT_EQ(static_cast<int>(out.scene.agents.size()), r.codes.num_vehicles());
  EXPECT_GT(out.agreement.speed_samples, 0);
  o.generator_params["sample"] = "yes";
  try {
    (void)pipeline::scene_from_codes(r.codes, o);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("sample must be 0 or 1"), std::string::npos) << e.what();
  }
}

TEST(DecoderGenerator, AMissingModelIsAClearError) {
  DecoderGeneratorOptions o;
  o.checkpoint = test::make_temp_dir("nomodel") + "/absent";
  try {
    DecoderGenerator g(o, codes::CodeOptions{});
    FAIL() << "expected an error";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(o.checkpoint), std::string::npos) << m;
    EXPECT_NE(m.find("train-default-model.sh"), std::string::npos) << m;
  }
}

TEST(DecoderGenerator, AnotherCodeBookIsRefused) {
  codes::CodeOptions other;
  other.vehicle_distance_gap_m = 10.0;
  try {
    DecoderGenerator g(shipped(), other);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("vehicle_distance_gap_m"), std::string::npos) << e.what();
  }
}

TEST(DecoderGenerator, AnotherCheckpointSchemaIsRefused) {
  const std::string dir = test::make_temp_dir("schema") + "/model";
  fs::create_directories(dir);
  for (const char* f : {"model.pt", "config.yaml", "state.json"}) {
    fs::copy_file(fs::path(default_model_dir()) / f, fs::path(dir) / f);
  }
  std::ifstream in(fs::path(dir) / "state.json");
  std::stringstream ss;
  ss << in.rdbuf();
  std::string s = ss.str();
  const std::string from = "interacttraj-checkpoint-1";
  const size_t at = s.find(from);
  ASSERT_NE(at, std::string::npos);
  s.replace(at, from.size(), "interacttraj-checkpoint-9");
  std::ofstream(fs::path(dir) / "state.json") << s;
  DecoderGeneratorOptions o;
  o.checkpoint = dir;
  try {
    DecoderGenerator g(o, codes::CodeOptions{});
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("interacttraj-checkpoint-9"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace itraj::inference
