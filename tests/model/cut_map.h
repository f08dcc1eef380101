// A sample's map cut to its first `segments` lane segments (it must have at least that many) (the start segments clamped into them),
// so that a batch pads it on both axes: fewer vehicles and fewer segments than the others.
#pragma once

#include <algorithm>
#include <cstdint>

#include "interacttraj/tensor/sample.h"

namespace itraj::test {

inline void cut_map(tensor::WindowSample& s, int segments) {
  s.num_segments = std::min(s.num_segments, segments);
  for (int i = 0; i < s.num_vehicles; ++i) s.start_segment[i] = std::min<int64_t>(s.start_segment[i], segments - 1);
  s.segments.resize(static_cast<size_t>(segments) * 4);  // 4 floats a segment (sample.h)
  s.segment_type.resize(static_cast<size_t>(segments));
  s.segment_signal.resize(static_cast<size_t>(segments));
}

}  // namespace itraj::test
