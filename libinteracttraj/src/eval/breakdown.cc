// Label types, interaction rules and code consistency (eval/breakdown.h; docs/evaluation.md).
#include "interacttraj/eval/breakdown.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <tuple>

namespace itraj::eval {

using codes::kMissing;
using codes::TrajectoryType;

// ---- Label types ------------------------------------------------------------------------------------

bool has_labels(const scene::Scene& s) { return s.provenance.source == "sumo" || !s.labels.empty(); }

std::vector<std::string> label_types(const scene::Scene& s, double min_passage_s) {
  const size_t n = s.agents.size();
  std::vector<std::string> out(n);
  if (!has_labels(s)) return out;
  const int32_t T = s.num_steps;
  const int32_t min_steps = std::max<int32_t>(1, static_cast<int32_t>(std::lround(min_passage_s / s.dt_s)));
  // Priority per agent: 3 turn passage, 2 lane change, 1 straight passage, 0 none.
  std::vector<int> rank(n, 0);
  auto set = [&](int32_t agent, int r, const char* name) {
    if (agent < 0 || static_cast<size_t>(agent) >= n) return;
    if (r > rank[static_cast<size_t>(agent)]) {
      rank[static_cast<size_t>(agent)] = r;
      out[static_cast<size_t>(agent)] = name;
    }
  };
  for (const auto& p : s.labels.junction_passages) {
    const int32_t a = std::max<int32_t>(p.enter_step, 0), b = std::min<int32_t>(p.exit_step, T - 1);
    if (b - a + 1 < min_steps) continue;
    if (p.roundabout) {
      set(p.agent, 3, "roundabout");
      continue;
    }
    switch (p.direction) {
      case scene::TurnDirection::kLeft:
        set(p.agent, 3, "left-turn");
        break;
      case scene::TurnDirection::kRight:
        set(p.agent, 3, "right-turn");
        break;
      case scene::TurnDirection::kTurnaround:
        set(p.agent, 3, "turnaround");
        break;
      case scene::TurnDirection::kPartlyLeft:
        set(p.agent, 3, "partly-left");
        break;
      case scene::TurnDirection::kPartlyRight:
        set(p.agent, 3, "partly-right");
        break;
      case scene::TurnDirection::kStraight:
        set(p.agent, 1, "straight");
        break;
    }
  }
  for (const auto& lc : s.labels.lane_changes) {
    if (lc.step < 0 || lc.step >= T) continue;
    set(lc.agent, 2, lc.direction == scene::LaneChangeDirection::kLeft ? "left-change-lane" : "right-change-lane");
  }
  for (size_t i = 0; i < n; ++i) {
    if (rank[i] == 0) out[i] = "no-label";
  }
  return out;
}

// ---- Interactions ---------------------------------------------------------------------------------

const char* to_string(InteractionType t) {
  switch (t) {
    case InteractionType::kOvertake:
      return "overtake";
    case InteractionType::kMerge:
      return "merge";
    case InteractionType::kYield:
      return "yield";
    case InteractionType::kFollow:
      return "follow";
  }
  return "?";
}

namespace {

// Region geometry for any number of regions: the centre bearing decides.
struct Regions {
  int n;
  int back;  // the region that contains the bearing pi (straight behind)
  explicit Regions(int n_) : n(n_), back(codes::region_of(geometry::kPi, n_)) {}
  [[nodiscard]] double bearing(int r) const { return codes::region_center_rad(r, n); }
  [[nodiscard]] bool front_half(int r) const { return std::fabs(bearing(r)) < geometry::kPi / 2 - 1e-9; }
  [[nodiscard]] bool back_half(int r) const { return std::fabs(bearing(r)) > geometry::kPi / 2 + 1e-9; }
  // > 0 left of the ego, < 0 right, 0 straight ahead/behind (within a tolerance).
  [[nodiscard]] int side(int r) const {
    const double s = std::sin(bearing(r));
    return s > 1e-9 ? 1 : s < -1e-9 ? -1 : 0;
  }
};

bool all_valid(const codes::InteractionCode& ic) {
  for (int k = 0; k < codes::kNumSamples; ++k) {
    if (ic.distance[static_cast<size_t>(k)] == kMissing || ic.region[static_cast<size_t>(k)] == kMissing) return false;
  }
  return true;
}

bool moving_throughout(const codes::VehicleCode& v) {
  for (int k = 0; k < codes::kNumSamples; ++k) {
    if (v.speed[static_cast<size_t>(k)] == kMissing || v.speed[static_cast<size_t>(k)] < 1) return false;
  }
  return true;
}

int max_speed_bin(const codes::VehicleCode& v) {
  int m = -1;
  for (const int s : v.speed) m = std::max(m, s);
  return m;
}

// Slows to a standstill: a speed bin >= 1 followed later by a bin 0.
bool comes_to_a_stop(const codes::VehicleCode& v) {
  bool moved = false;
  for (const int s : v.speed) {
    if (s == kMissing) continue;
    if (s >= 1) moved = true;
    if (s == 0 && moved) return true;
  }
  return false;
}

bool is_parallel(int direction) {
  return direction == static_cast<int>(codes::Direction::kParallelSame) ||
         direction == static_cast<int>(codes::Direction::kParallelOpposite);
}

// Largest distance bin whose whole range lies below `metres`.
int bins_below(double metres, double gap) {
  return static_cast<int>(std::floor(metres / gap + codes::kBinTolerance)) - 1;
}

}  // namespace

std::vector<Interaction> detect_interactions(const scene::Scene& s, const codes::ExtractedCodes& psi,
                                             const codes::CodeOptions& o, const InteractionOptions& rules) {
  std::vector<Interaction> out;
  const auto& rows = psi.codes.vehicles;
  const auto& inter = psi.codes.interactions;
  const Regions R(o.num_regions);
  if (!rows.empty() && psi.agent_indices.size() == rows.size() && inter.size() == rows.size()) {
    const int32_t ego = psi.agent_indices[0];
    const codes::VehicleCode& ev = rows[0];
    const int follow_bin = bins_below(rules.follow_max_distance_m, o.interaction_distance_gap_m);
    const int merge_bin = bins_below(rules.merge_max_distance_m, o.interaction_distance_gap_m);
    for (size_t r = 1; r < rows.size(); ++r) {
      const codes::VehicleCode& v = rows[r];
      const codes::InteractionCode& ic = inter[r];
      const int32_t agent = psi.agent_indices[r];
      const bool same = v.direction == static_cast<int>(codes::Direction::kParallelSame);
      // First and last valid samples.
      int first = -1, last = -1;
      for (int k = 0; k < codes::kNumSamples; ++k) {
        if (ic.region[static_cast<size_t>(k)] == kMissing) continue;
        if (first < 0) first = k;
        last = k;
      }
      // follow: steady distance straight behind / ahead, both moving.
      if (same && all_valid(ic) && moving_throughout(v) && moving_throughout(ev)) {
        const auto [dmin, dmax] = std::minmax_element(ic.distance.begin(), ic.distance.end());
        const bool steady = *dmin == *dmax && *dmax <= follow_bin;
        const bool behind = std::all_of(ic.region.begin(), ic.region.end(), [&](int p) { return p == R.back; });
        const bool ahead = std::all_of(ic.region.begin(), ic.region.end(), [](int p) { return p == 0; });
        if (steady && behind) out.push_back({InteractionType::kFollow, agent, ego, false});
        if (steady && ahead) out.push_back({InteractionType::kFollow, ego, agent, false});
      }
      // overtake: from the back half to the front half (it passes the ego) or the reverse (the
      // ego passes it); the one overtaken must move at some sample.
      if (same && first >= 0) {
        bool passes_ego = false, passed_by_ego = false;
        for (int a = first; a <= last; ++a) {
          for (int b = a + 1; b <= last; ++b) {
            const int pa = ic.region[static_cast<size_t>(a)], pb = ic.region[static_cast<size_t>(b)];
            if (pa == kMissing || pb == kMissing) continue;
            if (R.back_half(pa) && R.front_half(pb)) passes_ego = true;
            if (R.front_half(pa) && R.back_half(pb)) passed_by_ego = true;
          }
        }
        if (passes_ego && max_speed_bin(ev) >= 1) out.push_back({InteractionType::kOvertake, agent, ego, false});
        if (passed_by_ego && max_speed_bin(v) >= 1) out.push_back({InteractionType::kOvertake, ego, agent, false});
      }
      // merge: a lane change that ends directly ahead of (or, for the ego, directly in front of)
      // the other, coming from the side the change moves away from.
      if (same && first >= 0 && last > first) {
        const int p0 = ic.region[static_cast<size_t>(first)], p1 = ic.region[static_cast<size_t>(last)];
        const bool close = ic.distance[static_cast<size_t>(last)] <= merge_bin;
        const int v_from = v.type == static_cast<int>(TrajectoryType::kLeftLaneChange)    ? -1
                           : v.type == static_cast<int>(TrajectoryType::kRightLaneChange) ? 1
                                                                                          : 0;
        if (v_from != 0 && close && R.side(p0) == v_from && p1 == 0) {
          out.push_back({InteractionType::kMerge, agent, ego, false});
        }
        // The ego changes lanes to the left: the other starts on the ego's left and ends straight
        // behind it.
        const int e_to = ev.type == static_cast<int>(TrajectoryType::kLeftLaneChange)    ? 1
                         : ev.type == static_cast<int>(TrajectoryType::kRightLaneChange) ? -1
                                                                                         : 0;
        if (e_to != 0 && close && R.side(p0) == e_to && p1 == R.back) {
          out.push_back({InteractionType::kMerge, ego, agent, false});
        }
      }
    }
    // yield: near an intersection, a vehicle slows to a standstill while a crossing vehicle moves.
    if (psi.codes.map.has_intersection()) {
      for (size_t a = 0; a < rows.size(); ++a) {
        if (!comes_to_a_stop(rows[a])) continue;
        const int dir_a = a == 0 ? 0 : rows[a].direction;
        for (size_t b = 0; b < rows.size(); ++b) {
          if (b == a) continue;
          const int dir_b = b == 0 ? 0 : rows[b].direction;
          // Directions are relative to the ego, so the pair crosses when exactly one is parallel.
          if (is_parallel(dir_a) == is_parallel(dir_b)) continue;
          if (max_speed_bin(rows[b]) < rules.yield_min_crossing_speed_bin) continue;
          out.push_back({InteractionType::kYield, psi.agent_indices[a], psi.agent_indices[b], false});
          break;
        }
      }
    }
  }
  // Label rules.
  const int32_t n_agents = static_cast<int32_t>(s.agents.size());
  auto ok = [&](int32_t i) { return i >= 0 && i < n_agents; };
  const int32_t T = s.num_steps;
  const int32_t follow_steps =
      std::max<int32_t>(1, static_cast<int32_t>(std::lround(rules.follow_min_duration_s / s.dt_s)));
  for (const auto& f : s.labels.follows) {
    const int32_t a = std::max<int32_t>(f.start_step, 0), b = std::min<int32_t>(f.end_step, T - 1);
    if (!ok(f.follower) || !ok(f.leader) || b - a + 1 < follow_steps) continue;
    out.push_back({InteractionType::kFollow, f.follower, f.leader, true});
  }
  for (const auto& c : s.labels.conflicts) {
    if (!ok(c.agent_a) || !ok(c.agent_b)) continue;
    if (c.type == scene::ConflictType::kMerging) {
      out.push_back({InteractionType::kMerge, c.agent_a, c.agent_b, true});
      out.push_back({InteractionType::kMerge, c.agent_b, c.agent_a, true});
    } else if (c.type == scene::ConflictType::kCrossing && (c.first_agent == c.agent_a || c.first_agent == c.agent_b)) {
      const int32_t second = c.first_agent == c.agent_a ? c.agent_b : c.agent_a;
      out.push_back({InteractionType::kYield, second, c.first_agent, true});
    }
  }
  auto key = [](const Interaction& i) {
    return std::make_tuple(static_cast<int>(i.type), i.actor, i.other, i.from_label);
  };
  std::sort(out.begin(), out.end(), [&](const Interaction& a, const Interaction& b) { return key(a) < key(b); });
  out.erase(
      std::unique(out.begin(), out.end(), [&](const Interaction& a, const Interaction& b) { return key(a) == key(b); }),
      out.end());
  return out;
}

// ---- Consistency ------------------------------------------------------------------------------------

double FieldAgreement::fraction() const {
  return total > 0 ? static_cast<double>(agree) / static_cast<double>(total) : std::numeric_limits<double>::quiet_NaN();
}

const std::vector<std::string>& consistency_fields() {
  static const std::vector<std::string> k = {"map_same_direction_lanes",
                                             "map_opposite_lanes",
                                             "map_perpendicular_up_lanes",
                                             "map_perpendicular_down_lanes",
                                             "map_intersection_distance",
                                             "map_ego_lane",
                                             "vehicle_region",
                                             "vehicle_distance",
                                             "vehicle_direction",
                                             "vehicle_speed",
                                             "vehicle_type",
                                             "interaction_distance",
                                             "interaction_region",
                                             "vehicle_speed_within_one",
                                             "interaction_final_region"};
  return k;
}

namespace {
// Views of fields already counted (a looser speed test, the last region sample): reported
// beside them, left out of overall().
bool derived_field(const std::string& k) { return k == "vehicle_speed_within_one" || k == "interaction_final_region"; }
}  // namespace

void Consistency::merge(const Consistency& o) {
  for (const auto& [k, v] : o.fields) fields[k].merge(v);
}

FieldAgreement Consistency::overall() const {
  FieldAgreement a;
  for (const auto& [k, v] : fields) {
    if (!derived_field(k)) a.merge(v);
  }
  return a;
}

void add_consistency(const codes::SceneCodes& target, const codes::ExtractedCodes& gen, Consistency* out) {
  auto count = [&](const std::string& field, bool agree) {
    FieldAgreement& f = out->fields[field];
    ++f.total;
    if (agree) ++f.agree;
  };
  const auto tm = target.map.to_array(), gm = gen.codes.map.to_array();
  for (int k = 0; k < codes::kMapCodeLength; ++k) {
    count(consistency_fields()[static_cast<size_t>(k)], tm[static_cast<size_t>(k)] == gm[static_cast<size_t>(k)]);
  }
  for (size_t r = 0; r < target.vehicles.size(); ++r) {
    int gr = -1;
    for (size_t j = 0; j < gen.agent_indices.size(); ++j) {
      if (gen.agent_indices[j] == static_cast<int32_t>(r)) {
        gr = static_cast<int>(j);
        break;
      }
    }
    const codes::VehicleCode& tv = target.vehicles[r];
    const bool have = gr >= 0 && static_cast<size_t>(gr) < gen.codes.vehicles.size();
    const codes::VehicleCode gv = have ? gen.codes.vehicles[static_cast<size_t>(gr)] : codes::VehicleCode{};
    if (r > 0) {
      count("vehicle_region", have && tv.region == gv.region);
      count("vehicle_distance", have && tv.distance == gv.distance);
      count("vehicle_direction", have && tv.direction == gv.direction);
    }
    for (int k = 0; k < codes::kNumSpeedSamples; ++k) {
      const int ts = tv.speed[static_cast<size_t>(k)], gs = gv.speed[static_cast<size_t>(k)];
      count("vehicle_speed", have && ts == gs);
      if (ts != codes::kMissing) {
        count("vehicle_speed_within_one", have && gs != codes::kMissing && std::abs(ts - gs) <= 1);
      }
    }
    count("vehicle_type", have && tv.type == gv.type);
    if (r > 0 && r < target.interactions.size()) {
      const codes::InteractionCode& ti = target.interactions[r];
      const bool have_i = have && static_cast<size_t>(gr) < gen.codes.interactions.size();
      const codes::InteractionCode gi =
          have_i ? gen.codes.interactions[static_cast<size_t>(gr)] : codes::InteractionCode{};
      for (int k = 0; k < codes::kNumSamples; ++k) {
        count("interaction_distance",
              have_i && ti.distance[static_cast<size_t>(k)] == gi.distance[static_cast<size_t>(k)]);
        count("interaction_region", have_i && ti.region[static_cast<size_t>(k)] == gi.region[static_cast<size_t>(k)]);
      }
      const int tf = ti.region[codes::kNumSamples - 1];
      if (tf != codes::kMissing) {
        count("interaction_final_region", have_i && tf == gi.region[codes::kNumSamples - 1]);
      }
    }
  }
}

}  // namespace itraj::eval
