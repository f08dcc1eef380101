// The prompt's answer format and JSON: printing, strict parsing, round trips, rejections.
#include "interacttraj/codes/text_format.h"

#include <gtest/gtest.h>

#include "interacttraj/codes/extractor.h"
#include "interacttraj/core/error.h"
#include "test_util/scene_builder.h"

using namespace itraj;
using namespace itraj::codes;

namespace {

SceneCodes example() {
  SceneCodes c;
  c.map = MapCode::from_array({2, 2, 0, 0, -1, 1});
  c.vehicles.push_back(VehicleCode::from_array({-1, 0, 0, 4, 4, 4, 4, 4, 4, 1}));
  c.vehicles.push_back(VehicleCode::from_array({5, 1, 0, 3, 3, 2, 2, 3, 3, 4}));
  c.vehicles.push_back(VehicleCode::from_array({3, 0, 1, 0, -1, -1, -1, -1, -1, 0}));
  c.interactions.push_back(InteractionCode{});
  c.interactions.push_back(InteractionCode::from_array({1, 1, 1, 0, 0, 5, 5, 0, 0, 0}));
  c.interactions.push_back(InteractionCode::from_array({0, -1, -1, -1, -1, 3, -1, -1, -1, -1}));
  return c;
}

const char* const kExampleText =
    "Vehicle Code:\n"
    "- 'V1': [-1, 0, 0, 4, 4, 4, 4, 4, 4, 1]\n"
    "- 'V2': [5, 1, 0, 3, 3, 2, 2, 3, 3, 4]\n"
    "- 'V3': [3, 0, 1, 0, -1, -1, -1, -1, -1, 0]\n"
    "Map Code:\n"
    "- 'Map': [2, 2, 0, 0, -1, 1]\n"
    "Interaction Code:\n"
    "- 'I1': [0, 0, 0, 0, 0] | [0, 0, 0, 0, 0]\n"
    "- 'I2': [1, 1, 1, 0, 0] | [5, 5, 0, 0, 0]\n"
    "- 'I3': [0, -1, -1, -1, -1] | [3, -1, -1, -1, -1]\n";

// The message of the itraj::Error that f throws ("" when it does not throw).
template <typename F>
std::string error_of(F f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

std::string text_error(const std::string& text, const ParseOptions& po = {}) {
  return error_of([&] { (void)parse_text(text, CodeOptions{}, po); });
}
std::string json_error(const std::string& text) {
  return error_of([&] { (void)parse_json(text); });
}

#define EXPECT_CONTAINS(haystack, needle) \
  EXPECT_NE(std::string(haystack).find(needle), std::string::npos) << "message: " << (haystack)

}  // namespace

TEST(TextFormat, PrintsThePromptsAnswerFormat) { EXPECT_EQ(to_text(example()), kExampleText); }

TEST(TextFormat, RoundTripsTextCodesJson) {
  const SceneCodes c = example();
  EXPECT_EQ(parse_text(to_text(c)), c);
  EXPECT_EQ(parse_json(to_json(c)), c);
  EXPECT_EQ(parse_json(to_json(c, /*compact=*/true)), c);
  // text -> codes -> JSON -> codes -> text is the identity on the text.
  EXPECT_EQ(to_text(parse_json(to_json(parse_text(kExampleText)))), kExampleText);
}

TEST(TextFormat, RoundTripsPsiOutput) {
  test::SceneBuilder b(50, 0.1);
  b.straight_agent({0, 0}, 0, 10);
  b.straight_agent({20, 3.5}, 0, 8).invalidate(25, 50);
  b.straight_agent({-15, -3.5}, 0, 12);
  const SceneCodes c = extract_codes(b.build());
  ASSERT_EQ(c.vehicles.size(), 3u);
  EXPECT_EQ(parse_text(to_text(c)), c);
  EXPECT_EQ(parse_json(to_json(c)), c);
}

TEST(TextFormat, JsonLayout) {
  SceneCodes c;
  c.vehicles.push_back(VehicleCode::from_array({-1, 0, 0, 4, 4, 4, 4, 4, 4, 1}));
  c.interactions.push_back(InteractionCode{});
  EXPECT_EQ(to_json(c, true),
            "{\"map_code\": [1, 0, 0, 0, -1, 1], \"vehicle_codes\": [[-1, 0, 0, 4, 4, 4, 4, 4, 4, 1]], "
            "\"interaction_codes\": [[0, 0, 0, 0, 0, 0, 0, 0, 0, 0]]}");
  EXPECT_EQ(
      to_json(c),
      "{\n  \"map_code\": [1, 0, 0, 0, -1, 1],\n  \"vehicle_codes\": [\n    [-1, 0, 0, 4, 4, 4, 4, 4, 4, 1]\n  ],\n"
      "  \"interaction_codes\": [\n    [0, 0, 0, 0, 0, 0, 0, 0, 0, 0]\n  ]\n}");
}

TEST(TextFormat, ToleratesProseBlankLinesDecorationAndOrder) {
  // A typical LLM answer: Summary/Explanation prose, blank lines between rows (as in the
  // prompt), bold headings, double quotes, CRLF, the Map block last, prose after.
  const std::string answer =
      "Summary: two cars; the second changes lanes to the left.\r\n"
      "Explanation: V2 starts at the front left ('V2' is 15-30 m away).\r\n"
      "\r\n"
      "**Vehicle Code:**\r\n"
      "\r\n"
      "- 'V1': [-1, 0, 0, 4, 4, 4, 4, 4, 4, 1]\r\n"
      "\r\n"
      "- \"V2\": [5,1,0,3,3,2,2,3,3,4]\r\n"
      "\r\n"
      "### Interaction Code:\r\n"
      "* 'I1': [0, 0, 0, 0, 0] | [0, 0, 0, 0, 0]\r\n"
      "- 'I2':[1, 1, 1, 0, 0]|[5, 5, 0, 0, 0]\r\n"
      "Map codes:\r\n"
      "- 'Map': [2, 2, 0, 0, -1, 1]\r\n"
      "These codes describe the scene.\r\n";
  const SceneCodes c = parse_text(answer);
  ASSERT_EQ(c.vehicles.size(), 2u);
  EXPECT_EQ(c.vehicles[1].to_array(), (std::array<int, 10>{5, 1, 0, 3, 3, 2, 2, 3, 3, 4}));
  EXPECT_EQ(c.interactions[1].to_array(), (std::array<int, 10>{1, 1, 1, 0, 0, 5, 5, 0, 0, 0}));
  EXPECT_EQ(c.map.to_array(), (std::array<int, 6>{2, 2, 0, 0, -1, 1}));
}

TEST(TextFormat, AcceptsTheReferenceRepositorysVocabulary) {
  const SceneCodes c = parse_text(
      "Actor Vector:\n- 'V1': [-1, 0, 0, 8, 8, 8, 8, 8, 8, 1]\n- 'V2': [5, 3, 0, 5, 5, 5, 5, 5, 5, 1]\n"
      "Map Vector:\n- 'Map': [4, 4, 2, 2, 3, 3]\n"
      "Event Vector:\n- 'E1': [0, 0, 0, 0, 0] | [0, 0, 0, 0, 0]\n- 'E2': [3, 3, 3, 3, 3] | [2, 2, 2, 2, 2]\n");
  EXPECT_EQ(c.vehicles.size(), 2u);
  EXPECT_EQ(c.map.ego_lane, 3);
  EXPECT_EQ(c.interactions[1].region[0], 2);
}

TEST(TextFormat, RejectsMalformedRowsNamingTheLine) {
  // Line 3 has 9 values.
  EXPECT_CONTAINS(
      text_error("Vehicle Code:\n- 'V1': [-1, 0, 0, 4, 4, 4, 4, 4, 4, 1]\n- 'V2': [5, 1, 0, 3, 3, 2, 2, 3, 3]\n"),
      "line 3: 'V2' row: expected 10 integers in the list, found 9");
  // A fraction.
  EXPECT_CONTAINS(text_error("Map Code:\n- 'Map': [2, 2, 0, 0, -1, 1.5]\n"),
                  "line 2: expected an integer (no fraction or exponent), found '1.5]'");
  // Speed 9 > 8.
  EXPECT_CONTAINS(text_error("Vehicle Code:\n- 'V1': [-1, 0, 0, 9, 4, 4, 4, 4, 4, 1]\n"),
                  "line 2: 'V1' row: dim 3 (speed at sample 0) must be in [0, 8] or -1 (missing), found 9");
  // Distance 4 > 3 (60 m in 15 m bins).
  EXPECT_CONTAINS(text_error("Vehicle Code:\n\n- 'V1': [-1, 4, 0, 4, 4, 4, 4, 4, 4, 1]\n"),
                  "line 3: 'V1' row: dim 1 (distance)");
  // Rows out of order.
  EXPECT_CONTAINS(
      text_error("Vehicle Code:\n- 'V1': [-1, 0, 0, 4, 4, 4, 4, 4, 4, 1]\n- 'V3': [5, 1, 0, 3, 3, 2, 2, 3, 3, 4]\n"),
      "line 3: expected row 'V2' in the Vehicle Code block, found 'V3'");
  // The interaction row needs '|'.
  EXPECT_CONTAINS(text_error("Interaction Code:\n- 'I1': [0, 0, 0, 0, 0] [0, 0, 0, 0, 0]\n"),
                  "line 2: expected '|' between the distance and the region lists");
  // Trailing text after the list.
  EXPECT_CONTAINS(text_error("Map Code:\n- 'Map': [2, 2, 0, 0, -1, 1] # ego road\n"), "line 2: expected end of line");
  // Unquoted tag.
  EXPECT_CONTAINS(text_error("Map Code:\n- Map: [2, 2, 0, 0, -1, 1]\n"), "line 2: expected a quoted row name");
  // Wrong tag in the map block, and a second map row.
  EXPECT_CONTAINS(text_error("Map Code:\n- 'V1': [2, 2, 0, 0, -1, 1]\n"), "line 2: expected row 'Map'");
  EXPECT_CONTAINS(text_error("Map Code:\n- 'Map': [2, 2, 0, 0, -1, 1]\n- 'Map': [2, 2, 0, 0, -1, 1]\n"),
                  "line 3: a second row in the Map Code block");
  // Map dim 5 (ego lane) must be >= 1.
  EXPECT_CONTAINS(text_error("Map Code:\n- 'Map': [2, 2, 0, 0, -1, 0]\n"), "dim 5 (ego lane) must be in [1, 10]");
  // Overflow-sized integers and a trailing comma.
  EXPECT_CONTAINS(text_error("Map Code:\n- 'Map': [2, 2, 0, 0, -1, 99999999999]\n"), "at most 6 digits");
  EXPECT_CONTAINS(text_error("Map Code:\n- 'Map': [2, 2, 0, 0, -1, 1,]\n"), "line 2: expected an integer");
}

TEST(TextFormat, RejectsMissingDuplicateAndEmptyBlocks) {
  const std::string v = "Vehicle Code:\n- 'V1': [-1, 0, 0, 4, 4, 4, 4, 4, 4, 1]\n";
  const std::string m = "Map Code:\n- 'Map': [1, 0, 0, 0, -1, 1]\n";
  const std::string i = "Interaction Code:\n- 'I1': [0, 0, 0, 0, 0] | [0, 0, 0, 0, 0]\n";
  EXPECT_EQ(text_error(v + m + i), "");
  EXPECT_CONTAINS(text_error(v + m), "no 'Interaction Code:' block found in 5 lines");
  EXPECT_CONTAINS(text_error(v + m + i + v), "line 7: a second 'Vehicle Code:' block (the first is at line 1)");
  EXPECT_CONTAINS(text_error("Vehicle Code:\nThe ego drives straight.\n" + m + i),
                  "line 1: the 'Vehicle Code:' block has no rows");
  EXPECT_CONTAINS(text_error(""), "no 'Vehicle Code:' block found");
  // "Vehicle Code: A list of ..." (text after the colon) is prose, not a heading.
  EXPECT_CONTAINS(text_error("Vehicle Code: A list of codes\n- 'V1': [-1, 0, 0, 4, 4, 4, 4, 4, 4, 1]\n" + m + i),
                  "no 'Vehicle Code:' block found");
}

TEST(TextFormat, RejectsARowAfterProseThatEndedItsBlock) {
  const std::string m = "Map Code:\n- 'Map': [2, 2, 0, 0, -1, 1]\n";
  const std::string i =
      "Interaction Code:\n- 'I1': [0, 0, 0, 0, 0] | [0, 0, 0, 0, 0]\n- 'I2': [1, 1, 1, 0, 0] | [5, 5, 0, 0, 0]\n";
  // Line 3 (prose) ends the Vehicle Code block; V2 on line 4 used to be dropped silently.
  EXPECT_CONTAINS(text_error("Vehicle Code:\n- 'V1': [-1, 0, 0, 4, 4, 4, 4, 4, 4, 1]\nNow the second car:\n"
                             "- 'V2': [5, 1, 0, 3, 3, 2, 2, 3, 3, 4]\n" +
                             m + i),
                  "line 4: row 'V2' comes after the 'Vehicle Code:' block ended at line 3 (prose between rows is "
                  "not allowed; keep each block's rows contiguous");
  // Any row shape counts ('*' bullet, double quotes, no bullet): an 'I2' row on line 6 after the
  // prose on line 4 ended the Interaction block (blank lines 3 and 5 do not end it or excuse it).
  const std::string v = "Vehicle Code:\n- 'V1': [-1, 0, 0, 4, 4, 4, 4, 4, 4, 1]\n";
  EXPECT_CONTAINS(text_error("Interaction Code:\n* \"I1\": [0, 0, 0, 0, 0] | [0, 0, 0, 0, 0]\n\nThe second one:\n\n"
                             "'I2': [1, 1, 1, 0, 0] | [5, 5, 0, 0, 0]\n" +
                             v + m),
                  "line 6: row 'I2' comes after the 'Interaction Code:' block ended at line 4");
  // After the last block, a row-shaped line is an error too (line 7 ends the Map block).
  EXPECT_CONTAINS(text_error(v + "Interaction Code:\n- 'I1': [0, 0, 0, 0, 0] | [0, 0, 0, 0, 0]\n" + m +
                             "Map row repeated:\n- 'Map': [2, 2, 0, 0, -1, 1]\n"),
                  "line 8: row 'Map' comes after the 'Map Code:' block ended at line 7");
  // Still prose: bullets without a quoted row tag and ':' after a block (report_text's lists),
  // and row-shaped lines before the first heading (e.g. the prompt's template echoed back).
  const std::string ok = "Template:\n- 'V1': [,,,,,,,,,]\n" + v + "Notes on V1:\n- The ego drives straight.\n" + m + i +
                         "Not understood:\n  * 'V2' is a truck\n  * V2[0] region\n- \"Map\" is fine\n";
  EXPECT_EQ(text_error(ok), "");
  EXPECT_EQ(parse_text(ok).vehicles.size(), 1u);
}

TEST(TextFormat, EgoOnlyCodesRoundTripThroughTextAndJson) {
  // The smallest code set both parsers accept: one vehicle (the ego), its interaction row, a map.
  SceneCodes c;
  c.map = MapCode::from_array({2, 2, 0, 0, -1, 1});
  c.vehicles.push_back(VehicleCode::from_array({-1, 0, 0, 4, 4, 4, 4, 4, 4, 1}));
  c.interactions.push_back(InteractionCode{});
  const std::string text = to_text(c);
  EXPECT_EQ(text,
            "Vehicle Code:\n- 'V1': [-1, 0, 0, 4, 4, 4, 4, 4, 4, 1]\nMap Code:\n- 'Map': [2, 2, 0, 0, -1, 1]\n"
            "Interaction Code:\n- 'I1': [0, 0, 0, 0, 0] | [0, 0, 0, 0, 0]\n");
  EXPECT_EQ(parse_text(text), c);
  EXPECT_EQ(parse_json(to_json(c)), c);
  EXPECT_EQ(parse_json(to_json(c, /*compact=*/true)), c);
  // Across formats: text -> codes -> JSON -> codes -> text.
  EXPECT_EQ(to_text(parse_json(to_json(parse_text(text)))), text);
}

TEST(TextFormat, NeverEvaluatesAnything) {
  EXPECT_CONTAINS(text_error("Vehicle Code:\n- 'V1': __import__('os').system('rm -rf /')\n"),
                  "line 2: expected '[' opening the list");
  EXPECT_CONTAINS(text_error("Vehicle Code:\n- 'V1': [1+1, 0, 0, 4, 4, 4, 4, 4, 4, 1]\n"),
                  "line 2: expected ',' or ']'");
}

TEST(TextFormat, MissingSamplesCanBeForbidden) {
  ParseOptions strict;
  strict.allow_missing_samples = false;
  std::string t = kExampleText;
  EXPECT_CONTAINS(text_error(t, strict), "line 4: 'V3' row: dim 4 (speed at sample 1) must be in [0, 8], found -1");
  // The ego's region -1 is the ego sentinel, not a missing sample: fine even when strict.
  EXPECT_EQ(
      text_error("Vehicle Code:\n- 'V1': [-1, 0, 0, 4, 4, 4, 4, 4, 4, 1]\nMap Code:\n- 'Map': [1, 0, 0, 0, -1, 1]\n"
                 "Interaction Code:\n- 'I1': [0, 0, 0, 0, 0] | [0, 0, 0, 0, 0]\n",
                 strict),
      "");
}

TEST(TextFormat, AblationRangesComeFromTheOptions) {
  // With 8 regions region 7 is fine, with the default 6 it is not.
  const std::string t =
      "Vehicle Code:\n- 'V1': [-1, 0, 0, 4, 4, 4, 4, 4, 4, 1]\n- 'V2': [7, 0, 0, 4, 4, 4, 4, 4, 4, 1]\n"
      "Map Code:\n- 'Map': [1, 0, 0, 0, -1, 1]\nInteraction Code:\n"
      "- 'I1': [0, 0, 0, 0, 0] | [0, 0, 0, 0, 0]\n- 'I2': [5, 5, 5, 5, 5] | [7, 7, 7, 7, 7]\n";
  CodeOptions o;
  o.num_regions = 8;
  o.interaction_distance_gap_m = 10;  // 0..5
  EXPECT_NO_THROW((void)parse_text(t, o));
  EXPECT_CONTAINS(text_error(t), "line 3: 'V2' row: dim 0 (region) must be in [-1, 5], found 7");
}

TEST(JsonFormat, ToleratesFencesAndRejectsWithLineAndColumn) {
  const std::string good = "```json\n" + to_json(example()) + "\n```\nDone.";
  EXPECT_EQ(parse_json(good), example());
  // Row 1 of vehicle_codes has 9 values; the row starts on line 4, column 5.
  EXPECT_CONTAINS(
      json_error("{\n  \"map_code\": [1, 0, 0, 0, -1, 1],\n  \"vehicle_codes\": [[-1, 0, 0, 4, 4, 4, 4, 4, 4, 1],\n"
                 "    [5, 1, 0, 3, 3, 2, 2, 3, 3]],\n  \"interaction_codes\": []\n}"),
      "line 4, column 5: vehicle_codes[1]: expected 10 integers, found 9");
  EXPECT_CONTAINS(json_error("{\"map_code\": [1, 0, 0, 0, -1, 1], \"vehicle_codes\": [], \"extra\": 1}"),
                  "line 1, column 56: unknown key \"extra\"");
  EXPECT_CONTAINS(json_error("{\"map_code\": [1, 0, 0, 0, -1, 1.0]}"),
                  "line 1, column 31: expected an integer (no fraction");
  EXPECT_CONTAINS(json_error("{\"map_code\": [1, 0, 0, 0, -1, 1], \"map_code\": [1, 0, 0, 0, -1, 1]}"),
                  "a second \"map_code\" key");
  EXPECT_CONTAINS(json_error("{\"map_code\": [1, 0, 0, 0, -1, 1], \"vehicle_codes\": []}"),
                  "the object has no \"interaction_codes\" key");
  EXPECT_CONTAINS(json_error("{\"map_code\": [1, 0, 0, 0, -1, 1],}"), "expected a quoted key");
  EXPECT_CONTAINS(json_error("{\"map_code\": [1, 0, 0, 0, -1, 1]\n\"vehicle_codes\": []}"),
                  "line 2, column 1: expected ',' or '}'");
  EXPECT_CONTAINS(json_error("no json here"), "expected a JSON object '{'");
  EXPECT_CONTAINS(json_error("{\"map_code\": [1, 0, 0, 0, 9, 1]}"),
                  "map_code: dim 4 (distance to intersection) must be in [-1, 3]");
  EXPECT_CONTAINS(json_error("{\"map_code\": [1, 0, 0, 0, -1, 01]}"), "without leading zeros");
  EXPECT_CONTAINS(json_error("{\"interaction_codes\": [[0, 0, 0, 0, 0, 0, 0, 0, 0, 6]]}"),
                  "interaction_codes[0]: dim 9 (region at sample 4) must be in [0, 5]");
}

TEST(JsonFormat, RejectsEmptyRowListsAsTheTextFormatDoes) {
  // The text format has no way to write a block without rows ("the 'Vehicle Code:' block has no
  // rows"), and the ego's rows are required, so JSON rejects [] too, at the '[' (column 44 and 67:
  // 1-based offsets of the two "[]" in the input).
  const std::string none = "{\"map_code\":[2,2,0,0,-1,1],\"vehicle_codes\":[],\"interaction_codes\":[]}";
  EXPECT_CONTAINS(json_error(none),
                  "line 1, column 44: vehicle_codes: expected at least the ego row 'V1', found 0 rows");
  const std::string no_interactions =
      "{\"map_code\":[2,2,0,0,-1,1],\"vehicle_codes\":[[-1,0,0,4,4,4,4,4,4,1]],\"interaction_codes\":[]}";
  EXPECT_CONTAINS(json_error(no_interactions),
                  "line 1, column 89: interaction_codes: expected at least the ego row 'I1', found 0 rows");
  // to_text of such values is exactly what parse_text rejects.
  SceneCodes c;
  c.map = MapCode::from_array({2, 2, 0, 0, -1, 1});
  EXPECT_CONTAINS(text_error(to_text(c)), "line 1: the 'Vehicle Code:' block has no rows");
  c.vehicles.push_back(VehicleCode::from_array({-1, 0, 0, 4, 4, 4, 4, 4, 4, 1}));
  EXPECT_CONTAINS(text_error(to_text(c)), "line 5: the 'Interaction Code:' block has no rows");
  // With the ego's rows both parse.
  EXPECT_EQ(json_error("{\"map_code\":[2,2,0,0,-1,1],\"vehicle_codes\":[[-1,0,0,4,4,4,4,4,4,1]],"
                       "\"interaction_codes\":[[0,0,0,0,0,0,0,0,0,0]]}"),
            "");
}
