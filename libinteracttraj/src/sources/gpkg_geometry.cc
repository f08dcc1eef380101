#include "interacttraj/sources/gpkg_geometry.h"

#include <cmath>
#include <cstring>
#include <limits>

#include "interacttraj/core/error.h"

namespace itraj::sources {

using geometry::Vec2;

size_t WkbGeometry::num_points() const {
  size_t n = 0;
  for (const auto& member : parts)
    for (const auto& ring : member) n += ring.size();
  return n;
}

namespace {

// A bounds-checked cursor over a byte buffer with a switchable byte order.
class Cursor {
 public:
  Cursor(const uint8_t* data, size_t size, const std::string& where) : data_(data), size_(size), where_(where) {}

  void need(size_t n) const {
    ITRAJ_CHECK(n <= size_ - pos_, "%s: geometry truncated at byte %zu (needs %zu more, %zu left)", where_.c_str(),
                pos_, n, size_ - pos_);
  }
  uint8_t u8() {
    need(1);
    return data_[pos_++];
  }
  uint32_t u32() {
    need(4);
    uint32_t v = 0;
    for (int i = 0; i < 4; ++i) {
      const uint32_t b = data_[pos_ + static_cast<size_t>(little_ ? i : 3 - i)];
      v |= b << (8 * i);
    }
    pos_ += 4;
    return v;
  }
  double f64() {
    need(8);
    uint64_t v = 0;
    for (int i = 0; i < 8; ++i) {
      const uint64_t b = data_[pos_ + static_cast<size_t>(little_ ? i : 7 - i)];
      v |= b << (8 * i);
    }
    pos_ += 8;
    double d;
    std::memcpy(&d, &v, sizeof d);
    return d;
  }
  void skip(size_t n) {
    need(n);
    pos_ += n;
  }
  void set_little(bool little) { little_ = little; }
  [[nodiscard]] size_t pos() const { return pos_; }
  [[nodiscard]] size_t left() const { return size_ - pos_; }
  [[nodiscard]] const std::string& where() const { return where_; }

 private:
  const uint8_t* data_;
  size_t size_;
  size_t pos_ = 0;
  bool little_ = true;
  const std::string& where_;
};

struct TypeCode {
  WkbType base = WkbType::kPoint;
  bool z = false;
  bool m = false;
};

// Reads the byte-order byte and the type word of one (sub-)geometry.
TypeCode read_header(Cursor& c) {
  const size_t at = c.pos();
  const uint8_t order = c.u8();
  ITRAJ_CHECK(order <= 1, "%s: WKB byte-order byte at offset %zu is %u, expected 0 or 1", c.where().c_str(), at, order);
  c.set_little(order == 1);
  uint32_t code = c.u32();
  TypeCode t;
  // EWKB (PostGIS) flag bits.
  if (code & 0x80000000u) t.z = true;
  if (code & 0x40000000u) t.m = true;
  const bool has_srid = (code & 0x20000000u) != 0;
  code &= 0x0fffffffu;
  if (has_srid) c.skip(4);
  // ISO offsets.
  const uint32_t dims = code / 1000;
  const uint32_t base = code % 1000;
  ITRAJ_CHECK(dims <= 3, "%s: WKB type %u at offset %zu is not a known ISO/EWKB code", c.where().c_str(), code, at);
  if (dims == 1 || dims == 3) t.z = true;
  if (dims == 2 || dims == 3) t.m = true;
  ITRAJ_CHECK(base >= 1 && base <= 6,
              "%s: WKB geometry type %u at offset %zu is not supported (expected Point, "
              "LineString, Polygon or their Multi* forms)",
              c.where().c_str(), base, at);
  t.base = static_cast<WkbType>(base);
  return t;
}

std::vector<Vec2> read_points(Cursor& c, const TypeCode& t, uint32_t n) {
  const size_t stride = 8 * (2 + (t.z ? 1 : 0) + (t.m ? 1 : 0));
  ITRAJ_CHECK(static_cast<uint64_t>(n) * stride <= c.left(),
              "%s: geometry truncated: %u points of %zu bytes need %llu bytes, %zu left", c.where().c_str(), n, stride,
              static_cast<unsigned long long>(n) * stride, c.left());
  std::vector<Vec2> pts;
  pts.reserve(n);
  for (uint32_t i = 0; i < n; ++i) {
    const double x = c.f64();
    const double y = c.f64();
    if (t.z) (void)c.f64();
    if (t.m) (void)c.f64();
    pts.emplace_back(x, y);
  }
  return pts;
}

// Reads the body of a simple (non-multi) geometry of type t into one member.
std::vector<std::vector<Vec2>> read_simple(Cursor& c, const TypeCode& t) {
  std::vector<std::vector<Vec2>> rings;
  switch (t.base) {
    case WkbType::kPoint: {
      std::vector<Vec2> p = read_points(c, t, 1);
      if (std::isnan(p[0].x) && std::isnan(p[0].y)) p.clear();  // the WKB encoding of POINT EMPTY
      rings.push_back(std::move(p));
      break;
    }
    case WkbType::kLineString:
      rings.push_back(read_points(c, t, c.u32()));
      break;
    case WkbType::kPolygon: {
      const uint32_t num_rings = c.u32();
      ITRAJ_CHECK(static_cast<uint64_t>(num_rings) * 4 <= c.left(),
                  "%s: geometry truncated: polygon claims %u rings, %zu bytes left", c.where().c_str(), num_rings,
                  c.left());
      for (uint32_t r = 0; r < num_rings; ++r) rings.push_back(read_points(c, t, c.u32()));
      break;
    }
    default:
      ITRAJ_ASSERT(false);
  }
  return rings;
}

}  // namespace

WkbGeometry parse_wkb(const uint8_t* data, size_t size, const std::string& where) {
  Cursor c(data, size, where);
  const TypeCode top = read_header(c);
  WkbGeometry g;
  g.type = top.base;
  g.has_z = top.z;
  g.has_m = top.m;
  const uint32_t base = static_cast<uint32_t>(top.base);
  if (base <= 3) {
    g.parts.push_back(read_simple(c, top));
  } else {
    const WkbType member_type = static_cast<WkbType>(base - 3);
    const uint32_t n = c.u32();
    ITRAJ_CHECK(static_cast<uint64_t>(n) * 5 <= c.left(),
                "%s: geometry truncated: multi-geometry claims %u members, %zu bytes left", where.c_str(), n, c.left());
    for (uint32_t i = 0; i < n; ++i) {
      const size_t at = c.pos();
      const TypeCode mt = read_header(c);  // each member carries its own byte order
      ITRAJ_CHECK(mt.base == member_type,
                  "%s: member %u of a Multi* geometry (offset %zu) has WKB type %u, expected %u", where.c_str(), i, at,
                  static_cast<unsigned>(mt.base), static_cast<unsigned>(member_type));
      g.parts.push_back(read_simple(c, mt));
    }
  }
  ITRAJ_CHECK(c.left() == 0, "%s: %zu trailing bytes after the WKB geometry", where.c_str(), c.left());
  return g;
}

GpkgGeometry parse_gpkg_geometry(const uint8_t* data, size_t size, const std::string& where) {
  ITRAJ_CHECK(size >= 8 && data[0] == 'G' && data[1] == 'P',
              "%s: not a GeoPackage geometry blob (expected the magic \"GP\" and an 8-byte "
              "header, found %zu bytes)",
              where.c_str(), size);
  ITRAJ_CHECK(data[2] == 0, "%s: GeoPackage blob version byte is %u, expected 0 (version 1)", where.c_str(), data[2]);
  const uint8_t flags = data[3];
  ITRAJ_CHECK((flags & 0x20) == 0, "%s: GeoPackage blob uses an extended (non-standard) geometry type: unsupported",
              where.c_str());
  const unsigned envelope_kind = (flags >> 1) & 0x7;
  static constexpr size_t kEnvelopeBytes[] = {0, 32, 48, 48, 64};
  ITRAJ_CHECK(envelope_kind <= 4, "%s: GeoPackage blob envelope indicator %u, expected 0-4", where.c_str(),
              envelope_kind);
  const bool little = (flags & 0x1) != 0;
  uint32_t srs = 0;
  for (int i = 0; i < 4; ++i) srs |= static_cast<uint32_t>(data[4 + (little ? i : 3 - i)]) << (8 * i);
  const size_t header = 8 + kEnvelopeBytes[envelope_kind];
  ITRAJ_CHECK(size >= header,
              "%s: GeoPackage blob truncated: header with envelope needs %zu "
              "bytes, found %zu",
              where.c_str(), header, size);
  GpkgGeometry out;
  out.srs_id = static_cast<int32_t>(srs);
  out.empty = (flags & 0x10) != 0;
  out.geometry = parse_wkb(data + header, size - header, where);
  return out;
}

}  // namespace itraj::sources
