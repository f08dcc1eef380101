// 2-D vectors, angles and rigid transforms. Metres and radians throughout; angles are
// counter-clockwise from +x. No frame is implied: each caller's header states its frame.
#pragma once

#include <cmath>

namespace itraj::geometry {

inline constexpr double kPi = 3.14159265358979323846;

struct Vec2 {
  double x = 0.0;
  double y = 0.0;
  constexpr Vec2() = default;
  constexpr Vec2(double x_, double y_) : x(x_), y(y_) {}
  constexpr Vec2 operator+(Vec2 o) const { return {x + o.x, y + o.y}; }
  constexpr Vec2 operator-(Vec2 o) const { return {x - o.x, y - o.y}; }
  constexpr Vec2 operator*(double s) const { return {x * s, y * s}; }
  constexpr Vec2 operator/(double s) const { return {x / s, y / s}; }
  constexpr bool operator==(Vec2 o) const { return x == o.x && y == o.y; }
  constexpr bool operator!=(Vec2 o) const { return !(*this == o); }
  [[nodiscard]] double norm() const { return std::hypot(x, y); }
  [[nodiscard]] constexpr double squared_norm() const { return x * x + y * y; }
};

[[nodiscard]] constexpr double dot(Vec2 a, Vec2 b) { return a.x * b.x + a.y * b.y; }
/// z-component of the 3-D cross product: > 0 when b is counter-clockwise of a.
[[nodiscard]] constexpr double cross(Vec2 a, Vec2 b) { return a.x * b.y - a.y * b.x; }
[[nodiscard]] inline double distance(Vec2 a, Vec2 b) { return (a - b).norm(); }

/// Wraps an angle to [-pi, pi): fmod(a + pi, 2 pi), moved into [0, 2 pi), minus pi. fmod is
/// skipped where it returns its argument unchanged (|a + pi| < 2 pi, most calls), so the value is
/// the same bit for bit.
[[nodiscard]] inline double wrap_angle(double a_rad) {
  const double x = a_rad + kPi;
  double r = x > -2.0 * kPi && x < 2.0 * kPi ? x : std::fmod(x, 2.0 * kPi);
  if (r < 0) r += 2.0 * kPi;
  return r - kPi;
}

/// Rotates v counter-clockwise by angle_rad.
[[nodiscard]] inline Vec2 rotate(Vec2 v, double angle_rad) {
  const double c = std::cos(angle_rad), s = std::sin(angle_rad);
  return {c * v.x - s * v.y, s * v.x + c * v.y};
}

/// A rigid 2-D transform p_out = R(angle_rad) * p_in + translation.
struct Transform2d {
  Vec2 translation;
  double angle_rad = 0.0;

  /// The transform that maps world coordinates into the frame whose origin is `origin` and whose
  /// +x axis points along `heading_rad` (both given in world coordinates).
  [[nodiscard]] static Transform2d into_frame(Vec2 origin, double heading_rad) {
    Transform2d t;
    t.angle_rad = -heading_rad;
    t.translation = rotate(origin, -heading_rad) * -1.0;
    return t;
  }
  [[nodiscard]] Vec2 apply_point(Vec2 p) const { return rotate(p, angle_rad) + translation; }
  [[nodiscard]] Vec2 apply_vector(Vec2 v) const { return rotate(v, angle_rad); }
  [[nodiscard]] double apply_heading(double h_rad) const { return wrap_angle(h_rad + angle_rad); }
  [[nodiscard]] Transform2d inverse() const {
    Transform2d t;
    t.angle_rad = -angle_rad;
    t.translation = rotate(translation, -angle_rad) * -1.0;
    return t;
  }
};

}  // namespace itraj::geometry
