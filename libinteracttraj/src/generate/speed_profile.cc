#include "generate/speed_profile.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace itraj::generate::detail {

std::vector<double> speed_profile(const std::vector<std::pair<double, double>>& knots, int32_t T, double dt) {
  std::vector<double> v(static_cast<size_t>(T), 0.0);
  if (knots.empty()) return v;
  const size_t n = knots.size();
  if (n == 1) {
    std::fill(v.begin(), v.end(), knots[0].second);
    return v;
  }
  std::vector<double> delta(n - 1), m(n, 0.0);
  for (size_t i = 0; i + 1 < n; ++i) {
    delta[i] = (knots[i + 1].second - knots[i].second) / (knots[i + 1].first - knots[i].first);
  }
  m[0] = delta[0];
  m[n - 1] = delta[n - 2];
  for (size_t i = 1; i + 1 < n; ++i) {
    if (delta[i - 1] * delta[i] <= 0) {
      m[i] = 0.0;
    } else {
      // Weighted harmonic mean (Fritsch-Butland): keeps each piece monotone.
      const double h0 = knots[i].first - knots[i - 1].first, h1 = knots[i + 1].first - knots[i].first;
      const double w1 = 2 * h1 + h0, w2 = h1 + 2 * h0;
      m[i] = (w1 + w2) / (w1 / delta[i - 1] + w2 / delta[i]);
    }
  }
  for (size_t i = 0; i + 1 < n; ++i) {  // end slopes must not overshoot either
    if (delta[i] == 0) {
      m[i] = m[i + 1] = 0.0;
      continue;
    }
    const double a = m[i] / delta[i], b = m[i + 1] / delta[i];
    const double s = a * a + b * b;
    if (s > 9) {
      const double tau = 3 / std::sqrt(s);
      m[i] = tau * a * delta[i];
      m[i + 1] = tau * b * delta[i];
    }
  }
  for (int32_t t = 0; t < T; ++t) {
    const double x = t * dt;
    double value;
    if (x <= knots.front().first) {
      value = knots.front().second;
    } else if (x >= knots.back().first) {
      value = knots.back().second;
    } else {
      size_t i = 0;
      while (i + 2 < n && x > knots[i + 1].first) ++i;
      const double h = knots[i + 1].first - knots[i].first;
      const double u = (x - knots[i].first) / h;
      const double u2 = u * u, u3 = u2 * u;
      value = (2 * u3 - 3 * u2 + 1) * knots[i].second + (u3 - 2 * u2 + u) * h * m[i] +
              (-2 * u3 + 3 * u2) * knots[i + 1].second + (u3 - u2) * h * m[i + 1];
    }
    v[static_cast<size_t>(t)] = std::max(0.0, value);
  }
  return v;
}

double smooth_step5(double u) {
  u = std::clamp(u, 0.0, 1.0);
  return u * u * u * (10 + u * (-15 + 6 * u));
}
Motion motion_of(const VehicleCode& vc, int32_t T, double dt, const CodeOptions& o, const BaselineOptions& bo,
                 double fraction) {
  Motion m;
  m.fraction = fraction;
  std::array<int32_t, codes::kNumSpeedSamples> steps{};
  for (int k = 0; k < codes::kNumSamples; ++k) steps[static_cast<size_t>(k)] = o.sample_step(k, dt);
  steps[codes::kNumSamples] = T - 1;
  std::vector<std::pair<double, double>> knots;
  for (int k = 0; k < codes::kNumSpeedSamples; ++k) {
    const int32_t step = steps[static_cast<size_t>(k)];
    const int bin = vc.speed[static_cast<size_t>(k)];
    if (bin == codes::kMissing || step < 0 || step >= T) continue;
    const double t = step * dt;
    const double v = (bin + fraction) * o.speed_gap_mps;
    if (!knots.empty() && std::fabs(knots.back().first - t) < 1e-9) {
      knots.back().second = v;  // sample 4 and the last step coincide in a short window
    } else if (knots.empty() || t > knots.back().first) {
      knots.push_back({t, v});
    }
  }
  const bool stop = vc.type == static_cast<int>(TrajectoryType::kStop);
  m.v = stop ? std::vector<double>(static_cast<size_t>(T), 0.0) : speed_profile(knots, T, dt);
  m.s.assign(static_cast<size_t>(T), 0.0);
  for (int32_t t = 1; t < T; ++t) {
    const size_t i = static_cast<size_t>(t);
    m.s[i] = m.s[i - 1] + 0.5 * (m.v[i - 1] + m.v[i]) * dt;
  }
  // Validity: a trailing run of kMissing samples ends the track at its first sample step; an
  // interior kMissing sample is a one-step gap (the codes only say there was no state there).
  m.valid.assign(static_cast<size_t>(T), 1);
  if (bo.invalid_missing_tail && vc.speed[0] != codes::kMissing) {
    int last_known = 0;
    for (int k = 0; k < codes::kNumSpeedSamples; ++k) {
      if (vc.speed[static_cast<size_t>(k)] != codes::kMissing) last_known = k;
    }
    for (int k = 1; k < codes::kNumSpeedSamples; ++k) {
      if (vc.speed[static_cast<size_t>(k)] != codes::kMissing) continue;
      const int32_t step = steps[static_cast<size_t>(k)];
      if (step <= 0 || step >= T) continue;
      if (k > last_known) {
        for (int32_t t = step; t < T; ++t) m.valid[static_cast<size_t>(t)] = 0;
        break;
      }
      m.valid[static_cast<size_t>(step)] = 0;
    }
  }
  const double window_end = (T - 1) * dt;
  m.lc_duration = std::min(bo.lane_change_duration_s, std::max(window_end, dt));
  m.lc_start = std::clamp(bo.lane_change_start_s, 0.0, std::max(0.0, window_end - m.lc_duration));
  return m;
}
}  // namespace itraj::generate::detail
