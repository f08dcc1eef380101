// The offline interpreter: an English description of a traffic scene -> the codes the paper's
// prompt asks an LLM for (map, vehicle and interaction codes), with no network and
// deterministically for a seed. docs/interpreter.md lists what it understands.
//
// How it works (src/text/):
//   1. a tokenizer (lower case, lemmas, numbers with units) and a small rule-based parser find
//      the vehicles mentioned ("three cars", "the red truck", "it", "vehicle 2"), what each does
//      (stop, straight, turns, lane changes, speed trends, speeds in m/s, km/h, mph), where it is
//      (ahead, behind, left, right, front left, ..., in the left lane, 20 m ahead, oncoming,
//      crossing), the interactions between them (overtake, follow, merge, cut in, yield, rear-end,
//      traffic jam) and the road (lanes, one-way/two-way, highway, intersection, T-junction, the
//      distance to it, the ego's lane);
//   2. a planner applies the prompt's rules (a turn needs an intersection, slow down before a
//      turn, no lane change off the road, a crossing vehicle only at an intersection, ...), fills
//      what the text leaves open with realistic values drawn from the seed, and lays the scene out
//      as a small kinematic sketch (positions and speeds of every vehicle over the window);
//   3. the sketch is discretised with the code book's own functions (codes/code_book.h), so the
//      codes follow every CodeOptions setting (regions, bin widths, sample interval).
// Everything it did not understand is reported, not guessed silently.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "interacttraj/codes/code_book.h"
#include "interacttraj/codes/codes.h"
#include "interacttraj/codes/validate.h"

namespace itraj::text {

struct InterpretOptions {
  /// Seed of every value the text leaves open (speeds, distances, lane counts). Same description,
  /// options and seed -> the same codes.
  uint64_t seed = 0;
  /// Chance of an intersection ahead when the text neither mentions one nor rules one out (the
  /// prompt: "If no intersection is mentioned, generate intersection scenario randomly with
  /// real-world statistics"). 0 = never. Applied only when the text says nothing about the road:
  /// a highway, a "straight road" or a described road (lane counts, one-way / two-way) gets none.
  double random_intersection_probability = 0.25;
  /// Window length [s]; the last speed sample (vehicle dim 8) is taken here. The paper's windows
  /// are 5 s (speeds at 0..4 s "including initial speed and final speed").
  double window_s = 5.0;
};

/// What interpret_offline (or llm::interpret_with_llm) made of a description.
struct InterpretResult {
  codes::SceneCodes codes;
  /// What the description says that the codes cannot hold or the interpreter could not place:
  /// first the phrases recognised but not representable ("a pedestrian (not a vehicle: the codes
  /// describe vehicles only)", "u turn (no trajectory type for a U-turn)"), then the words no rule
  /// used, in text order ("honks"), then every phrase it read but ignored (the notes that end
  /// "ignored", e.g. "'lane 2' for a truck: lanes of other vehicles are read relative to the ego's
  /// lane; ignored").
  std::vector<std::string> not_understood;
  /// What the interpreter decided, filled in or changed, one sentence each (e.g. "took 'the
  /// car' as the ego", "rule: a turn needs an intersection; added one 15-30 m ahead").
  std::vector<std::string> notes;
  /// Misspelt words read as known ones, in text order ("'intersecton' read as 'intersection'"):
  /// a word of 5+ letters no list knows, one edit (two for 7+ letters) from one known word.
  std::vector<std::string> corrected;
  /// codes::validate_codes of the codes (empty for the offline interpreter unless a bug).
  std::vector<codes::Violation> findings;
  /// Requests a rule of the prompt forbids, each with the rule it breaks (`rule`, the validator's
  /// identifier where it has one: "lane_change_left_from_leftmost_lane", "turn_needs_intersection",
  /// ...), where (a row, a map dim or the vehicle's name) and what was done instead. The codes
  /// never break the rule (they are repaired, and `notes` says how); this list says that the text
  /// asked for it. Empty when the text is consistent.
  std::vector<codes::Violation> impossible;
  /// Row -> the vehicle's name in the text ("the ego", "the red truck", "car 2 of 'three cars'").
  std::vector<std::string> labels;
  /// Arms of the intersection the text asked for: 0 none or unknown, 3 a T-junction, 4 a four-way
  /// intersection. A hint for map synthesis: the map code itself has no field for it.
  int junction_arms = 0;
};

/// The offline interpreter. Throws itraj::Error for invalid options or an empty description; a
/// description it cannot use at all still gives valid codes (the ego alone) and says so in
/// not_understood.
[[nodiscard]] InterpretResult interpret_offline(const std::string& description, const codes::CodeOptions& options = {},
                                                const InterpretOptions& interpret = {});

/// Any text -> codes interpreter, as the pipeline takes it (pipeline::scene_from_text): the offline
/// one bound to its options, or the LLM one (llm::make_interpreter, llm/interpreter.h) built by the
/// caller, so that nothing below the caller needs the llm module. Throws itraj::Error as the
/// interpreter it wraps does.
using Interpreter = std::function<InterpretResult(const std::string& description)>;

/// Human-readable report: the codes in the prompt's answer format (parse_text reads it back),
/// then "Findings:", "Impossible:", "Not understood:" and "Notes:" lists.
[[nodiscard]] std::string report_text(const InterpretResult& result);
/// The same as one JSON object: {"codes": {...codes::to_json...}, "findings": [{"where", "rule",
/// "message"}], "impossible": [{"where", "rule", "message"}], "not_understood": [...], "notes":
/// [...], "labels": [...], "junction_arms": n}.
[[nodiscard]] std::string report_json(const InterpretResult& result);

/// One line per row in words, e.g. "V2: front left, 0-15 m, parallel same, straight, speed
/// 10-12.5 -> 12.5-15 m/s; ends front". Used for the few-shot explanations and reports.
[[nodiscard]] std::vector<std::string> describe_codes(const codes::SceneCodes& codes,
                                                      const codes::CodeOptions& options = {});

}  // namespace itraj::text
