// SUMO network reader on the hand-made tests/data/sumo/tiny.net.xml (its geometry is described
// in the file's comment) and on broken inputs.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <set>

#include "interacttraj/core/error.h"
#include "interacttraj/sources/sumo_net.h"
#include "test_util/paths.h"

namespace itraj::sources {
namespace {

std::string data(const std::string& name) { return test::source_dir() + "/tests/data/sumo/" + name; }

const scene::Lane& lane(const SumoNet& net, const std::string& name) {
  const int64_t id = net.lane_id(name);
  EXPECT_GE(id, 0) << name;
  return net.map.lanes.at(static_cast<size_t>(id));
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(SumoNet, LanesTypesAndFlags) {
  const SumoNet net = read_sumo_net(data("tiny.net.xml"));
  // 10 lanes in the file; BD_0 is a sidewalk (allow="pedestrian") and is not converted.
  EXPECT_EQ(net.map.lanes.size(), 9u);
  EXPECT_EQ(net.num_skipped_lanes, 1);
  EXPECT_EQ(net.lane_id("BD_0"), -1);
  EXPECT_EQ(net.lane_id("nope_0"), -2);
  for (size_t i = 0; i < net.map.lanes.size(); ++i) {
    EXPECT_EQ(net.map.lanes[i].id, static_cast<int64_t>(i));
    EXPECT_EQ(net.lane_names[i].empty(), false);
  }
  EXPECT_DOUBLE_EQ(net.net_offset.x, -10.0);
  EXPECT_DOUBLE_EQ(net.net_offset.y, 20.0);

  const scene::Lane& ab0 = lane(net, "AB_0");
  EXPECT_EQ(ab0.type, scene::LaneType::kSurfaceStreet);  // no edge type, 13.89 m/s < 22.2
  EXPECT_DOUBLE_EQ(ab0.speed_limit_mps, 13.89);
  ASSERT_EQ(ab0.centerline.size(), 2u);
  EXPECT_DOUBLE_EQ(ab0.centerline[1].x, 100.0);
  EXPECT_FALSE(ab0.is_junction_internal);
  EXPECT_FALSE(ab0.interpolating);
  EXPECT_EQ(lane(net, "BC_0").type, scene::LaneType::kFreeway);  // type="highway.motorway"

  const scene::Lane& turn = lane(net, ":B_0_0");
  EXPECT_TRUE(turn.is_junction_internal);
  EXPECT_TRUE(turn.interpolating);
  EXPECT_EQ(turn.type, scene::LaneType::kSurfaceStreet);  // inherited from AB_0
  EXPECT_EQ(net.lane_junction[static_cast<size_t>(turn.id)], "B");
  EXPECT_EQ(net.lane_dir[static_cast<size_t>(turn.id)], 'r');
  EXPECT_EQ(net.lane_dir[static_cast<size_t>(lane(net, ":B_1_1").id)], 's');
}

TEST(SumoNet, LaneGraphAndNeighbours) {
  const SumoNet net = read_sumo_net(data("tiny.net.xml"));
  const int64_t ab0 = net.lane_id("AB_0"), ab1 = net.lane_id("AB_1");
  const int64_t turn = net.lane_id(":B_0_0"), s0 = net.lane_id(":B_1_0"), s1 = net.lane_id(":B_1_1");
  const int64_t bc0 = net.lane_id("BC_0"), bd1 = net.lane_id("BD_1");
  // from-lane -> via lane -> to-lane, in connection order.
  EXPECT_EQ(lane(net, "AB_0").exit_lanes, (std::vector<int64_t>{turn, s0}));
  EXPECT_EQ(lane(net, "AB_1").exit_lanes, (std::vector<int64_t>{s1}));
  EXPECT_EQ(lane(net, ":B_0_0").entry_lanes, (std::vector<int64_t>{ab0}));
  EXPECT_EQ(lane(net, ":B_0_0").exit_lanes, (std::vector<int64_t>{bd1}));
  EXPECT_EQ(lane(net, "BD_1").entry_lanes, (std::vector<int64_t>{turn}));
  EXPECT_EQ(lane(net, "BC_0").entry_lanes, (std::vector<int64_t>{s0}));
  EXPECT_TRUE(lane(net, "BA_0").exit_lanes.empty());
  EXPECT_EQ(net.connection_dirs.at({ab0, bd1}), 'r');
  EXPECT_EQ(net.connection_dirs.at({ab0, bc0}), 's');
  // Right-hand traffic: index 1 is left of index 0.
  EXPECT_EQ(lane(net, "AB_0").left_neighbors, (std::vector<int64_t>{ab1}));
  EXPECT_TRUE(lane(net, "AB_0").right_neighbors.empty());
  EXPECT_EQ(lane(net, "AB_1").right_neighbors, (std::vector<int64_t>{ab0}));
  // BD_0 (sidewalk) is skipped, so BD_1 has no right neighbour.
  EXPECT_TRUE(lane(net, "BD_1").right_neighbors.empty());
}

TEST(SumoNet, RoadEdgesAndLinesFromLaneBoundaries) {
  const SumoNet net = read_sumo_net(data("tiny.net.xml"));
  // AB: right boundary of AB_0 at y = -4.8 - 3.2/2 = -6.4 (RoadEdge); its reverse BA exists, so
  // the left boundary of AB_1 (y = -1.6 + 1.6 = 0) is the centre line, written by AB only
  // (AB < BA); lane separator at y = -3.2. BA (westbound): right boundary at y = 1.6 + 1.6.
  auto has_edge_at_y = [&](double y, double x0, double x1) {
    for (const auto& e : net.map.road_edges) {
      if (e.polyline.size() == 2 && std::fabs(e.polyline[0].y - y) < 1e-9 && std::fabs(e.polyline[1].y - y) < 1e-9 &&
          std::fabs(e.polyline[0].x - x0) < 1e-9 && std::fabs(e.polyline[1].x - x1) < 1e-9) {
        return true;
      }
    }
    return false;
  };
  EXPECT_TRUE(has_edge_at_y(-6.4, 0, 100));
  EXPECT_TRUE(has_edge_at_y(3.2, 100, 0));
  int centre_lines = 0, separators_ab = 0;
  for (const auto& l : net.map.road_lines) {
    if (l.type == scene::RoadLineType::kSolidDoubleYellow) {
      ++centre_lines;
      EXPECT_NEAR(l.polyline[0].y, 0.0, 1e-9);
    }
    if (l.type == scene::RoadLineType::kBrokenSingleWhite && std::fabs(l.polyline[0].y + 3.2) < 1e-9 &&
        l.polyline[0].x == 0.0) {
      ++separators_ab;
    }
  }
  EXPECT_EQ(centre_lines, 1);
  EXPECT_EQ(separators_ab, 1);
  // Road edges: AB and BA one each (their left boundaries are the shared centre line), BC two,
  // BD two (the right one from BD_1, since the sidewalk BD_0 is not converted).
  EXPECT_EQ(net.map.road_edges.size(), 1u + 1u + 2u + 2u);
}

TEST(SumoNet, StaticSignalProgram) {
  const SumoNet net = read_sumo_net(data("tiny.net.xml"));
  ASSERT_EQ(net.signal_links.size(), 3u);
  EXPECT_EQ(net.signal_links[0].lane_id, net.lane_id(":B_0_0"));
  EXPECT_DOUBLE_EQ(net.signal_links[0].stop_point.x, 100.0);
  std::vector<scene::SignalLaneState> s;
  ASSERT_TRUE(signal_states_at(net, 5.0, &s));
  ASSERT_EQ(s.size(), 3u);
  EXPECT_EQ(s[0].state, scene::SignalState::kGo);
  ASSERT_TRUE(signal_states_at(net, 11.0, &s));  // phase 1 = [10, 13)
  EXPECT_EQ(s[2].state, scene::SignalState::kCaution);
  ASSERT_TRUE(signal_states_at(net, 13.0, &s));  // phase 2 starts exactly at 13
  EXPECT_EQ(s[1].state, scene::SignalState::kStop);
  ASSERT_TRUE(signal_states_at(net, 23.0, &s));  // cycle 23 s: back to phase 0
  EXPECT_EQ(s[1].state, scene::SignalState::kGo);
}

TEST(SumoNet, ProgramOffsetMatchesSumo) {
  // Observed with SUMO 1.15's SaveTLSStates on a netgenerate program 42/3/42/3 with offset 10:
  // phase 2 at t = 0, phase 3 from 7, phase 0 from 10, phase 1 from 52, phase 2 from 55.
  SumoTlsProgram p;
  p.type = "static";
  p.offset_s = 10;
  p.durations_s = {42, 3, 42, 3};
  p.states = {"a", "b", "c", "d"};
  EXPECT_EQ(p.state_at(0.0), "c");
  EXPECT_EQ(p.state_at(6.9), "c");
  EXPECT_EQ(p.state_at(7.0), "d");
  EXPECT_EQ(p.state_at(10.0), "a");
  EXPECT_EQ(p.state_at(51.9), "a");
  EXPECT_EQ(p.state_at(52.0), "b");
  EXPECT_EQ(p.state_at(55.0), "c");
}

// tiny.net.xml with a <roundabout> naming junction B and edge BD added before </net>.
std::string with_roundabout(const std::string& dir, const std::string& element) {
  std::ifstream in(data("tiny.net.xml"));
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  text.replace(text.rfind("</net>"), 6, "    " + element + "\n</net>");
  const std::string path = dir + "/roundabout.net.xml";
  std::ofstream(path) << text;
  return path;
}

TEST(SumoNet, RoundaboutMarksItsJunctionsAndRingLanes) {
  const std::string dir = test::make_temp_dir("sumo-net-roundabout");
  const SumoNet plain = read_sumo_net(data("tiny.net.xml"));
  EXPECT_TRUE(plain.roundabout_nodes.empty());
  EXPECT_EQ(plain.lane_on_roundabout, std::vector<uint8_t>(plain.map.lanes.size(), 0));

  const SumoNet net = read_sumo_net(with_roundabout(dir, "<roundabout nodes=\"B\" edges=\"BD\"/>"));
  EXPECT_EQ(net.roundabout_nodes, std::set<std::string>{"B"});
  EXPECT_EQ(net.roundabout_edges, std::set<std::string>{"BD"});
  auto on = [&](const char* lane) { return net.lane_on_roundabout.at(static_cast<size_t>(net.lane_id(lane))); };
  EXPECT_EQ(on(":B_0_0"), 1);  // internal lanes of junction B
  EXPECT_EQ(on(":B_1_1"), 1);
  EXPECT_EQ(on("BD_1"), 1);  // the ring edge (BD_0 is a sidewalk, not converted)
  EXPECT_EQ(on("AB_0"), 0);
  EXPECT_EQ(on("BC_1"), 0);

  // A roundabout naming a junction or an edge the net does not have.
  std::string e =
      error_of([&] { (void)read_sumo_net(with_roundabout(dir, "<roundabout nodes=\"B Q\" edges=\"BD\"/>")); });
  EXPECT_NE(e.find("roundabout.net.xml:"), std::string::npos) << e;
  EXPECT_NE(e.find("<roundabout nodes=...>: junction 'Q' is not in the net"), std::string::npos) << e;
  e = error_of([&] { (void)read_sumo_net(with_roundabout(dir, "<roundabout nodes=\"B\" edges=\"ring9\"/>")); });
  EXPECT_NE(e.find("<roundabout edges=...>: edge 'ring9' is not in the net"), std::string::npos) << e;
  e = error_of([&] { (void)read_sumo_net(with_roundabout(dir, "<roundabout nodes=\"B\"/>")); });
  EXPECT_NE(e.find("edges"), std::string::npos) << e;
}

TEST(SumoNet, Errors) {
  const std::string dir = test::make_temp_dir("sumo-net");
  // Missing file.
  EXPECT_NE(error_of([&] { (void)read_sumo_net(dir + "/absent.net.xml"); }).find("absent.net.xml: no such file"),
            std::string::npos);
  // Malformed XML: the expat message with file, line and column.
  {
    std::ofstream(dir + "/bad.net.xml") << "<net>\n  <edge id=\"x\">\n</net>\n";
    const std::string e = error_of([&] { (void)read_sumo_net(dir + "/bad.net.xml"); });
    EXPECT_NE(e.find("bad.net.xml:3:"), std::string::npos) << e;
    EXPECT_NE(e.find("malformed XML: mismatched tag"), std::string::npos) << e;
  }
  // Not a net.
  {
    std::ofstream(dir + "/routes.xml") << "<routes/>\n";
    const std::string e = error_of([&] { (void)read_sumo_net(dir + "/routes.xml"); });
    EXPECT_NE(e.find("root element is <routes>, expected <net>"), std::string::npos) << e;
  }
  // A connection naming an edge that does not exist.
  {
    std::ofstream(dir + "/conn.net.xml")
        << "<net>\n<edge id=\"a\" from=\"x\" to=\"y\"><lane id=\"a_0\" index=\"0\" speed=\"10\" "
           "shape=\"0,0 1,0\"/></edge>\n<connection from=\"a\" to=\"zz\" fromLane=\"0\" toLane=\"0\"/>\n</net>\n";
    const std::string e = error_of([&] { (void)read_sumo_net(dir + "/conn.net.xml"); });
    EXPECT_NE(e.find("conn.net.xml:3: <connection from=\"a\" to=\"zz\">: edge 'zz' is not in the net"),
              std::string::npos)
        << e;
  }
  // An unparsable shape.
  {
    std::ofstream(dir + "/shape.net.xml")
        << "<net>\n<edge id=\"a\"><lane id=\"a_0\" index=\"0\" speed=\"10\" shape=\"0,0 1;0\"/></edge>\n</net>\n";
    const std::string e = error_of([&] { (void)read_sumo_net(dir + "/shape.net.xml"); });
    EXPECT_NE(e.find("shape.net.xml:2:"), std::string::npos) << e;
    EXPECT_NE(e.find("found the point '1;0'"), std::string::npos) << e;
  }
}

}  // namespace
}  // namespace itraj::sources
