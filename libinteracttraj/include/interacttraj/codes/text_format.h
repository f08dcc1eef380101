// The codes as text, both ways: the answer format of the paper's prompt and a JSON object.
//
// Prompt answer format (what to_text prints; blank lines and prose around the blocks are fine):
//
//   Vehicle Code:
//   - 'V1': [-1, 0, 0, 4, 4, 4, 4, 4, 4, 1]
//   - 'V2': [5, 1, 0, 3, 3, 3, 3, 3, 3, 4]
//   Map Code:
//   - 'Map': [2, 2, 0, 0, -1, 1]
//   Interaction Code:
//   - 'I1': [0, 0, 0, 0, 0] | [0, 0, 0, 0, 0]
//   - 'I2': [1, 1, 1, 1, 1] | [5, 5, 0, 0, 0]
//
// JSON (what to_json prints):
//   {"map_code": [6 ints], "vehicle_codes": [[10 ints], ...],
//    "interaction_codes": [[d0..d4, p0..p4], ...]}
//
// Both parsers are strict and never evaluate anything: every row must have exactly its shape,
// length and value ranges (from CodeOptions), and every error is an itraj::Error whose message
// names the line (and for JSON the column) and says what was expected and what was found.
// Parsers check shapes and ranges only; the prompt's rules are codes/validate.h's job.
#pragma once

#include <string>

#include "interacttraj/codes/code_book.h"
#include "interacttraj/codes/codes.h"

namespace itraj::codes {

struct ParseOptions {
  /// Accept kMissing (-1) in speed and interaction samples (Psi produces it for vehicles that
  /// are not valid at a sample). Set false for LLM answers, which must fill every sample.
  bool allow_missing_samples = true;
};

/// The prompt's answer format (Vehicle Code, Map Code, Interaction Code blocks), '\n' line ends.
[[nodiscard]] std::string to_text(const SceneCodes& codes);

/// Parses the three blocks out of a text (an LLM answer). Accepted:
///   * headings "Vehicle Code:", "Map Code:", "Interaction Code:" (case-insensitive, optional
///     plural "Codes", optional markdown '#' / '*' decoration, nothing after the colon), and
///     the reference repository's "Actor Vector:", "Map Vector:", "Event Vector:";
///   * each block exactly once, in any order; blank lines inside a block;
///   * rows "- 'TAG': [ints]" ('*' bullet or double quotes also fine) with TAG V1, V2, ... in
///     order, Map (exactly one row), I1, I2, ... (or E1, E2, ...) in order, and interaction rows
///     "[5 ints] | [5 ints]";
///   * any other text before, between and after the blocks.
/// Inside a block a line that starts with '-', '*' or a quote is a row and must parse; any other
/// non-blank line ends the block. After prose has ended a block, a line shaped like a row of any
/// block (optional bullet, quoted V<n> / Map / I<n> / E<n>, ':') outside a block is an error: a
/// block's rows are contiguous. Before the first heading such lines are prose.
[[nodiscard]] SceneCodes parse_text(const std::string& text, const CodeOptions& options = {},
                                    const ParseOptions& parse_options = {});

/// JSON, one row per line: {"map_code": [...], "vehicle_codes": [[...], ...],
/// "interaction_codes": [[...], ...]}. compact = true puts it all on one line.
[[nodiscard]] std::string to_json(const SceneCodes& codes, bool compact = false);

/// Parses one JSON object with exactly the keys map_code, vehicle_codes and interaction_codes
/// (each once, any order; no other key). Integers only (no fractions or exponents). Text before
/// the first '{' and after the object's closing '}' is ignored (e.g. a ```json fence).
/// vehicle_codes and interaction_codes need at least one row (the ego's), as in the text format.
[[nodiscard]] SceneCodes parse_json(const std::string& text, const CodeOptions& options = {},
                                    const ParseOptions& parse_options = {});

}  // namespace itraj::codes
