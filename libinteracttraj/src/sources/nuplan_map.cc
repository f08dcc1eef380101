// The nuPlan map (GeoPackage) half of nuplan_reader.h: baseline_paths, lane_connectors,
// lanes_polygons, intersections and crosswalks, reprojected with PROJ into meta
// 'projectedCoordSystem'.
#include <proj.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <memory>
#include <optional>
#include <set>

#include "interacttraj/core/error.h"
#include "interacttraj/geometry/polyline.h"
#include "interacttraj/sources/gpkg_geometry.h"
#include "interacttraj/sources/nuplan_reader.h"
#include "nuplan_map.h"
#include "nuplan_sqlite.h"

namespace itraj::sources {

using geometry::Vec2;
using nuplan_detail::Db;
using nuplan_detail::Stmt;

namespace {

const char* const kMapSchema = "the nuPlan map GeoPackage schema";

// One PROJ transformation from a layer's CRS to the projected CRS, x = easting / longitude
// order on both sides (proj_normalize_for_visualization).
class Reprojector {
 public:
  Reprojector(const std::string& from, const std::string& to, const std::string& where) : where_(where) {
    ctx_ = proj_context_create();
    ITRAJ_ASSERT(ctx_ != nullptr);
    proj_log_level(ctx_, PJ_LOG_NONE);
    PJ* raw = proj_create_crs_to_crs(ctx_, from.c_str(), to.c_str(), nullptr);
    if (raw == nullptr) {
      const std::string msg = proj_context_errno_string(ctx_, proj_context_errno(ctx_));
      proj_context_destroy(ctx_);
      ITRAJ_FAIL("%s: PROJ cannot transform from '%s' to '%s': %s", where.c_str(), from.c_str(), to.c_str(),
                 msg.c_str());
    }
    pj_ = proj_normalize_for_visualization(ctx_, raw);
    proj_destroy(raw);
    if (pj_ == nullptr) {
      proj_context_destroy(ctx_);
      ITRAJ_FAIL("%s: PROJ cannot normalise the axis order of '%s' -> '%s'", where.c_str(), from.c_str(), to.c_str());
    }
  }
  ~Reprojector() {
    proj_destroy(pj_);
    proj_context_destroy(ctx_);
  }
  Reprojector(const Reprojector&) = delete;
  Reprojector& operator=(const Reprojector&) = delete;

  void apply(std::vector<Vec2>* pts, const std::string& what) const {
    if (pts->empty()) return;
    const size_t n = pts->size();
    const size_t stride = sizeof(Vec2);
    double* x = &(*pts)[0].x;
    double* y = &(*pts)[0].y;
    proj_trans_generic(pj_, PJ_FWD, x, stride, n, y, stride, n, nullptr, 0, 0, nullptr, 0, 0);
    for (const Vec2& p : *pts) {
      ITRAJ_CHECK(std::isfinite(p.x) && std::isfinite(p.y) && std::abs(p.x) < 1e20,
                  "%s: %s: a point could not be reprojected (PROJ: %s)", where_.c_str(), what.c_str(),
                  proj_context_errno_string(ctx_, proj_context_errno(ctx_)));
    }
  }

 private:
  PJ_CONTEXT* ctx_ = nullptr;
  PJ* pj_ = nullptr;
  std::string where_;
};

struct Layer {
  std::string geometry_column;
  std::string crs;  // PROJ-usable description of the stored CRS
};

// The geometry column of `table` and its CRS from gpkg_geometry_columns / gpkg_spatial_ref_sys.
Layer layer_info(const Db& db, const std::string& table) {
  Stmt s(db,
         "SELECT g.column_name, g.srs_id, s.organization, s.organization_coordsys_id, s.definition "
         "FROM gpkg_geometry_columns g LEFT JOIN gpkg_spatial_ref_sys s ON s.srs_id = g.srs_id "
         "WHERE lower(g.table_name) = lower(?1)");
  s.bind_text(1, table);
  ITRAJ_CHECK(s.step(), "%s: layer '%s' has no row in gpkg_geometry_columns (expected %s)", db.path().c_str(),
              table.c_str(), kMapSchema);
  Layer l;
  l.geometry_column = s.text(0);
  const int64_t srs_id = s.int64(1);
  ITRAJ_CHECK(!s.is_null(2) || !s.is_null(4),
              "%s: layer '%s' uses srs_id %lld, which has no row in gpkg_spatial_ref_sys", db.path().c_str(),
              table.c_str(), static_cast<long long>(srs_id));
  std::string org = s.text(2);
  std::transform(org.begin(), org.end(), org.begin(),
                 [](unsigned char c) { return static_cast<char>(std::toupper(c)); });
  const int64_t code = s.is_null(3) ? -1 : s.int64(3);
  const std::string definition = s.text(4);
  if (org == "EPSG" && code > 0) {
    l.crs = "EPSG:" + std::to_string(code);
  } else {
    ITRAJ_CHECK(!definition.empty() && definition != "undefined",
                "%s: layer '%s' has an undefined CRS (srs_id %lld): cannot reproject it", db.path().c_str(),
                table.c_str(), static_cast<long long>(srs_id));
    l.crs = definition;
  }
  return l;
}

// An integer id column that may be NULL or stored as text ('' meaning none).
std::optional<int64_t> optional_id(const Stmt& s, int col) {
  if (s.is_null(col)) return std::nullopt;
  const std::string t = s.text(col);
  if (t.empty()) return std::nullopt;
  return s.int64(col);
}

// The geometry of column `col` of the current row as parsed WKB (NULL -> nullopt).
std::optional<WkbGeometry> row_geometry(const Stmt& s, int col, const std::string& where) {
  if (s.is_null(col)) return std::nullopt;
  ITRAJ_CHECK(s.is_blob(col), "%s: geometry is not a BLOB", where.c_str());
  GpkgGeometry g = parse_gpkg_geometry(s.blob_data(col), s.blob_size(col), where);
  if (g.empty) return std::nullopt;
  return std::move(g.geometry);
}

// A LineString, or a MultiLineString joined member after member (a repeated joint dropped).
std::vector<Vec2> as_polyline(const WkbGeometry& g, const std::string& where) {
  ITRAJ_CHECK(g.type == WkbType::kLineString || g.type == WkbType::kMultiLineString,
              "%s: expected a LineString or MultiLineString, found WKB type %u", where.c_str(),
              static_cast<unsigned>(g.type));
  std::vector<Vec2> out;
  for (const auto& member : g.parts)
    for (const Vec2& p : member.at(0))
      if (out.empty() || p != out.back()) out.push_back(p);
  return out;
}

// Even-odd rule over every ring of a polygon (exterior and holes).
bool inside_rings(const std::vector<std::vector<Vec2>>& rings, Vec2 p) {
  bool inside = false;
  for (const auto& ring : rings) {
    const size_t n = ring.size();
    for (size_t i = 0, j = n - 1; i < n; j = i++) {
      const Vec2 a = ring[i], b = ring[j];
      if ((a.y > p.y) != (b.y > p.y) && p.x < (b.x - a.x) * (p.y - a.y) / (b.y - a.y) + a.x) inside = !inside;
    }
  }
  return inside;
}

}  // namespace

void nuplan_detail::prune_lane_links(scene::Map* map) {
  std::set<int64_t> ids;
  for (const auto& l : map->lanes) ids.insert(l.id);
  auto keep = [&](std::vector<int64_t>* v) {
    v->erase(std::remove_if(v->begin(), v->end(), [&](int64_t id) { return ids.count(id) == 0; }), v->end());
    std::sort(v->begin(), v->end());
    v->erase(std::unique(v->begin(), v->end()), v->end());
  };
  for (auto& l : map->lanes) {
    keep(&l.entry_lanes);
    keep(&l.exit_lanes);
  }
}

scene::Map read_nuplan_map(const std::string& gpkg_path) {
  Db db(gpkg_path, "nuPlan map GeoPackage (map.gpkg)");
  const std::string& file = db.path();
  db.require("gpkg_geometry_columns", {"table_name", "column_name", "srs_id"}, kMapSchema);
  db.require("gpkg_spatial_ref_sys", {"srs_id", "organization", "organization_coordsys_id", "definition"}, kMapSchema);
  db.require("meta", {"key", "value"}, kMapSchema);
  db.require("baseline_paths", {"lane_fid", "lane_connector_fid"}, kMapSchema);
  db.require("lane_connectors", {"fid", "exit_lane_fid", "entry_lane_fid"}, kMapSchema);
  db.require("intersections", {}, kMapSchema);

  std::string target;
  {
    Stmt s(db, "SELECT value FROM meta WHERE key = 'projectedCoordSystem'");
    ITRAJ_CHECK(s.step() && !s.text(0).empty(),
                "%s: table 'meta' has no key 'projectedCoordSystem' (expected the UTM zone of the "
                "map, e.g. 'epsg:32619')",
                file.c_str());
    target = s.text(0);
  }
  std::map<std::string, std::unique_ptr<Reprojector>> reprojectors;  // by source CRS
  auto reprojector = [&](const Layer& layer) -> const Reprojector* {
    if (layer.crs == target) return nullptr;
    auto& r = reprojectors[layer.crs];
    if (!r) r = std::make_unique<Reprojector>(layer.crs, target, file);
    return r.get();
  };

  // Centrelines by lane fid and by connector fid (the first baseline path of each wins).
  std::map<int64_t, std::vector<Vec2>> lane_lines, connector_lines;
  {
    const Layer layer = layer_info(db, "baseline_paths");
    const Reprojector* rp = reprojector(layer);
    Stmt s(db, "SELECT rowid, lane_fid, lane_connector_fid, \"" + layer.geometry_column +
                   "\" FROM baseline_paths ORDER BY rowid");
    while (s.step()) {
      const std::string where = file + ": baseline_paths fid " + std::to_string(s.int64(0));
      const auto lane = optional_id(s, 1);
      const auto connector = optional_id(s, 2);
      if (!lane && !connector) continue;
      auto& lines = connector ? connector_lines : lane_lines;
      const int64_t key = connector ? *connector : *lane;
      if (lines.count(key) != 0) continue;
      auto g = row_geometry(s, 3, where);
      if (!g) continue;
      std::vector<Vec2> pts = as_polyline(*g, where);
      if (pts.size() < 2) continue;
      if (rp != nullptr) rp->apply(&pts, "baseline_paths fid " + std::to_string(s.int64(0)));
      lines.emplace(key, std::move(pts));
    }
  }

  // Every Polygon / MultiPolygon member of a polygon layer, reprojected, as (fid, rings) in rowid
  // order; a row with another geometry type is an error naming the layer and the fid.
  auto read_polygons = [&](const std::string& table) {
    std::vector<std::pair<int64_t, std::vector<std::vector<Vec2>>>> out;
    const Layer layer = layer_info(db, table);
    const Reprojector* rp = reprojector(layer);
    Stmt s(db, "SELECT rowid, \"" + layer.geometry_column + "\" FROM " + table + " ORDER BY rowid");
    while (s.step()) {
      const int64_t fid = s.int64(0);
      const std::string what = table + " fid " + std::to_string(fid);
      auto g = row_geometry(s, 1, file + ": " + what);
      if (!g) continue;
      ITRAJ_CHECK(g->type == WkbType::kPolygon || g->type == WkbType::kMultiPolygon,
                  "%s: %s: expected a Polygon or MultiPolygon, found WKB type %u", file.c_str(), what.c_str(),
                  static_cast<unsigned>(g->type));
      for (auto& member : g->parts) {
        if (rp != nullptr)
          for (auto& ring : member) rp->apply(&ring, what);
        out.emplace_back(fid, std::move(member));
      }
    }
    return out;
  };

  // Intersection polygons, each as its members' rings.
  std::vector<std::vector<std::vector<Vec2>>> intersections;
  for (auto& [fid, rings] : read_polygons("intersections")) intersections.push_back(std::move(rings));
  auto in_intersection = [&](Vec2 p) {
    for (const auto& rings : intersections)
      if (inside_rings(rings, p)) return true;
    return false;
  };

  // Crosswalks (optional layer): the exterior ring of each Polygon / MultiPolygon member is one
  // Area, holes dropped, the closing point dropped, id = the crosswalk's fid.
  std::vector<scene::Area> crosswalks;
  if (db.has_table("crosswalks")) {
    for (auto& [fid, rings] : read_polygons("crosswalks")) {
      if (rings.empty()) continue;  // POLYGON EMPTY
      std::vector<Vec2> ring = std::move(rings.front());
      if (ring.size() >= 2 && ring.front() == ring.back()) ring.pop_back();
      if (ring.size() < 3) continue;  // degenerate, like a baseline path of one point
      scene::Area a;
      a.id = fid;
      a.type = scene::AreaType::kCrosswalk;
      a.polygon = std::move(ring);
      crosswalks.push_back(std::move(a));
    }
  }

  std::map<int64_t, double> lane_speed;
  if (db.has_table("lanes_polygons") && db.has_column("lanes_polygons", "fid") &&
      db.has_column("lanes_polygons", "speed_limit_mps")) {
    Stmt s(db, "SELECT fid, speed_limit_mps FROM lanes_polygons");
    while (s.step()) lane_speed[s.int64(0)] = s.real_or(1, 0.0);
  }

  scene::Map map;
  std::map<int64_t, size_t> lane_index;  // lane fid -> index in map.lanes
  for (auto& [fid, pts] : lane_lines) {
    scene::Lane l;
    l.id = fid;
    l.type = scene::LaneType::kSurfaceStreet;
    auto it = lane_speed.find(fid);
    l.speed_limit_mps = it != lane_speed.end() && std::isfinite(it->second) ? it->second : 0.0;
    l.centerline = std::move(pts);
    lane_index[fid] = map.lanes.size();
    map.lanes.push_back(std::move(l));
  }

  {
    const bool has_speed = db.has_column("lane_connectors", "speed_limit_mps");
    const bool has_intersection = db.has_column("lane_connectors", "intersection_fid");
    Stmt s(db, std::string("SELECT fid, exit_lane_fid, entry_lane_fid, ") + (has_speed ? "speed_limit_mps" : "NULL") +
                   ", " + (has_intersection ? "intersection_fid" : "NULL") + " FROM lane_connectors");
    while (s.step()) {
      const int64_t fid = s.int64(0);
      auto line = connector_lines.find(fid);
      if (line == connector_lines.end()) continue;  // a connector without a centreline
      scene::Lane c;
      c.id = kNuplanConnectorIdOffset + fid;
      c.type = scene::LaneType::kSurfaceStreet;
      const double v = s.real_or(3, 0.0);
      c.speed_limit_mps = std::isfinite(v) ? v : 0.0;
      c.is_junction_internal = true;
      c.centerline = std::move(line->second);
      const double half = geometry::polyline_length(c.centerline) / 2.0;
      c.interpolating =
          optional_id(s, 4).has_value() || in_intersection(geometry::interpolate_at(c.centerline, half).point);
      if (const auto from = optional_id(s, 1)) {
        c.entry_lanes.push_back(*from);
        auto it = lane_index.find(*from);
        if (it != lane_index.end()) map.lanes[it->second].exit_lanes.push_back(c.id);
      }
      if (const auto to = optional_id(s, 2)) {
        c.exit_lanes.push_back(*to);
        auto it = lane_index.find(*to);
        if (it != lane_index.end()) map.lanes[it->second].entry_lanes.push_back(c.id);
      }
      map.lanes.push_back(std::move(c));
    }
  }
  std::sort(map.lanes.begin(), map.lanes.end(), [](const scene::Lane& a, const scene::Lane& b) { return a.id < b.id; });
  nuplan_detail::prune_lane_links(&map);
  map.areas = std::move(crosswalks);
  return map;
}

}  // namespace itraj::sources
