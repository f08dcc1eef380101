// GeoPackage geometry blobs and the (ISO / extended) Well-Known Binary they carry, read into
// plain 2-D point lists. Used by the nuPlan map reader (nuplan_reader.h); nothing here knows
// nuPlan.
//
// A GeoPackage blob (OGC 12-128r18, section 2.1.3) is
//   'G' 'P' | version byte | flags byte | int32 srs_id | envelope | WKB geometry
// flags: bit 0 = byte order of srs_id and envelope (1 little-endian), bits 1-3 = envelope kind
// (0 none, 1 [minx maxx miny maxy] 32 bytes, 2 and 3 add z or m: 48 bytes, 4 adds both: 64
// bytes), bit 4 = empty geometry, bit 5 = extended (non-standard) geometry type.
// WKB: byte order byte (0 big-endian, 1 little-endian) | uint32 type | body. The type may be
// ISO (1000 adds Z, 2000 adds M, 3000 both) or EWKB (0x80000000 Z, 0x40000000 M, 0x20000000 an
// SRID follows). Z and M values are read and dropped.
//
// Coordinates stay in the stored CRS (for nuPlan maps usually lon/lat degrees as x/y); this
// header does no reprojection.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "interacttraj/geometry/vec2.h"

namespace itraj::sources {

/// WKB base geometry type codes (ISO 13249-3 / OGC SFA numbering).
enum class WkbType : uint32_t {
  kPoint = 1,
  kLineString = 2,
  kPolygon = 3,
  kMultiPoint = 4,
  kMultiLineString = 5,
  kMultiPolygon = 6,
};

/// A 2-D geometry. `parts` is [member][ring][point]:
///   Point:          1 member, 1 ring of 1 point (0 points for an empty point, x = y = NaN)
///   LineString:     1 member, 1 ring (the line)
///   Polygon:        1 member, its rings (exterior first, then holes), closing point as stored
///   Multi*:         one member per component, each shaped as above
struct WkbGeometry {
  WkbType type = WkbType::kPoint;
  bool has_z = false;  ///< the WKB carried z values (dropped)
  bool has_m = false;  ///< the WKB carried m values (dropped)
  std::vector<std::vector<std::vector<geometry::Vec2>>> parts;
  /// Total number of points over all members and rings.
  [[nodiscard]] size_t num_points() const;
};

/// A decoded GeoPackage geometry blob.
struct GpkgGeometry {
  int32_t srs_id = 0;  ///< gpkg_spatial_ref_sys.srs_id written in the header
  bool empty = false;  ///< header flag bit 4
  WkbGeometry geometry;
};

/// Parses WKB of `size` bytes. `where` (e.g. "map.gpkg: baseline_paths fid 12") prefixes every
/// error. Throws itraj::Error on a truncated buffer, an unknown byte-order byte, an unsupported
/// type (GeometryCollection, curves, TINs), a member of the wrong type inside a Multi* geometry,
/// or trailing bytes after the geometry.
[[nodiscard]] WkbGeometry parse_wkb(const uint8_t* data, size_t size, const std::string& where);

/// Parses a GeoPackage geometry blob (header + WKB). Throws itraj::Error naming `where` when the
/// magic is not "GP", the version is not 0, the envelope kind is 5-7, the extended-type flag is
/// set, or the WKB is bad (see parse_wkb).
[[nodiscard]] GpkgGeometry parse_gpkg_geometry(const uint8_t* data, size_t size, const std::string& where);

}  // namespace itraj::sources
