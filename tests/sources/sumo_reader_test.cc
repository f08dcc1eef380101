// SUMO FCD + label conversion on the hand-made files of tests/data/sumo (their contents are
// described in each file's comment), and the reader's errors.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <iterator>

#include "interacttraj/core/error.h"
#include "interacttraj/sources/sumo_reader.h"
#include "test_util/paths.h"

namespace itraj::sources {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::string data(const std::string& name) { return test::source_dir() + "/tests/data/sumo/" + name; }

SumoInputs tiny_inputs() {
  SumoInputs in;
  in.net = data("tiny.net.xml");
  in.fcd = data("tiny.fcd.xml");
  in.lanechanges = data("tiny.lc.xml");
  in.ssm = data("tiny.ssm.xml");
  in.vtypes = {data("tiny.rou.xml")};
  return in;
}

SumoReadOptions short_follows() {
  SumoReadOptions o;
  o.follow_min_steps = 3;  // the file has only 6 steps
  o.run_id = "tiny";
  return o;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

int agent_named(const scene::Scene& s, const std::string& name) {
  for (size_t i = 0; i < s.agents.size(); ++i) {
    if (s.agents[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

TEST(SumoReader, AgentsInFirstAppearanceOrder) {
  SumoReadStats st;
  const scene::Scene s = read_sumo(tiny_inputs(), short_follows(), &st);
  scene::validate(s, "tiny");
  EXPECT_EQ(s.num_steps, 6);
  EXPECT_DOUBLE_EQ(s.dt_s, 0.1);
  ASSERT_EQ(s.timestamps_s.size(), 6u);
  EXPECT_NEAR(s.timestamps_s[5], 0.5, 1e-12);
  ASSERT_EQ(s.agents.size(), 5u);
  const char* names[] = {"car0", "car1", "turner", "ped0", "lorry"};
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(s.agents[static_cast<size_t>(i)].name, names[i]);
    EXPECT_EQ(s.agents[static_cast<size_t>(i)].id, i);
  }
  EXPECT_EQ(s.frame, scene::FrameKind::kSource);
  EXPECT_EQ(s.provenance.source, "sumo");
  EXPECT_EQ(s.provenance.scenario_id, "tiny");
  EXPECT_EQ(st.timesteps, 6);
  EXPECT_EQ(st.vehicle_states, 20);  // 3 + 4 + 4 + 3 + 3 + 3
  EXPECT_EQ(st.person_states, 1);
  EXPECT_EQ(st.unknown_types, 0);
  EXPECT_EQ(s.map.lanes.size(), 9u);
}

TEST(SumoReader, BoxCentreFromFrontBumperAndHeading) {
  const scene::Scene s = read_sumo(tiny_inputs(), short_follows());
  // car0 (vType car: 4.0 x 2.0) at t = 0: front (50, -4.8), angle 90 (east) -> h = 0,
  // centre = front - 2 * (1, 0) = (48, -4.8), v = 10 * (1, 0).
  const scene::Agent& car0 = s.agents[0];
  EXPECT_DOUBLE_EQ(car0.length_m, 4.0);
  EXPECT_DOUBLE_EQ(car0.width_m, 2.0);
  EXPECT_EQ(car0.type, scene::AgentType::kVehicle);
  EXPECT_NEAR(car0.states[0].x_m, 48.0, 1e-12);
  EXPECT_NEAR(car0.states[0].y_m, -4.8, 1e-12);
  EXPECT_NEAR(car0.states[0].heading_rad, 0.0, 1e-12);
  EXPECT_NEAR(car0.states[0].vx_mps, 10.0, 1e-12);
  EXPECT_NEAR(car0.states[0].vy_mps, 0.0, 1e-12);
  // turner at step 2: front (101, -6), angle 135 -> h = (90 - 135) deg = -pi/4,
  // centre = (101 - 2 cos(-pi/4), -6 - 2 sin(-pi/4)) = (101 - sqrt2, -6 + sqrt2), v = 5 (cos, sin).
  const scene::AgentState& t2 = s.agents[2].states[2];
  EXPECT_NEAR(t2.heading_rad, -kPi / 4, 1e-12);
  EXPECT_NEAR(t2.x_m, 101.0 - std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(t2.y_m, -6.0 + std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(t2.vx_mps, 5.0 / std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(t2.vy_mps, -5.0 / std::sqrt(2.0), 1e-9);
  // lorry: vType lorry (in a vTypeDistribution) with vClass truck and no size -> 7.1 x 2.4;
  // angle 315 -> h = -225 deg, wrapped to +135 deg; centre = front - 3.55 (cos, sin)(135 deg).
  const scene::Agent& lorry = s.agents[4];
  EXPECT_DOUBLE_EQ(lorry.length_m, 7.1);
  EXPECT_DOUBLE_EQ(lorry.width_m, 2.4);
  EXPECT_FALSE(lorry.states[0].valid);
  ASSERT_TRUE(lorry.states[1].valid);
  EXPECT_FALSE(lorry.states[3].valid);
  EXPECT_NEAR(lorry.states[1].heading_rad, 3 * kPi / 4, 1e-12);
  EXPECT_NEAR(lorry.states[1].x_m, 150.0 + 3.55 / std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(lorry.states[1].y_m, -1.6 - 3.55 / std::sqrt(2.0), 1e-9);
  // ped0 (<person>, DEFAULT_PEDTYPE 0.215 x 0.478): angle 180 (south) -> h = -pi/2,
  // centre = (120, -8 + 0.1075).
  const scene::Agent& ped = s.agents[3];
  EXPECT_EQ(ped.type, scene::AgentType::kPedestrian);
  EXPECT_DOUBLE_EQ(ped.length_m, 0.215);
  EXPECT_NEAR(ped.states[0].heading_rad, -kPi / 2, 1e-12);
  EXPECT_NEAR(ped.states[0].y_m, -8.0 + 0.1075, 1e-12);
  EXPECT_FALSE(ped.states[1].valid);
}

TEST(SumoReader, DefaultSizesWithoutVTypes) {
  SumoInputs in = tiny_inputs();
  in.vtypes.clear();
  SumoReadStats st;
  const scene::Scene s = read_sumo(in, short_follows(), &st);
  // "car" and "lorry" are defined nowhere: passenger defaults 5.0 x 1.8, counted as unknown.
  EXPECT_DOUBLE_EQ(s.agents[0].length_m, 5.0);
  EXPECT_DOUBLE_EQ(s.agents[0].width_m, 1.8);
  EXPECT_DOUBLE_EQ(s.agents[4].length_m, 5.0);
  EXPECT_EQ(st.unknown_types, 4);  // car0, car1, turner, lorry (ped0 is DEFAULT_PEDTYPE)
  EXPECT_NEAR(s.agents[0].states[0].x_m, 50.0 - 2.5, 1e-12);
}

TEST(SumoReader, LaneChangeLabel) {
  const scene::Scene s = read_sumo(tiny_inputs(), short_follows());
  ASSERT_EQ(s.labels.lane_changes.size(), 1u);
  const auto& lc = s.labels.lane_changes[0];
  EXPECT_EQ(lc.agent, agent_named(s, "car1"));
  EXPECT_EQ(lc.step, 3);                                       // time 0.30
  EXPECT_EQ(lc.direction, scene::LaneChangeDirection::kLeft);  // dir="1"
  EXPECT_EQ(lc.reason, "speedGain");
}

TEST(SumoReader, TurningVehicleJunctionPassage) {
  const scene::Scene s = read_sumo(tiny_inputs(), short_follows());
  // turner is on :B_0_0 (via of the connection AB_0 -> BD_1, dir="r") at steps 2, 3, 4.
  ASSERT_EQ(s.labels.junction_passages.size(), 1u);
  const auto& p = s.labels.junction_passages[0];
  EXPECT_EQ(p.agent, agent_named(s, "turner"));
  EXPECT_EQ(p.enter_step, 2);
  EXPECT_EQ(p.exit_step, 4);
  EXPECT_EQ(p.direction, scene::TurnDirection::kRight);
}

TEST(SumoReader, PassageAtARoundaboutNodeIsFlagged) {
  // The same run on tiny.net.xml with junction B declared a roundabout node.
  const std::string dir = test::make_temp_dir("sumo-reader-roundabout");
  std::ifstream in(data("tiny.net.xml"));
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  text.replace(text.rfind("</net>"), 6, "<roundabout nodes=\"B\" edges=\"BD\"/>\n</net>");
  std::ofstream(dir + "/net.xml") << text;
  SumoInputs inputs = tiny_inputs();
  inputs.net = dir + "/net.xml";
  const scene::Scene s = read_sumo(inputs, short_follows());
  ASSERT_EQ(s.labels.junction_passages.size(), 1u);
  EXPECT_TRUE(s.labels.junction_passages[0].roundabout);
  EXPECT_EQ(s.labels.junction_passages[0].direction, scene::TurnDirection::kRight);
  EXPECT_FALSE(read_sumo(tiny_inputs(), short_follows()).labels.junction_passages[0].roundabout);
}

TEST(SumoReader, FollowLabelBridgesShortGaps) {
  // car1's leaderID is car0 at steps 0, 1, 3, 4, 5 (empty at 2).
  const scene::Scene s = read_sumo(tiny_inputs(), short_follows());
  ASSERT_EQ(s.labels.follows.size(), 1u);
  EXPECT_EQ(s.labels.follows[0].follower, 1);
  EXPECT_EQ(s.labels.follows[0].leader, 0);
  EXPECT_EQ(s.labels.follows[0].start_step, 0);  // the 1-step gap is bridged (max gap 5)
  EXPECT_EQ(s.labels.follows[0].end_step, 5);
  // Without bridging: runs [0, 1] (2 steps, shorter than 3: dropped) and [3, 5] (kept).
  SumoReadOptions o = short_follows();
  o.follow_max_gap_steps = 0;
  const scene::Scene s2 = read_sumo(tiny_inputs(), o);
  ASSERT_EQ(s2.labels.follows.size(), 1u);
  EXPECT_EQ(s2.labels.follows[0].start_step, 3);
  EXPECT_EQ(s2.labels.follows[0].end_step, 5);
}

TEST(SumoReader, SsmConflicts) {
  SumoReadStats st;
  const scene::Scene s = read_sumo(tiny_inputs(), short_follows(), &st);
  // Three <conflict>s; the second mirrors the first (both vehicles report it).
  EXPECT_EQ(st.conflicts_duplicate, 1);
  ASSERT_EQ(s.labels.conflicts.size(), 2u);
  // Sorted by time: car1 behind car0 (no TTC, maxDRAC type 2 = FOLLOWING_FOLLOWER: the foe
  // leads; step = begin 0.1 since neither TTC nor PET has a time).
  const auto& f = s.labels.conflicts[0];
  EXPECT_EQ(f.agent_a, 1);
  EXPECT_EQ(f.agent_b, 0);
  EXPECT_EQ(f.type, scene::ConflictType::kFollowing);
  EXPECT_EQ(f.first_agent, 0);
  EXPECT_EQ(f.step, 1);
  EXPECT_DOUBLE_EQ(f.min_ttc_s, -1.0);
  EXPECT_DOUBLE_EQ(f.pet_s, -1.0);
  // turner vs car1: minTTC type 10 = CROSSING_LEADER, so the ego (turner) passes first.
  const auto& c = s.labels.conflicts[1];
  EXPECT_EQ(c.agent_a, 2);
  EXPECT_EQ(c.agent_b, 1);
  EXPECT_EQ(c.type, scene::ConflictType::kCrossing);
  EXPECT_EQ(c.first_agent, 2);
  EXPECT_EQ(c.step, 2);
  EXPECT_DOUBLE_EQ(c.min_ttc_s, 1.5);
  EXPECT_DOUBLE_EQ(c.pet_s, 0.8);
}

TEST(SumoReader, StaticSignalsPerStep) {
  const scene::Scene s = read_sumo(tiny_inputs(), short_follows());
  ASSERT_EQ(s.signals.size(), 6u);
  ASSERT_EQ(s.signals[0].size(), 3u);
  EXPECT_EQ(s.signals[5][1].state, scene::SignalState::kGo);
  SumoReadOptions o = short_follows();
  o.signals = false;
  EXPECT_TRUE(read_sumo(tiny_inputs(), o).signals.empty());
}

TEST(SumoReader, SegmentsCoverTheRunWithOverlap) {
  const scene::Scene whole = read_sumo(tiny_inputs(), short_follows());
  const SumoNet net = read_sumo_net(data("tiny.net.xml"));
  SumoReadOptions o = short_follows();
  o.segment_s = 0.2;  // 2 steps
  o.overlap_s = 0.1;  // + 1
  std::vector<SumoSegment> segs;
  read_sumo_segments(net, tiny_inputs(), o, [&](SumoSegment&& s) { segs.push_back(std::move(s)); });
  // Segments [0, 3), [2, 5), [4, 6): starts 0, 2, 4; the last owns all its steps.
  ASSERT_EQ(segs.size(), 3u);
  const int starts[] = {0, 2, 4}, lengths[] = {3, 3, 2}, owned[] = {2, 2, 2};
  for (size_t k = 0; k < 3; ++k) {
    const scene::Scene& sc = segs[k].scene;
    EXPECT_EQ(sc.provenance.window_start, starts[k]);
    EXPECT_EQ(sc.num_steps, lengths[k]);
    EXPECT_EQ(segs[k].owned_steps, owned[k]);
    // Every agent's states equal the whole-run scene's at the same run step; ids are stable.
    for (const scene::Agent& a : sc.agents) {
      const scene::Agent& w = whole.agents[static_cast<size_t>(a.id)];
      EXPECT_EQ(a.name, w.name);
      for (int t = 0; t < sc.num_steps; ++t) {
        EXPECT_EQ(a.states[static_cast<size_t>(t)], w.states[static_cast<size_t>(starts[k] + t)]);
      }
    }
  }
  // Segment 1 ([2, 5)) has the lane change at step 3 -> 1, the whole passage [2, 4] -> [0, 2].
  const scene::Scene& s1 = segs[1].scene;
  ASSERT_EQ(s1.labels.lane_changes.size(), 1u);
  EXPECT_EQ(s1.labels.lane_changes[0].step, 1);
  ASSERT_EQ(s1.labels.junction_passages.size(), 1u);
  EXPECT_EQ(s1.labels.junction_passages[0].enter_step, 0);
  EXPECT_EQ(s1.labels.junction_passages[0].exit_step, 2);
  // Segment 0 ([0, 3)) sees the passage start at 2 and clips its exit to its last step.
  ASSERT_EQ(segs[0].scene.labels.junction_passages.size(), 1u);
  EXPECT_EQ(segs[0].scene.labels.junction_passages[0].exit_step, 2);
  // lorry (steps 1-2) is in segments 0 and 1 only.
  EXPECT_EQ(agent_named(segs[2].scene, "lorry"), -1);
}

TEST(SumoReader, GzipFcdReadsLikePlain) {
  const std::string dir = test::make_temp_dir("sumo-gz");
  const std::string gz = dir + "/tiny.fcd.xml.gz";
  ASSERT_EQ(std::system(("gzip -c " + data("tiny.fcd.xml") + " > " + gz).c_str()), 0);
  SumoInputs in = tiny_inputs();
  in.fcd = gz;
  const scene::Scene a = read_sumo(tiny_inputs(), short_follows());
  const scene::Scene b = read_sumo(in, short_follows());
  ASSERT_EQ(a.agents.size(), b.agents.size());
  for (size_t i = 0; i < a.agents.size(); ++i) EXPECT_EQ(a.agents[i], b.agents[i]);
  EXPECT_EQ(a.labels, b.labels);
}

TEST(SumoReader, Errors) {
  const std::string dir = test::make_temp_dir("sumo-err");
  auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir + "/" + name) << text;
    return dir + "/" + name;
  };
  const std::string head = "<fcd-export>\n<timestep time=\"0.00\">\n";
  // An FCD lane that the net does not have: names file:line, the vehicle and the lane.
  {
    SumoInputs in = tiny_inputs();
    in.fcd = write("lane.fcd.xml", head +
                                       "<vehicle id=\"v\" x=\"0\" y=\"0\" angle=\"90\" speed=\"1\" "
                                       "lane=\"nope_0\"/>\n</timestep>\n</fcd-export>\n");
    const std::string e = error_of([&] { (void)read_sumo(in); });
    EXPECT_NE(e.find("lane.fcd.xml:3:"), std::string::npos) << e;
    EXPECT_NE(e.find("<vehicle id=\"v\" lane=\"nope_0\">: lane 'nope_0' is not in the net"), std::string::npos) << e;
  }
  // Malformed FCD.
  {
    SumoInputs in = tiny_inputs();
    in.fcd = write("bad.fcd.xml", head + "<vehicle id=\"v\" x=\"0\"\n</fcd-export>\n");
    const std::string e = error_of([&] { (void)read_sumo(in); });
    EXPECT_NE(e.find("bad.fcd.xml:4:"), std::string::npos) << e;
    EXPECT_NE(e.find("malformed XML"), std::string::npos) << e;
  }
  // A vehicle id in the lane-change file that the FCD never lists.
  {
    SumoInputs in = tiny_inputs();
    in.lanechanges =
        write("ghost.lc.xml",
              "<lanechanges>\n<change id=\"ghost\" time=\"0.20\" dir=\"-1\" reason=\"keepRight\"/>\n</lanechanges>\n");
    const std::string e = error_of([&] { (void)read_sumo(in, short_follows()); });
    EXPECT_NE(e.find("ghost.lc.xml:2: <change id=\"ghost\">: vehicle 'ghost' is not in the FCD file"),
              std::string::npos)
        << e;
  }
  // ... and in the SSM file (a time after the end of the FCD is still checked).
  {
    SumoInputs in = tiny_inputs();
    in.ssm = write("ghost.ssm.xml",
                   "<SSMLog>\n<conflict begin=\"9\" end=\"10\" ego=\"car0\" foe=\"phantom\"/>\n</SSMLog>\n");
    const std::string e = error_of([&] { (void)read_sumo(in, short_follows()); });
    EXPECT_NE(e.find("ghost.ssm.xml:2: <conflict foe=\"phantom\">: vehicle 'phantom' is not in the FCD file"),
              std::string::npos)
        << e;
  }
  // A timestep off the 0.1 s grid.
  {
    SumoInputs in = tiny_inputs();
    in.fcd =
        write("grid.fcd.xml", "<fcd-export>\n<timestep time=\"0.00\"/>\n<timestep time=\"0.05\"/>\n</fcd-export>\n");
    const std::string e = error_of([&] { (void)read_sumo(in); });
    EXPECT_NE(e.find("grid.fcd.xml:3:"), std::string::npos) << e;
    EXPECT_NE(e.find("is not on the 0.1 s grid"), std::string::npos) << e;
  }
  // Missing files.
  {
    SumoInputs in = tiny_inputs();
    in.ssm = dir + "/absent.ssm.xml";
    EXPECT_NE(error_of([&] { (void)read_sumo(in); }).find("absent.ssm.xml: no such file"), std::string::npos);
  }
}

// Found with the SUMO fuzz target (fuzz/sumo_fuzz.cc, route 1) on a hand-made input
// (docs/fuzzing.md): an FCD whose second timestep is far from the first made the reader build a
// scene of that many steps. 1e8 s: 1e9 steps, an 8 GB allocation (libFuzzer: out-of-memory);
// 1e12 s: 1e13 steps, truncated to int32 for num_steps. Both are now an error naming the
// timestep; a gap of up to 600 steps is still read, with the agent invalid in between.
TEST(SumoReader, FarTimestepIsAnError) {
  const std::string dir = test::make_temp_dir("sumo-far");
  auto fcd = [&](const std::string& name, const std::string& t) {
    const std::string veh =
        "<vehicle id=\"car0\" x=\"50.00\" y=\"-4.80\" angle=\"90.00\" type=\"car\" speed=\"10.00\" lane=\"AB_0\"/>\n";
    std::ofstream(dir + "/" + name) << "<fcd-export>\n<timestep time=\"0.00\">\n"
                                    << veh << "</timestep>\n<timestep time=\"" << t << "\">\n"
                                    << veh << "</timestep>\n</fcd-export>\n";
    return dir + "/" + name;
  };
  SumoInputs in = tiny_inputs();
  in.lanechanges.clear();
  in.ssm.clear();
  const std::pair<const char*, const char*> cases[] = {
      {"100000000.0", "comes 1000000000 steps after the previous one (time 0), expected at most 600"},
      {"1e12", "is step 10000000000000 of the run (grid starting at 0 s), expected at most 2147483646 steps"}};
  for (const auto& [t, expected] : cases) {
    in.fcd = fcd("far.fcd.xml", t);
    const std::string e = error_of([&] { (void)read_sumo(in); });
    EXPECT_NE(e.find("far.fcd.xml:5:"), std::string::npos) << e;
    EXPECT_NE(e.find(expected), std::string::npos) << e;
  }
  in.fcd = fcd("gap.fcd.xml", "60.00");
  const scene::Scene s = read_sumo(in);
  EXPECT_EQ(s.num_steps, 601);
  ASSERT_EQ(s.agents.size(), 1u);
  EXPECT_TRUE(s.agents[0].states.front().valid);
  EXPECT_FALSE(s.agents[0].states[300].valid);
  EXPECT_TRUE(s.agents[0].states.back().valid);
  in.fcd = fcd("gap1.fcd.xml", "60.10");
  EXPECT_NE(error_of([&] { (void)read_sumo(in); }).find("comes 601 steps after"), std::string::npos);
}

}  // namespace
}  // namespace itraj::sources
