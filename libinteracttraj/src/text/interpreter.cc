// interpret_offline: parse -> plan -> discretise -> validate; and the reports.
#include "interacttraj/text/interpreter.h"

#include <cmath>

#include "description.h"
#include "interacttraj/codes/text_format.h"
#include "interacttraj/core/error.h"
#include "interacttraj/core/json_string.h"
#include "planner.h"
#include "sketch.h"

namespace itraj::text {

InterpretResult interpret_offline(const std::string& description, const codes::CodeOptions& options,
                                  const InterpretOptions& interpret) {
  options.validate();
  ITRAJ_CHECK(std::isfinite(interpret.window_s) && interpret.window_s > 0,
              "interpret options: window_s must be a finite value > 0, found %g", interpret.window_s);
  ITRAJ_CHECK(interpret.random_intersection_probability >= 0 && interpret.random_intersection_probability <= 1,
              "interpret options: random_intersection_probability must be in [0, 1], found %g",
              interpret.random_intersection_probability);
  bool blank = true;
  for (char c : description) blank = blank && std::isspace(static_cast<unsigned char>(c));
  ITRAJ_CHECK(!blank,
              "interpret: the description is empty; expected an English sentence such as \"The ego "
              "overtakes a slow truck.\"");

  const detail::Description d = detail::parse_description(description);
  const detail::Plan plan = detail::plan_scene(d, options, interpret);

  InterpretResult r;
  r.codes = detail::discretise(plan.vehicles, plan.types, plan.map, options, interpret.window_s);
  r.not_understood = d.not_understood;
  r.notes = d.notes;
  r.corrected = d.corrected;
  r.notes.insert(r.notes.end(), plan.notes.begin(), plan.notes.end());
  r.labels = plan.labels;
  r.impossible = plan.impossible;
  // What it read but could not place is not understood either.
  for (const auto& n : r.notes) {
    if (n.size() >= 7 && n.compare(n.size() - 7, 7, "ignored") == 0) r.not_understood.push_back(n);
  }
  r.junction_arms = plan.junction_arms;
  if (d.entities.size() == 1 && d.interactions.empty() && !d.ego_named && d.entities[0].noun.empty() &&
      !d.map.total_vehicles && !d.map.jam) {
    r.notes.push_back("no vehicle found in the description: the codes hold the ego alone");
  }
  r.findings = codes::validate_codes(r.codes, options, /*allow_missing_samples=*/false);
  return r;
}

namespace {

std::string json_list(const std::vector<std::string>& v) {
  std::string s = "[";
  for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + json_quote(v[i]);
  return s + "]";
}

void list(std::string& out, const char* title, const std::vector<std::string>& items) {
  out += "\n";
  out += title;
  out += ":\n";
  if (items.empty()) out += "  (none)\n";
  for (const auto& s : items) out += "  * " + s + "\n";
}

std::string bin_range(int bin, double gap, int top, const char* unit) {
  if (bin < 0) return "missing";
  if (bin >= top) return format("%g+ %s", bin * gap, unit);
  return format("%g-%g %s", bin * gap, (bin + 1) * gap, unit);
}

}  // namespace

std::string report_text(const InterpretResult& r) {
  std::string out = codes::to_text(r.codes);
  std::vector<std::string> findings;
  for (const auto& v : r.findings) findings.push_back(v.to_string());
  list(out, "Findings", findings);
  std::vector<std::string> impossible;
  for (const auto& v : r.impossible) impossible.push_back(v.to_string());
  list(out, "Impossible", impossible);
  list(out, "Not understood", r.not_understood);
  if (!r.corrected.empty()) list(out, "Corrected spelling", r.corrected);
  list(out, "Notes", r.notes);
  return out;
}

std::string report_json(const InterpretResult& r) {
  std::string s = "{\"codes\": " + codes::to_json(r.codes, true) + ",\n \"findings\": [";
  for (size_t i = 0; i < r.findings.size(); ++i) {
    const auto& v = r.findings[i];
    s += (i ? ", " : "") + std::string("{\"where\": ") + json_quote(v.where) + ", \"rule\": " + json_quote(v.rule) +
         ", \"message\": " + json_quote(v.message) + "}";
  }
  s += "],\n \"impossible\": [";
  for (size_t i = 0; i < r.impossible.size(); ++i) {
    const auto& v = r.impossible[i];
    s += (i ? ", " : "") + std::string("{\"where\": ") + json_quote(v.where) + ", \"rule\": " + json_quote(v.rule) +
         ", \"message\": " + json_quote(v.message) + "}";
  }
  s += "],\n \"not_understood\": " + json_list(r.not_understood);
  s += ",\n \"corrected\": " + json_list(r.corrected);
  s += ",\n \"notes\": " + json_list(r.notes);
  s += ",\n \"labels\": " + json_list(r.labels);
  s += ",\n \"junction_arms\": " + std::to_string(r.junction_arms) + "}";
  return s;
}

std::vector<std::string> describe_codes(const codes::SceneCodes& c, const codes::CodeOptions& o) {
  std::vector<std::string> out;
  const auto& m = c.map;
  std::string road =
      format("Map: %d lane(s) in the ego's direction, %d opposite; ", m.same_direction_lanes, m.opposite_lanes);
  if (m.has_intersection()) {
    road +=
        format("an intersection %s ahead with %d + %d crossing lane(s); ",
               bin_range(m.intersection_distance, o.intersection_distance_gap_m, o.max_intersection_distance_bin(), "m")
                   .c_str(),
               m.perpendicular_up_lanes, m.perpendicular_down_lanes);
  } else {
    road += "no intersection; ";
  }
  road += format("the ego in lane %d from the right", m.ego_lane);
  out.push_back(road);
  auto speeds = [&](const codes::VehicleCode& v) {
    const int top = o.max_speed_bin();
    return format("speed %s -> %s", bin_range(v.speed[0], o.speed_gap_mps, top, "m/s").c_str(),
                  bin_range(v.speed[codes::kNumSpeedSamples - 1], o.speed_gap_mps, top, "m/s").c_str());
  };
  for (size_t i = 0; i < c.vehicles.size(); ++i) {
    const auto& v = c.vehicles[i];
    const std::string type = v.type >= 0 && v.type < codes::kNumTrajectoryTypes
                                 ? codes::to_string(static_cast<codes::TrajectoryType>(v.type))
                                 : "?";
    if (i == 0) {
      out.push_back(format("V1 (the ego): %s, %s", type.c_str(), speeds(v).c_str()));
      continue;
    }
    const std::string dir = v.direction >= 0 && v.direction < codes::kNumDirections
                                ? codes::to_string(static_cast<codes::Direction>(v.direction))
                                : "?";
    std::string line =
        format("V%zu: starts %s, %s away, %s, %s, %s", i + 1, codes::region_name(v.region, o.num_regions).c_str(),
               bin_range(v.distance, o.vehicle_distance_gap_m, o.max_vehicle_distance_bin(), "m").c_str(), dir.c_str(),
               type.c_str(), speeds(v).c_str());
    if (i < c.interactions.size()) {
      const auto& ic = c.interactions[i];
      const int last = codes::kNumSamples - 1;
      line += format(
          "; ends %s, %s from the ego", codes::region_name(ic.region[last], o.num_regions).c_str(),
          bin_range(ic.distance[last], o.interaction_distance_gap_m, o.max_interaction_distance_bin(), "m").c_str());
    }
    out.push_back(line);
  }
  return out;
}

}  // namespace itraj::text
