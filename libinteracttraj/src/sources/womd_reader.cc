#include "interacttraj/sources/womd_reader.h"

#include <climits>
#include <cmath>
#include <utility>

#include "interacttraj/core/error.h"
#include "interacttraj/geometry/vec2.h"
#include "interacttraj/sources/tfrecord.h"
#include "womd_scenario.pb.h"

namespace itraj::sources {
namespace {

using scene::Vec2;

/// "file: record at byte N (scenario ID)": the prefix of every message about one record.
struct Where {
  const std::string& file;
  int64_t offset;
  std::string scenario_id;
  [[nodiscard]] std::string str() const {
    std::string s = format("%s: record at byte %lld", file.c_str(), static_cast<long long>(offset));
    if (!scenario_id.empty()) s += " (scenario " + scenario_id + ")";
    return s;
  }
};

bool finite2(double x, double y) { return std::isfinite(x) && std::isfinite(y); }

template <class Points>
std::vector<Vec2> to_points(const Points& pts, const Where& where, const char* what, int feature, int64_t id) {
  std::vector<Vec2> out;
  out.reserve(static_cast<size_t>(pts.size()));
  for (int i = 0; i < pts.size(); ++i) {
    const womd::MapPoint& p = pts.Get(i);
    ITRAJ_CHECK(finite2(p.x(), p.y()),
                "%s: map_features[%d] (id %lld) %s point %d: expected finite x/y, found (%g, %g)", where.str().c_str(),
                feature, static_cast<long long>(id), what, i, p.x(), p.y());
    out.emplace_back(p.x(), p.y());
  }
  return out;
}

template <class Ids>
std::vector<int64_t> to_ids(const Ids& ids) {
  return std::vector<int64_t>(ids.begin(), ids.end());
}

template <class Neighbors>
std::vector<int64_t> neighbor_ids(const Neighbors& ns) {
  std::vector<int64_t> out;
  out.reserve(static_cast<size_t>(ns.size()));
  for (const womd::LaneNeighbor& n : ns) out.push_back(n.feature_id());
  return out;
}

double wrap_if_needed(double h) { return (h >= -geometry::kPi && h < geometry::kPi) ? h : geometry::wrap_angle(h); }

scene::Agent convert_track(const womd::Track& tr, int index, int32_t num_steps, int32_t current_time_index,
                           const Where& where) {
  scene::Agent a;
  a.id = tr.id();
  a.type = static_cast<scene::AgentType>(tr.object_type());
  ITRAJ_CHECK(tr.states_size() == num_steps, "%s: tracks[%d] (id %d) has %d states, expected one per timestamp (%d)",
              where.str().c_str(), index, tr.id(), tr.states_size(), num_steps);
  a.states.resize(static_cast<size_t>(num_steps));
  int size_from = -1;
  for (int t = 0; t < num_steps; ++t) {
    const womd::ObjectState& s = tr.states(t);
    if (!s.valid()) continue;
    const double h = s.heading();
    ITRAJ_CHECK(finite2(s.center_x(), s.center_y()) && std::isfinite(h) && finite2(s.velocity_x(), s.velocity_y()) &&
                    std::isfinite(s.length()) && std::isfinite(s.width()) && std::isfinite(s.height()),
                "%s: tracks[%d] (id %d) state %d: valid state with a non-finite value", where.str().c_str(), index,
                tr.id(), t);
    scene::AgentState& st = a.states[static_cast<size_t>(t)];
    st.x_m = s.center_x();
    st.y_m = s.center_y();
    st.heading_rad = wrap_if_needed(h);
    st.vx_mps = s.velocity_x();
    st.vy_mps = s.velocity_y();
    st.valid = true;
    if (size_from < 0 || t == current_time_index) size_from = t;
  }
  if (size_from >= 0) {
    const womd::ObjectState& s = tr.states(size_from);
    a.length_m = s.length();
    a.width_m = s.width();
    a.height_m = s.height();
  }
  return a;
}

void convert_map(const womd::Scenario& sc, const Where& where, scene::Map& map) {
  for (int i = 0; i < sc.map_features_size(); ++i) {
    const womd::MapFeature& f = sc.map_features(i);
    const int64_t id = f.id();
    switch (f.feature_data_case()) {
      case womd::MapFeature::kLane: {
        const womd::LaneCenter& l = f.lane();
        scene::Lane lane;
        lane.id = id;
        lane.type = static_cast<scene::LaneType>(l.type());
        ITRAJ_CHECK(std::isfinite(l.speed_limit_mph()) && l.speed_limit_mph() >= 0,
                    "%s: map_features[%d] (id %lld) lane: expected a finite speed limit >= 0 mph, "
                    "found %g",
                    where.str().c_str(), i, static_cast<long long>(id), l.speed_limit_mph());
        lane.speed_limit_mps = l.speed_limit_mph() * kMetersPerSecondPerMph;
        lane.interpolating = l.interpolating();
        lane.centerline = to_points(l.polyline(), where, "lane polyline", i, id);
        lane.entry_lanes = to_ids(l.entry_lanes());
        lane.exit_lanes = to_ids(l.exit_lanes());
        lane.left_neighbors = neighbor_ids(l.left_neighbors());
        lane.right_neighbors = neighbor_ids(l.right_neighbors());
        map.lanes.push_back(std::move(lane));
        break;
      }
      case womd::MapFeature::kRoadLine: {
        scene::RoadLine rl;
        rl.id = id;
        rl.type = static_cast<scene::RoadLineType>(f.road_line().type());
        rl.polyline = to_points(f.road_line().polyline(), where, "road_line polyline", i, id);
        map.road_lines.push_back(std::move(rl));
        break;
      }
      case womd::MapFeature::kRoadEdge: {
        scene::RoadEdge re;
        re.id = id;
        re.type = static_cast<scene::RoadEdgeType>(f.road_edge().type());
        re.polyline = to_points(f.road_edge().polyline(), where, "road_edge polyline", i, id);
        map.road_edges.push_back(std::move(re));
        break;
      }
      case womd::MapFeature::kStopSign: {
        const womd::StopSign& s = f.stop_sign();
        scene::StopSign ss;
        ss.id = id;
        ss.lanes = to_ids(s.lane());
        ITRAJ_CHECK(finite2(s.position().x(), s.position().y()),
                    "%s: map_features[%d] (id %lld) stop_sign: expected a finite position, "
                    "found (%g, %g)",
                    where.str().c_str(), i, static_cast<long long>(id), s.position().x(), s.position().y());
        ss.position = Vec2(s.position().x(), s.position().y());
        map.stop_signs.push_back(std::move(ss));
        break;
      }
      case womd::MapFeature::kCrosswalk: {
        scene::Area a;
        a.id = id;
        a.type = scene::AreaType::kCrosswalk;
        a.polygon = to_points(f.crosswalk().polygon(), where, "crosswalk polygon", i, id);
        map.areas.push_back(std::move(a));
        break;
      }
      case womd::MapFeature::kSpeedBump: {
        scene::Area a;
        a.id = id;
        a.type = scene::AreaType::kSpeedBump;
        a.polygon = to_points(f.speed_bump().polygon(), where, "speed_bump polygon", i, id);
        map.areas.push_back(std::move(a));
        break;
      }
      case womd::MapFeature::kDriveway: {
        scene::Area a;
        a.id = id;
        a.type = scene::AreaType::kDriveway;
        a.polygon = to_points(f.driveway().polygon(), where, "driveway polygon", i, id);
        map.areas.push_back(std::move(a));
        break;
      }
      case womd::MapFeature::FEATURE_DATA_NOT_SET:
        break;  // a kind newer than this schema (or none): skipped, as documented
    }
  }
}

double dt_from_timestamps(const std::vector<double>& ts, const Where& where) {
  for (size_t t = 0; t < ts.size(); ++t) {
    ITRAJ_CHECK(std::isfinite(ts[t]), "%s: timestamps_seconds[%zu] is not finite (%g)", where.str().c_str(), t, ts[t]);
    ITRAJ_CHECK(t == 0 || ts[t] > ts[t - 1],
                "%s: timestamps_seconds must increase, found [%zu] = %.6f after [%zu] = %.6f", where.str().c_str(), t,
                ts[t], t - 1, ts[t - 1]);
  }
  if (ts.size() < 2) return 0.1;
  const double mean = (ts.back() - ts.front()) / static_cast<double>(ts.size() - 1);
  const double ms = std::round(mean * 1000.0) / 1000.0;
  return ms > 0 ? ms : mean;
}

}  // namespace

scene::Scene convert_womd_scenario(std::string_view payload, const std::string& file, int64_t record_offset) {
  Where where{file, record_offset, {}};
  ITRAJ_CHECK(payload.size() <= static_cast<size_t>(INT_MAX),
              "%s: payload of %zu bytes is larger than a protobuf message can be (2 GiB)", where.str().c_str(),
              payload.size());
  womd::Scenario sc;
  ITRAJ_CHECK(sc.ParseFromArray(payload.data(), static_cast<int>(payload.size())),
              "%s: the %zu-byte payload is not a valid WOMD Scenario protobuf", where.str().c_str(), payload.size());
  where.scenario_id = sc.scenario_id();

  scene::Scene s;
  s.frame = scene::FrameKind::kSource;
  s.timestamps_s.assign(sc.timestamps_seconds().begin(), sc.timestamps_seconds().end());
  ITRAJ_CHECK(sc.tracks_size() > 0, "%s: expected at least one track, found none", where.str().c_str());
  // Timestamps define the grid; a scenario without them falls back to its first track.
  const int num_steps = s.timestamps_s.empty() ? sc.tracks(0).states_size() : static_cast<int>(s.timestamps_s.size());
  ITRAJ_CHECK(num_steps > 0, "%s: expected at least one time step, found none", where.str().c_str());
  s.num_steps = num_steps;
  s.dt_s = dt_from_timestamps(s.timestamps_s, where);

  ITRAJ_CHECK(sc.current_time_index() >= 0 && sc.current_time_index() < num_steps,
              "%s: current_time_index %d out of range [0, %d)", where.str().c_str(), sc.current_time_index(),
              num_steps);
  s.current_time_index = sc.current_time_index();
  ITRAJ_CHECK(sc.sdc_track_index() >= 0 && sc.sdc_track_index() < sc.tracks_size(),
              "%s: sdc_track_index %d out of range [0, %d)", where.str().c_str(), sc.sdc_track_index(),
              sc.tracks_size());
  s.ego_index = sc.sdc_track_index();

  s.agents.reserve(static_cast<size_t>(sc.tracks_size()));
  for (int i = 0; i < sc.tracks_size(); ++i) {
    s.agents.push_back(convert_track(sc.tracks(i), i, num_steps, s.current_time_index, where));
  }
  for (int i = 0; i < sc.tracks_to_predict_size(); ++i) {
    const int32_t idx = sc.tracks_to_predict(i).track_index();
    ITRAJ_CHECK(idx >= 0 && idx < sc.tracks_size(), "%s: tracks_to_predict[%d].track_index %d out of range [0, %d)",
                where.str().c_str(), i, idx, sc.tracks_size());
    s.tracks_to_predict.push_back(idx);
  }
  s.objects_of_interest.assign(sc.objects_of_interest().begin(), sc.objects_of_interest().end());

  convert_map(sc, where, s.map);

  ITRAJ_CHECK(sc.dynamic_map_states_size() <= num_steps,
              "%s: %d dynamic_map_states, expected at most one per step (%d)", where.str().c_str(),
              sc.dynamic_map_states_size(), num_steps);
  s.signals.resize(static_cast<size_t>(num_steps));
  for (int t = 0; t < sc.dynamic_map_states_size(); ++t) {
    const womd::DynamicMapState& d = sc.dynamic_map_states(t);
    std::vector<scene::SignalLaneState>& out = s.signals[static_cast<size_t>(t)];
    out.reserve(static_cast<size_t>(d.lane_states_size()));
    for (int k = 0; k < d.lane_states_size(); ++k) {
      const womd::TrafficSignalLaneState& ls = d.lane_states(k);
      ITRAJ_CHECK(finite2(ls.stop_point().x(), ls.stop_point().y()),
                  "%s: dynamic_map_states[%d].lane_states[%d]: expected a finite stop point, "
                  "found (%g, %g)",
                  where.str().c_str(), t, k, ls.stop_point().x(), ls.stop_point().y());
      scene::SignalLaneState sig;
      sig.lane_id = ls.lane();
      sig.state = static_cast<scene::SignalState>(ls.state());
      sig.stop_point = Vec2(ls.stop_point().x(), ls.stop_point().y());
      out.push_back(sig);
    }
  }

  s.provenance.source = "womd";
  s.provenance.file = file;
  s.provenance.scenario_id = sc.scenario_id();
  s.provenance.record_offset = record_offset;
  s.provenance.window_start = 0;

  scene::validate(s, where.str());
  return s;
}

// ---- WomdFileReader ----------------------------------------------------------------------------

WomdFileReader::WomdFileReader(const std::string& path)
    : path_(path), reader_(std::make_unique<TfRecordReader>(path)) {}

WomdFileReader::~WomdFileReader() = default;

std::optional<WomdRecord> WomdFileReader::next() {
  TfRecordResult r = reader_->next();
  if (r.is_end()) return std::nullopt;
  WomdRecord out;
  if (r.is_issue()) {
    out.offset = r.issue.offset;
    out.skip_reason = r.issue.message();
    return out;
  }
  out.offset = r.record.offset;
  try {
    out.scene = convert_womd_scenario(r.record.data, path_, r.record.offset);
  } catch (const Error& e) {
    out.skip_reason = e.what();
  }
  return out;
}

WomdFileSummary read_womd_file(const std::string& path, const std::function<void(WomdRecord& record)>& on_record) {
  WomdFileReader reader(path);
  WomdFileSummary summary;
  while (std::optional<WomdRecord> rec = reader.next()) {
    ++summary.records;
    if (rec->ok()) {
      ++summary.scenes;
    } else {
      ++summary.skipped;
    }
    on_record(*rec);
  }
  return summary;
}

}  // namespace itraj::sources
