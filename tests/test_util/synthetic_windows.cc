#include "test_util/synthetic_windows.h"

#include <algorithm>
#include <cmath>
#include <random>

#include "interacttraj/io/shard.h"

namespace itraj::test {

namespace {
scene::Lane straight_lane(int64_t id, double y, bool forward) {
  scene::Lane l;
  l.id = id;
  l.type = scene::LaneType::kSurfaceStreet;
  l.speed_limit_mps = 13.9;
  for (double x = -60; x <= 120.0 + 1e-9; x += 10.0) l.centerline.push_back({forward ? x : 60.0 - x, y});
  return l;
}
}  // namespace

std::vector<scene::Scene> synthetic_windows(int count, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<scene::Scene> out;
  const int T = 50;
  const double dt = 0.1;
  for (int w = 0; w < count; ++w) {
    scene::Scene s;
    s.num_steps = T;
    s.dt_s = dt;
    s.frame = scene::FrameKind::kEgoAtWindowStart;
    s.provenance.source = "test";
    s.provenance.scenario_id = "synthetic-" + std::to_string(seed) + "-" + std::to_string(w);
    s.map.lanes = {straight_lane(1, 0.0, true), straight_lane(2, 3.5, true), straight_lane(3, 7.0, true),
                   straight_lane(4, -4.0, false)};
    s.map.lanes[0].left_neighbors = {2};
    s.map.lanes[1].right_neighbors = {1};
    s.map.lanes[1].left_neighbors = {3};
    s.map.lanes[2].right_neighbors = {2};
    const int others = 2 + static_cast<int>(u(rng) * 4.0);
    for (int a = 0; a <= others; ++a) {
      scene::Agent ag;
      ag.id = a;
      ag.type = scene::AgentType::kVehicle;
      ag.length_m = 4.0 + u(rng);
      ag.width_m = 1.8 + 0.3 * u(rng);
      ag.height_m = 1.5;
      const bool ego = a == 0;
      const int lane = ego ? 0 : static_cast<int>(u(rng) * 4.0);  // 3 = oncoming
      const double y0 = lane == 3 ? -4.0 : 3.5 * lane;
      const double x0 = ego ? 0.0 : -30.0 + 70.0 * u(rng);
      const double v0 = 6.0 + 8.0 * u(rng);
      const int behaviour = ego ? 0 : static_cast<int>(u(rng) * 3.0);  // 0 cruise, 1 brake, 2 lane change
      const double dir = lane == 3 ? -1.0 : 1.0;
      const double target_y = lane == 0 ? 3.5 : (lane == 1 || lane == 2 ? y0 - 3.5 : y0);
      const double decel = 1.0 + 2.0 * u(rng);
      for (int t = 0; t < T; ++t) {
        const double ts = t * dt;
        scene::AgentState st;
        double x = 0, vx = 0, y = y0, vy = 0;
        if (behaviour == 1) {
          const double tstop = v0 / decel;
          const double te = std::min(ts, tstop);
          x = v0 * te - 0.5 * decel * te * te;
          vx = std::max(0.0, v0 - decel * ts);
        } else {
          x = v0 * ts;
          vx = v0;
        }
        if (behaviour == 2 && lane != 3) {
          const double a0 = 1.0, a1 = 4.0;  // lane change between 1 s and 4 s
          const double p = std::clamp((ts - a0) / (a1 - a0), 0.0, 1.0);
          const double sm = p * p * (3 - 2 * p);
          y = y0 + (target_y - y0) * sm;
          const double dp = (ts > a0 && ts < a1) ? 6 * p * (1 - p) / (a1 - a0) : 0.0;
          vy = (target_y - y0) * dp;
        }
        st.x_m = x0 + dir * x;
        st.y_m = y;
        st.vx_mps = dir * vx;
        st.vy_mps = vy;
        st.heading_rad = lane == 3 ? -M_PI + std::atan2(vy, std::max(vx, 0.1)) * 0 : std::atan2(vy, std::max(vx, 0.5));
        if (lane == 3) st.heading_rad = -M_PI;
        st.valid = true;
        ag.states.push_back(st);
      }
      s.agents.push_back(std::move(ag));
    }
    s.ego_index = 0;
    out.push_back(std::move(s));
  }
  return out;
}

void write_synthetic_shard(const std::string& path, int count, uint64_t seed) {
  io::ShardInfo info;
  info.source = "test";
  io::ShardWriter w(path, info, 1);
  for (const scene::Scene& s : synthetic_windows(count, seed)) w.write(s);
  w.close();
}

}  // namespace itraj::test
