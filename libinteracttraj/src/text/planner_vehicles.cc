// Planner phase 1. Vehicles: the parsed entities, plus those a count asks for (planner_state.h).
#include "planner.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>

#include "interacttraj/core/error.h"
#include "planner_state.h"

namespace itraj::text::detail {

void Planner::vehicles() {
  for (const Entity& e : st_.text.entities) {
    PlannedVehicle v;
    v.e = e;
    st_.vehicles.push_back(v);
  }
  const int cap = st_.options.max_vehicles;
  const MapRequest& m = st_.text.map;
  int n = static_cast<int>(st_.vehicles.size());
  if (m.total_vehicles && *m.total_vehicles > n) {
    const int add = std::min(*m.total_vehicles, cap) - n;
    for (int k = 0; k < add; ++k)
      add_vehicle("vehicle (added: the text asks for " + std::to_string(*m.total_vehicles) + " vehicles)");
    note(format("the text asks for %d vehicles in all (the ego included); added %d unplaced ones", *m.total_vehicles,
                add));
  } else if (m.total_vehicles && *m.total_vehicles < n) {
    note(format("the text says %d vehicles but describes %d; kept all %d", *m.total_vehicles, n, n));
  }
  // A vehicle of the ego's queue, in the ego's lane, `rel` the ego; standing when the ego stands.
  const auto add_queued = [&](const std::string& label, Rel rel, int group, int rank) {
    const int j = add_vehicle(label);
    Entity& e = st_.vehicles[static_cast<size_t>(j)].e;
    e.rel = rel;
    e.ref = kEgo;
    e.lane_offset = 0;
    e.group = group;
    e.group_rank = rank;
    if (st_.text.entities[kEgo].maneuver == Maneuver::kStationary) e.maneuver = Maneuver::kStationary;
  };
  if (m.queue_position > 1 && !m.queue_in_text) {
    // "we are the fourth car in the queue": three vehicles ahead of the ego in its lane.
    for (int k = 1; k < m.queue_position && static_cast<int>(st_.vehicles.size()) < cap; ++k) {
      add_queued(format("vehicle %d of the queue ahead of the ego (added)", k), Rel::kAhead, 1000, k - 1);
    }
    note(format("the ego is car %d of a queue: added %d ahead of it", m.queue_position, m.queue_position - 1));
  }
  if (m.queue_position >= 1 && m.queue_length > m.queue_position && !m.queue_in_text) {
    // "second in a line of three cars": the rest of the line behind the ego.
    for (int k = m.queue_position + 1; k <= m.queue_length && static_cast<int>(st_.vehicles.size()) < cap; ++k) {
      add_queued(format("vehicle %d of the queue, behind the ego (added)", k), Rel::kBehind, 1001,
                 k - m.queue_position - 1);
    }
    note(format("the ego is car %d of a queue of %d: added %d behind it", m.queue_position, m.queue_length,
                m.queue_length - m.queue_position));
  }
  if (m.jam) {
    int others = static_cast<int>(st_.vehicles.size()) - 1;
    if (others < 3 && !m.total_vehicles) {
      const int want = st_.rng.integer(4, 6);
      for (int k = others; k < want; ++k) add_vehicle("vehicle in the jam (added)");
      note(format("traffic jam: added %d vehicles around the ego", want - others));
    }
    for (PlannedVehicle& v : st_.vehicles) v.jam = true;
  }
  if (static_cast<int>(st_.vehicles.size()) > cap) {
    note(format("%zu vehicles, but the codes hold at most max_vehicles = %d; dropped the rest", st_.vehicles.size(),
                cap));
    impossible("codes", "vehicle_count",
               format("the text asks for %zu vehicles; the codes hold at most max_vehicles = %d (dropped the rest)",
                      st_.vehicles.size(), cap));
    st_.vehicles.resize(static_cast<size_t>(cap));
  }
}

int Planner::add_vehicle(const std::string& lab) {
  PlannedVehicle v;
  v.e.label = lab;
  v.e.noun = "vehicle";
  v.added = true;
  st_.vehicles.push_back(v);
  return static_cast<int>(st_.vehicles.size()) - 1;
}

}  // namespace itraj::text::detail
