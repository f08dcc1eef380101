#include "sources/sumo_side_inputs.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <tuple>

#include "interacttraj/core/error.h"
#include "interacttraj/sources/sumo_reader.h"
#include "sources/sumo_xml.h"

namespace itraj::sources::sumo_detail {

using scene::AgentType;

AgentType agent_type_of(const std::string& vclass) {
  if (vclass == "pedestrian") return AgentType::kPedestrian;
  if (vclass == "bicycle") return AgentType::kCyclist;
  return AgentType::kVehicle;
}

std::unordered_map<std::string, VType> read_vtypes(const std::vector<std::string>& files) {
  std::unordered_map<std::string, VType> out;
  for (const std::string& path : files) {
    XmlFile f(path);
    f.parse([&](std::string_view el, const Attrs& a) {
      if (el != "vType") return;
      VType t;
      t.vclass = f.str_or(a, "vClass", "passenger");
      sumo_vclass_size(t.vclass, &t.length, &t.width);
      t.length = f.num_or("vType", a, "length", t.length);
      t.width = f.num_or("vType", a, "width", t.width);
      ITRAJ_CHECK(t.length > 0 && t.width > 0, "%s: <vType> length %g / width %g must be > 0", f.where().c_str(),
                  t.length, t.width);
      out[f.str("vType", a, "id")] = t;
    });
  }
  return out;
}

std::vector<RawLaneChange> read_lanechanges(const std::string& path) {
  std::vector<RawLaneChange> out;
  XmlFile f(path);
  f.parse([&](std::string_view el, const Attrs& a) {
    if (el != "change") return;
    RawLaneChange c;
    c.vehicle = f.str("change", a, "id");
    c.time = f.num("change", a, "time");
    c.dir = static_cast<int>(f.num("change", a, "dir"));
    c.reason = f.str_or(a, "reason", "");
    c.line = f.line();
    if (c.dir != 0) out.push_back(std::move(c));
  });
  return out;
}

namespace {

// SUMO's SSM encounter types (MSDevice_SSM::EncounterType).
bool classify_encounter(int t, scene::ConflictType* type, int* first) {
  switch (t) {
    case 1:
      *type = scene::ConflictType::kFollowing;
      *first = -1;
      return true;
    case 2:
      *type = scene::ConflictType::kFollowing;
      *first = 1;
      return true;  // ego follows
    case 3:
      *type = scene::ConflictType::kFollowing;
      *first = 0;
      return true;  // ego leads
    case 5:
    case 8:
      *type = scene::ConflictType::kMerging;
      *first = -1;
      return true;
    case 6:
      *type = scene::ConflictType::kMerging;
      *first = 0;
      return true;  // ego leads
    case 7:
      *type = scene::ConflictType::kMerging;
      *first = 1;
      return true;
    case 9:
      *type = scene::ConflictType::kCrossing;
      *first = -1;
      return true;
    case 10:
      *type = scene::ConflictType::kCrossing;
      *first = 0;
      return true;  // ego leads
    case 11:
      *type = scene::ConflictType::kCrossing;
      *first = 1;
      return true;
    default:
      return false;
  }
}

}  // namespace

std::vector<RawConflict> read_ssm(const std::string& path, int64_t* duplicates) {
  std::vector<RawConflict> out;
  XmlFile f(path);
  bool in_conflict = false;
  struct Measure {
    bool has_time = false, has_type = false, has_value = false;
    double time = 0, type = 0, value = 0;
  } ttc, drac, pet;
  f.parse(
      [&](std::string_view el, const Attrs& a) {
        if (el == "conflict") {
          RawConflict c;
          c.ego = f.str("conflict", a, "ego");
          c.foe = f.str("conflict", a, "foe");
          c.begin = f.num("conflict", a, "begin");
          c.line = f.line();
          out.push_back(std::move(c));
          in_conflict = true;
          ttc = drac = pet = Measure{};
          return;
        }
        if (!in_conflict) return;
        Measure* m = el == "minTTC" ? &ttc : el == "maxDRAC" ? &drac : el == "PET" ? &pet : nullptr;
        if (m == nullptr) return;
        m->has_time = f.num_opt(el, a, "time", &m->time);
        m->has_type = f.num_opt(el, a, "type", &m->type);
        m->has_value = f.num_opt(el, a, "value", &m->value);
      },
      [&](std::string_view el) {
        if (el != "conflict" || !in_conflict) return;
        in_conflict = false;
        RawConflict& c = out.back();
        bool typed = false;
        for (const Measure* m : {&ttc, &drac, &pet}) {
          if (!typed && m->has_type) typed = classify_encounter(static_cast<int>(m->type), &c.type, &c.first);
        }
        c.ttc = ttc.has_value ? ttc.value : -1.0;
        c.pet = pet.has_value ? pet.value : -1.0;
        c.step_time = ttc.has_time ? ttc.time : pet.has_time ? pet.time : c.begin;
      });
  // Both vehicles of a pair carry a device and report the same conflict: keep one.
  std::set<std::tuple<std::string, std::string, int, int64_t>> seen;
  std::vector<RawConflict> kept;
  for (RawConflict& c : out) {
    const auto key = std::make_tuple(std::min(c.ego, c.foe), std::max(c.ego, c.foe), static_cast<int>(c.type),
                                     std::llround(c.step_time * 1000));
    if (!seen.insert(key).second) {
      ++*duplicates;
      continue;
    }
    kept.push_back(std::move(c));
  }
  return kept;
}

std::unordered_map<std::string, TlsTimeline> read_tls_states(const std::string& path) {
  std::unordered_map<std::string, TlsTimeline> out;
  XmlFile f(path);
  f.parse([&](std::string_view el, const Attrs& a) {
    if (el != "tlsState") return;
    TlsTimeline& tl = out[f.str("tlsState", a, "id")];
    const double t = f.num("tlsState", a, "time");
    ITRAJ_CHECK(tl.times.empty() || t >= tl.times.back(), "%s: <tlsState time=\"%g\"> goes back in time",
                f.where().c_str(), t);
    tl.times.push_back(t);
    tl.states.push_back(f.str("tlsState", a, "state"));
  });
  return out;
}

}  // namespace itraj::sources::sumo_detail
