// The side inputs of a SUMO run that the FCD pass joins (internal to sources; the conversion
// rules are in docs/data-format.md, "SUMO conversion rules"): vehicle types (sizes, classes),
// lane changes, SSM conflicts and recorded signal states.
#pragma once

#include <algorithm>
#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include "interacttraj/scene/scene.h"

namespace itraj::sources::sumo_detail {

using scene::AgentType;

struct VType {
  double length = 0.0, width = 0.0;
  std::string vclass;
};

/// The agent type of a SUMO vClass (pedestrian, bicycle; everything else drives).
AgentType agent_type_of(const std::string& vclass);

/// The <vType>s of route / additional files by id (sizes default to sumo_vclass_size).
std::unordered_map<std::string, VType> read_vtypes(const std::vector<std::string>& files);

struct RawLaneChange {
  std::string vehicle, reason;
  double time = 0.0;
  int dir = 0;
  int64_t line = 0;
};

/// The <change> records of a --lanechange-output file (dir != 0), in file order.
std::vector<RawLaneChange> read_lanechanges(const std::string& path);

struct RawConflict {
  std::string ego, foe;
  double begin = 0.0, step_time = 0.0, ttc = -1.0, pet = -1.0;
  scene::ConflictType type = scene::ConflictType::kOther;
  int first = -1;  ///< 0 ego first, 1 foe first, -1 unknown
  int64_t line = 0;
};

/// The conflicts of an SSM device output file; *duplicates counts the repeated ones dropped.
std::vector<RawConflict> read_ssm(const std::string& path, int64_t* duplicates);

struct TlsTimeline {
  std::vector<double> times;  ///< ascending
  std::vector<std::string> states;
  [[nodiscard]] const std::string* at(double t) const {
    auto it = std::upper_bound(times.begin(), times.end(), t + 1e-6);
    if (it == times.begin()) return nullptr;
    return &states[static_cast<size_t>(it - times.begin() - 1)];
  }
};

/// The <tlsState> records of a SaveTLSStates output, per signal id.
std::unordered_map<std::string, TlsTimeline> read_tls_states(const std::string& path);

}  // namespace itraj::sources::sumo_detail
