// Scene exports: the ScenarioNet-style JSON round-trips; FCD states the SUMO conventions.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "interacttraj/core/error.h"
#include "interacttraj/io/scene_export.h"
#include "test_util/scene_builder.h"

namespace itraj::io {
namespace {

scene::Scene sample_scene() {
  scene::Scene s = test::SceneBuilder(20, 0.1)
                       .straight_agent({0, 0}, 0.0, 10.0)
                       .straight_agent({12, 3.5}, 0.3, 5.0)
                       .invalidate(15, 20)
                       .straight_agent({-5, -2}, M_PI / 2, 1.0, scene::AgentType::kPedestrian, 0.5, 0.5)
                       .lane(1, {{-40, 0}, {40, 0}}, {2})
                       .lane(2, {{40, 0}, {60, 5}}, {}, {1})
                       .build();
  s.map.lanes[0].left_neighbors = {3};
  scene::RoadLine r;
  r.id = 7;
  r.type = scene::RoadLineType::kSolidDoubleYellow;
  r.polyline = {{-40, 1.75}, {40, 1.75}};
  s.map.road_lines.push_back(r);
  scene::Area a;
  a.id = 9;
  a.polygon = {{10, -3}, {14, -3}, {14, 3}, {10, 3}};
  s.map.areas.push_back(a);
  s.frame = scene::FrameKind::kEgoAtWindowStart;
  s.provenance.scenario_id = "export-test";
  return s;
}

TEST(ScenarioJson, RoundTripsTracksStatesAndMap) {
  const scene::Scene s = sample_scene();
  const std::string text = scene_to_scenario_json(s);
  const scene::Scene back = scene_from_scenario_json(text, "scene.json");
  ASSERT_EQ(back.agents.size(), s.agents.size());
  EXPECT_EQ(back.num_steps, 20);
  EXPECT_EQ(back.frame, scene::FrameKind::kEgoAtWindowStart);
  EXPECT_EQ(back.provenance.scenario_id, "export-test");
  for (size_t a = 0; a < s.agents.size(); ++a) {
    EXPECT_EQ(back.agents[a].type, s.agents[a].type);
    EXPECT_DOUBLE_EQ(back.agents[a].length_m, s.agents[a].length_m);
    for (int t = 0; t < 20; ++t) {
      const auto& x = s.agents[a].states[t];
      const auto& y = back.agents[a].states[t];
      ASSERT_EQ(x.valid, y.valid) << a << " " << t;
      if (!x.valid) continue;
      EXPECT_DOUBLE_EQ(x.x_m, y.x_m);
      EXPECT_DOUBLE_EQ(x.heading_rad, y.heading_rad);
      EXPECT_DOUBLE_EQ(x.vy_mps, y.vy_mps);
    }
  }
  ASSERT_EQ(back.map.lanes.size(), 2u);
  EXPECT_EQ(back.map.lanes[0].exit_lanes, std::vector<int64_t>{2});
  EXPECT_EQ(back.map.lanes[1].entry_lanes, std::vector<int64_t>{1});
  EXPECT_EQ(back.map.lanes[0].left_neighbors, std::vector<int64_t>{3});
  EXPECT_NEAR(back.map.lanes[0].speed_limit_mps, 13.9, 1e-9);
  ASSERT_EQ(back.map.road_lines.size(), 1u);
  EXPECT_EQ(back.map.road_lines[0].type, scene::RoadLineType::kSolidDoubleYellow);
  ASSERT_EQ(back.map.areas.size(), 1u);
  EXPECT_EQ(back.map.areas[0].polygon.size(), 4u);
  // ScenarioNet's field names.
  const auto j = nlohmann::json::parse(text);
  EXPECT_EQ(j["tracks"]["1"]["type"], "VEHICLE");
  EXPECT_EQ(j["tracks"]["2"]["type"], "PEDESTRIAN");
  EXPECT_EQ(j["tracks"]["1"]["state"]["position"].size(), 20u);
  EXPECT_EQ(j["tracks"]["1"]["state"]["position"][0].size(), 3u);
  EXPECT_EQ(j["metadata"]["sdc_id"], "0");
  EXPECT_EQ(j["map_features"]["lane_1"]["type"], "LANE_SURFACE_STREET");
  EXPECT_EQ(j["map_features"]["line_7"]["type"], "ROAD_LINE_SOLID_DOUBLE_YELLOW");
  EXPECT_EQ(j["metadata"]["ts"].size(), 20u);
}

TEST(ScenarioJson, BadInputNamesTheField) {
  try {
    (void)scene_from_scenario_json("{\"length\": 5, \"metadata\": {}}", "x.json");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("x.json metadata: field 'dt_s' is missing"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)scene_from_scenario_json("not json", "y.json"), Error);
}

TEST(Fcd, FrontBumperAndClockwiseFromNorth) {
  const std::string xml = scene_to_fcd_xml(sample_scene());
  // Ego at (0, 0) heading east, 4.5 m long: front bumper x = 2.25, angle 90.
  EXPECT_NE(xml.find("<vehicle id=\"veh0\" x=\"2.25\" y=\"0.00\" angle=\"90.00\""), std::string::npos)
      << xml.substr(0, 600);
  EXPECT_NE(xml.find("<timestep time=\"1.90\">"), std::string::npos);
  EXPECT_EQ(xml.find("veh2"), std::string::npos) << "pedestrians are not vehicles in FCD";
  EXPECT_NE(xml.find("</fcd-export>"), std::string::npos);
}

}  // namespace
}  // namespace itraj::io
