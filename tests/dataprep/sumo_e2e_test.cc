// End to end with the real SUMO binaries (skipped when `sumo` / `netgenerate` are not on PATH):
// a 2x2 signalised grid, 60 s of random traffic, converted and cut into windows.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include "interacttraj/geometry/polyline.h"
#include "interacttraj/sources/sumo_reader.h"
#include "interacttraj/dataprep/ego_selection.h"
#include "test_util/paths.h"

namespace itraj::sources {
namespace {

using dataprep::choose_windows;
using dataprep::cut_sumo_window;
using dataprep::EgoSelectionOptions;
using dataprep::make_sumo_windows;
using dataprep::WindowPick;

bool have(const char* tool) {
  return std::system((std::string("command -v ") + tool + " >/dev/null 2>&1").c_str()) == 0;
}

int sh(const std::string& dir, const std::string& cmd) {
  const std::string full =
      "cd '" + dir + "' && export SUMO_HOME=${SUMO_HOME:-/usr/share/sumo} && " + cmd + " >>log.txt 2>&1";
  return std::system(full.c_str());
}

class SumoEndToEnd : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (!have("sumo") || !have("netgenerate")) return;
    dir_ = new std::string(test::make_temp_dir("sumo-e2e"));
    const std::string& d = *dir_;
    std::ofstream(d + "/tls.add.xml")
        << "<additional><timedEvent type=\"SaveTLSStates\" source=\"A0\" dest=\"tls.xml\"/></additional>\n";
    ok_ = sh(d,
             "netgenerate --grid --grid.number=2 --grid.length=120 --grid.attach-length=80 "
             "--default.lanenumber=2 --default-junction-type=traffic_light --no-turnarounds "
             "--seed 7 -o net.xml") == 0 &&
          sh(d,
             "python3 $SUMO_HOME/tools/randomTrips.py -n net.xml -b 0 -e 50 -p 0.7 --seed 7 "
             "--fringe-factor 10 -o trips.xml -r routes.rou.xml") == 0 &&
          sh(d,
             "sumo -n net.xml -r routes.rou.xml -a tls.add.xml --step-length 0.1 --end 60 --seed 7 "
             "--lanechange.duration 2 --fcd-output fcd.xml.gz --fcd-output.max-leader-distance 50 "
             "--lanechange-output lc.xml --device.ssm.probability 1 --device.ssm.file ssm.xml "
             "--device.ssm.measures 'TTC DRAC PET' --no-step-log true --no-warnings true "
             "--fcd-output.attributes x,y,angle,type,speed,lane,leaderID") == 0 &&
          sh(d,
             "sumo -n net.xml -r routes.rou.xml --step-length 0.1 --end 20 --seed 7 "
             "--fcd-output plain.fcd.xml --fcd-output.attributes x,y,angle,type,speed,lane,pos "
             "--no-step-log true --no-warnings true") == 0;
  }
  void SetUp() override {
    if (dir_ == nullptr) GTEST_SKIP() << "sumo / netgenerate not on PATH: SUMO end-to-end test skipped";
    ASSERT_TRUE(ok_) << "a SUMO command failed; see " << *dir_ << "/log.txt";
  }
  static SumoInputs inputs() {
    SumoInputs in;
    in.net = *dir_ + "/net.xml";
    in.fcd = *dir_ + "/fcd.xml.gz";
    in.lanechanges = *dir_ + "/lc.xml";
    in.ssm = *dir_ + "/ssm.xml";
    in.vtypes = {*dir_ + "/routes.rou.xml"};
    return in;
  }
  static std::string* dir_;
  static bool ok_;
};
std::string* SumoEndToEnd::dir_ = nullptr;
bool SumoEndToEnd::ok_ = false;

TEST_F(SumoEndToEnd, ConvertsAndCutsWindows) {
  SumoReadStats st;
  const scene::Scene src = read_sumo(inputs(), {}, &st);
  scene::validate(src, "e2e");
  EXPECT_EQ(src.num_steps, 600);  // timesteps 0.0 .. 59.9
  EXPECT_GT(src.agents.size(), 10u);
  EXPECT_GT(st.vehicle_states, 1000);
  // A signalised grid with turns: some passages turn, some vehicles follow others.
  int turns = 0;
  for (const auto& p : src.labels.junction_passages) {
    turns += p.direction != scene::TurnDirection::kStraight;
    EXPECT_FALSE(p.roundabout);  // netgenerate's grid has no <roundabout>
  }
  EXPECT_GT(turns, 0);
  EXPECT_FALSE(src.labels.follows.empty());
  EXPECT_FALSE(src.signals.empty());

  EgoSelectionOptions eo;
  scene::WindowOptions wo;
  const auto picks = choose_windows(src, wo, eo);
  ASSERT_FALSE(picks.empty());
  int interactive = 0;
  for (const WindowPick& p : picks) {
    const scene::Scene w = cut_sumo_window(src, p, wo);
    scene::validate(w, "window");
    EXPECT_EQ(w.num_steps, 50);
    EXPECT_EQ(w.agents[0].id, src.agents[static_cast<size_t>(p.ego)].id);
    EXPECT_EQ(w.agents[0].states[0].x_m, 0.0);
    for (const auto& step : w.signals) EXPECT_LE(step.size(), src.signals[0].size());
    interactive += p.interactive;
  }
  EXPECT_GT(interactive, 0);

  // make_sumo_windows crops the map per ego for speed: the windows must be exactly those of
  // cut_sumo_window with the whole map, and the segment's map must come back unchanged.
  SumoSegment seg;
  seg.scene = src;
  seg.owned_steps = src.num_steps;
  std::vector<WindowPick> picks2;
  const auto ws = make_sumo_windows(seg, wo, eo, &picks2);
  ASSERT_EQ(picks2.size(), picks.size());
  ASSERT_EQ(ws.size(), picks.size());
  for (size_t i = 0; i < ws.size(); ++i) {
    EXPECT_EQ(picks2[i].start, picks[i].start);
    EXPECT_EQ(picks2[i].ego, picks[i].ego);
    EXPECT_TRUE(ws[i] == cut_sumo_window(src, picks[i], wo)) << "window " << i;
  }
  EXPECT_TRUE(seg.scene.map == src.map);
}

TEST_F(SumoEndToEnd, SignalProgramsMatchSumoTlsStates) {
  // The static-program evaluation equals SUMO's own per-step SaveTLSStates output for A0.
  SumoInputs in = inputs();
  const scene::Scene from_program = read_sumo(in);
  in.tls_states = *dir_ + "/tls.xml";
  const scene::Scene from_file = read_sumo(in);
  const SumoNet net = read_sumo_net(in.net);
  ASSERT_EQ(from_program.signals.size(), from_file.signals.size());
  int compared = 0;
  for (size_t t = 0; t < from_file.signals.size(); ++t) {
    ASSERT_EQ(from_program.signals[t].size(), from_file.signals[t].size());
    for (size_t k = 0; k < from_file.signals[t].size(); ++k) {
      if (net.signal_links[k].tls != "A0") continue;
      EXPECT_EQ(from_program.signals[t][k].state, from_file.signals[t][k].state) << "step " << t;
      ++compared;
    }
  }
  EXPECT_GT(compared, 1000);
}

TEST_F(SumoEndToEnd, CentreIsHalfALengthBehindSumosFrontBumper) {
  // SUMO's `pos` is the front bumper's distance along the lane; our box centre must project onto
  // the lane centreline at pos - length/2, with no lateral offset (no lane change in progress).
  SumoInputs in = inputs();
  in.fcd = *dir_ + "/plain.fcd.xml";
  in.lanechanges.clear();
  in.ssm.clear();
  const scene::Scene s = read_sumo(in);
  const SumoNet net = read_sumo_net(in.net);
  std::ifstream f(in.fcd);
  const std::regex id_re(R"re(<vehicle id="([^"]+)")re"), pos_re(R"re( pos="([^"]+)")re"),
      lane_re(R"re( lane="([^"]+)")re");
  const std::regex time_re(R"re(<timestep time="([^"]+)")re");
  std::string line;
  int step = -1, checked = 0;
  std::smatch m, mp, ml;
  while (std::getline(f, line)) {
    if (std::regex_search(line, m, time_re)) {
      ++step;
      continue;
    }
    if (!std::regex_search(line, m, id_re) || !std::regex_search(line, mp, pos_re) ||
        !std::regex_search(line, ml, lane_re)) {
      continue;
    }
    const std::string lane_name = ml[1];
    const double pos = std::stod(mp[1]);
    if (lane_name[0] == ':' || pos < 6.0) continue;  // straight lanes, the whole box on the lane
    int idx = -1;
    for (size_t i = 0; i < s.agents.size(); ++i) {
      if (s.agents[i].name == m[1]) idx = static_cast<int>(i);
    }
    ASSERT_GE(idx, 0);
    const scene::Agent& a = s.agents[static_cast<size_t>(idx)];
    const scene::AgentState& st = a.states[static_cast<size_t>(step)];
    ASSERT_TRUE(st.valid);
    const auto& lane = net.map.lanes[static_cast<size_t>(net.lane_id(lane_name))];
    const auto proj = geometry::project_onto(lane.centerline, st.position());
    ASSERT_TRUE(proj.has_value());
    EXPECT_NEAR(proj->arc_length_m, pos - a.length_m / 2, 0.05) << a.name << " step " << step;
    EXPECT_NEAR(proj->lateral_m, 0.0, 0.05) << a.name << " step " << step;
    ++checked;
  }
  EXPECT_GT(checked, 100);
}

}  // namespace
// The corpus roundabout (scripts/sumo/plain_networks.py, through netconvert, which keeps the
// <roundabout> element): every junction passage is at a ring node and flagged, and SUMO labels the
// entries and exits of the counter-clockwise ring 'r'.
TEST(SumoRoundaboutEndToEnd, PassagesAtRingNodesAreFlagged) {
  if (!have("sumo") || !have("netconvert")) GTEST_SKIP() << "sumo / netconvert not on PATH";
  const std::string d = test::make_temp_dir("sumo-roundabout");
  ASSERT_EQ(sh(d, "python3 '" + test::source_dir() +
                      "/scripts/sumo/plain_networks.py' roundabout 1 pre && "
                      "netconvert -n pre.nod.xml -e pre.edg.xml -o net.xml"),
            0)
      << d << "/log.txt";
  ASSERT_EQ(sh(d,
               "python3 $SUMO_HOME/tools/randomTrips.py -n net.xml -b 0 -e 40 -p 1.5 --seed 3 "
               "-o trips.xml -r routes.rou.xml"),
            0)
      << d << "/log.txt";
  ASSERT_EQ(sh(d,
               "sumo -n net.xml -r routes.rou.xml --step-length 0.1 --end 60 --seed 3 "
               "--fcd-output fcd.xml --fcd-output.attributes x,y,angle,type,speed,lane "
               "--no-step-log true --no-warnings true"),
            0)
      << d << "/log.txt";
  const SumoNet net = read_sumo_net(d + "/net.xml");
  EXPECT_EQ(net.roundabout_nodes, (std::set<std::string>{"R0", "R1", "R2", "R3"}));
  EXPECT_EQ(net.roundabout_edges, (std::set<std::string>{"ring0", "ring1", "ring2", "ring3"}));
  EXPECT_EQ(net.lane_on_roundabout[static_cast<size_t>(net.lane_id("ring0_0"))], 1);
  EXPECT_EQ(net.lane_on_roundabout[static_cast<size_t>(net.lane_id("O0R0_0"))], 0);  // an approach
  SumoInputs in;
  in.net = d + "/net.xml";
  in.fcd = d + "/fcd.xml";
  const scene::Scene src = read_sumo(in);
  int right = 0;
  for (const auto& p : src.labels.junction_passages) {
    EXPECT_TRUE(p.roundabout);
    right += p.direction == scene::TurnDirection::kRight;
  }
  EXPECT_GT(right, 0);
  EXPECT_FALSE(src.labels.junction_passages.empty());
}

}  // namespace itraj::sources
