// The procedural builder: Psi(build_map(code)) == code over the whole grid of valid codes, the
// valid set itself, and the geometry the pipeline relies on.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <set>
#include <string>

#include "interacttraj/codes/extractor.h"
#include "interacttraj/core/error.h"
#include "interacttraj/geometry/polyline.h"
#include "interacttraj/mapgen/builder.h"
#include "interacttraj/scene/scene.h"

namespace itraj::mapgen {
namespace {

using codes::CodeOptions;
using codes::MapCode;

MapCode code(int same, int opp, int up, int down, int dist, int ego) {
  return MapCode::from_array({same, opp, up, down, dist, ego});
}

std::string str(const MapCode& c) {
  const auto a = c.to_array();
  return format("[%d, %d, %d, %d, %d, %d]", a[0], a[1], a[2], a[3], a[4], a[5]);
}

MapCode psi(const scene::Map& m, const CodeOptions& o, codes::MapAnalysis* an = nullptr) {
  return codes::extract_map_code(map_scene(m), o, an);
}

// Every code of the grid the issue asks for: same 1..4, opposite / up / down 0..4, every distance
// bin and -1, every ego lane 1..same, restricted to the valid set (docs/maps.md): -1 goes with
// up = down = 0 and a bin with up + down >= 1. Returns how many codes were checked.
int check_grid(const CodeOptions& o, const BuildOptions& b, int max_perp = 4) {
  int checked = 0, failures = 0;
  for (int same = 1; same <= 4; ++same) {
    for (int opp = 0; opp <= 4; ++opp) {
      for (int up = 0; up <= max_perp; ++up) {
        for (int down = 0; down <= max_perp; ++down) {
          for (int dist = -1; dist <= o.max_intersection_distance_bin(); ++dist) {
            if ((dist < 0) != (up + down == 0)) continue;
            for (int ego = 1; ego <= same; ++ego) {
              const MapCode want = code(same, opp, up, down, dist, ego);
              const std::string why = why_not_buildable(want, o, b);
              if (!why.empty()) {
                // The only exclusion inside this grid: a tee-end too deep for bin 0.
                EXPECT_TRUE(b.junction == JunctionShape::kTeeEnd && dist == 0) << str(want) << ": " << why;
                continue;
              }
              const MapCode got = psi(build_map(want, o, b), o);
              ++checked;
              if (got != want && ++failures <= 20) {
                ADD_FAILURE() << to_string(b.junction) << " " << str(want) << " -> Psi " << str(got);
              }
            }
          }
        }
      }
    }
  }
  EXPECT_EQ(failures, 0);
  return checked;
}

TEST(MapBuilder, PsiOfTheBuiltMapIsTheCodeOverTheWholeGridFourWay) {
  // 50 codes without an intersection (same 1..4 with 10 (same, ego) pairs x 5 opposite counts)
  // + 24 (up, down) pairs x 4 bins x 5 x 10 = 4800 with one.
  EXPECT_EQ(check_grid(CodeOptions{}, BuildOptions{}), 4850);
}

TEST(MapBuilder, PsiOfTheBuiltMapIsTheCodeForEveryThreeWayShape) {
  for (JunctionShape j : {JunctionShape::kTeeLeft, JunctionShape::kTeeRight, JunctionShape::kTeeEnd}) {
    BuildOptions b;
    b.junction = j;
    // The same 4850 codes; tee-end cannot put a junction deeper than 26 m into bin 0 (its entry
    // stays 2 m ahead, so its centre is >= 2 + depth / 2 >= 15 m). Depth = 4 m margin + 3.5 m per
    // down lane + the outermost up lane's centre (3.5 (up - 0.5) m): >= 26 m for up + down >= 7,
    // i.e. (3, 4), (4, 3), (4, 4): 3 pairs x bin 0 x 5 opposite counts x 10 = 150 codes.
    EXPECT_EQ(check_grid(CodeOptions{}, b), j == JunctionShape::kTeeEnd ? 4700 : 4850) << to_string(j);
  }
}

TEST(MapBuilder, OtherBinWidthsAndLaneWidths) {
  // 10 m bins over 60 m: bins 0..5; 20 m bins: 0..2. A 3.0 m lane width.
  CodeOptions o10;
  o10.intersection_distance_gap_m = 10.0;
  CodeOptions o20;
  o20.intersection_distance_gap_m = 20.0;
  CodeOptions narrow;
  narrow.lane_width_m = 3.0;
  for (const CodeOptions& o : {o10, o20, narrow}) {
    for (int dist = -1; dist <= o.max_intersection_distance_bin(); ++dist) {
      const int up = dist < 0 ? 0 : 2, down = dist < 0 ? 0 : 1;
      const MapCode want = code(3, 2, up, down, dist, 2);
      EXPECT_EQ(psi(build_map(want, o), o), want) << str(want) << " gap " << o.intersection_distance_gap_m;
    }
  }
}

TEST(MapBuilder, TeeEndTooDeepForBinZeroIsRejectedWithTheReason) {
  // tee-end with 4 up + 4 down lanes: connectors span x from the box's west edge (4 * 3.5 + 4 =
  // 18 m west of the crossing road's centre) to the outermost up lane (3.5 * 3.5 = 12.25 m east):
  // 30.25 m deep, so with its entry >= 2 m ahead its centre is >= 17.1 m: not in bin 0 = [0, 15).
  BuildOptions b;
  b.junction = JunctionShape::kTeeEnd;
  const MapCode deep = code(2, 2, 4, 4, 0, 1);
  EXPECT_NE(why_not_buildable(deep, CodeOptions{}, b).find("tee-end"), std::string::npos);
  try {
    (void)build_map(deep, CodeOptions{}, b);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("[2, 2, 4, 4, 0, 1]"), std::string::npos) << e.what();
  }
  // One lane each way: 1 * 3.5 + 4 west, 0.5 * 3.5 east = 9.25 m deep; the centre goes to the
  // bin's centre 7.5 m (entry at 7.5 - 4.625 = 2.875 m >= 2 m).
  const MapCode shallow = code(2, 2, 1, 1, 0, 1);
  EXPECT_EQ(psi(build_map(shallow, CodeOptions{}, b), CodeOptions{}), shallow);
}

TEST(MapBuilder, InvalidCodesAreRejected) {
  const CodeOptions o;
  EXPECT_NE(why_not_buildable(code(0, 1, 0, 0, -1, 1), o), "");   // no ego lane
  EXPECT_NE(why_not_buildable(code(2, 1, 0, 0, -1, 3), o), "");   // ego lane 3 of 2
  EXPECT_NE(why_not_buildable(code(2, 1, 1, 0, -1, 1), o), "");   // crossing lanes without intersection
  EXPECT_NE(why_not_buildable(code(2, 1, 0, 0, 1, 1), o), "");    // intersection without crossing lanes
  EXPECT_NE(why_not_buildable(code(2, 1, 1, 1, 4, 1), o), "");    // bin 4 > max bin 3
  EXPECT_NE(why_not_buildable(code(11, 0, 0, 0, -1, 1), o), "");  // > max_lane_count 10
  // 10 + 2 lanes with the ego rightmost: the leftmost opposite lane is 11 * 3.5 = 38.5 m left
  // (inside 40 m); 10 + 3: 42 m, beyond Psi's cross-section.
  EXPECT_EQ(why_not_buildable(code(10, 2, 0, 0, -1, 1), o), "");
  EXPECT_NE(why_not_buildable(code(10, 3, 0, 0, -1, 1), o), "");
  EXPECT_EQ(psi(build_map(code(10, 2, 0, 0, -1, 1), o), o), code(10, 2, 0, 0, -1, 1));
  EXPECT_THROW((void)build_map(code(2, 1, 0, 0, 1, 1), o), Error);
  // An explicit distance must fall into the requested bin.
  BuildOptions b;
  b.intersection_distance_m = 20.0;  // bin 1
  EXPECT_EQ(why_not_buildable(code(2, 1, 1, 1, 1, 1), o, b), "");
  EXPECT_NE(why_not_buildable(code(2, 1, 1, 1, 2, 1), o, b), "");
}

TEST(MapBuilder, StraightRoadGeometry) {
  // [3, 2, 0, 0, -1, 2]: eastbound lanes at y = -3.5, 0 (ego), 3.5; the median at 5.25; westbound
  // lanes 401 (rightmost, outer) at 10.5 and 402 at 7.0. Kerbs at -5.25 and 12.25.
  const BuiltMap b = build_map_detailed(code(3, 2, 0, 0, -1, 2), CodeOptions{});
  EXPECT_EQ(b.ego_lane_id, 102);
  EXPECT_EQ(b.same_direction_lane_ids, (std::vector<int64_t>{101, 102, 103}));
  ASSERT_EQ(b.map.lanes.size(), 5u);
  std::set<double> ys;
  for (const auto& l : b.map.lanes) {
    ys.insert(l.centerline.front().y);
    EXPECT_EQ(l.centerline.front().y, l.centerline.back().y);
    EXPECT_DOUBLE_EQ(l.speed_limit_mps, 13.4);
    if (l.id == 401) EXPECT_DOUBLE_EQ(l.centerline.front().y, 10.5);
    if (l.id == 102) {
      EXPECT_DOUBLE_EQ(l.centerline.front().x, -80);
      EXPECT_DOUBLE_EQ(l.centerline.back().x, 120);
      EXPECT_EQ(l.left_neighbors, (std::vector<int64_t>{103}));
      EXPECT_EQ(l.right_neighbors, (std::vector<int64_t>{101}));
    }
  }
  EXPECT_EQ(ys, (std::set<double>{-3.5, 0.0, 3.5, 7.0, 10.5}));
  // Lines: 2 white between the eastbound lanes, 1 double yellow, 1 white between westbound.
  int white = 0, yellow = 0;
  for (const auto& l : b.map.road_lines) {
    if (l.type == scene::RoadLineType::kBrokenSingleWhite) ++white;
    if (l.type == scene::RoadLineType::kSolidDoubleYellow) {
      ++yellow;
      EXPECT_DOUBLE_EQ(l.polyline.front().y, 5.25);
    }
  }
  EXPECT_EQ(white, 3);
  EXPECT_EQ(yellow, 1);
  ASSERT_EQ(b.map.road_edges.size(), 2u);
  EXPECT_DOUBLE_EQ(b.map.road_edges[0].polyline.front().y, -5.25);
  EXPECT_DOUBLE_EQ(b.map.road_edges[1].polyline.front().y, 12.25);
  EXPECT_FALSE(b.has_intersection);
}

TEST(MapBuilder, FourWayGeometryAndLaneGraph) {
  // [2, 1, 1, 1, 2, 1]: bin 2 = [30, 45) -> centre 37.5 m. Crossing road 2 lanes: kerbs 3.5 m
  // either side of its centre line, margin 4 m -> the box spans 37.5 -+ 7.5 m: entry at x = 30.
  const CodeOptions o;
  const BuiltMap b = build_map_detailed(code(2, 1, 1, 1, 2, 1), o);
  ASSERT_TRUE(b.has_intersection);
  EXPECT_NEAR(b.intersection_center.x, 37.5, 1e-9);
  EXPECT_NEAR(b.junction_entry_x_m, 30.0, 1e-9);
  codes::MapAnalysis an;
  EXPECT_EQ(psi(b.map, o, &an), code(2, 1, 1, 1, 2, 1));
  EXPECT_NEAR(an.intersection_center.x, 37.5, 1e-9);
  EXPECT_EQ(an.ego_lane_id, 101);
  int connectors = 0, turns = 0;
  const scene::Lane* approach = nullptr;
  for (const auto& l : b.map.lanes) {
    if (l.id == 101) approach = &l;
    if (!l.is_junction_internal) continue;
    ++connectors;
    EXPECT_TRUE(l.interpolating);
    ASSERT_EQ(l.entry_lanes.size(), 1u);
    ASSERT_EQ(l.exit_lanes.size(), 1u);
    if (l.speed_limit_mps < 13.4) ++turns;
  }
  // Straight: 2 + 1 + 1 + 1 = 5. Turns (star rule, docs/maps.md): ego left to up (2 lanes -> 1:
  // 2), ego right to down (2), opposite left (1 -> 1: 1), opposite right (1), up left to
  // opposite-out (1), up right to ego-out (1 -> 2: 2), down left to ego-out (2), down right (1).
  EXPECT_EQ(connectors, 5 + 12);
  EXPECT_EQ(turns, 12);
  ASSERT_NE(approach, nullptr);
  EXPECT_EQ(approach->exit_lanes.size(), 3u);  // straight, left, right
  EXPECT_EQ(b.map.areas.size(), 4u);           // a crosswalk per arm
  // Turning connectors end heading along their exit lane: the ego's right turn ends heading -y.
  for (const auto& l : b.map.lanes) {
    if (l.is_junction_internal && l.entry_lanes[0] == 101 && l.exit_lanes[0] == 801) {
      const auto& c = l.centerline;
      const auto end = geometry::interpolate_at(c, geometry::polyline_length(c));
      EXPECT_NEAR(end.heading_rad, -geometry::kPi / 2, 0.1);
    }
  }
}

TEST(MapBuilder, EgoInsideAFourWayAtBinZero) {
  // [2, 2, 4, 4, 0, 2]: 8 crossing lanes (28 m) + 2 * 4 m margins: the box spans 7.5 -+ 18 m, so
  // the ego (x = 0) is on the straight connector of its lane; Psi takes the section on the
  // approach lane and reports its own junction at bin 0.
  const CodeOptions o;
  const BuiltMap b = build_map_detailed(code(2, 2, 4, 4, 0, 2), o);
  EXPECT_NEAR(b.junction_entry_x_m, -10.5, 1e-9);
  codes::MapAnalysis an;
  EXPECT_EQ(psi(b.map, o, &an), code(2, 2, 4, 4, 0, 2));
  EXPECT_TRUE(an.ego_in_junction);
  EXPECT_EQ(an.ego_lane_id, b.ego_lane_id);
  EXPECT_EQ(an.reference_lane_id, 102);
}

TEST(MapBuilder, Deterministic) {
  const MapCode c = code(3, 2, 2, 1, 1, 2);
  EXPECT_TRUE(build_map(c, CodeOptions{}) == build_map(c, CodeOptions{}));
}

TEST(MapBuilder, ShapeNames) {
  EXPECT_EQ(junction_shape_from_string("tee-end"), JunctionShape::kTeeEnd);
  EXPECT_STREQ(to_string(JunctionShape::kFourWay), "four-way");
  EXPECT_THROW((void)junction_shape_from_string("roundabout"), Error);
}

}  // namespace
}  // namespace itraj::mapgen
