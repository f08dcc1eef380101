// Placing one code row of the baseline (internal to generate; docs/baseline.md): boxes and tracks
// for the overlap terms, the candidates and their costs, and RowPlacement, the steps that turn
// one vehicle code into an agent: what it asks for, candidate lanes, start positions, routes,
// then the cheapest candidate (lazily scored).
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <utility>
#include <vector>

#include "generate/lane_graph.h"
#include "generate/route.h"
#include "generate/speed_profile.h"
#include "interacttraj/codes/codes.h"
#include "interacttraj/generate/baseline.h"
#include "interacttraj/geometry/bounds.h"
#include "interacttraj/geometry/box_overlap.h"
#include "interacttraj/scene/scene.h"

namespace itraj::generate::detail {

// Cost terms of a candidate (docs/baseline.md, "Choice"). An overlapping step outweighs every
// interaction mismatch a row can have (at most 5 samples x 2 fields x a few bins).
constexpr double kOverlapStepCost = 100.0;
constexpr double kMismatchCost = 1.0;        // a region or distance bin that differs ...
constexpr double kExtraBinCost = 0.5;        // ... plus this per further region / bin apart
constexpr double kNoNeighborCost = 5.0;      // lane change without a neighbour lane
constexpr double kStartClearanceCost = 0.5;  // inflated start box overlaps an earlier one
constexpr double kSpeedFractionCost = 0.25;  // speed off the bin centre (speed_bin_fraction)
constexpr double kSnapCostPerM = 0.01;       // target to start position
// Work limits per row (the candidates are scored lazily, cheapest lower bound first).
constexpr size_t kMaxCandidatesPerPass = 512;  // lower bounds, in enumeration order
constexpr int kMaxFullEvaluations = 64;        // tracks sampled and checked for overlaps
constexpr int kMaxClassifications = 12;        // Psi type checks

// ---- Boxes -------------------------------------------------------------------------------------------
using geometry::BoxAxes;

// Boxes whose interiors overlap by at most this much do not overlap (touching ones have IoU 0).
constexpr double kOverlapToleranceM = 1e-9;

bool overlap(const BoxAxes& a, const BoxAxes& b);

BoxAxes inflated_box(Vec2 c, double heading, const BaselineOptions& o);

bool clear_of(const std::vector<BoxAxes>& placed, const BoxAxes& b);

// A generated track: the boxes at every step (valid steps only) and their bounding box.
struct Track {
  std::vector<BoxAxes> box;
  std::vector<double> heading;  // the states' headings (what Psi measures regions from)
  std::vector<uint8_t> valid;
  geometry::Bounds bounds;  // of the valid positions
};

void fill_track(const std::vector<scene::AgentState>& states, const BaselineOptions& o, Track* out);

// Steps at which `cand` overlaps any of `tracks`.
int overlap_steps(const Track& cand, const std::vector<Track>& tracks, const BaselineOptions& o);
// ---- Candidates -------------------------------------------------------------------------------------
double direction_heading(int direction);

// A start position: on a lane (lane >= 0, arc s) or free (lane = -1, point p).
struct Start {
  int64_t lane = -1;     // index into map.lanes, -1 free
  double s = 0.0;        // arc on the lane from its first point
  double offset0 = 0.0;  // lateral offset kept while driving (the ego: its offset from the lane)
  Vec2 p;                // free start
};

// One candidate: a start, a route from it, a speed fraction; scored lazily.
struct Candidate {
  size_t start = 0, route = 0, motion = 0;
  Plan plan;
  double lb = 0.0;  // cost without the overlap term
  double interaction_cost = 0.0;
  double snap_m = 0.0;
  bool start_clear = true;
  int samples = 0, mismatches = 0;
};

// What a row must match at the interaction samples (kMissing: nothing).
struct InteractionTarget {
  std::array<int32_t, codes::kNumSamples> step{};
  std::array<int, codes::kNumSamples> distance{}, region{};
  bool any = false;
};

int region_difference(int a, int b, int n);

double mismatch_cost(int difference);
// ---- The steps of one row ---------------------------------------------------------------------

// What every row reads (the map, the options, the time grid) and what the rows placed so far
// leave for the next ones.
struct GeneratorState {
  GeneratorState(const Map& map, const LaneGraph& graph, const CodeOptions& o, const BaselineOptions& bo, int32_t T,
                 double dt);

  const Map& map;
  const LaneGraph& graph;
  const CodeOptions& o;
  const BaselineOptions& bo;
  int32_t T;
  double dt;
  double turn_threshold;        // codes' turn_min_heading_change_rad
  std::vector<BoxAxes> placed;  // inflated start boxes of the rows so far
  std::vector<Track> tracks;    // their tracks (the ego's first)
  std::vector<std::pair<Vec2, double>> sample_buffer;
  scene::Agent scratch;  // Psi's classification input
};

// One vehicle row from its code to an agent: place() runs the steps in order, each filling the
// members it names; report() is the row's report afterwards. Appends the agent's start box and
// track to the state.
class RowPlacement {
 public:
  RowPlacement(GeneratorState& state, const codes::SceneCodes& codes, size_t row);
  scene::Agent place();
  [[nodiscard]] BaselineVehicleReport& report() { return rep; }

 private:
  // The steps, in order.
  void read_interaction_code();  // -> it
  void make_speed_profiles();    // -> motions, travel
  void set_target();             // -> target, ring_lo, ring_hi
  void find_candidate_lanes();   // -> cands
  void find_starts();            // -> starts, free, free_heading
  void find_routes();            // -> routes, routes_of
  void choose();                 // -> typed, any
  scene::Agent finish();         // the chosen candidate's states; rep; state.placed, state.tracks

  // The row's region, distance bin and direction hold at (p, heading) (always for the ego).
  [[nodiscard]] bool bins_ok(Vec2 p, double heading) const;
  void score_lower_bound(Candidate& c) const;
  void run_pass(size_t motion_begin, size_t motion_end);

  // The state shared by the rows.
  const Map& map;
  const LaneGraph& graph;
  const CodeOptions& o;
  const BaselineOptions& bo;
  const int32_t T;
  const double dt;
  const double turn_threshold;
  std::vector<BoxAxes>& placed;
  std::vector<Track>& tracks;
  std::vector<std::pair<Vec2, double>>& sample_buffer;
  scene::Agent& scratch;

  // The row and what its code asks for.
  const codes::SceneCodes& scene_codes;
  const size_t row;
  const VehicleCode& vc;
  bool is_ego = false;
  int direction = 0;
  bool is_stop = false;
  int want = 0;  // wanted turn: +1 left, -1 right, 0 none
  bool lane_change = false;
  double lc_sign = 1.0;
  BaselineVehicleReport rep;
  InteractionTarget it;
  std::vector<Motion> motions;  // the bin centre first, then the alternatives
  double travel = 0.0;          // the longest distance travelled
  Vec2 target{0, 0};
  double ring_lo = 0.0, ring_hi = 0.0;  // the distance bin's annulus with a margin

  // Candidate lanes, starts and routes.
  struct LaneCand {
    size_t lane;
    double dist, s_foot, lateral;
  };
  std::vector<LaneCand> cands;
  std::vector<Start> starts;
  bool free = false;  // no lane: free starts along free_heading
  double free_heading = 0.0;
  std::vector<Route> routes;
  std::vector<std::vector<size_t>> routes_of;  // [starts] indices into routes

  // The lazy choice: cheapest lower bound first; full cost = lb + overlap term; the first
  // candidate of the code's type at each cost level wins.
  struct Best {
    std::optional<Candidate> c;
    double cost = std::numeric_limits<double>::infinity();
    int overlap_steps = 0;
  };
  Best typed, any;
  int full_evaluations = 0, classifications = 0;
  std::vector<scene::AgentState> states;
  Track cand_track;
};

}  // namespace itraj::generate::detail
