#include "generate/placement.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "interacttraj/codes/extractor.h"
#include "interacttraj/core/error.h"

namespace itraj::generate::detail {

bool overlap(const BoxAxes& a, const BoxAxes& b) { return geometry::interiors_overlap(a, b, kOverlapToleranceM); }

BoxAxes inflated_box(Vec2 c, double heading, const BaselineOptions& o) {
  return geometry::box_axes(c, heading, o.length_m + o.clearance_longitudinal_m, o.width_m + o.clearance_lateral_m);
}

bool clear_of(const std::vector<BoxAxes>& placed, const BoxAxes& b) {
  for (const BoxAxes& p : placed) {
    if (overlap(p, b)) return false;
  }
  return true;
}

void fill_track(const std::vector<scene::AgentState>& states, const BaselineOptions& o, Track* out) {
  Track& tr = *out;
  tr.box.resize(states.size());
  tr.heading.assign(states.size(), 0.0);
  tr.valid.assign(states.size(), 0);
  tr.bounds = geometry::Bounds();
  for (size_t t = 0; t < states.size(); ++t) {
    const scene::AgentState& s = states[t];
    if (!s.valid) continue;
    tr.valid[t] = 1;
    tr.box[t] = geometry::box_axes(s.position(), s.heading_rad, o.length_m, o.width_m);
    tr.heading[t] = s.heading_rad;
    tr.bounds.add(s.position());
  }
}

int overlap_steps(const Track& cand, const std::vector<Track>& tracks, const BaselineOptions& o) {
  const double reach = std::hypot(o.length_m, o.width_m);  // two half diagonals
  std::vector<const Track*> near;
  for (const Track& tr : tracks) {
    const geometry::Bounds &a = tr.bounds, &b = cand.bounds;
    if (a.x0 > b.x1 + reach || b.x0 > a.x1 + reach || a.y0 > b.y1 + reach || b.y0 > a.y1 + reach) {
      continue;
    }
    near.push_back(&tr);
  }
  if (near.empty()) return 0;
  int n = 0;
  for (size_t t = 0; t < cand.box.size(); ++t) {
    if (!cand.valid[t]) continue;
    for (const Track* tr : near) {
      if (t < tr->valid.size() && tr->valid[t] && overlap(cand.box[t], tr->box[t])) {
        ++n;
        break;
      }
    }
  }
  return n;
}
double direction_heading(int direction) {
  switch (static_cast<Direction>(direction)) {
    case Direction::kParallelSame:
      return 0.0;
    case Direction::kParallelOpposite:
      return -kPi;
    case Direction::kPerpendicularUp:
      return kPi / 2;
    case Direction::kPerpendicularDown:
      return -kPi / 2;
  }
  return 0.0;
}

int region_difference(int a, int b, int n) {
  const int d = std::abs(a - b) % n;
  return std::min(d, n - d);
}

double mismatch_cost(int difference) {
  return difference == 0 ? 0.0 : kMismatchCost + kExtraBinCost * (difference - 1);
}
// ---- GeneratorState, RowPlacement -------------------------------------------------------------

GeneratorState::GeneratorState(const Map& map_, const LaneGraph& graph_, const CodeOptions& o_,
                               const BaselineOptions& bo_, int32_t T_, double dt_)
    : map(map_), graph(graph_), o(o_), bo(bo_), T(T_), dt(dt_), turn_threshold(o_.turn_min_heading_change_rad) {
  scratch.type = scene::AgentType::kVehicle;
  scratch.length_m = bo.length_m;
  scratch.width_m = bo.width_m;
}

RowPlacement::RowPlacement(GeneratorState& state, const codes::SceneCodes& codes, size_t row_index)
    : map(state.map),
      graph(state.graph),
      o(state.o),
      bo(state.bo),
      T(state.T),
      dt(state.dt),
      turn_threshold(state.turn_threshold),
      placed(state.placed),
      tracks(state.tracks),
      sample_buffer(state.sample_buffer),
      scratch(state.scratch),
      scene_codes(codes),
      row(row_index),
      vc(codes.vehicles[row_index]) {
  is_ego = row == 0;
  direction = is_ego ? 0 : vc.direction;
  is_stop = vc.type == static_cast<int>(TrajectoryType::kStop);
  want = wanted_turn(vc.type);
  lane_change = vc.type == static_cast<int>(TrajectoryType::kLeftLaneChange) ||
                vc.type == static_cast<int>(TrajectoryType::kRightLaneChange);
  lc_sign = vc.type == static_cast<int>(TrajectoryType::kLeftLaneChange) ? 1.0 : -1.0;
  rep.row = static_cast<int>(row);
  rep.turn_requested = want != 0;
  rep.lane_change_requested = lane_change;
}

scene::Agent RowPlacement::place() {
  read_interaction_code();
  make_speed_profiles();
  set_target();
  find_candidate_lanes();
  find_starts();
  find_routes();
  choose();
  return finish();
}

void RowPlacement::read_interaction_code() {
  // What the interaction code asks for, relative to the ego's generated track.
  if (!is_ego && bo.use_interaction_codes && row < scene_codes.interactions.size()) {
    const auto& ic = scene_codes.interactions[row];
    for (int k = 0; k < codes::kNumSamples; ++k) {
      const size_t kk = static_cast<size_t>(k);
      it.step[kk] = o.sample_step(k, dt);
      const bool in_window = it.step[kk] >= 0 && it.step[kk] < T;
      it.distance[kk] = in_window ? ic.distance[kk] : codes::kMissing;
      it.region[kk] = in_window ? ic.region[kk] : codes::kMissing;
      it.any = it.any || it.distance[kk] != codes::kMissing || it.region[kk] != codes::kMissing;
    }
  }
}

void RowPlacement::make_speed_profiles() {
  // Speed profiles: the bin centre first, then the alternatives (interaction rows only).
  motions = {motion_of(vc, T, dt, o, bo, bo.speed_bin_fraction)};
  if (it.any && !is_stop && bo.speed_fraction_spread > 0) {
    for (const double f :
         {bo.speed_bin_fraction - bo.speed_fraction_spread, bo.speed_bin_fraction + bo.speed_fraction_spread}) {
      const double fc = std::clamp(f, 0.05, 0.95);
      if (std::fabs(fc - bo.speed_bin_fraction) > 1e-9 &&
          std::none_of(motions.begin(), motions.end(), [&](const Motion& m) { return m.fraction == fc; })) {
        motions.push_back(motion_of(vc, T, dt, o, bo, fc));
      }
    }
  }
  travel = 0.0;
  for (const Motion& m : motions) travel = std::max(travel, m.s.back());
}

void RowPlacement::set_target() {
  target = {0, 0};
  if (!is_ego) {
    target =
        unit(codes::region_center_rad(vc.region, o.num_regions)) * ((vc.distance + 0.5) * o.vehicle_distance_gap_m);
  }
  // Cheap rejections first: direction, then the distance annulus with a margin, then the exact
  // bins.
  ring_lo = std::max(0.0, vc.distance * o.vehicle_distance_gap_m - 0.01);
  ring_hi = vc.distance >= o.max_vehicle_distance_bin() ? std::numeric_limits<double>::infinity()
                                                        : (vc.distance + 1) * o.vehicle_distance_gap_m + 0.01;
}

bool RowPlacement::bins_ok(Vec2 p, double heading) const {
  if (is_ego) return true;
  if (static_cast<int>(codes::direction_of(heading)) != vc.direction) return false;
  const double d2 = p.squared_norm();
  if (d2 < ring_lo * ring_lo || d2 > ring_hi * ring_hi) return false;
  return codes::region_of_offset(p, 0.0, o.num_regions) == vc.region &&
         codes::distance_bin(p.norm(), o.vehicle_distance_gap_m, o.distance_range_m) == vc.distance &&
         static_cast<int>(codes::direction_of(heading)) == vc.direction;
}

void RowPlacement::find_candidate_lanes() {
  const double reach = is_ego ? bo.ego_max_lane_distance_m : bo.max_snap_distance_m;
  auto add_cand = [&](size_t i, double max_dist) {
    const auto proj = graph.project(i, target, max_dist);
    if (!proj || proj->distance_m > max_dist) return;
    if (static_cast<int>(codes::direction_of(proj->heading_rad)) != direction) return;
    cands.push_back({i, proj->distance_m, proj->arc_length_m, proj->lateral_m});
  };
  for (size_t i = 0; i < map.lanes.size(); ++i) {
    if (graph.usable(i)) add_cand(i, reach);
  }
  auto by_distance = [](const LaneCand& a, const LaneCand& b) { return a.dist < b.dist; };
  std::stable_sort(cands.begin(), cands.end(), by_distance);
  if (!is_ego) {
    // The listed neighbours of the two nearest lanes, a little farther than the snap reach.
    const size_t n = std::min<size_t>(2, cands.size());
    for (size_t c = 0; c < n; ++c) {
      const Lane& l = map.lanes[cands[c].lane];
      for (const auto* ids : {&l.left_neighbors, &l.right_neighbors}) {
        for (const int64_t id : *ids) {
          const int f = graph.find(id);
          if (f < 0) continue;
          const size_t lane = static_cast<size_t>(f);
          if (std::any_of(cands.begin(), cands.end(), [&](const LaneCand& x) { return x.lane == lane; })) continue;
          add_cand(lane, reach + bo.neighbor_max_offset_m);
        }
      }
    }
    std::stable_sort(cands.begin(), cands.end(), by_distance);
  }
  if (cands.size() > static_cast<size_t>(bo.max_candidate_lanes))
    cands.resize(static_cast<size_t>(bo.max_candidate_lanes));
}

void RowPlacement::find_starts() {
  // Starts: every slide on the candidate lanes that keeps the bins; else the cell scan;
  // else the nearest foot; no lane: free starts along the class heading.
  for (const LaneCand& c : cands) {
    if (is_ego) {
      starts.push_back({static_cast<int64_t>(c.lane), c.s_foot, c.lateral, {}});
      continue;
    }
    for (int j = 0; j <= 2 * bo.slide_steps; ++j) {
      const int k = (j + 1) / 2 * (j % 2 == 1 ? 1 : -1);  // 0, +1, -1, +2, -2, ...
      const double sc = c.s_foot + k * bo.slide_step_m;
      if (sc < 0 || sc > graph.length(c.lane)) continue;
      const LanePose pose = graph.pose_at(c.lane, sc);
      if (bins_ok(pose.point, pose.heading_rad)) starts.push_back({static_cast<int64_t>(c.lane), sc, 0.0, {}});
    }
  }
  if (!is_ego && starts.empty()) {
    // Nothing near the target keeps the bins: the lane points inside the row's cell (its region,
    // distance bin and direction), per lane the one nearest the target and the nearest clear
    // one, clear ones and nearest lanes first.
    struct CellHit {
      size_t lane;
      double s, dist;
      bool clear;
    };
    std::vector<CellHit> hits;
    const double r_lo = vc.distance * o.vehicle_distance_gap_m;
    const double r_hi = vc.distance >= o.max_vehicle_distance_bin() ? std::numeric_limits<double>::infinity()
                                                                    : (vc.distance + 1) * o.vehicle_distance_gap_m;
    for (size_t i = 0; i < map.lanes.size(); ++i) {
      if (!graph.usable(i)) continue;
      if (graph.box_distance(i, {0, 0}) > r_hi + 1e-6 || graph.box_far(i, {0, 0}) < r_lo - 1e-6) continue;
      std::optional<CellHit> best_clear, best_any;
      const int n = static_cast<int>(std::ceil(graph.length(i) / bo.cell_scan_step_m));
      for (int k = 0; k <= n; ++k) {
        const double sc = std::min(graph.length(i), k * bo.cell_scan_step_m);
        const LanePose pose = graph.pose_at(i, sc);
        if (!bins_ok(pose.point, pose.heading_rad)) continue;
        const double d = distance(pose.point, target);
        if (!best_any || d < best_any->dist) best_any = CellHit{i, sc, d, false};
        if ((!best_clear || d < best_clear->dist) && clear_of(placed, inflated_box(pose.point, pose.heading_rad, bo))) {
          best_clear = CellHit{i, sc, d, true};
        }
      }
      if (best_clear) hits.push_back(*best_clear);
      if (best_any && (!best_clear || best_any->s != best_clear->s)) hits.push_back(*best_any);
    }
    std::stable_sort(hits.begin(), hits.end(),
                     [](const CellHit& a, const CellHit& b) { return a.clear != b.clear ? a.clear : a.dist < b.dist; });
    if (hits.size() > 2 * static_cast<size_t>(bo.max_candidate_lanes))
      hits.resize(2 * static_cast<size_t>(bo.max_candidate_lanes));
    for (const CellHit& h : hits) starts.push_back({static_cast<int64_t>(h.lane), h.s, 0.0, {}});
  }
  if (starts.empty() && !cands.empty()) {
    starts.push_back({static_cast<int64_t>(cands.front().lane), cands.front().s_foot, 0.0, {}});
    rep.bins_preserved = false;
    rep.note = "no position on a fitting lane keeps the code's region and distance bin";
  }
  free = starts.empty();
  free_heading = is_ego ? 0.0 : direction_heading(direction);
  if (free) {
    for (int j = 0; j <= (is_ego ? 0 : 2 * bo.slide_steps); ++j) {
      const int k = (j + 1) / 2 * (j % 2 == 1 ? 1 : -1);
      const Vec2 q = target + unit(free_heading) * (k * bo.slide_step_m);
      if (j == 0 || bins_ok(q, free_heading)) starts.push_back({-1, 0.0, 0.0, q});
    }
  }
}

void RowPlacement::find_routes() {
  // Routes per start lane (one list per lane, from the lane's start); routes that agree
  // over the distance driven are one.
  routes_of.assign(starts.size(), {});
  {
    std::vector<std::pair<int64_t, std::vector<size_t>>> lane_routes;  // lane -> route indices
    for (size_t si = 0; si < starts.size(); ++si) {
      const Start& st = starts[si];
      if (st.lane < 0) {
        routes_of[si].push_back(routes.size());
        routes.push_back(straight_route(st.p, free_heading, travel + 1.0));
        continue;
      }
      auto found =
          std::find_if(lane_routes.begin(), lane_routes.end(), [&](const auto& lr) { return lr.first == st.lane; });
      if (found == lane_routes.end()) {
        const size_t lane = static_cast<size_t>(st.lane);
        double s_min = graph.length(lane), s_max = 0.0;
        for (const Start& o2 : starts) {
          if (o2.lane != st.lane) continue;
          s_min = std::min(s_min, o2.s);
          s_max = std::max(s_max, o2.s);
        }
        const auto seqs = enumerate_routes(graph, lane, graph.length(lane) - s_max, travel + 20.0, want, turn_threshold,
                                           is_stop ? 1 : static_cast<size_t>(bo.max_routes));
        std::vector<std::vector<size_t>> prefixes;
        std::vector<size_t> ids;
        for (const auto& seq : seqs) {
          std::vector<size_t> prefix;
          double at = 0.0;
          for (const size_t l : seq) {
            if (at > s_max + travel + 1.0) break;
            prefix.push_back(l);
            at += graph.length(l);
          }
          if (std::find(prefixes.begin(), prefixes.end(), prefix) != prefixes.end()) continue;
          // The lanes driven on and one more (the tangent at the end of the last one).
          const std::vector<size_t> used(
              seq.begin(), seq.begin() + static_cast<std::ptrdiff_t>(std::min(seq.size(), prefix.size() + 1)));
          prefixes.push_back(std::move(prefix));
          ids.push_back(routes.size());
          routes.push_back(lane_route(graph, used, s_min, s_max + travel));
        }
        lane_routes.emplace_back(st.lane, std::move(ids));
        found = lane_routes.end() - 1;
      }
      routes_of[si] = found->second;
    }
  }
}

// Everything but the overlap term.
void RowPlacement::score_lower_bound(Candidate& c) const {
  const Track* ego_track = tracks.empty() ? nullptr : &tracks.front();
  const Start& st = starts[c.start];
  const Motion& m = motions[c.motion];
  Plan& plan = c.plan;
  plan.route = &routes[c.route];
  plan.on_lane = st.lane >= 0;
  plan.s0 = st.s - plan.route->origin;
  plan.offset0 = st.offset0;
  plan.still_heading = plan.on_lane ? 0.0 : free_heading;
  if (lane_change && !is_stop) {
    const auto off = neighbor_offset(plan, m, graph, lc_sign, dt, bo);
    plan.neighbor_found = off.has_value();
    plan.lc_offset = off ? *off : lc_sign * o.lane_width_m;
  }
  double h0 = 0.0;
  const Vec2 p0 = position_at(plan, m, 0, dt, is_ego, &h0);
  c.snap_m = is_ego ? std::fabs(st.offset0) : distance(p0, target);
  c.start_clear = is_ego || clear_of(placed, inflated_box(p0, h0, bo));
  double cost = kSnapCostPerM * c.snap_m + (c.start_clear ? 0.0 : kStartClearanceCost);
  if (lane_change && !is_stop && !plan.neighbor_found) cost += kNoNeighborCost;
  if (c.motion != 0) cost += kSpeedFractionCost;
  if (it.any && ego_track) {
    for (size_t k = 0; k < static_cast<size_t>(codes::kNumSamples); ++k) {
      const int32_t t = it.step[k];
      if (it.distance[k] == codes::kMissing && it.region[k] == codes::kMissing) continue;
      if (!m.valid[static_cast<size_t>(t)] || !ego_track->valid[static_cast<size_t>(t)]) continue;
      const Vec2 rel =
          (t == 0 ? p0 : position_at(plan, m, t, dt, is_ego)) - ego_track->box[static_cast<size_t>(t)].center;
      ++c.samples;
      if (it.distance[k] != codes::kMissing) {
        const int d = codes::distance_bin(rel.norm(), o.interaction_distance_gap_m, o.distance_range_m);
        const int diff = std::abs(d - it.distance[k]);
        c.mismatches += diff != 0;
        c.interaction_cost += mismatch_cost(diff);
      }
      if (it.region[k] != codes::kMissing) {
        const int r = codes::region_of_offset(rel, ego_track->heading[static_cast<size_t>(t)], o.num_regions);
        const int diff = region_difference(r, it.region[k], o.num_regions);
        c.mismatches += diff != 0;
        c.interaction_cost += mismatch_cost(diff);
      }
    }
  }
  c.lb = cost + c.interaction_cost;
}

void RowPlacement::run_pass(size_t motion_begin, size_t motion_end) {
  std::vector<Candidate> cs;
  for (size_t mi = motion_begin; mi < motion_end; ++mi) {
    for (size_t si = 0; si < starts.size(); ++si) {
      for (const size_t ri : routes_of[si]) {
        if (cs.size() >= kMaxCandidatesPerPass) break;
        Candidate c;
        c.start = si;
        c.route = ri;
        c.motion = mi;
        score_lower_bound(c);
        cs.push_back(c);
      }
    }
  }
  rep.candidates += static_cast<int>(cs.size());
  std::stable_sort(cs.begin(), cs.end(), [](const Candidate& a, const Candidate& b) { return a.lb < b.lb; });
  for (const Candidate& c : cs) {
    if (c.lb >= typed.cost) break;
    if (full_evaluations >= kMaxFullEvaluations) break;
    // Past the type-check limit only an untyped best can still improve.
    if (classifications >= kMaxClassifications && (typed.c || c.lb >= any.cost)) break;
    ++full_evaluations;
    sample(c.plan, motions[c.motion], is_ego, dt, &states, &sample_buffer);
    int ov = 0;
    if (!tracks.empty()) {
      fill_track(states, bo, &cand_track);
      ov = overlap_steps(cand_track, tracks, bo);
    }
    const double cost = c.lb + kOverlapStepCost * ov;
    if (cost >= typed.cost) continue;
    bool of_type = is_stop;
    if (!of_type && classifications < kMaxClassifications) {
      ++classifications;
      // A turn is decided without the lanes (Psi's turn rule does not read them).
      of_type = classify(states, dt, o, want != 0 ? nullptr : &map, &scratch) == vc.type;
    }
    if (of_type) {
      typed = {c, cost, ov};
    } else if (cost < any.cost) {
      any = {c, cost, ov};
    }
  }
}

void RowPlacement::choose() {
  run_pass(0, 1);
  if (motions.size() > 1) {
    const Best& so_far = typed.c ? typed : any;
    if (!so_far.c || so_far.c->interaction_cost > 0) run_pass(1, motions.size());
  }
}

scene::Agent RowPlacement::finish() {
  rep.type_reproduced = typed.c.has_value();
  const Best& best = typed.c ? typed : any;
  ITRAJ_ASSERT(best.c.has_value());
  const Candidate& chosen = *best.c;
  const Start& st = starts[chosen.start];
  sample(chosen.plan, motions[chosen.motion], is_ego, dt, &states, &sample_buffer);

  if (!free) {
    rep.placement = Placement::kLane;
    rep.lane_id = map.lanes[static_cast<size_t>(st.lane)].id;
    rep.overlaps_at_start = !chosen.start_clear;
  } else {
    rep.placement = Placement::kFree;
    rep.overlaps_at_start = !chosen.start_clear;
    if (rep.note.empty()) {
      rep.note = is_ego ? "no lane within ego_max_lane_distance_m fits the ego: straight along +x"
                        : "no lane within max_snap_distance_m fits the direction: free placement";
    }
  }
  rep.turn_found = want != 0 && rep.type_reproduced;
  rep.neighbor_lane_found = chosen.plan.neighbor_found;
  rep.lane_change_offset_m = chosen.plan.lc_offset;
  rep.speed_fraction = motions[chosen.motion].fraction;
  rep.interaction_samples = chosen.samples;
  rep.interaction_mismatches = chosen.mismatches;
  rep.overlap_steps = best.overlap_steps;
  rep.cost = best.cost;
  if (rep.note.empty() && !rep.type_reproduced) {
    rep.note =
        want != 0 ? "the lane graph offers no route with the wanted turn" : "no route gives the code's trajectory type";
  }
  if (rep.note.empty() && lane_change && !rep.neighbor_lane_found) {
    rep.note = "no neighbour lane on that side: offset by one lane width";
  }

  scene::Agent agent;
  agent.id = static_cast<int64_t>(row);
  agent.name = "V" + std::to_string(row + 1);
  agent.type = scene::AgentType::kVehicle;
  agent.length_m = bo.length_m;
  agent.width_m = bo.width_m;
  agent.height_m = bo.height_m;
  agent.states = std::move(states);
  const scene::AgentState& s0 = agent.states[0];
  rep.snap_distance_m = distance(s0.position(), target);
  if (!is_ego && rep.bins_preserved) rep.bins_preserved = bins_ok(s0.position(), s0.heading_rad);
  placed.push_back(inflated_box(s0.position(), s0.heading_rad, bo));
  tracks.emplace_back();
  fill_track(agent.states, bo, &tracks.back());
  return agent;
}

}  // namespace itraj::generate::detail
