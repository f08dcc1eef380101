// Blind suites of descriptions: each case states properties a correct answer must have
// (predicates over the codes, in JSON), not one exact code, so that several right answers pass.
// The format is the one of tests/text/blind/set1.json (its "schema" field):
//
//   {"num_vehicles": N | [a, b] | {"min": a, "max": b}}      rows, the ego included
//   {"ego": C}                                                 row 0 satisfies C
//   {"exists": C}                                              some non-ego row satisfies all of C
//   {"count": {"where": C, "min": a, "max": b}}                non-ego rows satisfying C, in [a, b]
//   {"map": M}                                                 every listed map field holds
//
// C: type, direction, start_region, final_region, initial_speed_bin, final_speed_bin,
// speed_trend ("increasing" | "decreasing" | "constant"), stopped_at_end (bool). M:
// same_direction_lanes, opposite_lanes, perpendicular_up_lanes, perpendicular_down_lanes,
// intersection_distance, ego_lane_from_right, has_intersection (bool). Values: an int (equal), a
// list (one of) or {"min", "max"} (inclusive, either optional). An unknown key is an error (a typo
// in a suite must not pass silently).
//
// bench_interpret --blind FILE runs a whole suite (docs/interpreter.md, "Blind suites").
#pragma once

#include <string>
#include <vector>

#include "interacttraj/codes/codes.h"
#include "interacttraj/text/interpreter.h"

namespace itraj::text {

struct BlindCase {
  std::string id;
  std::string category;
  std::string text;
  std::vector<std::string> predicates;  ///< each predicate as compact JSON text
};

/// Reads a suite file ({"cases": [{"id", "category", "text", "expect": [...]}, ...]}). Throws
/// itraj::Error naming the file and case on a malformed file or an unknown predicate.
[[nodiscard]] std::vector<BlindCase> load_blind_suite(const std::string& path);

struct PredicateCheck {
  std::string predicate;  ///< the predicate, compact JSON
  bool pass = false;
  std::string detail;  ///< why it failed, e.g. "no non-ego row has type 4 (closest: V2: type 1)"
};

/// Evaluates one predicate (compact JSON text of one object) against codes. Throws itraj::Error
/// for a malformed or unknown predicate.
[[nodiscard]] PredicateCheck check_predicate(const std::string& predicate_json, const codes::SceneCodes& codes);

struct BlindCaseResult {
  const BlindCase* c = nullptr;
  bool pass = true;                    ///< every predicate held under every seed run
  uint64_t failed_seed = 0;            ///< the first seed that failed
  std::vector<PredicateCheck> failed;  ///< the failed predicates under failed_seed
  InterpretResult result;              ///< the interpreter's answer under failed_seed (or the last seed)
  std::string error;                   ///< an exception from the interpreter, if any
};

/// Runs every case under seeds 0 .. seeds-1 with interpret_offline; a case passes when every
/// predicate holds under every seed.
[[nodiscard]] std::vector<BlindCaseResult> run_blind_suite(const std::vector<BlindCase>& cases, int seeds = 1,
                                                           const codes::CodeOptions& options = {},
                                                           const InterpretOptions& interpret = {});

/// The report bench_interpret --blind prints: the pass rate overall and by category, then every
/// failure with its text, the failed predicates and the codes produced.
[[nodiscard]] std::string blind_report(const std::vector<BlindCaseResult>& results, int seeds,
                                       bool list_failures = true);

}  // namespace itraj::text
