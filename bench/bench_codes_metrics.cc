// Psi (codes::extract_codes), the codes-only baseline generator and the full metric suite on
// 32-vehicle, 50-step scenes, single-threaded. The scenes are synthetic (a 4-lane two-way road with a crossing road, 32
// vehicles on its lanes, some changing lanes) so the figure needs no data; a shard may be given
// to time real windows too.
//
// Psi per window with its lane index (LaneSearch::kIndexed) against the scan of every lane and
// segment that Psi did before it (LaneSearch::kScan), in the same run, interleaved: on each window
// of the shard (e.g. the WOMD fixture's five) and on a synthetic 32-vehicle town window with ~640
// lanes (tests/codes/town_map.h). Each figure is this thread's CPU time per window, the median over
// --rounds rounds of --psi-reps calls; the codes of both searches are compared too.
//
//   build/bin/bench_codes_metrics [--scenes N] [--shard FILE.h5] [--psi-only] [--psi-reps N] [--rounds N]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <random>
#include <string>
#include <vector>

#include "interacttraj/codes/extractor.h"
#include "interacttraj/generate/baseline.h"
#include "interacttraj/geometry/polygon.h"
#include "interacttraj/io/shard.h"
#include "interacttraj/metrics/suite.h"
#include "interacttraj/metrics/variants.h"
#include "../tests/codes/town_map.h"
#include "bench_args.h"

using namespace itraj;
using Clock = std::chrono::steady_clock;

namespace {

scene::Lane straight_lane(int64_t id, geometry::Vec2 a, geometry::Vec2 b) {
  scene::Lane l;
  l.id = id;
  l.type = scene::LaneType::kSurfaceStreet;
  l.speed_limit_mps = 13.9;
  for (int k = 0; k <= 100; ++k) l.centerline.push_back(a + (b - a) * (k / 100.0));
  return l;
}

// 32 vehicles, the ego first at the origin; 4 lanes each way along x, 2 each way along y at x=40.
scene::Scene synthetic_scene(uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  scene::Scene s;
  s.num_steps = 50;
  s.dt_s = 0.1;
  s.frame = scene::FrameKind::kEgoAtWindowStart;
  int64_t id = 1;
  for (int k = 0; k < 4; ++k) {
    s.map.lanes.push_back(
        straight_lane(id++, {-80, -1.75 - 3.5 * (3 - k) + 3.5 * 3}, {120, -1.75 - 3.5 * (3 - k) + 3.5 * 3}));
    s.map.lanes.push_back(straight_lane(id++, {120, 1.75 + 3.5 * k + 3.5 * 3}, {-80, 1.75 + 3.5 * k + 3.5 * 3}));
  }
  for (int k = 0; k < 2; ++k) {
    s.map.lanes.push_back(straight_lane(id++, {38 - 3.5 * k, -80}, {38 - 3.5 * k, 80}));
    s.map.lanes.push_back(straight_lane(id++, {42 + 3.5 * k, 80}, {42 + 3.5 * k, -80}));
  }
  for (int i = 0; i < 32; ++i) {
    scene::Agent a;
    a.id = i;
    a.type = scene::AgentType::kVehicle;
    a.length_m = 4.5;
    a.width_m = 1.9;
    const bool oncoming = i > 0 && u(rng) < 0.3;
    const double y0 = i == 0 ? 0.0 : (oncoming ? 12.25 : -1.75 - 3.5 * std::floor(u(rng) * 3) + 1.75);
    const double x0 = i == 0 ? 0.0 : -45 + 90 * u(rng);
    const double v = 5 + 10 * u(rng);
    const double lc = (i % 5 == 0 && i > 0) ? 3.5 : 0.0;
    const double dir = oncoming ? -1.0 : 1.0;
    for (int t = 0; t < s.num_steps; ++t) {
      const double tt = t * s.dt_s;
      const double frac = std::min(1.0, std::max(0.0, (tt - 1.0) / 3.0));
      scene::AgentState st;
      st.x_m = x0 + dir * v * tt;
      st.y_m = y0 + lc * (3 * frac * frac - 2 * frac * frac * frac);
      st.heading_rad = oncoming ? geometry::kPi * 0.999999 : 0.0;
      st.vx_mps = dir * v;
      st.valid = true;
      a.states.push_back(st);
    }
    s.agents.push_back(a);
  }
  return s;
}

scene::Scene perturbed(const scene::Scene& s, uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, 0.5);
  scene::Scene g = s;
  for (auto& a : g.agents) {
    double dx = 0, dy = 0;
    for (auto& st : a.states) {
      dx += 0.1 * n(rng);
      dy += 0.05 * n(rng);
      st.x_m += dx;
      st.y_m += dy;
    }
  }
  return g;
}

// This thread's CPU time in seconds (the build machine is shared: wall time counts the other
// jobs' slices too).
double thread_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// Microseconds of CPU time per extract_codes_detailed call on `s` with each lane search: the
// median over `rounds` rounds, each timing `reps` calls of one search and then of the other.
struct PsiTiming {
  double scan_us = 0.0, indexed_us = 0.0;
  bool identical = true;
};
PsiTiming time_psi(const scene::Scene& s, int reps, int rounds) {
  PsiTiming out;
  std::vector<double> scan, indexed;
  int64_t sink = 0;
  for (int r = 0; r < rounds; ++r) {
    for (const codes::LaneSearch search : {codes::LaneSearch::kScan, codes::LaneSearch::kIndexed}) {
      const double t0 = thread_cpu_s();
      for (int k = 0; k < reps; ++k) sink += codes::extract_codes_detailed(s, {}, search).codes.num_vehicles();
      const double us = 1e6 * (thread_cpu_s() - t0) / reps;
      (search == codes::LaneSearch::kScan ? scan : indexed).push_back(us);
    }
  }
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  out.scan_us = median(scan);
  out.indexed_us = median(indexed);
  const auto a = codes::extract_codes_detailed(s, {}, codes::LaneSearch::kScan);
  const auto b = codes::extract_codes_detailed(s, {}, codes::LaneSearch::kIndexed);
  out.identical = a.codes == b.codes && sink > 0;
  return out;
}

void print_psi(const char* what, size_t lanes, size_t rows, const PsiTiming& t) {
  std::printf("Psi per window (CPU time), %s (%zu lanes, %zu rows): scan %.1f us, indexed %.1f us: %.1fx%s\n", what,
              lanes, rows, t.scan_us, t.indexed_us, t.scan_us / t.indexed_us, t.identical ? "" : "  CODES DIFFER");
}

}  // namespace

int main(int argc, char** argv) {
  int n = 500;
  int psi_reps = 50, rounds = 7;
  bool psi_only = false;
  std::string shard, write_town;
  itraj::bench::Args args("bench_codes_metrics", argc, argv);
  for (; args.more(); args.step()) {
    if (args.is("--scenes"))
      n = args.int_value(1);
    else if (args.is("--shard"))
      shard = args.value();
    else if (args.is("--psi-reps"))
      psi_reps = args.int_value(1);
    else if (args.is("--rounds"))
      rounds = args.int_value(1);
    else if (args.is("--psi-only"))
      psi_only = true;
    else if (args.is("--write-town"))
      write_town = args.value();
    else if (args.is("--help")) {
      std::printf(
          "usage: bench_codes_metrics [--scenes N] [--shard FILE.h5] [--psi-only] [--psi-reps N] [--rounds N]\n"
          "       bench_codes_metrics --write-town FILE.h5   (the synthetic town window as a one-window shard,\n"
          "                                                  for bench/bench_psi_before_after.sh)\n");
      return 0;
    } else {
      args.unknown("see --help");
    }
  }
  if (!write_town.empty()) {
    io::ShardInfo info;
    info.source = "synthetic";
    io::ShardWriter w(write_town, info);
    w.write(test::town::make_town());
    w.close();
    std::printf("wrote %s (1 window: the synthetic town, tests/codes/town_map.h)\n", write_town.c_str());
    return 0;
  }
  // Psi per window, the lane index against the scan, same run.
  {
    std::vector<scene::Scene> ws;
    if (!shard.empty()) {
      io::ShardReader reader(shard);
      for (int64_t i = 0; i < reader.num_scenes(); ++i) ws.push_back(reader.read(i));
    }
    double scan_sum = 0.0, indexed_sum = 0.0;
    bool identical = true;
    for (size_t i = 0; i < ws.size(); ++i) {
      const PsiTiming t = time_psi(ws[i], psi_reps, rounds);
      const std::string what = "shard window " + std::to_string(i);
      print_psi(what.c_str(), ws[i].map.lanes.size(), codes::extract_codes(ws[i]).vehicles.size(), t);
      scan_sum += t.scan_us;
      indexed_sum += t.indexed_us;
      identical = identical && t.identical;
    }
    if (!ws.empty()) {
      std::printf(
          "Psi per window (CPU time), mean over the shard's %zu windows: scan %.1f us, indexed %.1f us: %.1fx%s\n",
          ws.size(), scan_sum / ws.size(), indexed_sum / ws.size(), scan_sum / indexed_sum,
          identical ? "" : "  CODES DIFFER");
    }
    const scene::Scene town = test::town::make_town();
    print_psi("synthetic town, 32 vehicles", town.map.lanes.size(), codes::extract_codes(town).vehicles.size(),
              time_psi(town, std::max(1, psi_reps / 5), rounds));
    if (psi_only) return 0;
  }
  std::vector<scene::Scene> real, gen;
  for (int i = 0; i < 16; ++i) {
    real.push_back(synthetic_scene(100 + i));
    gen.push_back(perturbed(real.back(), 7 + i));
  }
  // Psi.
  int64_t rows = 0;
  const auto c0 = Clock::now();
  for (int i = 0; i < n; ++i) rows += codes::extract_codes(real[i % real.size()]).num_vehicles();
  const double psi_s = std::chrono::duration<double>(Clock::now() - c0).count();
  std::printf("Psi, synthetic 32 vehicles x 50 steps, %zu lanes: %.0f scenes/s (%lld rows)\n", real[0].map.lanes.size(),
              n / psi_s, static_cast<long long>(rows));
  // The codes-only baseline generator on Psi's codes of the same scenes (and their maps).
  auto time_baseline = [&](const std::vector<scene::Scene>& scenes, const char* what) {
    std::vector<codes::SceneCodes> cs;
    for (const auto& sc : scenes) cs.push_back(codes::extract_codes(sc));
    const codes::CodeOptions o;
    const auto g0 = Clock::now();
    size_t agents = 0;
    for (int i = 0; i < n; ++i) {
      const size_t k = static_cast<size_t>(i) % scenes.size();
      agents += generate::generate_baseline(cs[k], scenes[k].map, o).agents.size();
    }
    const double g_s = std::chrono::duration<double>(Clock::now() - g0).count();
    std::printf("baseline generator (codes -> trajectories), %s: %.0f scenes/s, %.2f ms/scene (%zu agents)\n", what,
                n / g_s, 1e3 * g_s / n, agents);
  };
  time_baseline(real, "synthetic 32 vehicles x 50 steps");
  // Full metrics: every metric of the "paper" variant (ADE/FDE/HD/SCR/MMD + Hungarian matching).
  for (const char* variant : {"paper", "reference"}) {
    metrics::MetricSuite suite(metrics::metric_variant(variant));
    const auto m0 = Clock::now();
    for (int i = 0; i < n; ++i) suite.add(real[i % real.size()], gen[i % gen.size()], {}, i);
    const double m_s = std::chrono::duration<double>(Clock::now() - m0).count();
    const auto r = suite.results();
    std::printf("metrics (%s variant), 32 vehicles x 50 steps: %.0f scene pairs/s (mADE %.3f m, SCR %.3f)\n", variant,
                n / m_s, r.values.at("mADE"), r.values.at("SCR"));
  }
  // Baseline in the same run: the naive SCR, exact IoU for every vehicle pair at every step with
  // no bounding-circle reject (what a direct port of the reference's shapely loop does).
  {
    const auto b0 = Clock::now();
    int64_t colliding = 0;
    for (int i = 0; i < n; ++i) {
      const scene::Scene& g = gen[i % gen.size()];
      for (size_t a = 0; a < g.agents.size(); ++a) {
        for (size_t b = a + 1; b < g.agents.size(); ++b) {
          for (int t = 0; t < g.num_steps; ++t) {
            const auto& sa = g.agents[a].states[t];
            const auto& sb = g.agents[b].states[t];
            const geometry::OrientedBox ba{sa.position(), sa.heading_rad, g.agents[a].length_m, g.agents[a].width_m};
            const geometry::OrientedBox bb{sb.position(), sb.heading_rad, g.agents[b].length_m, g.agents[b].width_m};
            if (geometry::box_iou(ba, bb) > 0.15) {
              ++colliding;
              break;
            }
          }
        }
      }
    }
    const double b_s = std::chrono::duration<double>(Clock::now() - b0).count();
    std::printf("baseline: naive all-pairs all-steps exact-IoU SCR alone: %.0f scenes/s (%lld colliding pairs)\n",
                n / b_s, static_cast<long long>(colliding));
  }
  if (!shard.empty()) {
    io::ShardReader reader(shard);
    std::vector<scene::Scene> ws;
    for (int64_t i = 0; i < reader.num_scenes(); ++i) ws.push_back(reader.read(i));
    const auto r0 = Clock::now();
    for (int i = 0; i < n; ++i) (void)reader.read(i % reader.num_scenes());
    const double r_s = std::chrono::duration<double>(Clock::now() - r0).count();
    std::printf("baseline: reading the same windows from the shard: %.0f scenes/s\n", n / r_s);
    const auto w0 = Clock::now();
    for (int i = 0; i < n; ++i) (void)codes::extract_codes(ws[i % ws.size()]);
    const double w_s = std::chrono::duration<double>(Clock::now() - w0).count();
    std::printf("Psi on %s (%zu windows): %.0f scenes/s\n", shard.c_str(), ws.size(), n / w_s);
    time_baseline(ws, "the shard's windows");
  }
  return 0;
}
