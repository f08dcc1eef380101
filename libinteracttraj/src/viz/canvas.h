// Internal: a truecolor libgd image with the few primitives the renderer needs, in continuous
// pixel coordinates (doubles; x right, y down). Thick strokes are drawn as one quad per segment
// plus round joins, which is exact for opaque colours; translucency is only used for single
// polygons and rectangles (no self-overlap, so no double blending).
#pragma once

#include <gd.h>

#include <cstdint>
#include <string>
#include <vector>

#include "interacttraj/geometry/vec2.h"
#include "interacttraj/viz/render.h"

namespace itraj::viz::detail {

using geometry::Vec2;

/// Linear blend: t = 0 gives a, t = 1 gives b.
[[nodiscard]] Rgb mix(Rgb a, Rgb b, double t);
/// A gd truecolor value; opacity in [0, 1] (1 = opaque).
[[nodiscard]] int gd_color(Rgb c, double opacity = 1.0);

enum class Cap : int8_t { kButt = 0, kRound = 1 };

class Canvas {
 public:
  Canvas(int width_px, int height_px);
  ~Canvas();
  Canvas(const Canvas&) = delete;
  Canvas& operator=(const Canvas&) = delete;
  Canvas(Canvas&& o) noexcept;
  Canvas& operator=(Canvas&& o) noexcept;

  [[nodiscard]] gdImagePtr image() const { return im_; }
  [[nodiscard]] int width() const { return width_; }
  [[nodiscard]] int height() const { return height_; }

  void clear(Rgb c);
  /// Copies every pixel of `other` (same size) into this canvas.
  void copy_from(const Canvas& other);
  /// A new canvas `factor` times smaller, each pixel the mean of a factor x factor block.
  [[nodiscard]] Canvas downsample(int factor) const;

  void fill_polygon(const std::vector<Vec2>& pts, int color);
  /// Diagonal stripes (45 degrees) clipped to the polygon: `period` px apart, `thickness` px wide.
  void hatch_polygon(const std::vector<Vec2>& pts, int color, int period, int thickness);
  void fill_circle(Vec2 c, double radius, int color);
  void fill_rect(double x0, double y0, double x1, double y1, int color);
  /// A polyline of the given width (opaque colours only for width > 1; see the file comment).
  void stroke(const std::vector<Vec2>& pts, double width, int color, Cap cap = Cap::kRound);
  /// The polyline closed back to its first point.
  void stroke_closed(const std::vector<Vec2>& pts, double width, int color);
  /// Dashes `on` px long with `off` px gaps, measured along the polyline from its start.
  void stroke_dashed(const std::vector<Vec2>& pts, double width, int color, double on, double off);

  /// libgd built-in font text, top-left corner at (x, y).
  void text(gdFontPtr font, int x, int y, const std::string& s, int color);
  /// Text with a 1-px halo around it (for labels over a busy picture).
  void text_halo(gdFontPtr font, int x, int y, const std::string& s, int color, int halo);

 private:
  void segment_quad(Vec2 a, Vec2 b, double half_width, int color);
  gdImagePtr im_ = nullptr;
  int width_ = 0, height_ = 0;
};

/// Ramer-Douglas-Peucker simplification with tolerance `tol` (same units as the points).
[[nodiscard]] std::vector<Vec2> simplify(const std::vector<Vec2>& pts, double tol);
/// geometry::offset_polyline of the polyline without its repeated points (closer than 1e-6).
[[nodiscard]] std::vector<Vec2> offset_polyline(const std::vector<Vec2>& pts, double offset);

}  // namespace itraj::viz::detail
