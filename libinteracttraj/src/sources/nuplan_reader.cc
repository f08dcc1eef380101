// The log (SQLite) half of nuplan_reader.h: scenes, lidar_pc frames resampled to the output
// grid, the ego from ego_pose, agents from lidar_box / track / category, traffic lights.
#include "interacttraj/sources/nuplan_reader.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <map>
#include <unordered_map>
#include <unordered_set>

#include "interacttraj/core/error.h"
#include "nuplan_map.h"
#include "nuplan_sqlite.h"

namespace itraj::sources {

using geometry::Vec2;
using nuplan_detail::Db;
using nuplan_detail::Stmt;
using nuplan_detail::to_hex;

namespace {

const char* const kLogSchema = "the nuPlan log schema (nuplan-devkit)";
const char* const kLogKind = "nuPlan log database (.db)";

struct Frame {
  std::string token;
  std::string ego_pose_token;
  int64_t timestamp_us = 0;
};

struct SceneRow {
  std::string token;  // raw bytes
  std::string name;
  std::vector<Frame> frames;  // sorted by timestamp
};

// A token column of the current row: must be a non-empty BLOB.
std::string token_at(const Stmt& s, int col, const Db& db, const char* table, const char* column) {
  ITRAJ_CHECK(s.is_blob(col) && s.blob_size(col) > 0,
              "%s: %s.%s holds a value that is not a token (expected an 8-byte BLOB)", db.path().c_str(), table,
              column);
  return s.blob(col);
}

void require_scene_tables(const Db& db) {
  db.require("scene", {"token", "name"}, kLogSchema);
  db.require("lidar_pc", {"token", "ego_pose_token", "scene_token", "timestamp"}, kLogSchema);
}

// Every scene (rowid order) with its lidar_pc frames sorted by timestamp.
std::vector<SceneRow> load_scenes(const Db& db) {
  std::vector<SceneRow> scenes;
  std::unordered_map<std::string, size_t> index;
  {
    Stmt s(db, "SELECT token, name FROM scene ORDER BY rowid");
    while (s.step()) {
      SceneRow r;
      r.token = token_at(s, 0, db, "scene", "token");
      r.name = s.text(1);
      index.emplace(r.token, scenes.size());
      scenes.push_back(std::move(r));
    }
  }
  Stmt s(db, "SELECT token, ego_pose_token, scene_token, timestamp FROM lidar_pc");
  while (s.step()) {
    if (s.is_null(2)) continue;  // a lidar_pc outside every scene
    auto it = index.find(token_at(s, 2, db, "lidar_pc", "scene_token"));
    if (it == index.end()) continue;
    ITRAJ_CHECK(!s.is_null(3), "%s: lidar_pc.timestamp is NULL (expected Unix microseconds)", db.path().c_str());
    Frame f;
    f.token = token_at(s, 0, db, "lidar_pc", "token");
    f.ego_pose_token = token_at(s, 1, db, "lidar_pc", "ego_pose_token");
    f.timestamp_us = s.int64(3);
    scenes[it->second].frames.push_back(std::move(f));
  }
  for (auto& sc : scenes)
    std::sort(sc.frames.begin(), sc.frames.end(),
              [](const Frame& a, const Frame& b) { return a.timestamp_us < b.timestamp_us; });
  return scenes;
}

scene::AgentType agent_type(std::string category) {
  std::transform(category.begin(), category.end(), category.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (category == "vehicle") return scene::AgentType::kVehicle;
  if (category == "pedestrian") return scene::AgentType::kPedestrian;
  if (category == "bicycle") return scene::AgentType::kCyclist;
  return scene::AgentType::kOther;
}

struct TrackInfo {
  scene::AgentType type = scene::AgentType::kOther;
  double width_m = 0.0, length_m = 0.0, height_m = 0.0;
};

// Where a chosen lidar_pc goes: scene (index into the batch) and step.
struct Slot {
  size_t scene = 0;
  int32_t step = 0;
};
using SlotMap = std::unordered_map<std::string, Slot>;  // lidar_pc token -> slot

// Calls `row(stmt, slot)` for every row of `table` whose lidar_pc_token is a key of `slots`.
// `columns` must start with lidar_pc_token. Uses one indexed lookup per frame when `indexed`,
// else one sequential pass over the table.
template <typename RowFn>
void scan_by_frames(const Db& db, const std::string& table, const std::string& columns, bool indexed,
                    const SlotMap& slots, RowFn&& row) {
  if (indexed) {
    Stmt s(db, "SELECT " + columns + " FROM " + table + " WHERE lidar_pc_token = ?1");
    for (const auto& [token, slot] : slots) {
      s.reset();
      s.bind_blob(1, token);
      while (s.step()) row(s, slot);
    }
  } else {
    Stmt s(db, "SELECT " + columns + " FROM " + table);
    while (s.step()) {
      if (!s.is_blob(0)) continue;
      auto it = slots.find(s.blob(0));
      if (it != slots.end()) row(s, it->second);
    }
  }
}

scene::SignalState signal_state(std::string status) {
  std::transform(status.begin(), status.end(), status.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (status == "green") return scene::SignalState::kGo;
  if (status == "yellow") return scene::SignalState::kCaution;
  if (status == "red") return scene::SignalState::kStop;
  return scene::SignalState::kUnknown;
}

// True when the segment a-b meets the box [lo, hi] (Liang-Barsky clipping).
bool segment_meets_box(Vec2 a, Vec2 b, Vec2 lo, Vec2 hi) {
  double t0 = 0.0, t1 = 1.0;
  const Vec2 d = b - a;
  const double p[4] = {-d.x, d.x, -d.y, d.y};
  const double q[4] = {a.x - lo.x, hi.x - a.x, a.y - lo.y, hi.y - a.y};
  for (int i = 0; i < 4; ++i) {
    if (p[i] == 0.0) {
      if (q[i] < 0.0) return false;
      continue;
    }
    const double r = q[i] / p[i];
    if (p[i] < 0.0)
      t0 = std::max(t0, r);
    else
      t1 = std::min(t1, r);
    if (t0 > t1) return false;
  }
  return true;
}

// The lanes of `full` whose centreline passes through [lo, hi], links pruned to them, and the
// areas with a polygon point inside [lo, hi].
scene::Map crop(const scene::Map& full, Vec2 lo, Vec2 hi) {
  scene::Map out;
  for (const auto& l : full.lanes) {
    bool near = l.centerline.size() == 1 && segment_meets_box(l.centerline[0], l.centerline[0], lo, hi);
    for (size_t i = 1; i < l.centerline.size() && !near; ++i)
      near = segment_meets_box(l.centerline[i - 1], l.centerline[i], lo, hi);
    if (near) out.lanes.push_back(l);
  }
  nuplan_detail::prune_lane_links(&out);
  for (const auto& a : full.areas) {
    const bool near = std::any_of(a.polygon.begin(), a.polygon.end(),
                                  [&](Vec2 p) { return p.x >= lo.x && p.x <= hi.x && p.y >= lo.y && p.y <= hi.y; });
    if (near) out.areas.push_back(a);
  }
  return out;
}

// A scene being filled in.
struct Building {
  const SceneRow* row = nullptr;
  std::vector<int> step_frame;  // [T] index into row->frames, -1 when no frame is near
  scene::Scene scene;
  struct Track {
    int32_t first_step = 0;
    scene::Agent agent;
    bool dims_from_box = false;
  };
  std::unordered_map<std::string, Track> tracks;  // by track token
};

class LogReader {
 public:
  explicit LogReader(const NuplanOptions& o) : o_(o), db_(o.db_path, kLogKind) {
    require_scene_tables(db_);
    db_.require("ego_pose", {"token", "x", "y", "qw", "qx", "qy", "qz", "vx", "vy", "angular_rate_z"}, kLogSchema);
    db_.require("lidar_box",
                {"lidar_pc_token", "track_token", "x", "y", "yaw", "vx", "vy", "width", "length", "height"},
                kLogSchema);
    db_.require("track", {"token", "category_token", "width", "length", "height"}, kLogSchema);
    db_.require("category", {"token", "name"}, kLogSchema);
    has_lights_ = db_.has_table("traffic_light_status");
    if (has_lights_) db_.require("traffic_light_status", {"lidar_pc_token", "lane_connector_id", "status"}, kLogSchema);
    boxes_indexed_ = db_.has_index_on("lidar_box", "lidar_pc_token");
    lights_indexed_ = has_lights_ && db_.has_index_on("traffic_light_status", "lidar_pc_token");
    dt_us_ = std::llround(o.dt_s * 1e6);
    load_tracks();
  }

  void run(const std::function<void(scene::Scene&&)>& sink) {
    std::vector<SceneRow> all = load_scenes(db_);
    std::vector<const SceneRow*> selected = select(all);
    if (!o_.map_path.empty()) map_ = read_nuplan_map(o_.map_path);
    // With indexes, one scene at a time keeps memory flat; without, one pass over the big
    // tables for every scene at once beats one pass per scene.
    const bool per_scene = boxes_indexed_ && (!has_lights_ || lights_indexed_);
    const size_t batch = per_scene ? 1 : std::max<size_t>(selected.size(), 1);
    for (size_t begin = 0; begin < selected.size(); begin += batch) {
      const size_t end = std::min(selected.size(), begin + batch);
      std::vector<Building> b(end - begin);
      for (size_t i = begin; i < end; ++i) start(selected[i], &b[i - begin]);
      fill(&b);
      for (auto& x : b) sink(finish(&x));
    }
  }

 private:
  void load_tracks() {
    Stmt s(db_,
           "SELECT t.token, c.name, t.width, t.length, t.height FROM track t "
           "LEFT JOIN category c ON c.token = t.category_token");
    while (s.step()) {
      TrackInfo t;
      t.type = s.is_null(1) ? scene::AgentType::kOther : agent_type(s.text(1));
      t.width_m = s.real_or(2, 0.0);
      t.length_m = s.real_or(3, 0.0);
      t.height_m = s.real_or(4, 0.0);
      tracks_.emplace(token_at(s, 0, db_, "track", "token"), t);
    }
  }

  std::vector<const SceneRow*> select(const std::vector<SceneRow>& all) const {
    std::vector<const SceneRow*> out;
    if (o_.scene_tokens.empty()) {
      for (const auto& s : all)
        if (!s.frames.empty()) out.push_back(&s);
      std::stable_sort(out.begin(), out.end(), [](const SceneRow* a, const SceneRow* b) {
        return a->frames.front().timestamp_us < b->frames.front().timestamp_us;
      });
      return out;
    }
    for (const auto& hex : o_.scene_tokens) {
      std::string bytes;
      ITRAJ_CHECK(nuplan_detail::from_hex(hex, &bytes),
                  "%s: scene token '%s' is not hex (expected e.g. 16 hex digits for an 8-byte "
                  "token)",
                  db_.path().c_str(), hex.c_str());
      auto it = std::find_if(all.begin(), all.end(), [&](const SceneRow& s) { return s.token == bytes; });
      ITRAJ_CHECK(it != all.end(), "%s: no scene with token %s in table 'scene'", db_.path().c_str(),
                  to_hex(bytes).c_str());
      ITRAJ_CHECK(!it->frames.empty(), "%s: scene %s has no lidar_pc rows", db_.path().c_str(), to_hex(bytes).c_str());
      out.push_back(&*it);
    }
    return out;
  }

  // Chooses the lidar_pc of every step and sets up the time grid and the ego.
  void start(const SceneRow* row, Building* b) const {
    b->row = row;
    const auto& frames = row->frames;
    const int64_t t0 = frames.front().timestamp_us;
    const int64_t span = frames.back().timestamp_us - t0;
    const int64_t steps = span / dt_us_ + 1;
    ITRAJ_CHECK(steps <= std::numeric_limits<int32_t>::max() / 2, "%s: scene %s spans %lld us, too long for dt %g s",
                db_.path().c_str(), to_hex(row->token).c_str(), static_cast<long long>(span), o_.dt_s);
    const int32_t T = static_cast<int32_t>(steps);
    b->step_frame.assign(static_cast<size_t>(T), -1);
    size_t j = 0;
    for (int32_t k = 0; k < T; ++k) {
      const int64_t instant = t0 + k * dt_us_;
      while (j + 1 < frames.size() &&
             std::llabs(frames[j + 1].timestamp_us - instant) <= std::llabs(frames[j].timestamp_us - instant))
        ++j;
      if (2 * std::llabs(frames[j].timestamp_us - instant) < dt_us_)
        b->step_frame[static_cast<size_t>(k)] = static_cast<int>(j);
    }
    scene::Scene& s = b->scene;
    s.dt_s = o_.dt_s;
    s.num_steps = T;
    s.timestamps_s.resize(static_cast<size_t>(T));
    for (int32_t k = 0; k < T; ++k)
      s.timestamps_s[static_cast<size_t>(k)] = static_cast<double>(t0 + k * dt_us_) * 1e-6;
    s.frame = scene::FrameKind::kSource;
    s.provenance.source = "nuplan";
    s.provenance.file = o_.db_path;
    s.provenance.scenario_id = to_hex(row->token);
    scene::Agent ego;
    ego.id = 0;
    ego.name = "ego";
    ego.type = scene::AgentType::kVehicle;
    ego.length_m = kPacificaLengthM;
    ego.width_m = kPacificaWidthM;
    ego.height_m = kPacificaHeightM;
    ego.states.resize(static_cast<size_t>(T));
    s.agents.push_back(std::move(ego));
    s.ego_index = 0;
  }

  void fill(std::vector<Building>* batch) {
    SlotMap slots;
    for (size_t i = 0; i < batch->size(); ++i) {
      const Building& b = (*batch)[i];
      for (size_t k = 0; k < b.step_frame.size(); ++k)
        if (b.step_frame[k] >= 0)
          slots[b.row->frames[static_cast<size_t>(b.step_frame[k])].token] = {i, static_cast<int32_t>(k)};
    }
    fill_ego(batch);
    scan_by_frames(db_, "lidar_box", "lidar_pc_token, track_token, x, y, yaw, vx, vy, width, length, height",
                   boxes_indexed_, slots,
                   [&](const Stmt& s, const Slot& slot) { add_box(s, slot, &(*batch)[slot.scene]); });
    if (has_lights_) {
      for (auto& b : *batch) b.scene.signals.assign(static_cast<size_t>(b.scene.num_steps), {});
      scan_by_frames(db_, "traffic_light_status", "lidar_pc_token, lane_connector_id, status", lights_indexed_, slots,
                     [&](const Stmt& s, const Slot& slot) {
                       if (s.is_null(1)) return;
                       scene::SignalLaneState st;
                       st.lane_id = kNuplanConnectorIdOffset + s.int64(1);
                       st.state = signal_state(s.text(2));
                       (*batch)[slot.scene].scene.signals[static_cast<size_t>(slot.step)].push_back(st);
                     });
    }
  }

  void fill_ego(std::vector<Building>* batch) {
    Stmt s(db_, "SELECT x, y, qw, qx, qy, qz, vx, vy, angular_rate_z FROM ego_pose WHERE token = ?1");
    const double offset = o_.ego_pose_is_rear_axle ? kPacificaRearAxleToCenterM : 0.0;
    for (auto& b : *batch) {
      auto& states = b.scene.agents[0].states;
      for (size_t k = 0; k < b.step_frame.size(); ++k) {
        if (b.step_frame[k] < 0) continue;
        s.reset();
        s.bind_blob(1, b.row->frames[static_cast<size_t>(b.step_frame[k])].ego_pose_token);
        if (!s.step() || s.is_null(0) || s.is_null(1) || s.is_null(2)) continue;  // no pose
        const double qw = s.real(2), qx = s.real_or(3, 0.0), qy = s.real_or(4, 0.0), qz = s.real_or(5, 0.0);
        const double yaw = std::atan2(2.0 * (qw * qz + qx * qy), 1.0 - 2.0 * (qy * qy + qz * qz));
        const Vec2 dir{std::cos(yaw), std::sin(yaw)};
        const Vec2 v_local{s.real_or(6, 0.0), s.real_or(7, 0.0)};
        const double yaw_rate = s.real_or(8, 0.0);
        // v_centre = v_rear_axle + yaw_rate x (offset along the heading).
        const Vec2 v = geometry::rotate(v_local, yaw) + Vec2{-dir.y, dir.x} * (yaw_rate * offset);
        scene::AgentState& st = states[k];
        st.x_m = s.real(0) + offset * dir.x;
        st.y_m = s.real(1) + offset * dir.y;
        st.heading_rad = geometry::wrap_angle(yaw);
        st.vx_mps = v.x;
        st.vy_mps = v.y;
        st.valid = true;
      }
    }
  }

  void add_box(const Stmt& s, const Slot& slot, Building* b) {
    if (s.is_null(2) || s.is_null(3) || s.is_null(4)) return;  // no position or yaw
    const std::string track = token_at(s, 1, db_, "lidar_box", "track_token");
    auto it = b->tracks.find(track);
    if (it == b->tracks.end()) {
      Building::Track t;
      t.first_step = slot.step;
      auto info = tracks_.find(track);
      const TrackInfo ti = info != tracks_.end() ? info->second : TrackInfo{};
      if (!o_.include_static_objects && ti.type == scene::AgentType::kOther) return;
      t.agent.name = to_hex(track);
      t.agent.type = ti.type;
      t.agent.width_m = ti.width_m;
      t.agent.length_m = ti.length_m;
      t.agent.height_m = ti.height_m;
      t.dims_from_box = !(ti.width_m > 0 && ti.length_m > 0);
      t.agent.states.resize(static_cast<size_t>(b->scene.num_steps));
      it = b->tracks.emplace(track, std::move(t)).first;
    }
    Building::Track& t = it->second;
    t.first_step = std::min(t.first_step, slot.step);
    if (t.dims_from_box && s.real_or(7, 0.0) > 0 && s.real_or(8, 0.0) > 0) {
      t.agent.width_m = s.real(7);
      t.agent.length_m = s.real(8);
      t.agent.height_m = s.real_or(9, 0.0);
      t.dims_from_box = false;
    }
    scene::AgentState& st = t.agent.states[static_cast<size_t>(slot.step)];
    st.x_m = s.real(2);
    st.y_m = s.real(3);
    st.heading_rad = geometry::wrap_angle(s.real(4));
    st.vx_mps = s.real_or(5, 0.0);
    st.vy_mps = s.real_or(6, 0.0);
    st.valid = std::isfinite(st.x_m) && std::isfinite(st.y_m) && std::isfinite(st.heading_rad) &&
               std::isfinite(st.vx_mps) && std::isfinite(st.vy_mps);
    if (!st.valid) st = scene::AgentState{};
  }

  scene::Scene finish(Building* b) const {
    scene::Scene& s = b->scene;
    std::vector<std::pair<std::string, Building::Track*>> order;
    for (auto& [token, t] : b->tracks) order.emplace_back(token, &t);
    std::sort(order.begin(), order.end(), [](const auto& a, const auto& c) {
      if (a.second->first_step != c.second->first_step) return a.second->first_step < c.second->first_step;
      return a.first < c.first;
    });
    for (auto& [token, t] : order) {
      t->agent.id = static_cast<int64_t>(s.agents.size());
      s.agents.push_back(std::move(t->agent));
    }
    b->tracks.clear();

    if (!o_.map_path.empty()) {
      if (o_.map_margin_m < 0) {
        s.map = map_;
      } else {
        const double inf = std::numeric_limits<double>::infinity();
        Vec2 lo{inf, inf}, hi{-inf, -inf};
        for (const auto& st : s.agents[0].states) {
          if (!st.valid) continue;
          lo = {std::min(lo.x, st.x_m), std::min(lo.y, st.y_m)};
          hi = {std::max(hi.x, st.x_m), std::max(hi.y, st.y_m)};
        }
        if (lo.x <= hi.x) {
          const Vec2 m{o_.map_margin_m, o_.map_margin_m};
          s.map = crop(map_, lo - m, hi + m);
        }
      }
    }
    if (!s.signals.empty()) {
      std::unordered_map<int64_t, Vec2> stop_points;
      for (const auto& l : s.map.lanes)
        if (l.is_junction_internal && !l.centerline.empty()) stop_points[l.id] = l.centerline.front();
      for (auto& step : s.signals) {
        step.erase(std::remove_if(step.begin(), step.end(),
                                  [&](const scene::SignalLaneState& x) { return stop_points.count(x.lane_id) == 0; }),
                   step.end());
        for (auto& x : step) x.stop_point = stop_points[x.lane_id];
        std::sort(step.begin(), step.end(), [](const auto& a, const auto& c) { return a.lane_id < c.lane_id; });
      }
    }
    scene::validate(s, db_.path() + ": scene " + s.provenance.scenario_id);
    return std::move(s);
  }

  const NuplanOptions& o_;
  Db db_;
  bool has_lights_ = false;
  bool boxes_indexed_ = false;
  bool lights_indexed_ = false;
  int64_t dt_us_ = 100000;
  std::unordered_map<std::string, TrackInfo> tracks_;
  scene::Map map_;
};

}  // namespace

void NuplanOptions::validate() const {
  ITRAJ_CHECK(!db_path.empty(), "nuPlan: no log database given (option db_path / --db)");
  ITRAJ_CHECK(std::isfinite(dt_s) && dt_s >= 1e-3 && dt_s <= 10.0, "nuPlan: dt_s must be in [0.001, 10] s, found %g",
              dt_s);
  ITRAJ_CHECK(std::isfinite(map_margin_m), "nuPlan: map_margin_m must be finite, found %g", map_margin_m);
}

std::vector<NuplanSceneInfo> list_nuplan_scenes(const std::string& db_path) {
  Db db(db_path, kLogKind);
  require_scene_tables(db);
  std::vector<NuplanSceneInfo> out;
  for (const SceneRow& r : load_scenes(db)) {
    NuplanSceneInfo i;
    i.token = to_hex(r.token);
    i.name = r.name;
    i.num_lidar_pc = static_cast<int64_t>(r.frames.size());
    if (!r.frames.empty()) {
      i.start_us = r.frames.front().timestamp_us;
      i.end_us = r.frames.back().timestamp_us;
    }
    out.push_back(std::move(i));
  }
  std::stable_sort(out.begin(), out.end(), [](const NuplanSceneInfo& a, const NuplanSceneInfo& b) {
    if ((a.num_lidar_pc == 0) != (b.num_lidar_pc == 0)) return b.num_lidar_pc == 0;
    return a.start_us < b.start_us;
  });
  return out;
}

void for_each_nuplan_scene(const NuplanOptions& options, const std::function<void(scene::Scene&&)>& sink) {
  options.validate();
  LogReader(options).run(sink);
}

std::vector<scene::Scene> read_nuplan(const NuplanOptions& options) {
  std::vector<scene::Scene> out;
  for_each_nuplan_scene(options, [&](scene::Scene&& s) { out.push_back(std::move(s)); });
  return out;
}

}  // namespace itraj::sources
