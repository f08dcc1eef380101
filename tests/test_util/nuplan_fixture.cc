#include "test_util/nuplan_fixture.h"

#include <sqlite3.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <vector>

namespace itraj::test::nuplan {

namespace {

constexpr double kPi = 3.14159265358979323846;

// ---- a minimal SQLite writer -----------------------------------------------------------------

class Writer {
 public:
  explicit Writer(const std::string& path) {
    std::filesystem::remove(path);
    if (sqlite3_open(path.c_str(), &db_) != SQLITE_OK) throw std::runtime_error("cannot create " + path);
    exec("BEGIN");
  }
  ~Writer() {
    sqlite3_exec(db_, "COMMIT", nullptr, nullptr, nullptr);
    sqlite3_close(db_);
  }
  void exec(const std::string& sql) {
    char* err = nullptr;
    if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
      const std::string msg = err != nullptr ? err : "?";
      sqlite3_free(err);
      throw std::runtime_error("fixture SQL failed: " + msg + " in: " + sql);
    }
  }
  sqlite3* db() { return db_; }

 private:
  sqlite3* db_ = nullptr;
};

// A value to bind: NULL, integer, real, text or blob.
struct Value {
  enum Kind { kNull, kInt, kReal, kText, kBlob } kind = kNull;
  int64_t i = 0;
  double d = 0.0;
  std::string s;
  Value() = default;
  Value(int v) : kind(kInt), i(v) {}
  Value(int64_t v) : kind(kInt), i(v) {}
  Value(double v) : kind(kReal), d(v) {}
  Value(const char* v) : kind(kText), s(v) {}
  static Value blob(std::string b) {
    Value v;
    v.kind = kBlob;
    v.s = std::move(b);
    return v;
  }
  static Value text(std::string t) {
    Value v;
    v.kind = kText;
    v.s = std::move(t);
    return v;
  }
};
const Value kNull;

void insert(Writer& w, const std::string& table, const std::vector<Value>& values) {
  std::string sql = "INSERT INTO " + table + " VALUES (";
  for (size_t i = 0; i < values.size(); ++i) sql += i == 0 ? "?" : ", ?";
  sql += ")";
  sqlite3_stmt* st = nullptr;
  if (sqlite3_prepare_v2(w.db(), sql.c_str(), -1, &st, nullptr) != SQLITE_OK)
    throw std::runtime_error(std::string("fixture: ") + sqlite3_errmsg(w.db()) + " in: " + sql);
  for (size_t i = 0; i < values.size(); ++i) {
    const int k = static_cast<int>(i) + 1;
    const Value& v = values[i];
    switch (v.kind) {
      case Value::kNull:
        sqlite3_bind_null(st, k);
        break;
      case Value::kInt:
        sqlite3_bind_int64(st, k, v.i);
        break;
      case Value::kReal:
        sqlite3_bind_double(st, k, v.d);
        break;
      case Value::kText:
        sqlite3_bind_text(st, k, v.s.c_str(), -1, SQLITE_TRANSIENT);
        break;
      case Value::kBlob:
        sqlite3_bind_blob(st, k, v.s.data(), static_cast<int>(v.s.size()), SQLITE_TRANSIENT);
        break;
    }
  }
  const int rc = sqlite3_step(st);
  sqlite3_finalize(st);
  if (rc != SQLITE_DONE) throw std::runtime_error("fixture insert into " + table + " failed");
}

// An 8-byte token: prefix byte, zeros, then `n` big-endian in the last 3 bytes.
Value token(uint8_t prefix, uint32_t n) {
  std::string b(8, '\0');
  b[0] = static_cast<char>(prefix);
  b[5] = static_cast<char>((n >> 16) & 0xff);
  b[6] = static_cast<char>((n >> 8) & 0xff);
  b[7] = static_cast<char>(n & 0xff);
  return Value::blob(b);
}

Value hex_token(const char* hex) {
  std::string b;
  for (size_t i = 0; hex[i] != '\0'; i += 2) b += static_cast<char>(std::stoi(std::string(hex + i, 2), nullptr, 16));
  return Value::blob(b);
}

// ---- a minimal GeoPackage geometry writer ------------------------------------------------------

struct Pt {
  double x, y;
};

class Bytes {
 public:
  explicit Bytes(bool little) : little_(little) {}
  void u8(uint8_t v) { out_ += static_cast<char>(v); }
  void u32(uint32_t v) {
    for (int i = 0; i < 4; ++i) {
      const int shift = 8 * (little_ ? i : 3 - i);
      out_ += static_cast<char>((v >> shift) & 0xff);
    }
  }
  void f64(double d) {
    uint64_t v;
    std::memcpy(&v, &d, sizeof v);
    for (int i = 0; i < 8; ++i) {
      const int shift = 8 * (little_ ? i : 7 - i);
      out_ += static_cast<char>((v >> shift) & 0xff);
    }
  }
  void raw(const std::string& s) { out_ += s; }
  [[nodiscard]] const std::string& str() const { return out_; }

 private:
  bool little_;
  std::string out_;
};

// GeoPackage header: magic, version 0, flags (byte order, envelope kind 0 or 1), srs 4326.
std::string gpkg_header(bool little, bool envelope, const std::vector<Pt>& pts) {
  Bytes h(little);
  h.u8('G');
  h.u8('P');
  h.u8(0);
  h.u8(static_cast<uint8_t>((little ? 1 : 0) | (envelope ? 1 << 1 : 0)));
  h.u32(4326);
  if (envelope) {
    double minx = pts[0].x, maxx = pts[0].x, miny = pts[0].y, maxy = pts[0].y;
    for (const Pt& p : pts) {
      minx = std::min(minx, p.x), maxx = std::max(maxx, p.x);
      miny = std::min(miny, p.y), maxy = std::max(maxy, p.y);
    }
    h.f64(minx), h.f64(maxx), h.f64(miny), h.f64(maxy);
  }
  return h.str();
}

void wkb_points(Bytes& b, const std::vector<Pt>& pts, bool z) {
  b.u32(static_cast<uint32_t>(pts.size()));
  for (const Pt& p : pts) {
    b.f64(p.x);
    b.f64(p.y);
    if (z) b.f64(12.5);  // an elevation, which the reader drops
  }
}

Value linestring(const std::vector<Pt>& pts, bool little = true, bool envelope = false, bool z = false) {
  Bytes b(little);
  b.u8(little ? 1 : 0);
  b.u32(z ? 1002 : 2);  // ISO LineString (Z)
  wkb_points(b, pts, z);
  return Value::blob(gpkg_header(little, envelope, pts) + b.str());
}

Value multilinestring(const std::vector<std::vector<Pt>>& lines) {
  Bytes b(true);
  b.u8(1);
  b.u32(5);
  b.u32(static_cast<uint32_t>(lines.size()));
  for (const auto& l : lines) {
    b.u8(1);
    b.u32(2);
    wkb_points(b, l, false);
  }
  return Value::blob(gpkg_header(true, false, lines[0]) + b.str());
}

// A WKB Polygon body (byte order, type, rings), each ring given open and written closed.
void wkb_polygon(Bytes& b, bool little, const std::vector<std::vector<Pt>>& rings_open, bool z) {
  b.u8(little ? 1 : 0);
  b.u32(z ? 1003 : 3);  // ISO Polygon (Z)
  b.u32(static_cast<uint32_t>(rings_open.size()));
  for (const auto& r : rings_open) {
    std::vector<Pt> ring = r;
    ring.push_back(r.front());  // WKB rings are closed
    wkb_points(b, ring, z);
  }
}

// A Polygon: exterior ring first, then holes (all given open).
Value polygon(const std::vector<std::vector<Pt>>& rings_open, bool little = true, bool envelope = false,
              bool z = false) {
  Bytes b(little);
  wkb_polygon(b, little, rings_open, z);
  return Value::blob(gpkg_header(little, envelope, rings_open[0]) + b.str());
}

// A MultiPolygon of single-ring polygons (rings given open).
Value multipolygon(const std::vector<std::vector<Pt>>& rings_open) {
  Bytes b(true);
  b.u8(1);
  b.u32(6);
  b.u32(static_cast<uint32_t>(rings_open.size()));
  for (const auto& r : rings_open) wkb_polygon(b, true, {r}, false);
  return Value::blob(gpkg_header(true, false, rings_open[0]) + b.str());
}

Value multipolygon_one(const std::vector<Pt>& ring_open) {
  std::vector<Pt> ring = ring_open;
  ring.push_back(ring_open.front());  // WKB rings are closed
  Bytes b(true);
  b.u8(1);
  b.u32(6);
  b.u32(1);
  b.u8(1);
  b.u32(3);
  b.u32(1);
  wkb_points(b, ring, false);
  return Value::blob(gpkg_header(true, false, ring) + b.str());
}

}  // namespace

int64_t frame_timestamp_us(int i) { return kT0Us + 50'000LL * i + (i % 3 - 1) * 2'000LL; }
double frame_time_s(int i) { return static_cast<double>(frame_timestamp_us(i) - kT0Us) * 1e-6; }

void exec_sql(const std::string& path, const std::string& sql) {
  sqlite3* db = nullptr;
  if (sqlite3_open(path.c_str(), &db) != SQLITE_OK) throw std::runtime_error("cannot open " + path);
  char* err = nullptr;
  const int rc = sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &err);
  const std::string msg = err != nullptr ? err : "";
  sqlite3_free(err);
  sqlite3_close(db);
  if (rc != SQLITE_OK) throw std::runtime_error("exec_sql failed: " + msg + " in: " + sql);
}

void write_log_db(const std::string& path) {
  Writer w(path);
  // The CREATE TABLEs of the devkit's minimal_db_test_utils.py (column names, types, order).
  w.exec(R"(
    CREATE TABLE log (token BLOB NOT NULL, vehicle_name VARCHAR(64), date VARCHAR(64),
      timestamp INTEGER, logfile VARCHAR(64), location VARCHAR(64), map_version VARCHAR(64),
      PRIMARY KEY (token));
    CREATE TABLE scene (token BLOB NOT NULL, log_token BLOB NOT NULL, name TEXT,
      goal_ego_pose_token BLOB, roadblock_ids TEXT, PRIMARY KEY (token));
    CREATE TABLE lidar_pc (token BLOB NOT NULL, next_token BLOB, prev_token BLOB,
      ego_pose_token BLOB NOT NULL, lidar_token BLOB NOT NULL, scene_token BLOB,
      filename VARCHAR(128), timestamp INTEGER, PRIMARY KEY (token));
    CREATE TABLE lidar (token BLOB NOT NULL, log_token BLOB NOT NULL, channel VARCHAR(64),
      model VARCHAR(64), translation BLOB, rotation BLOB, PRIMARY KEY (token));
    CREATE TABLE ego_pose (token BLOB NOT NULL, timestamp INTEGER, x FLOAT, y FLOAT, z FLOAT,
      qw FLOAT, qx FLOAT, qy FLOAT, qz FLOAT, vx FLOAT, vy FLOAT, vz FLOAT,
      acceleration_x FLOAT, acceleration_y FLOAT, acceleration_z FLOAT,
      angular_rate_x FLOAT, angular_rate_y FLOAT, angular_rate_z FLOAT, epsg INTEGER,
      log_token BLOB NOT NULL, PRIMARY KEY (token));
    CREATE TABLE lidar_box (token BLOB NOT NULL, lidar_pc_token BLOB NOT NULL,
      track_token BLOB NOT NULL, next_token BLOB, prev_token BLOB, x FLOAT, y FLOAT, z FLOAT,
      width FLOAT, length FLOAT, height FLOAT, vx FLOAT, vy FLOAT, vz FLOAT, yaw FLOAT,
      confidence FLOAT, PRIMARY KEY (token));
    CREATE TABLE track (token BLOB NOT NULL, category_token BLOB NOT NULL, width FLOAT,
      length FLOAT, height FLOAT, PRIMARY KEY (token));
    CREATE TABLE category (token BLOB NOT NULL, name VARCHAR(64), description TEXT,
      PRIMARY KEY (token));
    CREATE TABLE scenario_tag (token BLOB NOT NULL, lidar_pc_token BLOB NOT NULL, type TEXT,
      agent_track_token BLOB, PRIMARY KEY (token));
    CREATE TABLE traffic_light_status (token BLOB NOT NULL, lidar_pc_token BLOB NOT NULL,
      lane_connector_id INTEGER, status VARCHAR(8), PRIMARY KEY (token));
  )");
  const Value log = token(0x01, 1);
  insert(w, "log",
         {log, "veh-35", "2021-08-30", kT0Us, "2021.08.30.15.00.00_veh-35_00001_00002", "us-ma-boston",
          "us-ma-boston/9.12.1817"});
  insert(w, "lidar", {token(0x07, 1), log, "MergedPointCloud", "model", kNull, kNull});
  insert(w, "scene", {hex_token(kSceneA), log, "scene-000", token(0x20, 39), "1 2"});
  insert(w, "scene", {hex_token(kSceneB), log, "scene-001", token(0x20, 59), "2 3"});
  insert(w, "scene", {hex_token(kSceneC), log, "scene-002", kNull, ""});

  const char* categories[] = {"vehicle", "bicycle",    "pedestrian",    "traffic_cone",
                              "barrier", "czone_sign", "generic_object"};
  for (uint32_t c = 0; c < 7; ++c)
    insert(w, "category", {token(0x90, c), categories[c], Value::text(std::string(categories[c]) + ".")});
  insert(w, "track", {hex_token(kTrackVehicle), token(0x90, 0), 2.0, 4.8, 1.6});
  insert(w, "track", {hex_token(kTrackPedestrian), token(0x90, 2), 0.7, 0.6, 1.8});
  insert(w, "track", {hex_token(kTrackBicycle), token(0x90, 1), 0.6, 1.8, 1.5});
  insert(w, "track", {hex_token(kTrackCone), token(0x90, 3), kNull, kNull, kNull});
  insert(w, "scenario_tag", {token(0x80, 1), token(0x10, 0), "changing_lane", kNull});

  uint32_t box = 0, light = 0;
  auto add_box = [&](int i, const char* track, double x, double y, double yaw, double vx, double vy, double w_m,
                     double l_m, double h_m) {
    insert(w, "lidar_box",
           {token(0x30, box++), token(0x10, static_cast<uint32_t>(i)), hex_token(track), kNull, kNull, x, y, 0.5, w_m,
            l_m, h_m, vx, vy, 0.0, yaw, 0.9});
  };
  for (int i = kNumFrames - 1; i >= 0; --i) {  // reverse order: the reader must sort
    const bool in_a = i < kSceneAFrames;
    const double t = frame_time_s(i);
    const auto u = static_cast<uint32_t>(i);
    insert(w, "lidar_pc",
           {token(0x10, u), i + 1 < kNumFrames ? token(0x10, u + 1) : kNull, i > 0 ? token(0x10, u - 1) : kNull,
            token(0x20, u), token(0x07, 1), hex_token(in_a ? kSceneA : kSceneB),
            Value::text("pc_" + std::to_string(i) + ".pcd"), frame_timestamp_us(i)});
    double x, y, yaw, rate;
    if (in_a) {
      x = kE0 + 5.0 * t, y = kN0, yaw = 0.0, rate = 0.0;
    } else {
      x = kE0 + 10.0, y = kN0 + 5.0 * (t - 2.0), yaw = kPi / 2 + 0.2 * (t - 2.0), rate = 0.2;
    }
    // The ego_pose timestamp is a little off the lidar_pc's, as in the devkit's generator.
    insert(w, "ego_pose",
           {token(0x20, u),
            frame_timestamp_us(i) + 333,
            x,
            y,
            0.0,
            std::cos(yaw / 2),
            0.0,
            0.0,
            std::sin(yaw / 2),
            5.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            rate,
            32619,
            log});
    add_box(i, kTrackVehicle, kE0 + 20.0 + 10.0 * t, kN0 + 3.5, 0.1, 10.0, 0.0, 2.0, 4.8, 1.6);
    if (i < 20) add_box(i, kTrackPedestrian, kE0 + 30.0, kN0 + 8.0 - t, -kPi / 2, 0.0, -1.0, 0.7, 0.6, 1.8);
    if (!in_a) add_box(i, kTrackBicycle, kE0 + 12.0, kN0 + 10.0 + 4.0 * (t - 2.0), kPi / 2, 0.0, 4.0, 0.6, 1.8, 1.5);
    if (in_a) {
      add_box(i, kTrackCone, kE0 + 15.0, kN0 - 4.0, 0.0, 0.0, 0.0, 0.4, 0.4, 0.8);
      insert(w, "traffic_light_status", {token(0x40, light++), token(0x10, u), 1, i < 20 ? "green" : "red"});
      insert(w, "traffic_light_status", {token(0x40, light++), token(0x10, u), 2, "unknown"});
      insert(w, "traffic_light_status", {token(0x40, light++), token(0x10, u), 99, "green"});
    }
  }
}

void write_map_gpkg(const std::string& path) {
  Writer w(path);
  w.exec("PRAGMA application_id = 1196444487");  // 'GPKG'
  // GeoPackage 1.x core tables (OGC 12-128r18, tables 18, 21 and 23).
  w.exec(R"(
    CREATE TABLE gpkg_spatial_ref_sys (srs_name TEXT NOT NULL, srs_id INTEGER NOT NULL PRIMARY KEY,
      organization TEXT NOT NULL, organization_coordsys_id INTEGER NOT NULL,
      definition TEXT NOT NULL, description TEXT);
    CREATE TABLE gpkg_contents (table_name TEXT NOT NULL PRIMARY KEY, data_type TEXT NOT NULL,
      identifier TEXT UNIQUE, description TEXT DEFAULT '',
      last_change DATETIME NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ','now')),
      min_x DOUBLE, min_y DOUBLE, max_x DOUBLE, max_y DOUBLE, srs_id INTEGER);
    CREATE TABLE gpkg_geometry_columns (table_name TEXT NOT NULL, column_name TEXT NOT NULL,
      geometry_type_name TEXT NOT NULL, srs_id INTEGER NOT NULL, z TINYINT NOT NULL,
      m TINYINT NOT NULL, CONSTRAINT pk_geom_cols PRIMARY KEY (table_name, column_name));
    INSERT INTO gpkg_spatial_ref_sys VALUES
      ('Undefined cartesian SRS', -1, 'NONE', -1, 'undefined', NULL),
      ('Undefined geographic SRS', 0, 'NONE', 0, 'undefined', NULL),
      ('WGS 84 geodetic', 4326, 'EPSG', 4326, 'GEOGCS["WGS 84",DATUM["WGS_1984",SPHEROID["WGS 84",6378137,298.257223563]],PRIMEM["Greenwich",0],UNIT["degree",0.0174532925199433]]', NULL);
    CREATE TABLE baseline_paths (fid INTEGER PRIMARY KEY AUTOINCREMENT NOT NULL, geom LINESTRING,
      path_type_fid MEDIUMINT, creator_id TEXT, lane_fid TEXT, lane_connector_fid TEXT,
      dubins_node_fids TEXT);
    CREATE TABLE lanes_polygons (fid INTEGER PRIMARY KEY AUTOINCREMENT NOT NULL, geom POLYGON,
      lane_group_fid MEDIUMINT, lane_fid TEXT, lane_index MEDIUMINT, creator_id TEXT,
      name TEXT, road_type_fid MEDIUMINT, lane_type_fid MEDIUMINT, width REAL,
      left_offset REAL, right_offset REAL, min_speed REAL, max_speed REAL, stops BOOLEAN,
      left_boundary_fid MEDIUMINT, right_boundary_fid MEDIUMINT, speed_limit_mps REAL);
    CREATE TABLE lane_connectors (fid INTEGER PRIMARY KEY AUTOINCREMENT NOT NULL, geom LINESTRING,
      exit_lane_group_fid MEDIUMINT, exit_lane_fid MEDIUMINT, entry_lane_group_fid MEDIUMINT,
      lane_group_connector_fid MEDIUMINT, entry_lane_fid MEDIUMINT, intersection_fid MEDIUMINT,
      turn_type_fid MEDIUMINT, bulb_fids TEXT, traffic_light_stop_line_fids TEXT,
      overlap BOOLEAN, creator_id TEXT, speed_limit_mps REAL);
    CREATE TABLE intersections (fid INTEGER PRIMARY KEY AUTOINCREMENT NOT NULL,
      geom MULTIPOLYGON, intersection_type_fid MEDIUMINT, creator_id TEXT);
    CREATE TABLE crosswalks (fid INTEGER PRIMARY KEY AUTOINCREMENT NOT NULL, geom GEOMETRY,
      creator_id TEXT, intersection_fids TEXT);
    CREATE TABLE meta (fid INTEGER PRIMARY KEY AUTOINCREMENT NOT NULL, key TEXT, value TEXT);
  )");
  for (const char* t : {"baseline_paths", "lanes_polygons", "lane_connectors", "intersections", "crosswalks"})
    insert(w, "gpkg_contents", {t, "features", t, "", "2021-01-01T00:00:00.000Z", kNull, kNull, kNull, kNull, 4326});
  insert(w, "gpkg_contents",
         {"meta", "attributes", "meta", "", "2021-01-01T00:00:00.000Z", kNull, kNull, kNull, kNull, kNull});
  insert(w, "gpkg_geometry_columns", {"baseline_paths", "geom", "LINESTRING", 4326, 2, 0});
  insert(w, "gpkg_geometry_columns", {"lanes_polygons", "geom", "POLYGON", 4326, 0, 0});
  insert(w, "gpkg_geometry_columns", {"lane_connectors", "geom", "LINESTRING", 4326, 0, 0});
  insert(w, "gpkg_geometry_columns", {"intersections", "geom", "MULTIPOLYGON", 4326, 0, 0});
  insert(w, "gpkg_geometry_columns", {"crosswalks", "geom", "GEOMETRY", 4326, 2, 0});
  insert(w, "meta", {1, "projectedCoordSystem", "epsg:32619"});
  insert(w, "meta", {2, "geographicCoordSystem", "epsg:4326"});
  insert(w, "meta", {3, "version", "9.12.1817"});

  const std::vector<Pt> lane1{{-71.0530, 42.3500}, {-71.0515, 42.3500}, {-71.0505, 42.3500}};
  const std::vector<Pt> lane2{{-71.0495, 42.3500}, {-71.0480, 42.3500}, {-71.0470, 42.3500}};
  const std::vector<Pt> lane3{{-71.0500, 42.3496}, {-71.0500, 42.3480}};
  const std::vector<Pt> lane4{{-70.9000, 42.3500}, {-70.8990, 42.3500}};
  const std::vector<Pt> conn1{{-71.0505, 42.35}, {-71.0500, 42.35}, {-71.0495, 42.35}};
  const std::vector<Pt> conn3{{-71.0470, 42.35}, {-71.0460, 42.35}};
  const std::vector<Pt> conn4{{-71.0497, 42.3504}, {-71.0495, 42.3504}};
  // baseline_paths: fid, geom, path_type_fid, creator_id, lane_fid, lane_connector_fid, dubins
  insert(w, "baseline_paths", {1, linestring(lane1), 1, "fixture", "1", kNull, kNull});
  insert(w, "baseline_paths", {2, linestring(lane2, true, /*envelope=*/true), 1, "fixture", "2", kNull, kNull});
  insert(w, "baseline_paths",
         {3, linestring(lane3, /*little=*/false, false, /*z=*/true), 1, "fixture", "3", kNull, kNull});
  insert(w, "baseline_paths", {4, linestring(lane4), 1, "fixture", "4", kNull, kNull});
  insert(w, "baseline_paths", {5, linestring(conn1), 2, "fixture", kNull, "1", kNull});
  insert(w, "baseline_paths",
         {6, multilinestring({{{-71.0505, 42.3500}, {-71.0501, 42.3499}}, {{-71.0501, 42.3499}, {-71.0500, 42.3496}}}),
          2, "fixture", kNull, "2", kNull});
  insert(w, "baseline_paths", {7, linestring(conn3), 2, "fixture", kNull, "3", kNull});
  insert(w, "baseline_paths", {8, linestring(conn4), 2, "fixture", kNull, "4", kNull});
  // lanes_polygons: fid, geom, lane_group_fid, lane_fid, ..., speed_limit_mps
  const double lane_speed[] = {13.4, 13.4, 8.9, -1.0};
  for (int fid = 1; fid <= 4; ++fid) {
    const Value speed = lane_speed[fid - 1] < 0 ? kNull : Value(lane_speed[fid - 1]);
    insert(w, "lanes_polygons",
           {fid, kNull, 100 + fid, Value::text(std::to_string(fid)), 0, "fixture",
            Value::text("lane_" + std::to_string(fid)), 1, 1, 3.5, kNull, kNull, kNull, kNull, 0, kNull, kNull, speed});
  }
  // lane_connectors: fid, geom, exit_lane_group_fid, exit_lane_fid, entry_lane_group_fid,
  // lane_group_connector_fid, entry_lane_fid, intersection_fid, turn_type_fid, bulb_fids,
  // traffic_light_stop_line_fids, overlap, creator_id, speed_limit_mps
  insert(w, "lane_connectors", {1, linestring(conn1), 101, 1, 102, 500, 2, 1, 1, kNull, kNull, 0, "fixture", 11.0});
  insert(w, "lane_connectors", {2, kNull, 101, 1, 103, 501, 3, kNull, 3, kNull, kNull, 0, "fixture", kNull});
  insert(w, "lane_connectors", {3, linestring(conn3), 102, 2, 104, 502, 4, kNull, 1, kNull, kNull, 0, "fixture", 13.4});
  insert(w, "lane_connectors", {4, linestring(conn4), 103, 3, 102, 503, 2, kNull, 2, kNull, kNull, 0, "fixture", 8.0});
  insert(w, "intersections",
         {1,
          multipolygon_one({{-71.0506, 42.3494},
                            {-71.0494, 42.3494},
                            {-71.0494, 42.3502},
                            {-71.0498, 42.3502},
                            {-71.0498, 42.3506},
                            {-71.0506, 42.3506}}),
          1, "fixture"});
  // crosswalks: fid, geom, creator_id, intersection_fids
  insert(w, "crosswalks",
         {1,
          polygon({{{-71.0517, 42.34995}, {-71.0515, 42.34995}, {-71.0515, 42.35005}, {-71.0517, 42.35005}},
                   {{-71.05165, 42.34998}, {-71.05155, 42.34998}, {-71.05155, 42.35002}, {-71.05165, 42.35002}}},
                  true, /*envelope=*/true),
          "fixture", kNull});
  insert(w, "crosswalks",
         {2,
          multipolygon({{{-71.0502, 42.3490}, {-71.0498, 42.3490}, {-71.0498, 42.3488}, {-71.0502, 42.3488}},
                        {{-70.9005, 42.3502}, {-70.9003, 42.3502}, {-70.9003, 42.3504}, {-70.9005, 42.3504}}}),
          "fixture", "1"});
  insert(w, "crosswalks",
         {3,
          polygon({{{-70.8995, 42.3498}, {-70.8993, 42.3498}, {-70.8993, 42.3502}, {-70.8995, 42.3502}}},
                  /*little=*/false, false, /*z=*/true),
          "fixture", kNull});
  insert(w, "crosswalks", {4, kNull, "fixture", kNull});
}

}  // namespace itraj::test::nuplan
