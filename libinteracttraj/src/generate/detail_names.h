// The names the baseline's internal headers (lane_graph.h, route.h, speed_profile.h, placement.h)
// use unqualified, declared once for namespace itraj::generate::detail.
#pragma once

#include "interacttraj/codes/code_book.h"
#include "interacttraj/codes/codes.h"
#include "interacttraj/geometry/vec2.h"
#include "interacttraj/scene/scene.h"

namespace itraj::generate::detail {

using codes::CodeOptions;
using codes::Direction;
using codes::TrajectoryType;
using codes::VehicleCode;
using geometry::kPi;
using geometry::Vec2;
using scene::Lane;
using scene::Map;

}  // namespace itraj::generate::detail
