#include "viz/canvas.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <utility>

#include "interacttraj/core/error.h"
#include "interacttraj/geometry/polyline.h"

namespace itraj::viz::detail {

namespace {

// Continuous coordinate -> gd's integer pixel: gd pixel i is centred at continuous i + 0.5.
int to_gd(double v) {
  constexpr double kLimit = 1e8;  // far outside any image; keeps the int conversion defined
  return static_cast<int>(std::lround(std::clamp(v, -kLimit, kLimit) - 0.5));
}

std::vector<gdPoint> to_gd_points(const std::vector<Vec2>& pts) {
  std::vector<gdPoint> out(pts.size());
  for (size_t i = 0; i < pts.size(); ++i) out[i] = gdPoint{to_gd(pts[i].x), to_gd(pts[i].y)};
  return out;
}

std::vector<Vec2> dedupe(const std::vector<Vec2>& pts) {
  std::vector<Vec2> out;
  out.reserve(pts.size());
  for (const Vec2& p : pts) {
    if (out.empty() || (p - out.back()).squared_norm() > 1e-12) out.push_back(p);
  }
  return out;
}

}  // namespace

Rgb mix(Rgb a, Rgb b, double t) {
  t = std::clamp(t, 0.0, 1.0);
  auto ch = [t](uint8_t x, uint8_t y) {
    return static_cast<uint8_t>(std::lround(x + (static_cast<double>(y) - x) * t));
  };
  return {ch(a.r, b.r), ch(a.g, b.g), ch(a.b, b.b)};
}

int gd_color(Rgb c, double opacity) {
  const int alpha = static_cast<int>(std::lround((1.0 - std::clamp(opacity, 0.0, 1.0)) * gdAlphaMax));
  return gdTrueColorAlpha(c.r, c.g, c.b, alpha);
}

Canvas::Canvas(int width_px, int height_px) : width_(width_px), height_(height_px) {
  ITRAJ_CHECK(width_px > 0 && height_px > 0, "viz: canvas size must be positive, found %d x %d", width_px, height_px);
  im_ = gdImageCreateTrueColor(width_px, height_px);
  ITRAJ_CHECK(im_ != nullptr, "viz: libgd could not allocate a %d x %d image", width_px, height_px);
  gdImageAlphaBlending(im_, 1);
  gdImageSaveAlpha(im_, 0);
}

Canvas::~Canvas() {
  if (im_) gdImageDestroy(im_);
}

Canvas::Canvas(Canvas&& o) noexcept : im_(std::exchange(o.im_, nullptr)), width_(o.width_), height_(o.height_) {}

Canvas& Canvas::operator=(Canvas&& o) noexcept {
  if (this != &o) {
    if (im_) gdImageDestroy(im_);
    im_ = std::exchange(o.im_, nullptr);
    width_ = o.width_;
    height_ = o.height_;
  }
  return *this;
}

void Canvas::clear(Rgb c) {
  const int v = gd_color(c);
  for (int y = 0; y < height_; ++y) std::fill(im_->tpixels[y], im_->tpixels[y] + width_, v);
}

void Canvas::copy_from(const Canvas& other) {
  ITRAJ_ASSERT(other.width_ == width_ && other.height_ == height_);
  for (int y = 0; y < height_; ++y) {
    std::memcpy(im_->tpixels[y], other.im_->tpixels[y], sizeof(int) * static_cast<size_t>(width_));
  }
}

Canvas Canvas::downsample(int factor) const {
  ITRAJ_ASSERT(factor >= 1 && width_ % factor == 0 && height_ % factor == 0);
  Canvas out(width_ / factor, height_ / factor);
  const int n = factor * factor;
  for (int y = 0; y < out.height_; ++y) {
    for (int x = 0; x < out.width_; ++x) {
      int r = 0, g = 0, b = 0;
      for (int dy = 0; dy < factor; ++dy) {
        const int* row = im_->tpixels[y * factor + dy] + x * factor;
        for (int dx = 0; dx < factor; ++dx) {
          r += gdTrueColorGetRed(row[dx]);
          g += gdTrueColorGetGreen(row[dx]);
          b += gdTrueColorGetBlue(row[dx]);
        }
      }
      out.im_->tpixels[y][x] = gdTrueColor((r + n / 2) / n, (g + n / 2) / n, (b + n / 2) / n);
    }
  }
  return out;
}

void Canvas::fill_polygon(const std::vector<Vec2>& pts, int color) {
  if (pts.size() < 3) return;
  std::vector<gdPoint> p = to_gd_points(pts);
  gdImageFilledPolygon(im_, p.data(), static_cast<int>(p.size()), color);
}

void Canvas::hatch_polygon(const std::vector<Vec2>& pts, int color, int period, int thickness) {
  if (pts.size() < 3 || period < 2) return;
  gdImagePtr tile = gdImageCreateTrueColor(period, period);
  ITRAJ_CHECK(tile != nullptr, "viz: libgd could not allocate a hatch tile");
  gdImageAlphaBlending(tile, 0);
  gdImageSaveAlpha(tile, 1);
  const int clear = gdTrueColorAlpha(0, 0, 0, gdAlphaMax);
  for (int y = 0; y < period; ++y) {
    for (int x = 0; x < period; ++x) {
      tile->tpixels[y][x] = ((x + y) % period) < thickness ? color : clear;
    }
  }
  gdImageColorTransparent(tile, clear);
  gdImageSetTile(im_, tile);
  std::vector<gdPoint> p = to_gd_points(pts);
  gdImageFilledPolygon(im_, p.data(), static_cast<int>(p.size()), gdTiled);
  gdImageSetTile(im_, nullptr);  // safe for a truecolor image: gd only inspects the tile of palette images
  gdImageDestroy(tile);
}

void Canvas::fill_circle(Vec2 c, double radius, int color) {
  if (radius <= 0.0) return;
  const int d = std::max(1, static_cast<int>(std::lround(2.0 * radius)));
  if (d <= 1) {
    gdImageSetPixel(im_, to_gd(c.x), to_gd(c.y), color);
    return;
  }
  gdImageFilledEllipse(im_, to_gd(c.x), to_gd(c.y), d, d, color);
}

void Canvas::fill_rect(double x0, double y0, double x1, double y1, int color) {
  gdImageFilledRectangle(im_, to_gd(x0 + 0.5), to_gd(y0 + 0.5), to_gd(x1 - 0.5), to_gd(y1 - 0.5), color);
}

void Canvas::segment_quad(Vec2 a, Vec2 b, double hw, int color) {
  const Vec2 d = b - a;
  const double len = d.norm();
  if (len < 1e-9) return;
  const Vec2 n = Vec2{-d.y, d.x} * (hw / len);
  fill_polygon({a + n, b + n, b - n, a - n}, color);
}

void Canvas::stroke(const std::vector<Vec2>& raw, double width, int color, Cap cap) {
  const std::vector<Vec2> pts = dedupe(raw);
  if (pts.empty() || width <= 0.0) return;
  const double hw = 0.5 * width;
  if (pts.size() == 1) {
    if (cap == Cap::kRound) fill_circle(pts[0], hw, color);
    return;
  }
  if (width <= 1.0) {
    gdImageSetThickness(im_, 1);
    for (size_t i = 0; i + 1 < pts.size(); ++i) {
      gdImageLine(im_, to_gd(pts[i].x), to_gd(pts[i].y), to_gd(pts[i + 1].x), to_gd(pts[i + 1].y), color);
    }
    return;
  }
  for (size_t i = 0; i + 1 < pts.size(); ++i) segment_quad(pts[i], pts[i + 1], hw, color);
  for (size_t i = 1; i + 1 < pts.size(); ++i) fill_circle(pts[i], hw, color);  // round joins
  if (cap == Cap::kRound) {
    fill_circle(pts.front(), hw, color);
    fill_circle(pts.back(), hw, color);
  }
}

void Canvas::stroke_closed(const std::vector<Vec2>& pts, double width, int color) {
  if (pts.size() < 2) return;
  std::vector<Vec2> closed = pts;
  closed.push_back(pts.front());
  stroke(closed, width, color, Cap::kRound);
}

void Canvas::stroke_dashed(const std::vector<Vec2>& raw, double width, int color, double on, double off) {
  const std::vector<Vec2> pts = dedupe(raw);
  if (pts.size() < 2 || on <= 0.0) return;
  if (off <= 0.0) {
    stroke(pts, width, color, Cap::kButt);
    return;
  }
  bool drawing = true;
  double left = on;  // length left in the current dash or gap
  std::vector<Vec2> dash{pts[0]};
  for (size_t i = 0; i + 1 < pts.size(); ++i) {
    Vec2 a = pts[i];
    const Vec2 b = pts[i + 1];
    double seg = (b - a).norm();
    while (seg > left) {
      const Vec2 p = a + (b - a) * (left / seg);
      if (drawing) {
        dash.push_back(p);
        stroke(dash, width, color, Cap::kButt);
        dash.clear();
      } else {
        dash = {p};
      }
      seg -= left;
      a = p;
      drawing = !drawing;
      left = drawing ? on : off;
    }
    left -= seg;
    if (drawing) dash.push_back(b);
  }
  if (drawing && dash.size() >= 2) stroke(dash, width, color, Cap::kButt);
}

void Canvas::text(gdFontPtr font, int x, int y, const std::string& s, int color) {
  std::vector<unsigned char> buf(s.begin(), s.end());
  buf.push_back(0);
  gdImageString(im_, font, x, y, buf.data(), color);
}

void Canvas::text_halo(gdFontPtr font, int x, int y, const std::string& s, int color, int halo) {
  for (int dy = -1; dy <= 1; ++dy) {
    for (int dx = -1; dx <= 1; ++dx) {
      if (dx != 0 || dy != 0) text(font, x + dx, y + dy, s, halo);
    }
  }
  text(font, x, y, s, color);
}

std::vector<Vec2> simplify(const std::vector<Vec2>& raw, double tol) {
  const std::vector<Vec2> pts = dedupe(raw);
  if (pts.size() <= 2) return pts;
  std::vector<char> keep(pts.size(), 0);
  keep.front() = keep.back() = 1;
  std::vector<std::pair<size_t, size_t>> stack{{0, pts.size() - 1}};
  const double tol2 = tol * tol;
  while (!stack.empty()) {
    const auto [i0, i1] = stack.back();
    stack.pop_back();
    const Vec2 a = pts[i0], d = pts[i1] - pts[i0];
    const double len2 = d.squared_norm();
    double worst = -1.0;
    size_t worst_i = i0;
    for (size_t i = i0 + 1; i < i1; ++i) {
      const Vec2 v = pts[i] - a;
      double dist2;
      if (len2 < 1e-18) {
        dist2 = v.squared_norm();
      } else {
        const double t = std::clamp(geometry::dot(v, d) / len2, 0.0, 1.0);
        dist2 = (v - d * t).squared_norm();
      }
      if (dist2 > worst) {
        worst = dist2;
        worst_i = i;
      }
    }
    if (worst > tol2) {
      keep[worst_i] = 1;
      stack.push_back({i0, worst_i});
      stack.push_back({worst_i, i1});
    }
  }
  std::vector<Vec2> out;
  for (size_t i = 0; i < pts.size(); ++i) {
    if (keep[i]) out.push_back(pts[i]);
  }
  return out;
}

std::vector<Vec2> offset_polyline(const std::vector<Vec2>& pts, double offset) {
  return geometry::offset_polyline(dedupe(pts), offset);
}

}  // namespace itraj::viz::detail
