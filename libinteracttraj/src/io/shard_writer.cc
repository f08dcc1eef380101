#include <cstdio>
#include <exception>
#include <filesystem>
#include <limits>
#include <system_error>

#include "interacttraj/core/error.h"
#include "interacttraj/core/version.h"
#include "interacttraj/io/shard.h"
#include "io/columns.h"
#include "io/h5.h"
#include "io/shard_schema.h"

namespace itraj::io {

struct ShardWriter::Impl {
  std::string path;
  std::string partial;
  h5::File file;
  std::vector<TableWriter> tables;
  int64_t num_scenes = 0;
  bool closed = false;
  int uncaught_at_start = 0;

  TableWriter& table(const char* name) {
    const auto& specs = schema::tables();
    for (size_t i = 0; i < specs.size(); ++i) {
      if (std::strcmp(specs[i].name, name) == 0) return tables[i];
    }
    ITRAJ_ASSERT(false && "unknown table");
    return tables.front();
  }
};

namespace {

void check_string(const std::string& s, const std::string& where, const char* field) {
  ITRAJ_CHECK(s.find('\0') == std::string::npos, "%s: %s contains a NUL byte (shards store NUL-terminated strings)",
              where.c_str(), field);
}

int32_t count32(size_t n, const std::string& where, const char* what) {
  ITRAJ_CHECK(n <= static_cast<size_t>(std::numeric_limits<int32_t>::max()), "%s: %zu %s, at most %d fit a shard",
              where.c_str(), n, what, std::numeric_limits<int32_t>::max());
  return static_cast<int32_t>(n);
}

template <class E>
int8_t i8(E e) {
  return static_cast<int8_t>(e);
}

void append_points(const std::vector<scene::Vec2>& pts, std::vector<double>& xy) {
  for (const auto& p : pts) {
    xy.push_back(p.x);
    xy.push_back(p.y);
  }
}

}  // namespace

ShardWriter::ShardWriter(const std::string& path, const ShardInfo& info, int compression_level)
    : impl_(std::make_unique<Impl>()) {
  h5::QuietErrors quiet;
  impl_->path = path;
  impl_->partial = path + ".partial";
  impl_->uncaught_at_start = std::uncaught_exceptions();
  const std::string where = "shard '" + path + "'";
  ITRAJ_CHECK(compression_level >= 0 && compression_level <= 9, "%s: compression_level must be in [0, 9], found %d",
              where.c_str(), compression_level);
  info.window.validate();
  check_string(info.source, where, "ShardInfo.source");
  check_string(info.converter_version, where, "ShardInfo.converter_version");
  check_string(info.created_by, where, "ShardInfo.created_by");

  const hid_t f = H5Fcreate(impl_->partial.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (f < 0) {
    const std::string cause = h5::last_error();
    ITRAJ_FAIL(
        "shard '%s': cannot create '%s' (does the directory exist and is it writable?) "
        "(HDF5: %s)",
        path.c_str(), impl_->partial.c_str(), cause.c_str());
  }
  impl_->file = h5::File(h5::Hid(f));
  const hid_t root = h5::id(impl_->file);
  h5::write_attr_string(root, schema::kAttrMagic, kShardMagic, where);
  h5::write_attr_i64(root, schema::kAttrSchemaVersion, kShardSchemaVersion, where);
  h5::write_attr_string(root, schema::kAttrSource, info.source, where);
  h5::write_attr_string(root, schema::kAttrConverterVersion,
                        info.converter_version.empty() ? std::string(kVersion) : info.converter_version, where);
  h5::write_attr_string(root, schema::kAttrCreatedBy, info.created_by, where);
  h5::write_attr_i64(root, schema::kAttrCompressionLevel, compression_level, where);
  h5::write_attr_string(root, schema::kAttrChecksum, schema::kChecksumFletcher32, where);
  h5::write_attr_f64(root, schema::kAttrWindowLength, info.window.window_s, where);
  h5::write_attr_f64(root, schema::kAttrWindowStride, info.window.stride_s, where);
  h5::write_attr_i64(root, schema::kAttrWindowMaxVehicles, info.window.max_vehicles, where);
  h5::write_attr_f64(root, schema::kAttrWindowRange, info.window.range_m, where);
  h5::write_attr_f64(root, schema::kAttrWindowStart, info.window.start_s, where);

  const auto& specs = schema::tables();
  impl_->tables.reserve(specs.size());
  for (const auto& spec : specs) impl_->tables.emplace_back(root, spec, compression_level, path);
}

ShardWriter::~ShardWriter() {
  if (!impl_ || impl_->closed) return;
  if (std::uncaught_exceptions() > impl_->uncaught_at_start) {
    // Unwinding from an error: the shard is incomplete, so it stays "<path>.partial".
    h5::QuietErrors quiet;
    impl_->tables.clear();
    impl_->file.reset();
    impl_->closed = true;
    return;
  }
  try {
    close();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ShardWriter: %s\n", e.what());
  }
}

void ShardWriter::write(const scene::Scene& s) {
  Impl& m = *impl_;
  ITRAJ_CHECK(!m.closed, "shard '%s': write() after close()", m.path.c_str());
  h5::QuietErrors quiet;
  const std::string where = format("shard '%s' scene %lld (scenario_id '%s')", m.path.c_str(),
                                   static_cast<long long>(m.num_scenes), s.provenance.scenario_id.c_str());

  // ---- validate everything before the first row is buffered, so a rejected scene leaves the
  // shard unchanged.
  scene::validate(s, where);
  check_string(s.provenance.source, where, "provenance.source");
  check_string(s.provenance.file, where, "provenance.file");
  check_string(s.provenance.scenario_id, where, "provenance.scenario_id");
  for (const auto& a : s.agents) check_string(a.name, where, "an agent name");
  for (const auto& l : s.labels.lane_changes) check_string(l.reason, where, "a lane-change reason");
  for (const auto& l : s.map.lanes) {
    count32(l.centerline.size(), where, "lane centerline points");
    count32(l.entry_lanes.size() + l.exit_lanes.size() + l.left_neighbors.size() + l.right_neighbors.size(), where,
            "lane links");
  }
  for (const auto& x : s.map.road_lines) count32(x.polyline.size(), where, "road line points");
  for (const auto& x : s.map.road_edges) count32(x.polyline.size(), where, "road edge points");
  for (const auto& x : s.map.areas) count32(x.polygon.size(), where, "area points");
  for (const auto& x : s.map.stop_signs) count32(x.lanes.size(), where, "stop sign lanes");
  for (const auto& x : s.signals) count32(x.size(), where, "signal states in one step");

  // ---- scenes: one row
  {
    TableWriter& t = m.table("scenes");
    t.col("dt_s").append(std::vector<double>{s.dt_s});
    t.col("num_steps").append(std::vector<int32_t>{s.num_steps});
    t.col("ego_index").append(std::vector<int32_t>{s.ego_index});
    t.col("current_time_index").append(std::vector<int32_t>{s.current_time_index});
    t.col("frame").append(std::vector<int8_t>{i8(s.frame)});
    t.col("source").append(std::vector<std::string>{s.provenance.source});
    t.col("file").append(std::vector<std::string>{s.provenance.file});
    t.col("scenario_id").append(std::vector<std::string>{s.provenance.scenario_id});
    t.col("record_offset").append(std::vector<int64_t>{s.provenance.record_offset});
    t.col("window_start").append(std::vector<int32_t>{s.provenance.window_start});
  }
  m.table("timestamps").col("t_s").append(s.timestamps_s);

  // ---- agents and their states ([num_agents * T, 6], agent-major)
  {
    std::vector<int64_t> id;
    std::vector<std::string> name;
    std::vector<int8_t> type;
    std::vector<double> length, width, height, state;
    state.reserve(s.agents.size() * static_cast<size_t>(s.num_steps) * 6);
    for (const auto& a : s.agents) {
      id.push_back(a.id);
      name.push_back(a.name);
      type.push_back(i8(a.type));
      length.push_back(a.length_m);
      width.push_back(a.width_m);
      height.push_back(a.height_m);
      for (const auto& st : a.states) {
        state.insert(state.end(), {st.x_m, st.y_m, st.heading_rad, st.vx_mps, st.vy_mps, st.valid ? 1.0 : 0.0});
      }
    }
    TableWriter& t = m.table("agents");
    t.col("id").append(id);
    t.col("name").append(name);
    t.col("type").append(type);
    t.col("length_m").append(length);
    t.col("width_m").append(width);
    t.col("height_m").append(height);
    m.table("states").col("state").append(state);
  }
  m.table("tracks_to_predict").col("agent").append(s.tracks_to_predict);
  m.table("objects_of_interest").col("id").append(s.objects_of_interest);

  // ---- map
  {
    std::vector<int64_t> id, links;
    std::vector<int8_t> type;
    std::vector<double> speed, xy;
    std::vector<uint8_t> interp, internal;
    std::vector<int32_t> np, ne, nx, nl, nr;
    for (const auto& l : s.map.lanes) {
      id.push_back(l.id);
      type.push_back(i8(l.type));
      speed.push_back(l.speed_limit_mps);
      interp.push_back(l.interpolating ? 1 : 0);
      internal.push_back(l.is_junction_internal ? 1 : 0);
      np.push_back(static_cast<int32_t>(l.centerline.size()));
      ne.push_back(static_cast<int32_t>(l.entry_lanes.size()));
      nx.push_back(static_cast<int32_t>(l.exit_lanes.size()));
      nl.push_back(static_cast<int32_t>(l.left_neighbors.size()));
      nr.push_back(static_cast<int32_t>(l.right_neighbors.size()));
      append_points(l.centerline, xy);
      for (const auto* v : {&l.entry_lanes, &l.exit_lanes, &l.left_neighbors, &l.right_neighbors}) {
        links.insert(links.end(), v->begin(), v->end());
      }
    }
    TableWriter& t = m.table("map/lanes");
    t.col("id").append(id);
    t.col("type").append(type);
    t.col("speed_limit_mps").append(speed);
    t.col("interpolating").append(interp);
    t.col("is_junction_internal").append(internal);
    t.col("num_points").append(np);
    t.col("num_entry_lanes").append(ne);
    t.col("num_exit_lanes").append(nx);
    t.col("num_left_neighbors").append(nl);
    t.col("num_right_neighbors").append(nr);
    m.table("map/lane_points").col("xy").append(xy);
    m.table("map/lane_links").col("lane_id").append(links);
  }
  // Road lines, road edges and areas share one shape: id, type, a point list.
  auto write_polylines = [&m](const char* table, const char* points_table, const auto& features, auto points_of) {
    std::vector<int64_t> id;
    std::vector<int8_t> type;
    std::vector<int32_t> np;
    std::vector<double> xy;
    for (const auto& f : features) {
      id.push_back(f.id);
      type.push_back(i8(f.type));
      np.push_back(static_cast<int32_t>(points_of(f).size()));
      append_points(points_of(f), xy);
    }
    TableWriter& t = m.table(table);
    t.col("id").append(id);
    t.col("type").append(type);
    t.col("num_points").append(np);
    m.table(points_table).col("xy").append(xy);
  };
  write_polylines(
      "map/road_lines", "map/road_line_points", s.map.road_lines,
      [](const scene::RoadLine& f) -> const auto& { return f.polyline; });
  write_polylines(
      "map/road_edges", "map/road_edge_points", s.map.road_edges,
      [](const scene::RoadEdge& f) -> const auto& { return f.polyline; });
  write_polylines(
      "map/areas", "map/area_points", s.map.areas, [](const scene::Area& f) -> const auto& { return f.polygon; });
  {
    std::vector<int64_t> id, lanes;
    std::vector<double> pos;
    std::vector<int32_t> nl;
    for (const auto& x : s.map.stop_signs) {
      id.push_back(x.id);
      pos.push_back(x.position.x);
      pos.push_back(x.position.y);
      nl.push_back(static_cast<int32_t>(x.lanes.size()));
      lanes.insert(lanes.end(), x.lanes.begin(), x.lanes.end());
    }
    TableWriter& t = m.table("map/stop_signs");
    t.col("id").append(id);
    t.col("position").append(pos);
    t.col("num_lanes").append(nl);
    m.table("map/stop_sign_lanes").col("lane_id").append(lanes);
  }

  // ---- signals: one row per step (0 or T rows), then the states of every step
  {
    std::vector<int32_t> n;
    std::vector<int64_t> lane;
    std::vector<int8_t> state;
    std::vector<double> stop;
    for (const auto& step : s.signals) {
      n.push_back(static_cast<int32_t>(step.size()));
      for (const auto& x : step) {
        lane.push_back(x.lane_id);
        state.push_back(i8(x.state));
        stop.push_back(x.stop_point.x);
        stop.push_back(x.stop_point.y);
      }
    }
    m.table("signals/steps").col("num_states").append(n);
    TableWriter& t = m.table("signals/states");
    t.col("lane_id").append(lane);
    t.col("state").append(state);
    t.col("stop_point").append(stop);
  }

  // ---- labels
  {
    std::vector<int32_t> agent, step;
    std::vector<int8_t> dir;
    std::vector<std::string> reason;
    for (const auto& x : s.labels.lane_changes) {
      agent.push_back(x.agent);
      step.push_back(x.step);
      dir.push_back(i8(x.direction));
      reason.push_back(x.reason);
    }
    TableWriter& t = m.table("labels/lane_changes");
    t.col("agent").append(agent);
    t.col("step").append(step);
    t.col("direction").append(dir);
    t.col("reason").append(reason);
  }
  {
    std::vector<int32_t> agent, enter, exit;
    std::vector<int8_t> dir, roundabout;
    for (const auto& x : s.labels.junction_passages) {
      agent.push_back(x.agent);
      enter.push_back(x.enter_step);
      exit.push_back(x.exit_step);
      dir.push_back(i8(x.direction));
      roundabout.push_back(x.roundabout ? 1 : 0);
    }
    TableWriter& t = m.table("labels/junction_passages");
    t.col("agent").append(agent);
    t.col("enter_step").append(enter);
    t.col("exit_step").append(exit);
    t.col("direction").append(dir);
    t.col("roundabout").append(roundabout);
  }
  {
    std::vector<int32_t> follower, leader, start, end;
    for (const auto& x : s.labels.follows) {
      follower.push_back(x.follower);
      leader.push_back(x.leader);
      start.push_back(x.start_step);
      end.push_back(x.end_step);
    }
    TableWriter& t = m.table("labels/follows");
    t.col("follower").append(follower);
    t.col("leader").append(leader);
    t.col("start_step").append(start);
    t.col("end_step").append(end);
  }
  {
    std::vector<int32_t> a, b, step, first;
    std::vector<int8_t> type;
    std::vector<double> ttc, pet;
    for (const auto& x : s.labels.conflicts) {
      a.push_back(x.agent_a);
      b.push_back(x.agent_b);
      type.push_back(i8(x.type));
      step.push_back(x.step);
      first.push_back(x.first_agent);
      ttc.push_back(x.min_ttc_s);
      pet.push_back(x.pet_s);
    }
    TableWriter& t = m.table("labels/conflicts");
    t.col("agent_a").append(a);
    t.col("agent_b").append(b);
    t.col("type").append(type);
    t.col("step").append(step);
    t.col("first_agent").append(first);
    t.col("min_ttc_s").append(ttc);
    t.col("pet_s").append(pet);
  }

  for (auto& t : m.tables) t.end_scene();
  ++m.num_scenes;
}

int64_t ShardWriter::num_scenes() const { return impl_->num_scenes; }

void ShardWriter::close() {
  Impl& m = *impl_;
  if (m.closed) return;
  m.closed = true;  // even if finishing fails below: the shard then stays "<path>.partial"
  h5::QuietErrors quiet;
  const std::string where = "shard '" + m.path + "'";
  for (auto& t : m.tables) t.flush(true);
  h5::write_attr_i64(h5::id(m.file), schema::kAttrNumScenes, m.num_scenes, where);
  m.tables.clear();
  h5::check(H5Fclose(m.file.release().id), where, "H5Fclose");
  std::error_code ec;
  std::filesystem::rename(m.partial, m.path, ec);
  ITRAJ_CHECK(!ec, "%s: cannot rename '%s' to its final name: %s", where.c_str(), m.partial.c_str(),
              ec.message().c_str());
}

}  // namespace itraj::io
