// Synthetic 5 s windows for the learned-model tests: a straight three-lane road (lanes at
// y = 0, 3.5, 7 heading +x, one oncoming lane at y = -4), the ego at the origin heading +x
// (FrameKind::kEgoAtWindowStart), and 2-5 other vehicles drawn from a seeded RNG: constant
// speed, braking, or a smooth lane change. Deterministic for a given (count, seed).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "interacttraj/scene/scene.h"

namespace itraj::test {

[[nodiscard]] std::vector<scene::Scene> synthetic_windows(int count, uint64_t seed);

/// Writes the windows into one shard (needs interacttraj::io; see synthetic_shard.cc users).
void write_synthetic_shard(const std::string& path, int count, uint64_t seed);

}  // namespace itraj::test
