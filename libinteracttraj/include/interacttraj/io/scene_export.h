// Scenes out of the project, in the formats the field uses (docs/data-format.md, "Exports").
//
//   scene.json  ScenarioNet's scenario description, field for field: {id, version, length,
//               metadata {dataset, scenario_id, ts [T], sdc_id, coordinate_frame, ...},
//               tracks {id: {type, state {position [T][3], heading [T], velocity [T][2],
//               valid [T], length [T], width [T], height [T]}, metadata {track_length, type,
//               object_id}}}, map_features {id: {type, polyline [P][3] | polygon [P][3],
//               entry_lanes, exit_lanes, left_neighbor, right_neighbor, speed_limit_kmh}},
//               dynamic_map_states {lane id: {type "TRAFFIC_LIGHT", state {object_state [T]},
//               lane, stop_point [3]}}}. Metres, seconds, radians, m/s; z = 0. Types use
//               ScenarioNet's names (VEHICLE, PEDESTRIAN, CYCLIST, LANE_SURFACE_STREET, ...).
//               scripts/to_scenarionet.py writes ScenarioNet's pickle from it with numpy alone.
//   FCD         SUMO's fcd-export XML (<fcd-export><timestep time=".."><vehicle id x y angle
//               speed type lane pos slope/>): SUMO's angle is degrees clockwise from north
//               (+y), SUMO's position is the FRONT bumper; both converted from the scene.
#pragma once

#include <string>

#include "interacttraj/scene/scene.h"

namespace itraj::io {

/// The ScenarioNet-style JSON of a scene (valid states only are marked valid).
[[nodiscard]] std::string scene_to_scenario_json(const scene::Scene& scene);
/// Reads what scene_to_scenario_json wrote back into a Scene (tracks, states, boxes, lanes with
/// their links, road lines, road edges, crosswalks, signals, metadata). Errors name `where` and
/// the field.
[[nodiscard]] scene::Scene scene_from_scenario_json(const std::string& text, const std::string& where);

/// SUMO fcd-export XML of the scene's vehicles (every valid state).
[[nodiscard]] std::string scene_to_fcd_xml(const scene::Scene& scene);

/// Writes text to a file atomically (temporary file + rename); errors name the path.
void write_text_file(const std::string& path, const std::string& text);

}  // namespace itraj::io
