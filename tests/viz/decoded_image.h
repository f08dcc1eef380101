// The viz tests' view of the renderer's bytes: PNG / GIF decoded back with libgd, and pixels read
// as viz::Rgb. Header-only, for tests/viz (which links libgd).
#pragma once

#include <gd.h>

#include <cstdint>
#include <memory>
#include <vector>

#include "interacttraj/viz/render.h"

namespace itraj::test {

struct ImageFree {
  void operator()(gdImagePtr p) const { gdImageDestroy(p); }
};
/// A decoded image; null when libgd could not decode the bytes.
using Image = std::unique_ptr<gdImageStruct, ImageFree>;

inline Image decode_png(const std::vector<uint8_t>& bytes) {
  return Image(gdImageCreateFromPngPtr(static_cast<int>(bytes.size()), const_cast<uint8_t*>(bytes.data())));
}

inline Image decode_gif(const std::vector<uint8_t>& bytes) {
  return Image(gdImageCreateFromGifPtr(static_cast<int>(bytes.size()), const_cast<uint8_t*>(bytes.data())));
}

/// The colour of pixel (x, y) (column, row from the top).
inline viz::Rgb pixel(const Image& im, int x, int y) {
  const int c = gdImageGetTrueColorPixel(im.get(), x, y);
  return {static_cast<uint8_t>(gdTrueColorGetRed(c)), static_cast<uint8_t>(gdTrueColorGetGreen(c)),
          static_cast<uint8_t>(gdTrueColorGetBlue(c))};
}

}  // namespace itraj::test
