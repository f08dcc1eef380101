// Hand-built lane maps for the codes tests (ego frame: the ego at the origin heading +x).
#pragma once

#include <vector>

#include "interacttraj/scene/scene.h"
#include "test_util/scene_builder.h"

namespace itraj::test::codes_maps {

using scene::Lane;
using scene::Scene;
using scene::Vec2;

inline Lane& add_lane(Scene& s, int64_t id, std::vector<Vec2> pts, bool junction = false) {
  Lane l;
  l.id = id;
  l.type = scene::LaneType::kSurfaceStreet;
  l.centerline = std::move(pts);
  l.is_junction_internal = junction;
  s.map.lanes.push_back(std::move(l));
  return s.map.lanes.back();
}

inline Lane* find(Scene& s, int64_t id) {
  for (Lane& l : s.map.lanes) {
    if (l.id == id) return &l;
  }
  return nullptr;
}

inline void link(Scene& s, int64_t from, int64_t to) {
  find(s, from)->exit_lanes.push_back(to);
  find(s, to)->entry_lanes.push_back(from);
}

inline Scene ego_only() {
  SceneBuilder b(50, 0.1);
  b.straight_agent({0, 0}, 0, 10);
  Scene s = b.build();
  s.frame = scene::FrameKind::kEgoAtWindowStart;
  return s;
}

// A straight two-way road along x from -100 to 100: `same` eastbound lanes whose rightmost
// centreline is at y = y_right, then (after a 0 m median) `opp` westbound lanes further left.
// Ids: eastbound 1.., westbound 11... Neighbour links between adjacent eastbound lanes.
inline void two_way_road(Scene& s, int same, int opp, double y_right, bool neighbours = true) {
  for (int k = 0; k < same; ++k) {
    const double y = y_right + 3.5 * k;
    add_lane(s, 1 + k, {{-100, y}, {0, y}, {100, y}});
    if (neighbours && k > 0) {
      find(s, 1 + k)->right_neighbors.push_back(k);
      find(s, k)->left_neighbors.push_back(1 + k);
    }
  }
  for (int k = 0; k < opp; ++k) {
    const double y = y_right + 3.5 * (same + k);
    add_lane(s, 11 + k, {{100, y}, {0, y}, {-100, y}});
  }
}

// A four-way intersection centred at (cx, 5.25) on the road above (2 + 2 lanes, rightmost at
// y = 0, so the road's median is y = 5.25). The junction box is x in [cx - 11, cx + 11],
// y in [-5.75, 16.25]. The crossing road runs along y at x = cx with 3 northbound ("up", +y)
// lanes east of it at x = cx + 1.75, + 5.25, + 8.75 and 1 southbound ("down") lane at cx - 1.75.
// Approach lanes end at the box, exit lanes start there, and junction-internal lanes connect
// them straight through (linked when `links`).
inline Scene four_way(double cx, bool links = true, Scene s = ego_only()) {
  const double x0 = cx - 11, x1 = cx + 11, y0 = -5.75, y1 = 16.25;
  for (int k = 0; k < 2; ++k) {  // eastbound: approach 1,2; internal 101,102; exit 201,202
    const double y = 3.5 * k;
    add_lane(s, 1 + k, {{x0 - 100, y}, {x0, y}});
    add_lane(s, 101 + k, {{x0, y}, {x1, y}}, true);
    add_lane(s, 201 + k, {{x1, y}, {x1 + 100, y}});
    if (links) {
      link(s, 1 + k, 101 + k);
      link(s, 101 + k, 201 + k);
    }
  }
  find(s, 2)->right_neighbors.push_back(1);
  find(s, 1)->left_neighbors.push_back(2);
  for (int k = 0; k < 2; ++k) {  // westbound: approach 11,12; internal 111,112; exit 211,212
    const double y = 7.0 + 3.5 * k;
    add_lane(s, 11 + k, {{x1 + 100, y}, {x1, y}});
    add_lane(s, 111 + k, {{x1, y}, {x0, y}}, true);
    add_lane(s, 211 + k, {{x0, y}, {x0 - 100, y}});
    if (links) {
      link(s, 11 + k, 111 + k);
      link(s, 111 + k, 211 + k);
    }
  }
  for (int k = 0; k < 3; ++k) {  // northbound: 21.. from the south arm, 121.. internal, 221.. north arm
    const double x = cx + 1.75 + 3.5 * k;
    add_lane(s, 21 + k, {{x, y0 - 100}, {x, y0}});
    add_lane(s, 121 + k, {{x, y0}, {x, y1}}, true);
    add_lane(s, 221 + k, {{x, y1}, {x, y1 + 100}});
    if (links) {
      link(s, 21 + k, 121 + k);
      link(s, 121 + k, 221 + k);
    }
  }
  {  // southbound: 31 from the north arm, 131 internal, 231 south arm
    const double x = cx - 1.75;
    add_lane(s, 31, {{x, y1 + 100}, {x, y1}});
    add_lane(s, 131, {{x, y1}, {x, y0}}, true);
    add_lane(s, 231, {{x, y0}, {x, y0 - 100}});
    if (links) {
      link(s, 31, 131);
      link(s, 131, 231);
    }
  }
  return s;
}

}  // namespace itraj::test::codes_maps
