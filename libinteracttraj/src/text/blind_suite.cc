// Blind suites: predicates over the codes (blind_suite.h) and the runner behind
// bench_interpret --blind.
#include "interacttraj/text/blind_suite.h"

#include <algorithm>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "interacttraj/codes/text_format.h"
#include "interacttraj/core/error.h"

namespace itraj::text {

namespace {

using nlohmann::json;

const std::set<std::string>& vehicle_fields() {
  static const std::set<std::string> k = {"type",         "direction",         "start_region",
                                          "final_region", "initial_speed_bin", "final_speed_bin",
                                          "speed_trend",  "stopped_at_end"};
  return k;
}
const std::set<std::string>& map_fields() {
  static const std::set<std::string> k = {"same_direction_lanes",     "opposite_lanes",        "perpendicular_up_lanes",
                                          "perpendicular_down_lanes", "intersection_distance", "ego_lane_from_right",
                                          "has_intersection"};
  return k;
}

/// An int value form: int (equal), list (one of), {"min", "max"} (inclusive).
bool int_holds(const json& want, int got) {
  if (want.is_number_integer()) return got == want.get<int>();
  if (want.is_array()) {
    for (const auto& w : want) {
      if (w.is_number_integer() && w.get<int>() == got) return true;
    }
    return false;
  }
  if (want.is_object()) {
    if (want.contains("min") && got < want["min"].get<int>()) return false;
    if (want.contains("max") && got > want["max"].get<int>()) return false;
    return true;
  }
  ITRAJ_FAIL("blind predicate: expected an int, a list or {min, max}, found %s", want.dump().c_str());
}

bool string_holds(const json& want, const std::string& got) {
  if (want.is_string()) return want.get<std::string>() == got;
  if (want.is_array()) {
    for (const auto& w : want) {
      if (w.is_string() && w.get<std::string>() == got) return true;
    }
    return false;
  }
  ITRAJ_FAIL("blind predicate: expected a string or a list of strings, found %s", want.dump().c_str());
}

bool bool_holds(const json& want, bool got) {
  ITRAJ_CHECK(want.is_boolean(), "blind predicate: expected true or false, found %s", want.dump().c_str());
  return want.get<bool>() == got;
}

std::string trend_of(const codes::VehicleCode& v) {
  const int a = v.speed.front(), b = v.speed.back();
  return b > a ? "increasing" : b < a ? "decreasing" : "constant";
}

/// The constraints of C that row `row` breaks, as "field (got x)".
std::vector<std::string> vehicle_misses(const json& c, const codes::SceneCodes& sc, size_t row) {
  ITRAJ_CHECK(c.is_object(), "blind predicate: vehicle constraints must be an object, found %s", c.dump().c_str());
  const codes::VehicleCode& v = sc.vehicles[row];
  const int last = codes::kNumSamples - 1;
  std::vector<std::string> miss;
  for (const auto& [k, want] : c.items()) {
    ITRAJ_CHECK(vehicle_fields().count(k) > 0, "blind predicate: unknown vehicle field '%s'", k.c_str());
    bool ok = true;
    std::string got;
    if (k == "type") {
      ok = int_holds(want, v.type);
      got = std::to_string(v.type);
    } else if (k == "direction") {
      ok = int_holds(want, v.direction);
      got = std::to_string(v.direction);
    } else if (k == "start_region") {
      const int r = row < sc.interactions.size() && row > 0 ? sc.interactions[row].region[0] : v.region;
      ok = int_holds(want, v.region) && int_holds(want, r);
      got = std::to_string(v.region);
    } else if (k == "final_region") {
      const int r = row < sc.interactions.size() ? sc.interactions[row].region[static_cast<size_t>(last)] : -99;
      ok = int_holds(want, r);
      got = std::to_string(r);
    } else if (k == "initial_speed_bin") {
      ok = int_holds(want, v.speed.front());
      got = std::to_string(v.speed.front());
    } else if (k == "final_speed_bin") {
      ok = int_holds(want, v.speed.back());
      got = std::to_string(v.speed.back());
    } else if (k == "speed_trend") {
      got = trend_of(v);
      ok = string_holds(want, got);
    } else if (k == "stopped_at_end") {
      ok = bool_holds(want, v.speed.back() == 0);
      got = v.speed.back() == 0 ? "true" : "false";
    }
    if (!ok) miss.push_back(k + " " + got);
  }
  return miss;
}

std::string row_name(size_t row) { return "V" + std::to_string(row + 1); }

}  // namespace

PredicateCheck check_predicate(const std::string& predicate_json, const codes::SceneCodes& sc) {
  PredicateCheck out;
  out.predicate = predicate_json;
  json p;
  try {
    p = json::parse(predicate_json);
  } catch (const json::exception& e) {
    ITRAJ_FAIL("blind predicate: not JSON: %s (%s)", predicate_json.c_str(), e.what());
  }
  ITRAJ_CHECK(p.is_object() && p.size() == 1, "blind predicate: expected an object with one key, found %s",
              predicate_json.c_str());
  const std::string key = p.begin().key();
  const json& v = p.begin().value();
  const size_t n = sc.vehicles.size();
  if (key == "num_vehicles") {
    out.pass = int_holds(v, static_cast<int>(n));
    if (!out.pass) out.detail = format("%zu rows", n);
  } else if (key == "ego") {
    ITRAJ_CHECK(n >= 1, "blind predicate: codes without an ego row");
    const auto miss = vehicle_misses(v, sc, 0);
    out.pass = miss.empty();
    if (!out.pass) {
      out.detail = "V1:";
      for (const auto& m : miss) out.detail += " " + m;
    }
  } else if (key == "exists") {
    size_t best = 0, best_misses = SIZE_MAX;
    std::vector<std::string> best_list;
    for (size_t r = 1; r < n; ++r) {
      const auto miss = vehicle_misses(v, sc, r);
      if (miss.empty()) {
        out.pass = true;
        break;
      }
      if (miss.size() < best_misses) {
        best = r;
        best_misses = miss.size();
        best_list = miss;
      }
    }
    if (n <= 1) (void)vehicle_misses(v, sc, 0);  // validates the field names even with no rows
    if (!out.pass) {
      if (n <= 1) {
        out.detail = "no non-ego row";
      } else {
        out.detail = "no non-ego row matches; closest " + row_name(best) + ":";
        for (const auto& m : best_list) out.detail += " " + m;
      }
    }
  } else if (key == "count") {
    ITRAJ_CHECK(v.is_object() && v.contains("where"),
                "blind predicate: count needs {\"where\": C, \"min\", \"max\"}: %s", predicate_json.c_str());
    for (const auto& [k, _] : v.items()) {
      ITRAJ_CHECK(k == "where" || k == "min" || k == "max", "blind predicate: unknown count field '%s'", k.c_str());
    }
    int count = 0;
    (void)vehicle_misses(v["where"], sc, 0);  // validates the field names
    for (size_t r = 1; r < n; ++r) count += vehicle_misses(v["where"], sc, r).empty() ? 1 : 0;
    json range = json::object();
    if (v.contains("min")) range["min"] = v["min"];
    if (v.contains("max")) range["max"] = v["max"];
    out.pass = int_holds(range, count);
    if (!out.pass) out.detail = format("%d matching rows", count);
  } else if (key == "map") {
    ITRAJ_CHECK(v.is_object(), "blind predicate: map needs an object: %s", predicate_json.c_str());
    const codes::MapCode& m = sc.map;
    std::vector<std::string> miss;
    for (const auto& [k, want] : v.items()) {
      ITRAJ_CHECK(map_fields().count(k) > 0, "blind predicate: unknown map field '%s'", k.c_str());
      bool ok = true;
      int got = 0;
      if (k == "has_intersection") {
        ok = bool_holds(want, m.has_intersection());
        got = m.has_intersection() ? 1 : 0;
      } else {
        got = k == "same_direction_lanes"       ? m.same_direction_lanes
              : k == "opposite_lanes"           ? m.opposite_lanes
              : k == "perpendicular_up_lanes"   ? m.perpendicular_up_lanes
              : k == "perpendicular_down_lanes" ? m.perpendicular_down_lanes
              : k == "intersection_distance"    ? m.intersection_distance
                                                : m.ego_lane;
        ok = int_holds(want, got);
      }
      if (!ok) miss.push_back(format("%s %d", k.c_str(), got));
    }
    out.pass = miss.empty();
    if (!out.pass) {
      out.detail = "Map:";
      for (const auto& s : miss) out.detail += " " + s;
    }
  } else {
    ITRAJ_FAIL("blind predicate: unknown kind '%s' (expected num_vehicles, ego, exists, count or map)", key.c_str());
  }
  return out;
}

std::vector<BlindCase> load_blind_suite(const std::string& path) {
  std::ifstream in(path);
  ITRAJ_CHECK(in.good(), "blind suite: cannot open '%s'", path.c_str());
  json j;
  try {
    j = json::parse(in);
  } catch (const json::exception& e) {
    ITRAJ_FAIL("blind suite '%s': not JSON (%s)", path.c_str(), e.what());
  }
  ITRAJ_CHECK(j.is_object() && j.contains("cases") && j["cases"].is_array(),
              "blind suite '%s': expected {\"cases\": [...]}", path.c_str());
  std::vector<BlindCase> out;
  const codes::SceneCodes probe = [] {
    codes::SceneCodes c;
    c.vehicles.resize(2);
    c.interactions.resize(2);
    return c;
  }();
  for (const auto& c : j["cases"]) {
    BlindCase b;
    try {
      b.id = c.at("id").get<std::string>();
      b.category = c.contains("category") ? c["category"].get<std::string>() : "uncategorised";
      b.text = c.at("text").get<std::string>();
      for (const auto& p : c.at("expect")) b.predicates.push_back(p.dump());
    } catch (const json::exception& e) {
      ITRAJ_FAIL("blind suite '%s': case %zu: %s", path.c_str(), out.size() + 1, e.what());
    }
    for (const auto& p : b.predicates) {
      try {
        (void)check_predicate(p, probe);  // a malformed predicate is an error now, not a silent miss
      } catch (const Error& e) {
        ITRAJ_FAIL("blind suite '%s': case %s: %s", path.c_str(), b.id.c_str(), e.what());
      }
    }
    out.push_back(std::move(b));
  }
  return out;
}

std::vector<BlindCaseResult> run_blind_suite(const std::vector<BlindCase>& cases, int seeds,
                                             const codes::CodeOptions& options, const InterpretOptions& interpret) {
  std::vector<BlindCaseResult> out;
  for (const BlindCase& c : cases) {
    BlindCaseResult r;
    r.c = &c;
    for (int s = 0; s < std::max(1, seeds); ++s) {
      InterpretOptions io = interpret;
      io.seed = static_cast<uint64_t>(s);
      InterpretResult ir;
      try {
        ir = interpret_offline(c.text, options, io);
      } catch (const std::exception& e) {
        r.pass = false;
        r.failed_seed = io.seed;
        r.error = e.what();
        break;
      }
      std::vector<PredicateCheck> failed;
      for (const auto& p : c.predicates) {
        PredicateCheck pc = check_predicate(p, ir.codes);
        if (!pc.pass) failed.push_back(std::move(pc));
      }
      r.result = std::move(ir);
      if (!failed.empty()) {
        r.pass = false;
        r.failed_seed = io.seed;
        r.failed = std::move(failed);
        break;
      }
    }
    out.push_back(std::move(r));
  }
  return out;
}

std::string blind_report(const std::vector<BlindCaseResult>& results, int seeds, bool list_failures) {
  std::map<std::string, std::pair<int, int>> by_cat;  // category -> (passed, total)
  int passed = 0;
  for (const auto& r : results) {
    auto& c = by_cat[r.c->category];
    c.second += 1;
    if (r.pass) {
      c.first += 1;
      passed += 1;
    }
  }
  const int total = static_cast<int>(results.size());
  std::string s = format("blind suite: %d/%d cases pass (%.1f%%), every predicate under seeds 0-%d\n\n", passed, total,
                         100.0 * passed / std::max(1, total), std::max(1, seeds) - 1);
  s += "| category | pass | cases | rate |\n|---|---|---|---|\n";
  for (const auto& [cat, pt] : by_cat) {
    s += format("| %s | %d | %d | %.0f%% |\n", cat.c_str(), pt.first, pt.second,
                100.0 * pt.first / std::max(1, pt.second));
  }
  if (!list_failures) return s;
  s += "\nfailures:\n";
  for (const auto& r : results) {
    if (r.pass) continue;
    s += format("\n[%s] %s (seed %llu): \"%s\"\n", r.c->id.c_str(), r.c->category.c_str(),
                static_cast<unsigned long long>(r.failed_seed), r.c->text.c_str());
    if (!r.error.empty()) {
      s += "  error: " + r.error + "\n";
      continue;
    }
    for (const auto& f : r.failed) s += "  failed: " + f.predicate + "  -> " + f.detail + "\n";
    std::string codes = codes::to_text(r.result.codes);
    std::string indented = "  ";
    for (char ch : codes) {
      indented += ch;
      if (ch == '\n') indented += "  ";
    }
    while (!indented.empty() && (indented.back() == ' ')) indented.pop_back();
    s += indented;
    if (!indented.empty() && indented.back() != '\n') s += "\n";
    for (const auto& u : r.result.not_understood) s += "  not understood: " + u + "\n";
  }
  return s;
}

}  // namespace itraj::text
