// Psi for vehicles and interactions (docs/codes.md, "Vehicle code" and "Interaction code").
#include "interacttraj/codes/extractor.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "interacttraj/core/error.h"
#include "interacttraj/scene/window.h"
#include "lane_match.h"

namespace itraj::codes {

using geometry::Vec2;
using scene::Agent;
using scene::AgentState;
using scene::Scene;

namespace {

/// Lanes "do not bend" when their direction along the track varies by less than this.
constexpr double kMaxRouteBendRad = 5.0 * geometry::kPi / 180.0;
/// Off every lane, a lane change moves at most this many lane widths sideways.
constexpr double kMaxOffLaneChangeLaneWidths = 1.5;

// Speed at step t (t must be valid): the state's velocity, or central differences of the valid
// neighbouring positions when asked (one-sided at track ends and gaps; the state's velocity when
// the state has no valid neighbour).
double speed_at(const Agent& a, int32_t t, double dt_s, bool from_positions) {
  const auto& st = a.states;
  const AgentState& s = st[static_cast<size_t>(t)];
  if (!from_positions) return s.speed_mps();
  const int32_t n = static_cast<int32_t>(st.size());
  const bool prev = t > 0 && st[static_cast<size_t>(t - 1)].valid;
  const bool next = t + 1 < n && st[static_cast<size_t>(t + 1)].valid;
  if (!prev && !next) return s.speed_mps();
  const AgentState& a0 = prev ? st[static_cast<size_t>(t - 1)] : s;
  const AgentState& a1 = next ? st[static_cast<size_t>(t + 1)] : s;
  const double span = ((prev ? 1 : 0) + (next ? 1 : 0)) * dt_s;
  return distance(a1.position(), a0.position()) / span;
}

// The smallest and the largest norm (std::hypot) of the vectors added: the same values as
// std::min and std::max over every d.norm() (vectors without NaN, as differences and velocities
// of finite states are), with the norm computed only for the few vectors that may be an extreme,
// when asked. Squared norms order the norms up to rounding (a few ulps): a vector whose squared
// norm is more than 1e-9 (relative) above the smallest squared norm, and as far below the largest,
// is neither extreme, and one more than that beyond every candidate so far replaces them all.
// Squared norms that may have underflowed or overflowed are not compared (their norms are taken
// at once); a zero vector's norm is +0.
class NormExtremes {
 public:
  void add(Vec2 d) {
    const double q = d.squared_norm();
    if (!(q >= kTiny && q <= kHuge)) {
      const double v = norm_of(d);
      lo_ = std::min(lo_, v);
      hi_ = std::max(hi_, v);
      return;
    }
    if (q > qhi_ * (1 + kSlack)) {  // above every candidate for the largest
      qhi_ = q;
      n_hi_ = 0;
      push(hi_cand_, n_hi_, d, true);
    } else if (q >= qhi_ * (1 - kSlack)) {
      qhi_ = std::max(qhi_, q);
      push(hi_cand_, n_hi_, d, true);
    }
    if (q < qlo_ * (1 - kSlack)) {  // below every candidate for the smallest
      qlo_ = q;
      n_lo_ = 0;
      push(lo_cand_, n_lo_, d, false);
    } else if (q <= qlo_ * (1 + kSlack)) {
      qlo_ = std::min(qlo_, q);
      push(lo_cand_, n_lo_, d, false);
    }
  }
  /// +inf and -inf when nothing was added.
  [[nodiscard]] double lo() const {
    double v = lo_;
    for (int k = 0; k < n_lo_; ++k) v = std::min(v, norm_of(lo_cand_[k]));
    return v;
  }
  [[nodiscard]] double hi() const {
    double v = hi_;
    for (int k = 0; k < n_hi_; ++k) v = std::max(v, norm_of(hi_cand_[k]));
    return v;
  }

 private:
  static constexpr double kInf = std::numeric_limits<double>::infinity();
  static constexpr double kSlack = 1e-9, kTiny = 1e-200, kHuge = 1e200;
  static constexpr int kCandidates = 4;
  static double norm_of(Vec2 d) { return d.x == 0 && d.y == 0 ? 0.0 : d.norm(); }
  // Adds a candidate; a full list is first folded into lo_ or hi_ (with the norms).
  void push(Vec2* cand, int& n, Vec2 d, bool high) {
    if (n == kCandidates) {
      for (int k = 0; k < n; ++k) {
        if (high) {
          hi_ = std::max(hi_, norm_of(cand[k]));
        } else {
          lo_ = std::min(lo_, norm_of(cand[k]));
        }
      }
      n = 0;
    }
    cand[n++] = d;
  }
  double lo_ = kInf, hi_ = -kInf;  // extremes of the norms taken
  double qlo_ = kInf, qhi_ = -kInf;
  Vec2 lo_cand_[kCandidates], hi_cand_[kCandidates];
  int n_lo_ = 0, n_hi_ = 0;
};

// The bin of v.norm() (std::hypot) with bins of gap and the last one `top`, as distance_bin and
// speed_bin give it (floor(d / gap + kBinTolerance), at most top, 0 for d = 0), taken from the
// square root of the squared norm where that decides it: it is within a few ulps of hypot's, so
// unless d / gap + kBinTolerance is within 1e-9 (relative) of an integer the floor and the
// comparison with top are the same. `exact`: the bin of a norm, for the others.
template <typename Exact>
int norm_bin(Vec2 v, double gap, int top, Exact exact) {
  const double q = v.squared_norm();
  if (q >= 1e-200 && q <= 1e200) {  // no underflow or overflow; d > 0
    const double b = std::sqrt(q) / gap + kBinTolerance, m = 1e-9 * (b + 1);
    if (b >= top + m) return top;
    if (b < top) {
      const int k = static_cast<int>(b);  // floor (b > 0)
      if (b - k > m && k + 1 - b > m) return k;
    }
  }
  return exact(v.norm());
}

// The first pass over an agent's valid steps (in order) that max_squared_distance continues: the
// positions' bounding box and the step farthest from the first one.
struct TrackSpan {
  double x0 = std::numeric_limits<double>::infinity(), y0 = x0, x1 = -x0, y1 = -x0;
  double best = 0.0;  // max over i of |s_i - s_0|^2
  size_t far = 0;     // the first i that reaches it (0 when every one is 0)
};

// max over pairs of valid steps of |s_j - s_i|^2, the same value as the all-pairs loop. It starts
// from an actual pair (the step farthest from the first step, then the step farthest from that
// one: on a track that does not double back, already the answer). A step whose squared distance
// to the farthest corner of the positions' bounding box is below the largest value found so far
// (by a margin far above rounding) cannot be in a larger pair, so only the others take part,
// farthest-bound first, and their pairs are skipped as the largest value grows. `track`: the
// first pass over `steps`.
double max_squared_distance(const Agent& a, const std::vector<int32_t>& steps, const TrackSpan& track) {
  const size_t n = steps.size();
  if (n < 2) return 0.0;
  auto pos = [&](size_t i) { return a.states[static_cast<size_t>(steps[i])].position(); };
  const double x0 = track.x0, y0 = track.y0, x1 = track.x1, y1 = track.y1;
  // The all-pairs loop computes s_later - s_earlier; a negated difference squares the same, so
  // every pair below gives the value the loop gives it.
  double best = track.best;
  const size_t far = track.far;
  const Vec2 p0 = pos(0);
  const Vec2 pf = pos(far);
  for (size_t i = 0; i < n; ++i) best = std::max(best, (pos(i) - pf).squared_norm());
  // No pair is farther apart than the bounding box's extents: each coordinate difference is at
  // most the extent in magnitude and rounding is monotone, so no pair's squared distance, as the
  // loop computes it, exceeds the box's as computed here.
  const double ex = x1 - x0, ey = y1 - y0;
  if (best >= ex * ex + ey * ey) return best;
  if (best == 0 && std::all_of(steps.begin(), steps.end(), [&](int32_t t) {
        const Vec2 p = a.states[static_cast<size_t>(t)].position();
        return p.x == p0.x && p.y == p0.y;
      })) {
    return 0.0;  // one position throughout: every difference is 0
  }
  thread_local std::vector<std::pair<double, int32_t>> order;  // (bound, step)
  order.clear();
  for (size_t i = 0; i < n; ++i) {
    const Vec2 p = pos(i);
    const double dx = std::max(p.x - x0, x1 - p.x), dy = std::max(p.y - y0, y1 - p.y);
    const double bound = dx * dx + dy * dy;
    if (!(bound * (1 + 1e-9) + 1e-12 < best)) order.emplace_back(bound, steps[i]);
  }
  std::sort(order.begin(), order.end(), [](const auto& u, const auto& v) { return u.first > v.first; });
  // A pair larger than `best` needs both bounds above it: only steps before `end` (the first
  // whose bound is certainly below best) take part, and end only moves down as best grows.
  size_t end = order.size();
  auto shrink = [&] {
    while (end > 0 && order[end - 1].first * (1 + 1e-9) + 1e-12 < best) --end;
  };
  for (size_t i = 0; i < end; ++i) {
    const Vec2 pi = a.states[static_cast<size_t>(order[i].second)].position();
    for (size_t j = i + 1; j < end; ++j) {
      const Vec2 pj = a.states[static_cast<size_t>(order[j].second)].position();
      const double d2 = (pj - pi).squared_norm();
      if (d2 > best) {
        best = d2;
        shrink();
      }
    }
  }
  return best;
}

}  // namespace

namespace {
TrajectoryFeatures features_of(const Agent& agent, double dt_s, const CodeOptions& o, const detail::LaneIndex* lanes);
}  // namespace

TrajectoryFeatures trajectory_features(const Agent& agent, double dt_s, const CodeOptions& o, const scene::Map* map) {
  if (!map) return features_of(agent, dt_s, o, nullptr);
  const detail::LaneIndex index(*map);
  return features_of(agent, dt_s, o, &index);
}

namespace {
TrajectoryFeatures features_of(const Agent& agent, double dt_s, const CodeOptions& o, const detail::LaneIndex* lanes) {
  const bool speed_from_positions = o.speed_from_positions;
  TrajectoryFeatures f;
  thread_local std::vector<int32_t> steps;  // the valid steps (kept for its capacity)
  steps.clear();
  // One pass over the valid steps, in order: the heading change (the wrapped differences of
  // consecutive valid headings, summed in order), the velocities' norm extremes, the first pass
  // of the diameter (TrackSpan) and the displacements over `gap` steps between valid states (each
  // pair (t, t + gap) met at t + gap, so in the order of t).
  const int32_t gap = std::max<int32_t>(1, o.sample_step(1, dt_s));
  const int32_t n = static_cast<int32_t>(agent.states.size());
  double dh = 0.0, prev_heading = 0.0;
  NormExtremes speeds;  // of the velocities: speed_at is their norm (without speed_from_positions)
  NormExtremes moves;
  TrackSpan track;
  Vec2 p0;
  for (int32_t t = 0; t < n; ++t) {
    const AgentState& st = agent.states[static_cast<size_t>(t)];
    if (!st.valid) continue;
    const Vec2 p = st.position();
    if (steps.empty()) {
      p0 = p;
    } else {
      dh += geometry::wrap_angle(st.heading_rad - prev_heading);
      const double d2 = (p - p0).squared_norm();
      if (d2 > track.best) {
        track.best = d2;
        track.far = steps.size();
      }
    }
    prev_heading = st.heading_rad;
    track.x0 = std::min(track.x0, p.x);
    track.x1 = std::max(track.x1, p.x);
    track.y0 = std::min(track.y0, p.y);
    track.y1 = std::max(track.y1, p.y);
    if (!speed_from_positions) speeds.add(st.velocity());
    if (t >= gap) {
      const AgentState& a0 = agent.states[static_cast<size_t>(t - gap)];
      if (a0.valid) moves.add(p - a0.position());
    }
    steps.push_back(t);
  }
  f.valid_steps = static_cast<int>(steps.size());
  if (steps.empty()) return f;
  f.first_step = steps.front();
  f.last_step = steps.back();
  const AgentState& s0 = agent.states[static_cast<size_t>(f.first_step)];
  const AgentState& s1 = agent.states[static_cast<size_t>(f.last_step)];

  // min and max of speed_at over the valid steps.
  if (!speed_from_positions) {
    f.min_speed_mps = speeds.lo();
    f.max_speed_mps = speeds.hi();
  } else {
    f.min_speed_mps = f.max_speed_mps = speed_at(agent, f.first_step, dt_s, speed_from_positions);
    for (const int32_t t : steps) {
      const double v = speed_at(agent, t, dt_s, speed_from_positions);
      f.min_speed_mps = std::min(f.min_speed_mps, v);
      f.max_speed_mps = std::max(f.max_speed_mps, v);
    }
  }
  f.diameter_m = std::sqrt(max_squared_distance(agent, steps, track));
  f.heading_change_rad = dh;

  // min and max of distance(s_t+gap, s_t) / (gap * dt) over the pairs of valid states: the
  // extremes of the distances divided by the span (a division by a finite span > 0 keeps their
  // order, rounding included).
  const double span = gap * dt_s;
  double lo = moves.lo(), hi = moves.hi();
  if (hi >= lo) {
    if (std::isfinite(span)) {
      lo /= span;
      hi /= span;
    } else {  // x / inf is 0 or NaN: every quotient in order
      lo = std::numeric_limits<double>::infinity();
      hi = -lo;
      for (int32_t t = 0; t + gap < n; ++t) {
        const AgentState& a0 = agent.states[static_cast<size_t>(t)];
        const AgentState& a1 = agent.states[static_cast<size_t>(t + gap)];
        if (!a0.valid || !a1.valid) continue;
        const double v = distance(a1.position(), a0.position()) / span;
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
    }
  }
  f.stop_speed_range_mps = hi >= lo ? hi - lo : f.max_speed_mps - f.min_speed_mps;
  if (lanes) {
    const bool junction_turn = std::fabs(dh) >= o.lane_change_max_heading_change_rad;
    const detail::LaneEvidence ev =
        detail::lane_evidence(*lanes, agent, o, dt_s, junction_turn, f.first_step, f.last_step);
    auto id = [&](int i) { return i >= 0 ? lanes->lane(i).id : int64_t{-1}; };
    f.lane_lateral_m = ev.lateral_m;
    f.lane_lateral_held_m = ev.held_m;
    f.route_bend_rad = ev.bend_rad;
    f.start_lane_id = id(ev.start_lane);
    f.route_lane_id = id(ev.route_lane);
    f.end_lane_id = id(ev.end_lane);
    f.off_lanes = ev.off_lanes;
    f.lane_graph_change = ev.lane_graph_change;
    f.junction_turn_rad = ev.junction_turn_rad;
  }

  const Vec2 d = s1.position() - s0.position();
  const Vec2 h0{std::cos(s0.heading_rad), std::sin(s0.heading_rad)};
  f.longitudinal_m = dot(d, h0);
  f.lateral_m = cross(h0, d);
  const double hm_angle = s0.heading_rad + 0.5 * dh;
  const Vec2 hm{std::cos(hm_angle), std::sin(hm_angle)};
  f.lateral_bisector_m = cross(hm, d);
  return f;
}
}  // namespace

TrajectoryType classify_trajectory(const TrajectoryFeatures& f, const CodeOptions& o) {
  if (f.valid_steps == 0) return TrajectoryType::kStraight;
  if (f.diameter_m <= o.stop_max_displacement_m && f.stop_speed_range_mps <= o.stop_max_speed_change_mps &&
      f.max_speed_mps < o.speed_gap_mps) {
    return TrajectoryType::kStop;
  }
  if (f.valid_steps < 2) return TrajectoryType::kStraight;
  const double turn_lateral = o.turn_min_lateral_lane_widths * o.lane_width_m;
  const double lc_lateral = o.lane_change_min_lateral_lane_widths * o.lane_width_m;
  const double dh = f.heading_change_rad;
  if (std::fabs(dh) >= o.turn_min_heading_change_rad) {
    if (dh > 0 && f.lateral_m >= turn_lateral) return TrajectoryType::kLeftTurn;
    if (dh < 0 && -f.lateral_m >= turn_lateral) return TrajectoryType::kRightTurn;
  }
  // A turn that ends inside the junction: the movement it is on turns, and so has the vehicle.
  const double jt = f.junction_turn_rad;
  if (!std::isnan(jt) && std::fabs(jt) >= o.turn_min_heading_change_rad &&
      std::fabs(dh) >= o.lane_change_max_heading_change_rad && (jt > 0) == (dh > 0)) {
    return jt > 0 ? TrajectoryType::kLeftTurn : TrajectoryType::kRightTurn;
  }
  if (std::fabs(dh) >= o.turn_min_heading_change_rad) return TrajectoryType::kStraight;
  double lateral = 0.0;
  if (!std::isnan(f.lane_lateral_m) && !f.off_lanes) {
    // Relative to the lanes (road geometry does not count): a change of lane in the lane graph,
    // or an offset held to the end against lanes that keep their direction (a lane missing
    // from the map). A swing of the offset along a bending lane is neither.
    if (f.lane_graph_change) {
      lateral = f.lane_lateral_m;
    } else if (f.route_bend_rad < kMaxRouteBendRad) {
      lateral = f.lane_lateral_held_m;
    }
  } else {
    if (std::fabs(dh) >= o.lane_change_max_heading_change_rad) return TrajectoryType::kStraight;
    // Without lanes both lateral measures must agree: against the initial heading (the paper's)
    // and against the mean heading (which removes a road's curvature). A path that is straight
    // and then starts to turn has them of opposite signs; a curve followed in lane has the
    // second near zero.
    if ((f.lateral_m > 0) == (f.lateral_bisector_m > 0)) {
      lateral = std::fabs(f.lateral_m) < std::fabs(f.lateral_bisector_m) ? f.lateral_m : f.lateral_bisector_m;
    }
    // Off every lane of a map, more than a lane's width of sideways motion is not a change of
    // lane (there is no lane to change to): it left the road, or came onto it.
    if (f.off_lanes && std::fabs(lateral) > kMaxOffLaneChangeLaneWidths * o.lane_width_m) lateral = 0.0;
  }
  if (lateral >= lc_lateral) return TrajectoryType::kLeftLaneChange;
  if (-lateral >= lc_lateral) return TrajectoryType::kRightLaneChange;
  return TrajectoryType::kStraight;
}

namespace {

// Throws when a valid state of agent `index` in steps [0, end) holds a non-finite value (the
// first one found, naming the step and the field). Invalid states are never read. First one pass
// summing v - v over every value of the valid states (0 exactly when every one is finite; with
// SSE2 x, y and heading, vx two at a time); only a sum that is not 0 looks for the first.
void check_finite_states(const Scene& s, int32_t index, int32_t end) {
  const Agent& a = s.agents[static_cast<size_t>(index)];
  const AgentState* st = a.states.data();
  double z = 0.0;
#if defined(__SSE2__)
  static_assert(offsetof(AgentState, y_m) == offsetof(AgentState, x_m) + sizeof(double) &&
                    offsetof(AgentState, heading_rad) == offsetof(AgentState, x_m) + 2 * sizeof(double) &&
                    offsetof(AgentState, vx_mps) == offsetof(AgentState, x_m) + 3 * sizeof(double),
                "x, y, heading and vx are loaded as two pairs of adjacent doubles");
  __m128d zv = _mm_setzero_pd();
  for (int32_t t = 0; t < end; ++t) {
    if (!st[t].valid) continue;
    const __m128d xy = _mm_loadu_pd(&st[t].x_m), hv = _mm_loadu_pd(&st[t].heading_rad);
    zv = _mm_add_pd(zv, _mm_add_pd(_mm_sub_pd(xy, xy), _mm_sub_pd(hv, hv)));
    z += st[t].vy_mps - st[t].vy_mps;
  }
  double zs[2];
  _mm_storeu_pd(zs, zv);
  z += zs[0] + zs[1];
#else
  for (int32_t t = 0; t < end; ++t) {
    if (st[t].valid) z += scene::all_finite(st[t]) ? 0.0 : std::numeric_limits<double>::quiet_NaN();
  }
#endif
  if (z == 0.0) return;
  for (int32_t t = 0; t < end; ++t) {
    const AgentState& state = st[t];
    if (!state.valid || scene::all_finite(state)) continue;
    double value = 0.0;
    const char* field = scene::first_non_finite_field(state, &value);
    ITRAJ_CHECK(field == nullptr,
                "scenario '%s': agent %d has a non-finite %s (%g) in its valid state at step %d; "
                "codes need finite values in every valid state they read",
                s.provenance.scenario_id.c_str(), index, field, value, t);
  }
}

// Throws when a lane centreline point is not finite (the map code and the lane matching read every
// lane).
void check_finite_lanes(const Scene& s) {
  for (size_t i = 0; i < s.map.lanes.size(); ++i) {
    const auto& cl = s.map.lanes[i].centerline;
    if (geometry::all_finite(cl)) continue;
    for (size_t k = 0; k < cl.size(); ++k) {
      ITRAJ_CHECK(std::isfinite(cl[k].x) && std::isfinite(cl[k].y),
                  "scenario '%s': lane %zu (id %lld) has a non-finite centreline point %zu (%g, %g)",
                  s.provenance.scenario_id.c_str(), i, static_cast<long long>(s.map.lanes[i].id), k, cl[k].x, cl[k].y);
    }
  }
}

// Is the ego at the origin heading +x at step 0 (the scene is in the frame in_ego_frame gives)?
bool in_ego_frame_already(const Scene& s) {
  const AgentState& e0 = s.ego().states[0];
  return e0.x_m == 0.0 && e0.y_m == 0.0 && e0.heading_rad == 0.0;
}

// The scene in the frame of the ego's step-0 pose (a copy only when it is not already there).
const Scene& in_ego_frame(const Scene& s, Scene& storage) {
  const AgentState& e0 = s.ego().states[0];
  if (in_ego_frame_already(s)) return s;
  storage = scene::transform_scene(s, geometry::Transform2d::into_frame(e0.position(), e0.heading_rad));
  AgentState& z = storage.agents[static_cast<size_t>(storage.ego_index)].states[0];
  z.x_m = z.y_m = z.heading_rad = 0.0;
  return storage;
}

}  // namespace

ExtractedCodes extract_codes_detailed(const Scene& input, const CodeOptions& o) {
  return extract_codes_detailed(input, o, LaneSearch::kIndexed);
}

ExtractedCodes extract_codes_detailed(const Scene& input, const CodeOptions& o, LaneSearch search) {
  o.validate();
  const std::string& sid = input.provenance.scenario_id;
  ITRAJ_CHECK(input.ego_index >= 0 && input.ego_index < static_cast<int32_t>(input.agents.size()),
              "scenario '%s': ego index %d out of range [0, %zu)", sid.c_str(), input.ego_index, input.agents.size());
  ITRAJ_CHECK(input.num_steps >= 1 && std::isfinite(input.dt_s) && input.dt_s > 0,
              "scenario '%s': codes need num_steps >= 1 and dt_s > 0, found %d steps of %g s", sid.c_str(),
              input.num_steps, input.dt_s);
  for (size_t i = 0; i < input.agents.size(); ++i) {
    ITRAJ_CHECK(static_cast<int32_t>(input.agents[i].states.size()) == input.num_steps,
                "scenario '%s': agent %zu has %zu states, expected num_steps = %d", sid.c_str(), i,
                input.agents[i].states.size(), input.num_steps);
  }
  ITRAJ_CHECK(input.ego().states[0].valid,
              "scenario '%s': the ego (agent %d) is not valid at step 0; codes need it there", sid.c_str(),
              input.ego_index);
  // Non-finite values are rejected on the input (before the frame change spreads the ego's to
  // every agent): every valid state of the ego, the step-0 state of every other vehicle valid at
  // step 0 (the row ranking reads it) and, once the rows are known, every valid state of the row
  // vehicles. Invalid states are never read and may hold anything.
  check_finite_states(input, input.ego_index, input.num_steps);
  for (int32_t i = 0; i < static_cast<int32_t>(input.agents.size()); ++i) {
    const Agent& a = input.agents[static_cast<size_t>(i)];
    if (i != input.ego_index && a.is_vehicle() && a.states[0].valid) check_finite_states(input, i, 1);
  }
  // The lane index, built here on the input's map when the input is already in the ego's frame
  // (then its table tells whether every lane point is finite, without a pass of its own).
  std::optional<detail::LaneIndex> lane_index;
  if (in_ego_frame_already(input)) {
    lane_index.emplace(input.map, search);
    if (!lane_index->all_finite()) check_finite_lanes(input);  // throws, naming the first one
  } else {
    check_finite_lanes(input);
  }
  Scene storage;
  const Scene& s = in_ego_frame(input, storage);
  if (!lane_index) lane_index.emplace(s.map, search);
  const detail::LaneIndex& lanes = *lane_index;  // shared by the features and the map code
  const int32_t T = s.num_steps;

  ExtractedCodes out;
  // Rows: the ego, then vehicles valid at step 0, nearest first.
  struct Cand {
    int32_t index;
    double d2;
  };
  std::vector<Cand> cands;
  for (int32_t i = 0; i < static_cast<int32_t>(s.agents.size()); ++i) {
    if (i == s.ego_index) continue;
    const Agent& a = s.agents[static_cast<size_t>(i)];
    if (!a.is_vehicle() || !a.states[0].valid) continue;
    cands.push_back({i, a.states[0].position().squared_norm()});
  }
  std::stable_sort(cands.begin(), cands.end(),
                   [](const Cand& a, const Cand& b) { return a.d2 != b.d2 ? a.d2 < b.d2 : a.index < b.index; });
  out.agent_indices.push_back(s.ego_index);
  for (const Cand& c : cands) {
    if (static_cast<int>(out.agent_indices.size()) >= o.max_vehicles) break;
    out.agent_indices.push_back(c.index);
  }
  for (size_t row = 1; row < out.agent_indices.size(); ++row) {
    check_finite_states(input, out.agent_indices[row], input.num_steps);
  }

  // Absolute sample steps, the same for every vehicle; speed samples add the last step.
  std::array<int32_t, kNumSpeedSamples> speed_steps{};
  for (int k = 0; k < kNumSamples; ++k) speed_steps[static_cast<size_t>(k)] = o.sample_step(k, s.dt_s);
  speed_steps[kNumSamples] = T - 1;

  const Agent& ego = s.ego();
  const int vehicle_top = o.max_vehicle_distance_bin(), interaction_top = o.max_interaction_distance_bin();
  const int speed_top = o.max_speed_bin();
  out.codes.vehicles.reserve(out.agent_indices.size());
  out.codes.interactions.reserve(out.agent_indices.size());
  out.features.reserve(out.agent_indices.size());
  for (size_t row = 0; row < out.agent_indices.size(); ++row) {
    const Agent& a = s.agents[static_cast<size_t>(out.agent_indices[row])];
    const bool is_ego = row == 0;
    const TrajectoryFeatures f = features_of(a, s.dt_s, o, s.map.lanes.empty() ? nullptr : &lanes);
    VehicleCode v;
    const AgentState& a0 = a.states[0];
    if (is_ego) {
      v.region = kEgoRegion;
      v.distance = 0;
      v.direction = 0;
    } else {
      v.region = region_of_offset(a0.position(), 0.0, o.num_regions);
      v.distance = norm_bin(a0.position(), o.vehicle_distance_gap_m, vehicle_top,
                            [&](double d) { return distance_bin(d, o.vehicle_distance_gap_m, o.distance_range_m); });
      v.direction = static_cast<int>(direction_of(a0.heading_rad));
    }
    for (size_t k = 0; k < kNumSpeedSamples; ++k) {
      const int32_t t = speed_steps[k];
      v.speed[k] =
          (t >= 0 && t < T && a.states[static_cast<size_t>(t)].valid)
              ? (o.speed_from_positions ? speed_bin(speed_at(a, t, s.dt_s, true), o)
                                        : norm_bin(a.states[static_cast<size_t>(t)].velocity(), o.speed_gap_mps,
                                                   speed_top, [&](double v) { return speed_bin(v, o); }))
              : kMissing;
    }
    v.type = static_cast<int>(classify_trajectory(f, o));

    InteractionCode ic;  // the ego row stays all zeros
    if (!is_ego) {
      for (size_t k = 0; k < kNumSamples; ++k) {
        const int32_t t = speed_steps[k];
        const bool ok = t < T && a.states[static_cast<size_t>(t)].valid && ego.states[static_cast<size_t>(t)].valid;
        if (!ok) {
          ic.distance[k] = kMissing;
          ic.region[k] = kMissing;
          continue;
        }
        const AgentState& e = ego.states[static_cast<size_t>(t)];
        const Vec2 rel = a.states[static_cast<size_t>(t)].position() - e.position();
        ic.distance[k] = norm_bin(rel, o.interaction_distance_gap_m, interaction_top, [&](double d) {
          return distance_bin(d, o.interaction_distance_gap_m, o.distance_range_m);
        });
        ic.region[k] = region_of_offset(rel, e.heading_rad, o.num_regions);
      }
    }
    out.codes.vehicles.push_back(v);
    out.codes.interactions.push_back(ic);
    out.features.push_back(f);
  }
  out.codes.map = detail::map_code(o, lanes, &out.map);
  return out;
}

SceneCodes extract_codes(const Scene& scene, const CodeOptions& options) {
  return extract_codes_detailed(scene, options).codes;
}

}  // namespace itraj::codes
