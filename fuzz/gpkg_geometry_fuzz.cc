// libFuzzer target for the GeoPackage geometry parser (sources/gpkg_geometry.h), which reads the
// geometry blobs of a nuPlan map (.gpkg). The first input byte picks the entry point:
//   byte % 2 == 0: the rest is a GeoPackage blob (header, envelope, WKB): parse_gpkg_geometry;
//   byte % 2 == 1: the rest is bare (ISO / extended) WKB: parse_wkb.
// itraj::Error is the documented answer to bad input and is swallowed; anything else (a crash,
// an ASan report, another exception, a broken invariant) is a finding. The invariants, from the
// header's shape rules: a Point has 1 member of 1 ring of at most 1 point; a LineString 1 member
// of 1 ring; a Polygon 1 member; a Multi* geometry members of its component's shape; every point
// came from at least 16 input bytes (so num_points() * 16 <= size); num_points() is the sum.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "interacttraj/core/error.h"
#include "interacttraj/sources/gpkg_geometry.h"

namespace {

using itraj::sources::WkbGeometry;
using itraj::sources::WkbType;

[[noreturn]] void finding(const char* what, size_t detail) {
  std::fprintf(stderr, "gpkg_geometry_fuzz: %s: %zu\n", what, detail);
  std::abort();
}

// The members' shape for a single (non-multi) type.
void check_member(WkbType base, const std::vector<std::vector<itraj::geometry::Vec2>>& member) {
  switch (base) {
    case WkbType::kPoint:
      if (member.size() != 1 || member[0].size() > 1)
        finding("a point member is not 1 ring of <= 1 point", member.size());
      break;
    case WkbType::kLineString:
      if (member.size() != 1) finding("a line string member is not 1 ring", member.size());
      break;
    default:
      break;  // a polygon: any number of rings
  }
}

void check(const WkbGeometry& g, size_t size) {
  size_t n = 0;
  for (const auto& member : g.parts)
    for (const auto& ring : member) n += ring.size();
  if (n != g.num_points()) finding("num_points() is not the sum over the rings", g.num_points());
  if (n > size / 16) finding("more points than the input has bytes for", n);
  const auto t = static_cast<uint32_t>(g.type);
  if (t < 1 || t > 6) finding("a type outside 1..6", t);
  if (t <= 3) {
    if (g.parts.size() != 1) finding("a single geometry without exactly 1 member", g.parts.size());
    check_member(g.type, g.parts[0]);
  } else {
    const auto base = static_cast<WkbType>(t - 3);
    for (const auto& member : g.parts) check_member(base, member);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const uint8_t* body = data + 1;
  const size_t n = size - 1;
  try {
    if (data[0] % 2 == 0) {
      check(itraj::sources::parse_gpkg_geometry(body, n, "fuzz.gpkg: layer fid 1").geometry, n);
    } else {
      check(itraj::sources::parse_wkb(body, n, "fuzz.gpkg: layer fid 1"), n);
    }
  } catch (const itraj::Error&) {
  }
  return 0;
}
