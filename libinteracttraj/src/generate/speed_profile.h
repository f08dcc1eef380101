// Speed profiles of the baseline (internal to generate; docs/baseline.md, "Speeds"): the speed
// bins of a vehicle code as a monotone curve, the distance travelled and the valid steps.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "generate/detail_names.h"
#include "interacttraj/codes/code_book.h"
#include "interacttraj/codes/codes.h"
#include "interacttraj/generate/baseline.h"
#include "interacttraj/geometry/vec2.h"

namespace itraj::generate::detail {

// ---- Speeds --------------------------------------------------------------------------------------
// Monotone cubic Hermite interpolation (Fritsch-Carlson) of (t, v) knots, held constant outside.
std::vector<double> speed_profile(const std::vector<std::pair<double, double>>& knots, int32_t T, double dt);

double smooth_step5(double u);
// A row's time profile: speed, travelled arc length and validity per step; lane-change timing.
struct Motion {
  std::vector<double> v, s;
  std::vector<uint8_t> valid;
  double lc_start = 0.0, lc_duration = 1.0;
  double fraction = 0.5;
};

Motion motion_of(const VehicleCode& vc, int32_t T, double dt, const CodeOptions& o, const BaselineOptions& bo,
                 double fraction);
}  // namespace itraj::generate::detail
