// A polyline measured once for many queries (a lane centreline searched by a generator): the
// tables it is measured by (arc lengths, segment headings; scene::LaneTable keeps them per lane)
// and projection and interpolation from those tables. Metres and radians, the polyline's own
// frame.
#pragma once

#include <vector>

#include "interacttraj/geometry/polyline.h"
#include "interacttraj/geometry/vec2.h"

namespace itraj::geometry {

/// [points - 1] atan2 of each segment (empty for fewer than 2 points).
[[nodiscard]] std::vector<double> segment_headings(const std::vector<Vec2>& points);

/// End segments shorter than this do not give a polyline's end heading.
constexpr double kMinEndSegmentM = 1e-6;

/// Heading (atan2) of the first (front) or last segment longer than kMinEndSegmentM; 0 when none
/// is.
[[nodiscard]] double end_heading(const std::vector<Vec2>& points, bool front);

/// A polyline with its tables: arc == arc_lengths(points), heading == segment_headings(points).
/// Nothing is copied: the three must outlive this, unchanged.
class MeasuredPolyline {
 public:
  MeasuredPolyline(const std::vector<Vec2>& points, const std::vector<double>& arc, const std::vector<double>& heading);

  /// arc.back() (== polyline_length(points) bit for bit); 0 for no points.
  [[nodiscard]] double length() const { return arc_->empty() ? 0.0 : arc_->back(); }

  /// The closest point to p (>= 2 points): the nearest segment by squared distance (the first of
  /// equals), distance_m its square root, arc_length_m and heading_rad from the tables. The same
  /// foot as project_onto; the numbers may differ from it in the last bits.
  [[nodiscard]] PolylineProjection project(Vec2 p) const;

  /// The point at arc s (clamped to the polyline) and the heading of its segment, as
  /// interpolate_at gives them, found by binary search on the arcs (>= 2 points).
  [[nodiscard]] PolylinePose pose_at(double s_m) const;

 private:
  const std::vector<Vec2>* points_;
  const std::vector<double>* arc_;
  const std::vector<double>* heading_;
};

}  // namespace itraj::geometry
