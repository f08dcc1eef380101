// SUMO reader: one simulated run (net + FCD [+ lane changes, SSM, vTypes, TLS states]) to
// source scenes on the 0.1 s grid, with SUMO's own knowledge of each manoeuvre as labels.
//
// SUMO TRAFFIC IS SIMULATED, not recorded: the labels are what the simulator's models did.
//
// Scene produced (FrameKind::kSource = SUMO's net frame, metres; docs/data-format.md, "SUMO conversion rules"):
//   * dt_s = options.dt_s (0.1). Every FCD <timestep time> must lie on that grid (simulate with
//     --step-length 0.1); step k <-> time t0 + k*dt, t0 = the first timestep (or the segment's
//     start); timestamps_s holds the absolute simulation times.
//   * agents: every <vehicle> (and <person>) in order of first appearance in the FCD;
//     Agent::id = that running index (stable across segments of one run), Agent::name = the
//     SUMO id. States are valid exactly at the steps where the FCD lists the agent:
//       heading h = (90 - angle) deg in radians (SUMO's angle is navigational: 0 = north, cw),
//       box centre = (x, y) - (length/2) (cos h, sin h) (SUMO's x, y is the FRONT BUMPER centre),
//       velocity = speed (cos h, sin h).
//     length/width: from the <vType> of the FCD `type` attribute in options' vType files (route
//     or additional files); a vType without length/width and a type found in no file take
//     SUMO's vClass defaults (passenger 5.0 x 1.8 m, truck 7.1 x 2.4, bus 12 x 2.5, bicycle
//     1.6 x 0.65, pedestrian 0.215 x 0.478, ...; sumo_vclass_size()). AgentType: vClass
//     pedestrian (and every <person>) -> kPedestrian, bicycle -> kCyclist, else kVehicle.
//   * map: the net (sumo_net.h), the whole net in every scene.
//   * signals: per step, every signalised link's state from a TLS-states file when given
//     (SUMO's SaveTLSStates output), else from the static <tlLogic> programs; empty when the
//     net has no traffic lights.
//   * labels (steps relative to the scene; agents = indices into Scene::agents):
//       lane_changes: one per <change> of the --lanechange-output (step = round(time/dt),
//         direction = sign of `dir`: > 0 left, < 0 right; reason = SUMO's `reason`);
//       junction_passages: maximal runs of consecutive steps on internal lanes of one junction
//         (FCD `lane` ":J_k_i"); direction = `dir` of the connection whose via is the first
//         internal lane of the run; roundabout = the junction is a node of a <roundabout>
//         (sumo_net.h: SUMO's dir there is the merge into / out of the ring);
//       follows: maximal runs of FCD `leaderID` = the same vehicle, gaps of up to
//         follow_max_gap_steps bridged, runs shorter than follow_min_steps dropped (needs
//         --fcd-output.max-leader-distance);
//       conflicts: one per SSM <conflict> (pairs reported by both vehicles kept once): type
//         from the minTTC, else maxDRAC, else PET encounter type (1-3 following, 5-8 merging,
//         9-11 crossing, others kOther); step = minTTC time, else PET time, else `begin`;
//         first_agent = the ego for the *_LEADER types (3, 6, 10), the foe for the *_FOLLOWER
//         types (2, 7, 11), -1 otherwise.
//     Labels that reach past a scene's end are clipped to it; a label whose agent is not in
//     the scene is dropped (counted in SumoReadStats).
//   * provenance: source "sumo", file = the FCD path, scenario_id = options.run_id (the FCD
//     file name when empty), window_start = the scene's first step in the run.
//
// Errors (itraj::Error, naming file:line:column and element): a missing file, malformed XML,
// an FCD lane that the net does not have, a timestep off the dt grid or out of order, a
// timestep more than 600 steps after the previous one (or past step 2^31 - 2 of the run), a
// vehicle id in the lane-change or SSM file that the FCD never lists.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "interacttraj/scene/scene.h"
#include "interacttraj/sources/sumo_net.h"

namespace itraj::sources {

/// The files of one simulated run.
struct SumoInputs {
  std::string net;                  ///< .net.xml[.gz] (required)
  std::string fcd;                  ///< --fcd-output, .xml or .xml.gz (required)
  std::string lanechanges;          ///< --lanechange-output (optional)
  std::string ssm;                  ///< SSM device output (optional)
  std::vector<std::string> vtypes;  ///< route/additional files holding <vType> (optional)
  std::string tls_states;           ///< SaveTLSStates output (optional; overrides the programs)
};

struct SumoReadOptions {
  double dt_s = 0.1;
  /// Segmenting (read_sumo_segments): each scene covers [k*segment_s, (k+1)*segment_s +
  /// overlap_s) of the run; 0 = the whole run in one scene.
  double segment_s = 0.0;
  double overlap_s = 0.0;
  int follow_min_steps = 10;     ///< follow runs shorter than this are dropped (1 s)
  int follow_max_gap_steps = 5;  ///< leader gaps up to this many steps are bridged (0.5 s)
  bool signals = true;           ///< fill Scene::signals
  std::string run_id;            ///< provenance.scenario_id
  /// Throws itraj::Error naming the bad field.
  void validate() const;
};

/// What the reader saw (for the app's summary and the tests).
struct SumoReadStats {
  int64_t timesteps = 0;
  int64_t vehicle_states = 0;
  int64_t person_states = 0;
  int64_t agents = 0;
  int64_t unknown_types = 0;  ///< agents whose type no vType file defined (defaults used)
  int64_t lane_changes = 0, junction_passages = 0, follows = 0, conflicts = 0;  ///< in the run
  int64_t labels_dropped = 0;       ///< labels whose agents were not in the scene they fell in
  int64_t conflicts_duplicate = 0;  ///< mirrored SSM reports merged
  int64_t segments = 0;
};

/// Default (length, width) of a SUMO vClass (SUMO 1.15's vClass defaults; passenger when the
/// class is unknown or empty).
void sumo_vclass_size(const std::string& vclass, double* length_m, double* width_m);

/// One scene of a segmented read; windows should start in [0, owned_steps) so that the
/// overlap with the next segment is not cut twice.
struct SumoSegment {
  scene::Scene scene;
  int32_t owned_steps = 0;
};

/// Streams the run once and calls on_segment for each segment in time order (one call for the
/// whole run when options.segment_s == 0). Memory: the FCD records of one segment plus the
/// overlap, and the (small) label files. An error found late in the FCD (or a label vehicle id
/// that the FCD never lists, checked at the end) is thrown after the earlier segments were
/// handed over: callers that write files should treat their output as incomplete then.
void read_sumo_segments(const SumoNet& net, const SumoInputs& inputs, const SumoReadOptions& options,
                        const std::function<void(SumoSegment&&)>& on_segment, SumoReadStats* stats = nullptr);

/// The whole run as one scene (reads inputs.net).
[[nodiscard]] scene::Scene read_sumo(const SumoInputs& inputs, const SumoReadOptions& options = {},
                                     SumoReadStats* stats = nullptr);

}  // namespace itraj::sources
