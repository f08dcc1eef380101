#include "interacttraj/dataprep/ego_selection.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>
#include <unordered_set>

#include "interacttraj/core/error.h"

namespace itraj::dataprep {

using scene::Scene;

void EgoSelectionOptions::validate() const {
  ITRAJ_CHECK(stride_s > 0 && std::isfinite(stride_s), "ego selection: stride_s must be > 0, found %g", stride_s);
  ITRAJ_CHECK(max_windows_per_vehicle >= 1, "ego selection: max_windows_per_vehicle must be >= 1, found %d",
              max_windows_per_vehicle);
  ITRAJ_CHECK(min_gap_s >= 0, "ego selection: min_gap_s must be >= 0, found %g", min_gap_s);
  ITRAJ_CHECK(max_egos_per_start >= 1, "ego selection: max_egos_per_start must be >= 1, found %d", max_egos_per_start);
  ITRAJ_CHECK(plain_fraction >= 0 && std::isfinite(plain_fraction),
              "ego selection: plain_fraction must be >= 0, found %g", plain_fraction);
}

namespace {

uint64_t mix(uint64_t x) {  // splitmix64 finaliser
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

struct Interval {
  int32_t from, to;  // inclusive
};
int count_overlaps(const std::vector<Interval>& v, int32_t a, int32_t b) {
  int n = 0;
  for (const Interval& i : v) n += (i.to >= a && i.from <= b) ? 1 : 0;
  return n;
}

}  // namespace

std::vector<WindowPick> choose_windows(const Scene& src, const scene::WindowOptions& window,
                                       const EgoSelectionOptions& o) {
  window.validate();
  o.validate();
  const int32_t T = static_cast<int32_t>(std::lround(window.window_s / src.dt_s));
  const int32_t stride = std::max<int32_t>(1, static_cast<int32_t>(std::lround(o.stride_s / src.dt_s)));
  const int32_t gap = static_cast<int32_t>(std::lround(o.min_gap_s / src.dt_s));
  const int32_t first = static_cast<int32_t>(std::lround(window.start_s / src.dt_s));
  const size_t n = src.agents.size();
  const double range = window.range_m;

  // Events per agent.
  std::vector<std::vector<Interval>> strong(n), turns(n), weak(n);
  auto ok = [&](int32_t a) { return a >= 0 && static_cast<size_t>(a) < n; };
  for (const auto& l : src.labels.lane_changes) {
    if (ok(l.agent)) strong[static_cast<size_t>(l.agent)].push_back({l.step, l.step});
  }
  for (const auto& c : src.labels.conflicts) {
    const bool inter = c.type == scene::ConflictType::kMerging || c.type == scene::ConflictType::kCrossing;
    for (int32_t a : {c.agent_a, c.agent_b}) {
      if (ok(a)) (inter ? strong : weak)[static_cast<size_t>(a)].push_back({c.step, c.step});
    }
  }
  for (const auto& p : src.labels.junction_passages) {
    if (ok(p.agent) && p.direction != scene::TurnDirection::kStraight) {
      turns[static_cast<size_t>(p.agent)].push_back({p.enter_step, p.exit_step});
    }
  }
  for (const auto& f : src.labels.follows) {
    if (ok(f.follower)) weak[static_cast<size_t>(f.follower)].push_back({f.start_step, f.end_step});
  }

  // Prefix counts of valid steps (full-validity test of an ego window).
  std::vector<std::vector<int32_t>> valid_prefix(n);
  for (size_t a = 0; a < n; ++a) {
    if (!src.agents[a].is_vehicle()) continue;
    auto& p = valid_prefix[a];
    p.assign(static_cast<size_t>(src.num_steps) + 1, 0);
    for (int32_t t = 0; t < src.num_steps; ++t) {
      p[static_cast<size_t>(t) + 1] =
          p[static_cast<size_t>(t)] + (src.agents[a].states[static_cast<size_t>(t)].valid ? 1 : 0);
    }
  }

  int32_t last_start = src.num_steps - T;
  if (o.max_start >= 0) last_start = std::min(last_start, o.max_start - 1);
  std::vector<WindowPick> interactive, plain;
  std::vector<int32_t> nb_events(n, 0);
  std::vector<int32_t> valid_now;
  for (int32_t s = first; s <= last_start; s += stride) {
    const int32_t e = s + T - 1;
    valid_now.clear();
    for (size_t a = 0; a < n; ++a) {
      if (!src.agents[a].is_vehicle() || !src.agents[a].states[static_cast<size_t>(s)].valid) continue;
      valid_now.push_back(static_cast<int32_t>(a));
      nb_events[a] = count_overlaps(strong[a], s, e) + count_overlaps(turns[a], s, e);
    }
    for (int32_t v : valid_now) {
      const auto& p = valid_prefix[static_cast<size_t>(v)];
      if (p[static_cast<size_t>(s + T)] - p[static_cast<size_t>(s)] != T) continue;
      const scene::AgentState& ev = src.agents[static_cast<size_t>(v)].states[static_cast<size_t>(s)];
      const double c = std::cos(ev.heading_rad), sn = std::sin(ev.heading_rad);
      int neighbour = 0;
      for (int32_t u : valid_now) {
        if (u == v || nb_events[static_cast<size_t>(u)] == 0) continue;
        const scene::AgentState& eu = src.agents[static_cast<size_t>(u)].states[static_cast<size_t>(s)];
        const double dx = eu.x_m - ev.x_m, dy = eu.y_m - ev.y_m;
        const double lx = c * dx + sn * dy, ly = -sn * dx + c * dy;
        if (std::fabs(lx) <= range && std::fabs(ly) <= range) neighbour += nb_events[static_cast<size_t>(u)];
      }
      const size_t vi = static_cast<size_t>(v);
      const int own_strong = count_overlaps(strong[vi], s, e);
      const int own_turns = count_overlaps(turns[vi], s, e);
      const int own_weak = count_overlaps(weak[vi], s, e);
      WindowPick w;
      w.start = s;
      w.ego = v;
      w.interactive = own_strong + own_turns + neighbour > 0;
      w.score = 3.0 * own_strong + 2.0 * own_turns + own_weak + neighbour;
      (w.interactive ? interactive : plain).push_back(w);
    }
  }

  auto key = [&](const WindowPick& w) {
    return mix(mix(static_cast<uint64_t>(w.start) * 0x100000001b3ULL + static_cast<uint64_t>(w.ego)) ^ o.seed);
  };
  std::sort(interactive.begin(), interactive.end(), [&](const WindowPick& a, const WindowPick& b) {
    if (a.score != b.score) return a.score > b.score;
    return key(a) < key(b);
  });
  std::sort(plain.begin(), plain.end(), [&](const WindowPick& a, const WindowPick& b) { return key(a) < key(b); });

  std::unordered_map<int32_t, std::vector<int32_t>> starts_of_ego;
  std::unordered_map<int32_t, int> egos_at_start;
  std::vector<WindowPick> out;
  auto try_accept = [&](const WindowPick& w) {
    auto& mine = starts_of_ego[w.ego];
    if (static_cast<int>(mine.size()) >= o.max_windows_per_vehicle) return false;
    for (int32_t s : mine) {
      if (std::abs(s - w.start) < gap) return false;
    }
    int& at = egos_at_start[w.start];
    if (at >= o.max_egos_per_start) return false;
    ++at;
    mine.push_back(w.start);
    out.push_back(w);
    return true;
  };
  size_t n_inter = 0;
  for (const WindowPick& w : interactive) n_inter += try_accept(w) ? 1 : 0;
  const size_t plain_quota = static_cast<size_t>(std::floor(o.plain_fraction * static_cast<double>(n_inter)));
  size_t n_plain = 0;
  for (const WindowPick& w : plain) {
    if (n_plain >= plain_quota) break;
    n_plain += try_accept(w) ? 1 : 0;
  }
  std::sort(out.begin(), out.end(), [](const WindowPick& a, const WindowPick& b) {
    return a.start != b.start ? a.start < b.start : a.ego < b.ego;
  });
  return out;
}

Scene cut_sumo_window(const Scene& source, const WindowPick& pick, const scene::WindowOptions& window) {
  Scene w = scene::cut_window(source, pick.start, window, pick.ego);
  if (!w.signals.empty()) {
    std::unordered_set<int64_t> lanes;
    lanes.reserve(w.map.lanes.size() * 2);
    for (const auto& l : w.map.lanes) lanes.insert(l.id);
    for (auto& step : w.signals) {  // rebuilt, not erased, so that the memory is returned
      std::vector<scene::SignalLaneState> kept;
      for (const auto& s : step) {
        if (lanes.count(s.lane_id) > 0) kept.push_back(s);
      }
      step = std::move(kept);
    }
  }
  w.provenance.window_start = source.provenance.window_start + pick.start;
  return w;
}

namespace {

struct Box {
  double x0, y0, x1, y1;
};
template <typename T>
Box bounds(const std::vector<T>& pts) {
  Box b{1e300, 1e300, -1e300, -1e300};
  for (const auto& p : pts) {
    b.x0 = std::min(b.x0, p.x);
    b.y0 = std::min(b.y0, p.y);
    b.x1 = std::max(b.x1, p.x);
    b.y1 = std::max(b.y1, p.y);
  }
  return b;
}
bool near(const Box& b, scene::Vec2 c, double r) {
  return b.x0 <= c.x + r && b.x1 >= c.x - r && b.y0 <= c.y + r && b.y1 >= c.y - r;
}

// The map features that can touch a window box around `c`: every point inside the box
// |x|, |y| <= range (in any rotation) is within range * sqrt(2) of c, so a feature none of whose
// points (vertices or points on its segments) lies in that square, i.e. whose bounding box
// misses it, cannot be kept by cut_window.
class MapCropper {
 public:
  explicit MapCropper(const scene::Map& m) : map_(m) {
    for (const auto& l : m.lanes) lanes_.push_back(bounds(l.centerline));
    for (const auto& l : m.road_lines) lines_.push_back(bounds(l.polyline));
    for (const auto& e : m.road_edges) edges_.push_back(bounds(e.polyline));
    for (const auto& a : m.areas) areas_.push_back(bounds(a.polygon));
  }
  scene::Map crop(scene::Vec2 c, double range) const {
    const double r = range * 1.4142135623730951 + 1e-6;
    scene::Map out;
    for (size_t i = 0; i < lanes_.size(); ++i)
      if (near(lanes_[i], c, r)) out.lanes.push_back(map_.lanes[i]);
    for (size_t i = 0; i < lines_.size(); ++i)
      if (near(lines_[i], c, r)) out.road_lines.push_back(map_.road_lines[i]);
    for (size_t i = 0; i < edges_.size(); ++i)
      if (near(edges_[i], c, r)) out.road_edges.push_back(map_.road_edges[i]);
    for (size_t i = 0; i < areas_.size(); ++i)
      if (near(areas_[i], c, r)) out.areas.push_back(map_.areas[i]);
    for (const auto& s : map_.stop_signs) {
      if (near(Box{s.position.x, s.position.y, s.position.x, s.position.y}, c, r)) out.stop_signs.push_back(s);
    }
    return out;
  }

 private:
  const scene::Map& map_;
  std::vector<Box> lanes_, lines_, edges_, areas_;
};

}  // namespace

std::vector<Scene> make_sumo_windows(sources::SumoSegment& segment, const scene::WindowOptions& window,
                                     EgoSelectionOptions options, std::vector<WindowPick>* picks) {
  options.max_start = options.max_start >= 0 ? std::min(options.max_start, segment.owned_steps) : segment.owned_steps;
  std::vector<WindowPick> chosen = choose_windows(segment.scene, window, options);
  std::vector<Scene> out;
  out.reserve(chosen.size());
  Scene& src = segment.scene;
  scene::Map whole = std::move(src.map);
  struct Restore {  // puts the whole map back, also on an exception
    Scene& s;
    scene::Map& m;
    ~Restore() { s.map = std::move(m); }
  } restore{src, whole};
  const MapCropper cropper(whole);
  for (const WindowPick& p : chosen) {
    const scene::AgentState& e = src.agents[static_cast<size_t>(p.ego)].states[static_cast<size_t>(p.start)];
    src.map = cropper.crop(e.position(), window.range_m);
    out.push_back(cut_sumo_window(src, p, window));
  }
  if (picks != nullptr) *picks = std::move(chosen);
  return out;
}

}  // namespace itraj::dataprep
