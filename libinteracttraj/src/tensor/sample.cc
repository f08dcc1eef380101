// Window -> WindowSample (tensor/sample.h).
#include "interacttraj/tensor/sample.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <unordered_map>

#include "interacttraj/core/error.h"
#include "interacttraj/geometry/polyline.h"
#include "interacttraj/scene/window.h"

namespace itraj::tensor {

using geometry::point_segment_distance;
using geometry::Vec2;

void SampleOptions::validate() const {
  ITRAJ_CHECK(max_segments >= 1, "sample options: max_segments must be >= 1, found %d", max_segments);
  ITRAJ_CHECK(std::isfinite(segment_length_m) && segment_length_m > 0,
              "sample options: segment_length_m must be > 0, found %g", segment_length_m);
  ITRAJ_CHECK(std::isfinite(range_m) && range_m > 0, "sample options: range_m must be > 0, found %g", range_m);
  ITRAJ_CHECK(max_lane_distance_m >= 0, "sample options: max_lane_distance_m must be >= 0, found %g",
              max_lane_distance_m);
  ITRAJ_CHECK(num_steps >= 2, "sample options: num_steps must be >= 2, found %d", num_steps);
}

int signal_class(scene::SignalState s) {
  switch (s) {
    case scene::SignalState::kArrowStop:
    case scene::SignalState::kStop:
    case scene::SignalState::kFlashingStop:
      return 1;
    case scene::SignalState::kArrowCaution:
    case scene::SignalState::kCaution:
    case scene::SignalState::kFlashingCaution:
      return 2;
    case scene::SignalState::kArrowGo:
    case scene::SignalState::kGo:
      return 3;
    default:
      return 0;
  }
}

namespace {

std::string sample_id(const scene::Scene& w) {
  return w.provenance.scenario_id + "@" + std::to_string(w.provenance.window_start);
}

}  // namespace

void build_segments(const scene::Scene& window_in, const SampleOptions& options, WindowSample* out) {
  options.validate();
  scene::Scene storage;
  const scene::Scene& w = scene::in_ego_frame(window_in, &storage);
  std::unordered_map<int64_t, int> signal_of_lane;
  if (!w.signals.empty()) {
    for (const scene::SignalLaneState& s : w.signals.front()) signal_of_lane[s.lane_id] = signal_class(s.state);
  }
  struct Piece {
    Vec2 a, b;
    int64_t type, signal;
    double key;
  };
  std::vector<Piece> pieces;
  const double r = options.range_m;
  auto inside = [r](Vec2 p) { return std::abs(p.x) < r && std::abs(p.y) < r; };
  for (const scene::Lane& lane : w.map.lanes) {
    if (lane.centerline.size() < 2) continue;
    const double len = geometry::polyline_length(lane.centerline);
    if (!(len > 1e-6)) continue;
    const int n = std::max(1, static_cast<int>(std::lround(len / options.segment_length_m)));
    const bool junction = lane.interpolating || lane.is_junction_internal;
    const int64_t type = static_cast<int64_t>(lane.type) + (junction ? 4 : 0);
    const auto it = signal_of_lane.find(lane.id);
    const int64_t signal = it == signal_of_lane.end() ? 0 : it->second;
    Vec2 prev = geometry::interpolate_at(lane.centerline, 0.0).point;
    for (int k = 1; k <= n; ++k) {
      const Vec2 next = geometry::interpolate_at(lane.centerline, len * k / n).point;
      // The key is rounded to 1e-4 m^2 so that float noise (a scene moved into the ego frame)
      // never reorders pieces at the same distance; ties keep the map's order.
      if (inside(prev) && inside(next)) {
        pieces.push_back({prev, next, type, signal, std::round(prev.squared_norm() * 1e4)});
      }
      prev = next;
    }
  }
  std::stable_sort(pieces.begin(), pieces.end(), [](const Piece& a, const Piece& b) { return a.key < b.key; });
  if (static_cast<int>(pieces.size()) > options.max_segments) pieces.resize(static_cast<size_t>(options.max_segments));
  out->num_segments = static_cast<int>(pieces.size());
  out->segments.resize(pieces.size() * 4);
  out->segment_type.resize(pieces.size());
  out->segment_signal.resize(pieces.size());
  for (size_t i = 0; i < pieces.size(); ++i) {
    out->segments[4 * i + 0] = static_cast<float>(pieces[i].a.x);
    out->segments[4 * i + 1] = static_cast<float>(pieces[i].a.y);
    out->segments[4 * i + 2] = static_cast<float>(pieces[i].b.x);
    out->segments[4 * i + 3] = static_cast<float>(pieces[i].b.y);
    out->segment_type[i] = pieces[i].type;
    out->segment_signal[i] = pieces[i].signal;
  }
}

WindowSample build_sample(const scene::Scene& window_in, const codes::ExtractedCodes& ex,
                          const SampleOptions& options) {
  options.validate();
  WindowSample s;
  s.scenario_id = sample_id(window_in);
  ITRAJ_CHECK(window_in.num_steps == options.num_steps,
              "window %s: the model is built for %d steps, the window has %d (re-window the data or "
              "train a model for this length)",
              s.scenario_id.c_str(), options.num_steps, window_in.num_steps);
  scene::Scene storage;
  const scene::Scene& w = scene::in_ego_frame(window_in, &storage);
  build_segments(w, options, &s);
  ITRAJ_CHECK(s.num_segments > 0,
              "window %s: no lane segment within %g m of the ego (nothing to place "
              "vehicles on)",
              s.scenario_id.c_str(), options.range_m);
  const int n = ex.codes.num_vehicles();
  ITRAJ_CHECK(
      n >= 1 && static_cast<int>(ex.agent_indices.size()) == n && static_cast<int>(ex.codes.interactions.size()) == n,
      "window %s: codes with %d vehicle rows, %zu interaction rows and %zu agent indices do not "
      "fit together",
      s.scenario_id.c_str(), n, ex.codes.interactions.size(), ex.agent_indices.size());
  const int T = w.num_steps;
  const int F = T - 1;
  s.num_vehicles = n;
  s.num_future = F;
  s.vehicle_code.resize(static_cast<size_t>(n) * codes::kVehicleCodeLength);
  s.interaction_code.resize(static_cast<size_t>(n) * codes::kInteractionCodeLength);
  s.type.resize(n);
  s.start_segment.resize(n);
  s.position.resize(2 * n);
  s.heading.resize(n);
  s.speed.resize(n);
  s.velocity_heading.resize(n);
  s.box.resize(2 * n);
  s.pose0.resize(3 * n);
  s.future.assign(static_cast<size_t>(n) * F * 5, 0.f);
  s.future_valid.assign(static_cast<size_t>(n) * F, 0);
  s.off_lane.assign(n, 0);
  s.agent_index = ex.agent_indices;
  for (int i = 0; i < n; ++i) {
    const auto vc = ex.codes.vehicles[i].to_array();
    const auto ic = ex.codes.interactions[i].to_array();
    std::copy(vc.begin(), vc.end(), s.vehicle_code.begin() + i * codes::kVehicleCodeLength);
    std::copy(ic.begin(), ic.end(), s.interaction_code.begin() + i * codes::kInteractionCodeLength);
    s.type[i] = ex.codes.vehicles[i].type;
    const int32_t ai = ex.agent_indices[i];
    ITRAJ_CHECK(ai >= 0 && ai < static_cast<int32_t>(w.agents.size()),
                "window %s: code row %d names agent %d, the scene has %zu", s.scenario_id.c_str(), i, ai,
                w.agents.size());
    const scene::Agent& a = w.agents[ai];
    ITRAJ_CHECK(static_cast<int>(a.states.size()) == T && a.states[0].valid,
                "window %s: code row %d (agent %d) is not valid at step 0", s.scenario_id.c_str(), i, ai);
    const scene::AgentState& s0 = a.states[0];
    const Vec2 p0 = s0.position();
    const double h0 = s0.heading_rad;
    // Start segment: nearest aligned segment within reach, else nearest of any direction.
    int best = -1, best_any = -1;
    double best_d = std::numeric_limits<double>::infinity(), best_any_d = best_d;
    for (int k = 0; k < s.num_segments; ++k) {
      const Vec2 sa{s.segments[4 * k], s.segments[4 * k + 1]};
      const Vec2 sb{s.segments[4 * k + 2], s.segments[4 * k + 3]};
      const double d = point_segment_distance(p0, sa, sb);
      if (d < best_any_d) best_any_d = d, best_any = k;
      const Vec2 dir = sb - sa;
      const double dh = std::abs(geometry::wrap_angle(std::atan2(dir.y, dir.x) - h0));
      if (d <= options.max_lane_distance_m && dh <= options.max_lane_heading_rad && d < best_d) best_d = d, best = k;
    }
    if (best < 0) {
      best = best_any;
      s.off_lane[i] = 1;
    }
    s.start_segment[i] = best;
    const Vec2 sa{s.segments[4 * best], s.segments[4 * best + 1]};
    const Vec2 sb{s.segments[4 * best + 2], s.segments[4 * best + 3]};
    const Vec2 mid = (sa + sb) * 0.5;
    const double phi = std::atan2(sb.y - sa.y, sb.x - sa.x);
    const Vec2 rel = geometry::rotate(p0 - mid, -phi);
    s.position[2 * i] = static_cast<float>(rel.x);
    s.position[2 * i + 1] = static_cast<float>(rel.y);
    s.heading[i] = static_cast<float>(geometry::wrap_angle(h0 - phi));
    const double v = s0.speed_mps();
    s.speed[i] = static_cast<float>(v);
    s.velocity_heading[i] =
        v < 0.1 ? 0.f : static_cast<float>(geometry::wrap_angle(std::atan2(s0.vy_mps, s0.vx_mps) - h0));
    s.box[2 * i] = static_cast<float>(a.length_m);
    s.box[2 * i + 1] = static_cast<float>(a.width_m);
    s.pose0[3 * i] = static_cast<float>(p0.x);
    s.pose0[3 * i + 1] = static_cast<float>(p0.y);
    s.pose0[3 * i + 2] = static_cast<float>(h0);
    for (int t = 1; t < T; ++t) {
      const scene::AgentState& st = a.states[t];
      if (!st.valid) continue;
      const Vec2 d = geometry::rotate(st.position() - p0, -h0);
      const Vec2 vl = geometry::rotate(st.velocity(), -h0);
      float* f = &s.future[(static_cast<size_t>(i) * F + (t - 1)) * 5];
      f[0] = static_cast<float>(d.x);
      f[1] = static_cast<float>(d.y);
      f[2] = static_cast<float>(geometry::wrap_angle(st.heading_rad - h0));
      f[3] = static_cast<float>(vl.x);
      f[4] = static_cast<float>(vl.y);
      s.future_valid[static_cast<size_t>(i) * F + (t - 1)] = 1;
    }
  }
  return s;
}

}  // namespace itraj::tensor
