// GeoPackage geometry blobs and WKB (gpkg_geometry.h) on hand-written bytes.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "interacttraj/core/error.h"
#include "interacttraj/sources/gpkg_geometry.h"

namespace itraj::sources {
namespace {

std::vector<uint8_t> from_hex(const std::string& hex) {
  std::vector<uint8_t> out;
  for (size_t i = 0; i < hex.size(); i += 2)
    out.push_back(static_cast<uint8_t>(std::stoi(hex.substr(i, 2), nullptr, 16)));
  return out;
}

// Appends numbers in either byte order.
struct Buf {
  bool little = true;
  std::vector<uint8_t> b;
  Buf& u8(uint8_t v) {
    b.push_back(v);
    return *this;
  }
  Buf& u32(uint32_t v) {
    for (int i = 0; i < 4; ++i) b.push_back(static_cast<uint8_t>(v >> (8 * (little ? i : 3 - i))));
    return *this;
  }
  Buf& f64(double d) {
    uint64_t v;
    std::memcpy(&v, &d, 8);
    for (int i = 0; i < 8; ++i) b.push_back(static_cast<uint8_t>(v >> (8 * (little ? i : 7 - i))));
    return *this;
  }
  Buf& append(const std::vector<uint8_t>& o) {
    b.insert(b.end(), o.begin(), o.end());
    return *this;
  }
};

std::string error_of(const std::vector<uint8_t>& bytes, bool gpkg) {
  try {
    if (gpkg)
      (void)parse_gpkg_geometry(bytes.data(), bytes.size(), "test.gpkg: layer fid 7");
    else
      (void)parse_wkb(bytes.data(), bytes.size(), "test.gpkg: layer fid 7");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(GpkgGeometry, ParsesTheCanonicalPointExamplesInBothByteOrders) {
  // POINT(1 2): the textbook WKB, little-endian then big-endian (1.0 = 3FF0..., 2.0 = 4000...).
  for (const char* hex : {"0101000000000000000000F03F0000000000000040", "00000000013FF00000000000004000000000000000"}) {
    const auto bytes = from_hex(hex);
    const WkbGeometry g = parse_wkb(bytes.data(), bytes.size(), "t");
    EXPECT_EQ(g.type, WkbType::kPoint);
    ASSERT_EQ(g.num_points(), 1u) << hex;
    EXPECT_EQ(g.parts[0][0][0].x, 1.0);
    EXPECT_EQ(g.parts[0][0][0].y, 2.0);
  }
}

TEST(GpkgGeometry, ReadsABigEndianBlobWithAnEnvelopeAndIsoZ) {
  Buf h{false};  // big-endian header: flags bit 0 = 0, envelope kind 1 (bits 1-3 = 001)
  h.u8('G').u8('P').u8(0).u8(0x02).u32(32619).f64(10).f64(20).f64(30).f64(40);
  Buf w{false};
  w.u8(0).u32(1002).u32(2);  // ISO LineString Z, 2 points
  w.f64(10).f64(30).f64(99).f64(20).f64(40).f64(98);
  h.append(w.b);
  const GpkgGeometry g = parse_gpkg_geometry(h.b.data(), h.b.size(), "t");
  EXPECT_EQ(g.srs_id, 32619);
  EXPECT_FALSE(g.empty);
  EXPECT_EQ(g.geometry.type, WkbType::kLineString);
  EXPECT_TRUE(g.geometry.has_z);
  EXPECT_FALSE(g.geometry.has_m);
  ASSERT_EQ(g.geometry.parts.size(), 1u);
  ASSERT_EQ(g.geometry.parts[0][0].size(), 2u);
  EXPECT_EQ(g.geometry.parts[0][0][1].x, 20.0);  // the z value 98 was skipped, not read as y
  EXPECT_EQ(g.geometry.parts[0][0][1].y, 40.0);
}

TEST(GpkgGeometry, ReadsEwkbZAndIsoZmStrides) {
  // EWKB: type 0x80000002 = LineString with Z; then ISO 3002 = LineString ZM (4 doubles a point).
  Buf e;
  e.u8(1).u32(0x80000002u).u32(1).f64(1).f64(2).f64(3);
  WkbGeometry g = parse_wkb(e.b.data(), e.b.size(), "t");
  EXPECT_TRUE(g.has_z);
  EXPECT_EQ(g.parts[0][0][0].y, 2.0);
  Buf zm;
  zm.u8(1).u32(3002).u32(2).f64(1).f64(2).f64(3).f64(4).f64(5).f64(6).f64(7).f64(8);
  g = parse_wkb(zm.b.data(), zm.b.size(), "t");
  EXPECT_TRUE(g.has_z && g.has_m);
  EXPECT_EQ(g.parts[0][0][1].x, 5.0);
  EXPECT_EQ(g.parts[0][0][1].y, 6.0);
}

TEST(GpkgGeometry, ReadsAMultiPolygonWithAHoleAndMixedMemberByteOrder) {
  Buf w;
  w.u8(1).u32(6).u32(2);
  // member 0, little-endian: square with a square hole
  w.u8(1).u32(3).u32(2);
  w.u32(5).f64(0).f64(0).f64(4).f64(0).f64(4).f64(4).f64(0).f64(4).f64(0).f64(0);
  w.u32(4).f64(1).f64(1).f64(2).f64(1).f64(2).f64(2).f64(1).f64(1);
  // member 1, big-endian triangle
  Buf m{false};
  m.u8(0).u32(3).u32(1).u32(4).f64(10).f64(10).f64(11).f64(10).f64(10).f64(11).f64(10).f64(10);
  w.append(m.b);
  // GeoPackage wrapper: little-endian header, no envelope, srs 4326.
  Buf h;
  h.u8('G').u8('P').u8(0).u8(0x01).u32(4326).append(w.b);
  const GpkgGeometry g = parse_gpkg_geometry(h.b.data(), h.b.size(), "t");
  EXPECT_EQ(g.srs_id, 4326);
  ASSERT_EQ(g.geometry.type, WkbType::kMultiPolygon);
  ASSERT_EQ(g.geometry.parts.size(), 2u);
  EXPECT_EQ(g.geometry.parts[0].size(), 2u);  // exterior + hole
  EXPECT_EQ(g.geometry.parts[0][1].size(), 4u);
  EXPECT_EQ(g.geometry.parts[1][0][1].x, 11.0);  // big-endian member decoded
  EXPECT_EQ(g.geometry.num_points(), 5u + 4u + 4u);
}

TEST(GpkgGeometry, EmptyFlagAndEmptyPoint) {
  Buf h;
  h.u8('G').u8('P').u8(0).u8(0x11).u32(4326);  // little-endian, empty
  h.u8(1).u32(1).f64(std::nan("")).f64(std::nan(""));
  const GpkgGeometry g = parse_gpkg_geometry(h.b.data(), h.b.size(), "t");
  EXPECT_TRUE(g.empty);
  EXPECT_EQ(g.geometry.num_points(), 0u);
}

TEST(GpkgGeometry, RejectsBadInputWithTheLocationInTheMessage) {
  // not "GP"
  std::string m = error_of(from_hex("4142000100000000"), true);
  EXPECT_NE(m.find("test.gpkg: layer fid 7"), std::string::npos) << m;
  EXPECT_NE(m.find("GP"), std::string::npos) << m;
  // a LineString claiming 3 points but carrying 1
  Buf t;
  t.u8(1).u32(2).u32(3).f64(1).f64(2);
  m = error_of(t.b, false);
  EXPECT_NE(m.find("truncated"), std::string::npos) << m;
  // trailing bytes
  auto point = from_hex("0101000000000000000000F03F0000000000000040FF");
  m = error_of(point, false);
  EXPECT_NE(m.find("trailing"), std::string::npos) << m;
  // GeometryCollection (7) is not supported
  Buf gc;
  gc.u8(1).u32(7).u32(0);
  m = error_of(gc.b, false);
  EXPECT_NE(m.find("not supported"), std::string::npos) << m;
  // a MultiLineString whose member is a Point
  Buf wrong;
  wrong.u8(1).u32(5).u32(1).u8(1).u32(1).f64(0).f64(0);
  m = error_of(wrong.b, false);
  EXPECT_NE(m.find("member 0"), std::string::npos) << m;
  // byte-order byte 2
  m = error_of(from_hex("0201000000"), false);
  EXPECT_NE(m.find("byte-order"), std::string::npos) << m;
  // envelope indicator 5
  Buf env;
  env.u8('G').u8('P').u8(0).u8(0x0b).u32(4326);
  m = error_of(env.b, true);
  EXPECT_NE(m.find("envelope"), std::string::npos) << m;
}

}  // namespace
}  // namespace itraj::sources
