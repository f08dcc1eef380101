// Scene exports: ScenarioNet-style JSON and SUMO FCD (io/scene_export.h).
#include "interacttraj/io/scene_export.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "interacttraj/core/error.h"
#include "interacttraj/core/version.h"

namespace itraj::io {

using nlohmann::json;

namespace {

const char* agent_type_name(scene::AgentType t) {
  switch (t) {
    case scene::AgentType::kVehicle:
      return "VEHICLE";
    case scene::AgentType::kPedestrian:
      return "PEDESTRIAN";
    case scene::AgentType::kCyclist:
      return "CYCLIST";
    case scene::AgentType::kOther:
      return "OTHER";
    default:
      return "UNSET";
  }
}

scene::AgentType agent_type_from(const std::string& s, const std::string& where) {
  if (s == "VEHICLE") return scene::AgentType::kVehicle;
  if (s == "PEDESTRIAN") return scene::AgentType::kPedestrian;
  if (s == "CYCLIST") return scene::AgentType::kCyclist;
  if (s == "OTHER") return scene::AgentType::kOther;
  if (s == "UNSET") return scene::AgentType::kUnset;
  ITRAJ_FAIL("%s: track type '%s' is not VEHICLE, PEDESTRIAN, CYCLIST, OTHER or UNSET", where.c_str(), s.c_str());
}

const char* lane_type_name(scene::LaneType t) {
  switch (t) {
    case scene::LaneType::kFreeway:
      return "LANE_FREEWAY";
    case scene::LaneType::kSurfaceStreet:
      return "LANE_SURFACE_STREET";
    case scene::LaneType::kBikeLane:
      return "LANE_BIKE_LANE";
    default:
      return "LANE_UNKNOWN";
  }
}

const char* line_type_name(scene::RoadLineType t) {
  static const char* names[] = {"ROAD_LINE_UNKNOWN",
                                "ROAD_LINE_BROKEN_SINGLE_WHITE",
                                "ROAD_LINE_SOLID_SINGLE_WHITE",
                                "ROAD_LINE_SOLID_DOUBLE_WHITE",
                                "ROAD_LINE_BROKEN_SINGLE_YELLOW",
                                "ROAD_LINE_BROKEN_DOUBLE_YELLOW",
                                "ROAD_LINE_SOLID_SINGLE_YELLOW",
                                "ROAD_LINE_SOLID_DOUBLE_YELLOW",
                                "ROAD_LINE_PASSING_DOUBLE_YELLOW"};
  const int i = static_cast<int>(t);
  return i >= 0 && i <= 8 ? names[i] : names[0];
}

const char* signal_name(scene::SignalState s) {
  static const char* names[] = {"LANE_STATE_UNKNOWN",  "LANE_STATE_ARROW_STOP",    "LANE_STATE_ARROW_CAUTION",
                                "LANE_STATE_ARROW_GO", "LANE_STATE_STOP",          "LANE_STATE_CAUTION",
                                "LANE_STATE_GO",       "LANE_STATE_FLASHING_STOP", "LANE_STATE_FLASHING_CAUTION"};
  const int i = static_cast<int>(s);
  return i >= 0 && i <= 8 ? names[i] : names[0];
}

json points3(const std::vector<geometry::Vec2>& pts) {
  json a = json::array();
  for (const auto& p : pts) a.push_back({p.x, p.y, 0.0});
  return a;
}

std::vector<geometry::Vec2> points_from(const json& a, const std::string& where) {
  ITRAJ_CHECK(a.is_array(), "%s: expected an array of [x, y, z] points", where.c_str());
  std::vector<geometry::Vec2> out;
  for (const auto& p : a) {
    ITRAJ_CHECK(p.is_array() && p.size() >= 2 && p[0].is_number() && p[1].is_number(), "%s: a point is not [x, y, z]",
                where.c_str());
    out.push_back({p[0].get<double>(), p[1].get<double>()});
  }
  return out;
}

template <typename T>
T get(const json& j, const char* key, const std::string& where) {
  ITRAJ_CHECK(j.is_object() && j.contains(key), "%s: field '%s' is missing", where.c_str(), key);
  try {
    return j.at(key).get<T>();
  } catch (const std::exception&) {
    ITRAJ_FAIL("%s: field '%s' has the wrong type", where.c_str(), key);
  }
}

}  // namespace

std::string scene_to_scenario_json(const scene::Scene& s) {
  const int T = s.num_steps;
  json ts = json::array();
  for (int t = 0; t < T; ++t)
    ts.push_back(s.timestamps_s.size() == static_cast<size_t>(T) ? s.timestamps_s[t] : t * s.dt_s);
  json tracks = json::object();
  for (size_t a = 0; a < s.agents.size(); ++a) {
    const scene::Agent& ag = s.agents[a];
    json pos = json::array(), head = json::array(), vel = json::array(), valid = json::array(), len = json::array(),
         wid = json::array(), hei = json::array();
    for (int t = 0; t < T; ++t) {
      const scene::AgentState& st = ag.states[static_cast<size_t>(t)];
      pos.push_back({st.x_m, st.y_m, 0.0});
      head.push_back(st.heading_rad);
      vel.push_back({st.vx_mps, st.vy_mps});
      valid.push_back(st.valid);
      len.push_back(ag.length_m);
      wid.push_back(ag.width_m);
      hei.push_back(ag.height_m);
    }
    const std::string id = std::to_string(ag.id);
    tracks[id] = {
        {"type", agent_type_name(ag.type)},
        {"state",
         {{"position", pos},
          {"heading", head},
          {"velocity", vel},
          {"valid", valid},
          {"length", len},
          {"width", wid},
          {"height", hei}}},
        {"metadata", {{"track_length", T}, {"type", agent_type_name(ag.type)}, {"object_id", id}, {"name", ag.name}}}};
  }
  json features = json::object();
  auto ids = [](const std::vector<int64_t>& v) {
    json a = json::array();
    for (int64_t x : v) a.push_back(std::to_string(x));
    return a;
  };
  for (const scene::Lane& l : s.map.lanes) {
    features["lane_" + std::to_string(l.id)] = {{"type", lane_type_name(l.type)},
                                                {"polyline", points3(l.centerline)},
                                                {"entry_lanes", ids(l.entry_lanes)},
                                                {"exit_lanes", ids(l.exit_lanes)},
                                                {"left_neighbor", ids(l.left_neighbors)},
                                                {"right_neighbor", ids(l.right_neighbors)},
                                                {"speed_limit_kmh", l.speed_limit_mps * 3.6},
                                                {"interpolating", l.interpolating},
                                                {"junction_internal", l.is_junction_internal},
                                                {"lane_id", l.id}};
  }
  for (const scene::RoadLine& r : s.map.road_lines) {
    features["line_" + std::to_string(r.id)] = {{"type", line_type_name(r.type)}, {"polyline", points3(r.polyline)}};
  }
  for (const scene::RoadEdge& r : s.map.road_edges) {
    features["edge_" + std::to_string(r.id)] = {
        {"type", r.type == scene::RoadEdgeType::kMedian ? "ROAD_EDGE_MEDIAN" : "ROAD_EDGE_BOUNDARY"},
        {"polyline", points3(r.polyline)}};
  }
  for (const scene::Area& a : s.map.areas) {
    const char* t = a.type == scene::AreaType::kCrosswalk   ? "CROSSWALK"
                    : a.type == scene::AreaType::kSpeedBump ? "SPEED_BUMP"
                                                            : "DRIVEWAY";
    features["area_" + std::to_string(a.id)] = {{"type", t}, {"polygon", points3(a.polygon)}};
  }
  json dyn = json::object();
  if (!s.signals.empty()) {
    std::map<int64_t, json> by_lane;
    std::map<int64_t, geometry::Vec2> stop;
    for (int t = 0; t < T && t < static_cast<int>(s.signals.size()); ++t) {
      for (const scene::SignalLaneState& sl : s.signals[t]) {
        if (!by_lane.count(sl.lane_id)) by_lane[sl.lane_id] = json::array();
        stop[sl.lane_id] = sl.stop_point;
      }
    }
    for (auto& [lane, arr] : by_lane) {
      for (int t = 0; t < T; ++t) {
        std::string st = "LANE_STATE_UNKNOWN";
        if (t < static_cast<int>(s.signals.size())) {
          for (const auto& sl : s.signals[t]) {
            if (sl.lane_id == lane) st = signal_name(sl.state);
          }
        }
        arr.push_back(st);
      }
      dyn[std::to_string(lane)] = {{"type", "TRAFFIC_LIGHT"},
                                   {"state", {{"object_state", arr}}},
                                   {"lane", lane},
                                   {"stop_point", {stop[lane].x, stop[lane].y, 0.0}}};
    }
  }
  const json meta = {
      {"dataset", "interacttraj-" + s.provenance.source},
      {"scenario_id", s.provenance.scenario_id},
      {"source_file", s.provenance.file},
      {"window_start", s.provenance.window_start},
      {"ts", ts},
      {"sdc_id", std::to_string(s.ego().id)},
      {"coordinate_frame", s.frame == scene::FrameKind::kEgoAtWindowStart ? "ego_at_window_start" : "source"},
      {"dt_s", s.dt_s},
      {"interacttraj_version", kVersion}};
  const json out = {{"id", s.provenance.scenario_id},
                    {"version", "interacttraj-scenario-1"},
                    {"length", T},
                    {"metadata", meta},
                    {"tracks", tracks},
                    {"map_features", features},
                    {"dynamic_map_states", dyn}};
  return out.dump(1) + "\n";
}

scene::Scene scene_from_scenario_json(const std::string& text, const std::string& where) {
  const json j = json::parse(text, nullptr, false);
  ITRAJ_CHECK(!j.is_discarded() && j.is_object(), "%s: not a JSON object", where.c_str());
  scene::Scene s;
  s.num_steps = get<int>(j, "length", where);
  ITRAJ_CHECK(s.num_steps >= 1, "%s: length must be >= 1, found %d", where.c_str(), s.num_steps);
  const json& meta = j.at("metadata");
  s.dt_s = get<double>(meta, "dt_s", where + " metadata");
  s.provenance.scenario_id = get<std::string>(meta, "scenario_id", where + " metadata");
  s.provenance.source = "scenario_json";
  s.frame = get<std::string>(meta, "coordinate_frame", where + " metadata") == "ego_at_window_start"
                ? scene::FrameKind::kEgoAtWindowStart
                : scene::FrameKind::kSource;
  const std::string sdc = get<std::string>(meta, "sdc_id", where + " metadata");
  const json& tracks = j.at("tracks");
  ITRAJ_CHECK(tracks.is_object(), "%s: 'tracks' must be an object", where.c_str());
  for (const auto& [id, tr] : tracks.items()) {
    const std::string w = where + " tracks." + id;
    scene::Agent a;
    a.id = std::strtoll(id.c_str(), nullptr, 10);
    a.type = agent_type_from(get<std::string>(tr, "type", w), w);
    const json& st = tr.at("state");
    const auto pos = points_from(st.at("position"), w + ".state.position");
    const json& head = st.at("heading");
    const json& vel = st.at("velocity");
    const json& valid = st.at("valid");
    ITRAJ_CHECK(static_cast<int>(pos.size()) == s.num_steps && head.size() == pos.size() && vel.size() == pos.size() &&
                    valid.size() == pos.size(),
                "%s: state arrays must all have length %d", w.c_str(), s.num_steps);
    a.length_m = st.at("length").at(0).get<double>();
    a.width_m = st.at("width").at(0).get<double>();
    a.height_m = st.at("height").at(0).get<double>();
    if (tr.contains("metadata") && tr["metadata"].contains("name")) a.name = tr["metadata"]["name"].get<std::string>();
    for (int t = 0; t < s.num_steps; ++t) {
      scene::AgentState x;
      x.valid = valid[t].get<bool>();
      if (x.valid) {
        x.x_m = pos[t].x;
        x.y_m = pos[t].y;
        x.heading_rad = head[t].get<double>();
        x.vx_mps = vel[t][0].get<double>();
        x.vy_mps = vel[t][1].get<double>();
      }
      a.states.push_back(x);
    }
    if (id == sdc) s.ego_index = static_cast<int32_t>(s.agents.size());
    s.agents.push_back(std::move(a));
  }
  auto id_list = [&](const json& f, const char* key, const std::string& w) {
    std::vector<int64_t> v;
    if (!f.contains(key)) return v;
    for (const auto& x : f.at(key)) v.push_back(std::strtoll(x.get<std::string>().c_str(), nullptr, 10));
    (void)w;
    return v;
  };
  for (const auto& [key, f] : j.at("map_features").items()) {
    const std::string w = where + " map_features." + key;
    const std::string type = get<std::string>(f, "type", w);
    if (type.rfind("LANE_", 0) == 0) {
      scene::Lane l;
      l.id = get<int64_t>(f, "lane_id", w);
      l.type = type == "LANE_FREEWAY"          ? scene::LaneType::kFreeway
               : type == "LANE_SURFACE_STREET" ? scene::LaneType::kSurfaceStreet
               : type == "LANE_BIKE_LANE"      ? scene::LaneType::kBikeLane
                                               : scene::LaneType::kUndefined;
      l.centerline = points_from(f.at("polyline"), w + ".polyline");
      l.entry_lanes = id_list(f, "entry_lanes", w);
      l.exit_lanes = id_list(f, "exit_lanes", w);
      l.left_neighbors = id_list(f, "left_neighbor", w);
      l.right_neighbors = id_list(f, "right_neighbor", w);
      l.speed_limit_mps = get<double>(f, "speed_limit_kmh", w) / 3.6;
      l.interpolating = f.value("interpolating", false);
      l.is_junction_internal = f.value("junction_internal", false);
      s.map.lanes.push_back(std::move(l));
    } else if (type.rfind("ROAD_LINE_", 0) == 0) {
      scene::RoadLine r;
      r.id = std::strtoll(key.substr(key.find('_') + 1).c_str(), nullptr, 10);
      for (int k = 0; k <= 8; ++k) {
        if (type == line_type_name(static_cast<scene::RoadLineType>(k))) r.type = static_cast<scene::RoadLineType>(k);
      }
      r.polyline = points_from(f.at("polyline"), w + ".polyline");
      s.map.road_lines.push_back(std::move(r));
    } else if (type.rfind("ROAD_EDGE_", 0) == 0) {
      scene::RoadEdge r;
      r.id = std::strtoll(key.substr(key.find('_') + 1).c_str(), nullptr, 10);
      r.type = type == "ROAD_EDGE_MEDIAN" ? scene::RoadEdgeType::kMedian : scene::RoadEdgeType::kBoundary;
      r.polyline = points_from(f.at("polyline"), w + ".polyline");
      s.map.road_edges.push_back(std::move(r));
    } else {
      scene::Area a;
      a.id = std::strtoll(key.substr(key.find('_') + 1).c_str(), nullptr, 10);
      a.type = type == "CROSSWALK"    ? scene::AreaType::kCrosswalk
               : type == "SPEED_BUMP" ? scene::AreaType::kSpeedBump
                                      : scene::AreaType::kDriveway;
      a.polygon = points_from(f.at("polygon"), w + ".polygon");
      s.map.areas.push_back(std::move(a));
    }
  }
  scene::validate(s, where);
  return s;
}

std::string scene_to_fcd_xml(const scene::Scene& s) {
  std::ostringstream o;
  o << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  o << "<!-- interacttraj " << kVersion << ": scenario " << s.provenance.scenario_id
    << " (positions are front bumpers, angles degrees clockwise from north, as SUMO writes them) -->\n";
  o << "<fcd-export xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" "
       "xsi:noNamespaceSchemaLocation=\"http://sumo.dlr.de/xsd/fcd_file.xsd\">\n";
  char buf[512];
  for (int t = 0; t < s.num_steps; ++t) {
    const double time = s.timestamps_s.size() == static_cast<size_t>(s.num_steps) ? s.timestamps_s[t] : t * s.dt_s;
    std::snprintf(buf, sizeof buf, "    <timestep time=\"%.2f\">\n", time);
    o << buf;
    for (size_t a = 0; a < s.agents.size(); ++a) {
      const scene::Agent& ag = s.agents[a];
      const scene::AgentState& st = ag.states[static_cast<size_t>(t)];
      if (!st.valid || ag.type != scene::AgentType::kVehicle) continue;
      const double fx = st.x_m + 0.5 * ag.length_m * std::cos(st.heading_rad);
      const double fy = st.y_m + 0.5 * ag.length_m * std::sin(st.heading_rad);
      double angle = 90.0 - st.heading_rad * 180.0 / M_PI;
      angle = std::fmod(angle + 360.0, 360.0);
      const std::string id = ag.name.empty() ? "veh" + std::to_string(ag.id) : ag.name;
      std::snprintf(
          buf, sizeof buf,
          "        <vehicle id=\"%s\" x=\"%.2f\" y=\"%.2f\" angle=\"%.2f\" type=\"DEFAULT_VEHTYPE\" speed=\"%.2f\" "
          "pos=\"0.00\" lane=\"\" slope=\"0.00\"/>\n",
          id.c_str(), fx, fy, angle, st.speed_mps());
      o << buf;
    }
    o << "    </timestep>\n";
  }
  o << "</fcd-export>\n";
  return o.str();
}

void write_text_file(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".partial";
  {
    std::ofstream f(tmp, std::ios::binary);
    ITRAJ_CHECK(f.good(), "cannot open %s for writing", tmp.c_str());
    f << text;
    f.close();
    ITRAJ_CHECK(f.good(), "writing %s failed (disk full?)", tmp.c_str());
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  ITRAJ_CHECK(!ec, "cannot rename %s to %s: %s", tmp.c_str(), path.c_str(), ec.message().c_str());
}

}  // namespace itraj::io
