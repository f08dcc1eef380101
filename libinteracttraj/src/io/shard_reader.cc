#include <algorithm>
#include <filesystem>

#include "interacttraj/core/error.h"
#include "interacttraj/io/shard.h"
#include "io/columns.h"
#include "io/h5.h"
#include "io/shard_schema.h"

namespace itraj::io {

namespace fs = std::filesystem;

struct ShardReader::Impl {
  std::string path;
  ShardInfo info;
  h5::File file;
  int64_t num_scenes = 0;
  bool checksummed = false;
  std::vector<TableReader> tables;

  const TableReader& table(const char* name) const {
    const auto& specs = schema::tables();
    for (size_t i = 0; i < specs.size(); ++i) {
      if (std::strcmp(specs[i].name, name) == 0) return tables[i];
    }
    ITRAJ_ASSERT(false && "unknown table");
    return tables.front();
  }
};

namespace {

/// Checks that per-feature counts are >= 0 and add up to the rows of the matching table.
void check_counts(const std::vector<int32_t>& counts, int64_t total, const std::string& where, const char* what) {
  int64_t sum = 0;
  for (int32_t c : counts) {
    ITRAJ_CHECK(c >= 0, "%s: negative %s count %d (corrupt shard)", where.c_str(), what, c);
    sum += c;
  }
  ITRAJ_CHECK(sum == total, "%s: %s counts add up to %lld, the table has %lld rows for this scene", where.c_str(), what,
              static_cast<long long>(sum), static_cast<long long>(total));
}

std::vector<scene::Vec2> take_points(const std::vector<double>& xy, int64_t& cursor, int32_t n) {
  std::vector<scene::Vec2> out;
  out.reserve(static_cast<size_t>(n));
  for (int32_t k = 0; k < n; ++k, ++cursor) {
    out.emplace_back(xy[static_cast<size_t>(2 * cursor)], xy[static_cast<size_t>(2 * cursor + 1)]);
  }
  return out;
}

std::vector<int64_t> take_ids(const std::vector<int64_t>& ids, int64_t& cursor, int32_t n) {
  std::vector<int64_t> out(ids.begin() + cursor, ids.begin() + cursor + n);
  cursor += n;
  return out;
}

}  // namespace

ShardReader::ShardReader(const std::string& path) : impl_(std::make_unique<Impl>()) {
  h5::QuietErrors quiet;
  Impl& m = *impl_;
  m.path = path;
  const char* p = path.c_str();
  std::error_code ec;
  ITRAJ_CHECK(fs::exists(path, ec), "shard '%s': no such file (expected an interacttraj shard)", p);
  ITRAJ_CHECK(fs::is_regular_file(path, ec), "shard '%s': not a regular file (expected an interacttraj shard .h5 file)",
              p);
  ITRAJ_CHECK(H5Fis_hdf5(p) > 0,
              "shard '%s': not an HDF5 file (expected an interacttraj shard written by "
              "ShardWriter; found no HDF5 signature)",
              p);
  const hid_t f = H5Fopen(p, H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) {
    const std::string cause = h5::last_error();
    ITRAJ_FAIL("shard '%s': cannot open the HDF5 file (HDF5: %s)", p, cause.c_str());
  }
  m.file = h5::File(h5::Hid(f));
  const hid_t root = h5::id(m.file);
  const std::string where = "shard '" + path + "'";

  ITRAJ_CHECK(h5::has_attr(root, schema::kAttrMagic),
              "shard '%s': an HDF5 file without a 'magic' attribute, expected magic '%s' (not an "
              "interacttraj shard)",
              p, kShardMagic);
  const std::string magic = h5::read_attr_string(root, schema::kAttrMagic, where);
  ITRAJ_CHECK(magic == kShardMagic, "shard '%s': magic '%s', expected '%s' (not an interacttraj shard)", p,
              magic.c_str(), kShardMagic);
  ITRAJ_CHECK(h5::has_attr(root, schema::kAttrSchemaVersion),
              "shard '%s': no 'schema_version' attribute, expected %d. HINT: re-run preprocess "
              "with this build to rewrite the shard.",
              p, kShardSchemaVersion);
  const int64_t version = h5::read_attr_i64(root, schema::kAttrSchemaVersion, where);
  ITRAJ_CHECK(version == kShardSchemaVersion,
              "shard '%s': schema_version %lld, expected %d. HINT: re-run preprocess with this "
              "build to rewrite the shard.",
              p, static_cast<long long>(version), kShardSchemaVersion);
  ITRAJ_CHECK(h5::has_attr(root, schema::kAttrNumScenes),
              "shard '%s': no 'num_scenes' attribute: the writer never closed the file (a crashed "
              "or interrupted write?). HINT: re-run preprocess.",
              p);
  m.num_scenes = h5::read_attr_i64(root, schema::kAttrNumScenes, where);
  ITRAJ_CHECK(m.num_scenes >= 0, "shard '%s': num_scenes %lld, expected >= 0", p, static_cast<long long>(m.num_scenes));

  m.info.source = h5::read_attr_string(root, schema::kAttrSource, where);
  m.info.converter_version = h5::read_attr_string(root, schema::kAttrConverterVersion, where);
  m.info.created_by = h5::read_attr_string(root, schema::kAttrCreatedBy, where);
  m.info.window.window_s = h5::read_attr_f64(root, schema::kAttrWindowLength, where);
  m.info.window.stride_s = h5::read_attr_f64(root, schema::kAttrWindowStride, where);
  m.info.window.max_vehicles = static_cast<int>(h5::read_attr_i64(root, schema::kAttrWindowMaxVehicles, where));
  m.info.window.range_m = h5::read_attr_f64(root, schema::kAttrWindowRange, where);
  m.info.window.start_s = h5::read_attr_f64(root, schema::kAttrWindowStart, where);
  m.checksummed = h5::has_attr(root, schema::kAttrChecksum) &&
                  h5::read_attr_string(root, schema::kAttrChecksum, where) == schema::kChecksumFletcher32;

  const auto& specs = schema::tables();
  m.tables.reserve(specs.size());
  for (const auto& spec : specs) m.tables.emplace_back(root, spec, path, m.num_scenes);
}

ShardReader::~ShardReader() = default;

int64_t ShardReader::num_scenes() const { return impl_->num_scenes; }
const ShardInfo& ShardReader::info() const { return impl_->info; }
const std::string& ShardReader::path() const { return impl_->path; }
bool ShardReader::checksummed() const { return impl_->checksummed; }

scene::Scene ShardReader::read(int64_t i) const {
  const Impl& m = *impl_;
  ITRAJ_CHECK(i >= 0 && i < m.num_scenes, "shard '%s': scene index %lld out of range, expected [0, %lld)",
              m.path.c_str(), static_cast<long long>(i), static_cast<long long>(m.num_scenes));
  h5::QuietErrors quiet;
  const std::string where = format("shard '%s' scene %lld", m.path.c_str(), static_cast<long long>(i));
  scene::Scene s;

  // ---- scenes
  {
    const TableReader& t = m.table("scenes");
    s.dt_s = t.col("dt_s").read<double>(i, 1)[0];
    s.num_steps = t.col("num_steps").read<int32_t>(i, 1)[0];
    s.ego_index = t.col("ego_index").read<int32_t>(i, 1)[0];
    s.current_time_index = t.col("current_time_index").read<int32_t>(i, 1)[0];
    s.frame = static_cast<scene::FrameKind>(t.col("frame").read<int8_t>(i, 1)[0]);
    s.provenance.source = t.col("source").read_strings(i, 1)[0];
    s.provenance.file = t.col("file").read_strings(i, 1)[0];
    s.provenance.scenario_id = t.col("scenario_id").read_strings(i, 1)[0];
    s.provenance.record_offset = t.col("record_offset").read<int64_t>(i, 1)[0];
    s.provenance.window_start = t.col("window_start").read<int32_t>(i, 1)[0];
  }
  ITRAJ_CHECK(s.num_steps > 0, "%s: num_steps %d, expected > 0 (corrupt shard)", where.c_str(), s.num_steps);
  const auto T = static_cast<int64_t>(s.num_steps);
  {
    const TableReader& t = m.table("timestamps");
    const auto [b, n] = t.scene_rows(i);
    s.timestamps_s = t.col("t_s").read<double>(b, n);
  }

  // ---- agents and states
  {
    const TableReader& t = m.table("agents");
    const auto [b, n] = t.scene_rows(i);
    const auto id = t.col("id").read<int64_t>(b, n);
    const auto name = t.col("name").read_strings(b, n);
    const auto type = t.col("type").read<int8_t>(b, n);
    const auto length = t.col("length_m").read<double>(b, n);
    const auto width = t.col("width_m").read<double>(b, n);
    const auto height = t.col("height_m").read<double>(b, n);
    const TableReader& st = m.table("states");
    const auto [sb, sn] = st.scene_rows(i);
    ITRAJ_CHECK(sn == n * T, "%s: %lld state rows, expected num_agents * num_steps = %lld * %lld", where.c_str(),
                static_cast<long long>(sn), static_cast<long long>(n), static_cast<long long>(T));
    const auto state = st.col("state").read<double>(sb, sn);
    s.agents.resize(static_cast<size_t>(n));
    for (int64_t a = 0; a < n; ++a) {
      scene::Agent& ag = s.agents[static_cast<size_t>(a)];
      const auto k = static_cast<size_t>(a);
      ag.id = id[k];
      ag.name = name[k];
      ag.type = static_cast<scene::AgentType>(type[k]);
      ag.length_m = length[k];
      ag.width_m = width[k];
      ag.height_m = height[k];
      ag.states.resize(static_cast<size_t>(T));
      for (int64_t step = 0; step < T; ++step) {
        const double* r = &state[static_cast<size_t>((a * T + step) * 6)];
        scene::AgentState& x = ag.states[static_cast<size_t>(step)];
        x.x_m = r[0];
        x.y_m = r[1];
        x.heading_rad = r[2];
        x.vx_mps = r[3];
        x.vy_mps = r[4];
        x.valid = r[5] != 0.0;
      }
    }
  }
  {
    const TableReader& t = m.table("tracks_to_predict");
    const auto [b, n] = t.scene_rows(i);
    s.tracks_to_predict = t.col("agent").read<int32_t>(b, n);
  }
  {
    const TableReader& t = m.table("objects_of_interest");
    const auto [b, n] = t.scene_rows(i);
    s.objects_of_interest = t.col("id").read<int64_t>(b, n);
  }

  // ---- map
  {
    const TableReader& t = m.table("map/lanes");
    const auto [b, n] = t.scene_rows(i);
    const auto id = t.col("id").read<int64_t>(b, n);
    const auto type = t.col("type").read<int8_t>(b, n);
    const auto speed = t.col("speed_limit_mps").read<double>(b, n);
    const auto interp = t.col("interpolating").read<uint8_t>(b, n);
    const auto internal = t.col("is_junction_internal").read<uint8_t>(b, n);
    const auto np = t.col("num_points").read<int32_t>(b, n);
    const auto ne = t.col("num_entry_lanes").read<int32_t>(b, n);
    const auto nx = t.col("num_exit_lanes").read<int32_t>(b, n);
    const auto nl = t.col("num_left_neighbors").read<int32_t>(b, n);
    const auto nr = t.col("num_right_neighbors").read<int32_t>(b, n);
    const TableReader& pt = m.table("map/lane_points");
    const auto [pb, pn] = pt.scene_rows(i);
    check_counts(np, pn, where, "lane point");
    const auto xy = pt.col("xy").read<double>(pb, pn);
    const TableReader& lt = m.table("map/lane_links");
    const auto [lb, ln] = lt.scene_rows(i);
    std::vector<int32_t> nlinks;
    for (int64_t k = 0; k < n; ++k) {
      const auto u = static_cast<size_t>(k);
      for (int32_t c : {ne[u], nx[u], nl[u], nr[u]}) nlinks.push_back(c);
    }
    check_counts(nlinks, ln, where, "lane link");
    const auto links = lt.col("lane_id").read<int64_t>(lb, ln);
    int64_t pc = 0, lc = 0;
    s.map.lanes.resize(static_cast<size_t>(n));
    for (int64_t k = 0; k < n; ++k) {
      const auto u = static_cast<size_t>(k);
      scene::Lane& l = s.map.lanes[u];
      l.id = id[u];
      l.type = static_cast<scene::LaneType>(type[u]);
      l.speed_limit_mps = speed[u];
      l.interpolating = interp[u] != 0;
      l.is_junction_internal = internal[u] != 0;
      l.centerline = take_points(xy, pc, np[u]);
      l.entry_lanes = take_ids(links, lc, ne[u]);
      l.exit_lanes = take_ids(links, lc, nx[u]);
      l.left_neighbors = take_ids(links, lc, nl[u]);
      l.right_neighbors = take_ids(links, lc, nr[u]);
    }
  }
  auto read_polylines = [&](const char* table, const char* points_table, auto& out, auto set_points) {
    const TableReader& t = m.table(table);
    const auto [b, n] = t.scene_rows(i);
    const auto id = t.col("id").read<int64_t>(b, n);
    const auto type = t.col("type").read<int8_t>(b, n);
    const auto np = t.col("num_points").read<int32_t>(b, n);
    const TableReader& pt = m.table(points_table);
    const auto [pb, pn] = pt.scene_rows(i);
    check_counts(np, pn, where, points_table);
    const auto xy = pt.col("xy").read<double>(pb, pn);
    using Feature = typename std::decay_t<decltype(out)>::value_type;
    int64_t pc = 0;
    out.resize(static_cast<size_t>(n));
    for (int64_t k = 0; k < n; ++k) {
      const auto u = static_cast<size_t>(k);
      Feature& f = out[u];
      f.id = id[u];
      f.type = static_cast<decltype(f.type)>(type[u]);
      set_points(f, take_points(xy, pc, np[u]));
    }
  };
  read_polylines("map/road_lines", "map/road_line_points", s.map.road_lines,
                 [](scene::RoadLine& f, std::vector<scene::Vec2> p) { f.polyline = std::move(p); });
  read_polylines("map/road_edges", "map/road_edge_points", s.map.road_edges,
                 [](scene::RoadEdge& f, std::vector<scene::Vec2> p) { f.polyline = std::move(p); });
  read_polylines("map/areas", "map/area_points", s.map.areas,
                 [](scene::Area& f, std::vector<scene::Vec2> p) { f.polygon = std::move(p); });
  {
    const TableReader& t = m.table("map/stop_signs");
    const auto [b, n] = t.scene_rows(i);
    const auto id = t.col("id").read<int64_t>(b, n);
    const auto pos = t.col("position").read<double>(b, n);
    const auto nl = t.col("num_lanes").read<int32_t>(b, n);
    const TableReader& lt = m.table("map/stop_sign_lanes");
    const auto [lb, ln] = lt.scene_rows(i);
    check_counts(nl, ln, where, "stop sign lane");
    const auto lanes = lt.col("lane_id").read<int64_t>(lb, ln);
    int64_t lc = 0;
    s.map.stop_signs.resize(static_cast<size_t>(n));
    for (int64_t k = 0; k < n; ++k) {
      const auto u = static_cast<size_t>(k);
      scene::StopSign& x = s.map.stop_signs[u];
      x.id = id[u];
      x.position = {pos[2 * u], pos[2 * u + 1]};
      x.lanes = take_ids(lanes, lc, nl[u]);
    }
  }

  // ---- signals
  {
    const TableReader& t = m.table("signals/steps");
    const auto [b, n] = t.scene_rows(i);
    const auto counts = t.col("num_states").read<int32_t>(b, n);
    const TableReader& st = m.table("signals/states");
    const auto [sb, sn] = st.scene_rows(i);
    check_counts(counts, sn, where, "signal state");
    const auto lane = st.col("lane_id").read<int64_t>(sb, sn);
    const auto state = st.col("state").read<int8_t>(sb, sn);
    const auto stop = st.col("stop_point").read<double>(sb, sn);
    size_t c = 0;
    s.signals.resize(static_cast<size_t>(n));
    for (int64_t k = 0; k < n; ++k) {
      auto& step = s.signals[static_cast<size_t>(k)];
      step.resize(static_cast<size_t>(counts[static_cast<size_t>(k)]));
      for (auto& x : step) {
        x.lane_id = lane[c];
        x.state = static_cast<scene::SignalState>(state[c]);
        x.stop_point = {stop[2 * c], stop[2 * c + 1]};
        ++c;
      }
    }
  }

  // ---- labels
  {
    const TableReader& t = m.table("labels/lane_changes");
    const auto [b, n] = t.scene_rows(i);
    const auto agent = t.col("agent").read<int32_t>(b, n);
    const auto step = t.col("step").read<int32_t>(b, n);
    const auto dir = t.col("direction").read<int8_t>(b, n);
    const auto reason = t.col("reason").read_strings(b, n);
    for (size_t k = 0; k < static_cast<size_t>(n); ++k) {
      s.labels.lane_changes.push_back({agent[k], step[k], static_cast<scene::LaneChangeDirection>(dir[k]), reason[k]});
    }
  }
  {
    const TableReader& t = m.table("labels/junction_passages");
    const auto [b, n] = t.scene_rows(i);
    const auto agent = t.col("agent").read<int32_t>(b, n);
    const auto enter = t.col("enter_step").read<int32_t>(b, n);
    const auto exit = t.col("exit_step").read<int32_t>(b, n);
    const auto dir = t.col("direction").read<int8_t>(b, n);
    const auto roundabout = t.col("roundabout").read<int8_t>(b, n);
    for (size_t k = 0; k < static_cast<size_t>(n); ++k) {
      s.labels.junction_passages.push_back(
          {agent[k], enter[k], exit[k], static_cast<scene::TurnDirection>(dir[k]), roundabout[k] != 0});
    }
  }
  {
    const TableReader& t = m.table("labels/follows");
    const auto [b, n] = t.scene_rows(i);
    const auto follower = t.col("follower").read<int32_t>(b, n);
    const auto leader = t.col("leader").read<int32_t>(b, n);
    const auto start = t.col("start_step").read<int32_t>(b, n);
    const auto end = t.col("end_step").read<int32_t>(b, n);
    for (size_t k = 0; k < static_cast<size_t>(n); ++k) {
      s.labels.follows.push_back({follower[k], leader[k], start[k], end[k]});
    }
  }
  {
    const TableReader& t = m.table("labels/conflicts");
    const auto [b, n] = t.scene_rows(i);
    const auto a = t.col("agent_a").read<int32_t>(b, n);
    const auto bb = t.col("agent_b").read<int32_t>(b, n);
    const auto type = t.col("type").read<int8_t>(b, n);
    const auto step = t.col("step").read<int32_t>(b, n);
    const auto first = t.col("first_agent").read<int32_t>(b, n);
    const auto ttc = t.col("min_ttc_s").read<double>(b, n);
    const auto pet = t.col("pet_s").read<double>(b, n);
    for (size_t k = 0; k < static_cast<size_t>(n); ++k) {
      s.labels.conflicts.push_back(
          {a[k], bb[k], static_cast<scene::ConflictType>(type[k]), step[k], first[k], ttc[k], pet[k]});
    }
  }

  scene::validate(s, where);
  return s;
}

std::vector<std::string> list_shards(const std::string& dir_or_file) {
  std::error_code ec;
  ITRAJ_CHECK(fs::exists(dir_or_file, ec),
              "list_shards: '%s' does not exist (expected a shard file or a directory of *.h5)", dir_or_file.c_str());
  if (!fs::is_directory(dir_or_file, ec)) return {dir_or_file};
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir_or_file)) {
    if (e.is_regular_file() && e.path().extension() == ".h5") out.push_back(e.path().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace itraj::io
