// How the interpreter names vehicles (the ego's many names, vehicles labelled by letter as accident
// reports write them, test-protocol names, words of a name no list knows), and the side a signal gives.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "interacttraj/text/interpreter.h"
#include "phrasing_check.h"

namespace itraj::test {
namespace {

TEST(Names, TheEgoByWhatMakesItTheEgo) {
  // Each names the ego, so the scene is the ego and the one other vehicle (2 rows, nothing more).
  const char* const kTwo = R"({"num_vehicles": 2})";
  expect_all({
      {"Our automated car follows a bus.", {kTwo, R"({"exists": {"start_region": 0}})"}},
      {"The automated test vehicle is overtaken by a van.", {kTwo}},
      {"A truck cuts in front of the driverless car.", {kTwo}},
      {"The vehicle under test brakes behind a lorry.", {kTwo, R"({"ego": {"speed_trend": "decreasing"}})"}},
      {"Behind the car under test a taxi waits.", {kTwo, R"({"exists": {"start_region": 3}})"}},
      {"The VUT approaches a stationary car in its lane.", {kTwo}},
      {"My blue hatchback is tailgated by a van.", {kTwo, R"({"exists": {"start_region": 3}})"}},
      {"Our own car passes a parked truck.", {kTwo}},
      {"The instrumented vehicle follows a coach at 50 km/h.", {kTwo}},
  });
}

TEST(Names, TheEgosNameInACount) {
  expect_all({
      {"Four cars, the automated vehicle among them, wait at a red light.", {R"({"num_vehicles": 4})"}},
      {"Three vehicles including the VUT drive on a two-lane road.", {R"({"num_vehicles": 3})"}},
  });
}

TEST(Names, VehiclesLabelledByLetter) {
  expect_all({
      // No other name of the ego: vehicle A is the ego, B the other.
      {"Vehicle A was travelling at 30 mph when Vehicle B pulled out in front of it and braked.",
       {R"({"num_vehicles": 2})", R"({"exists": {"start_region": 0, "speed_trend": "decreasing"}})"}},
      {"Car A is followed by car B.", {R"({"num_vehicles": 2})", R"({"exists": {"start_region": 3}})"}},
      {"Truck C overtakes car A while car B follows car A.", {R"({"num_vehicles": 3})"}},
      // The ego named otherwise: A and B are both others.
      {"The ego follows Vehicle A, and Vehicle B follows the ego.",
       {R"({"num_vehicles": 3})", R"({"exists": {"start_region": 0}})", R"({"exists": {"start_region": 3}})"}},
      // "a" as an article is not a label.
      {"A car follows a van.", {R"({"num_vehicles": 2})"}},
  });
}

TEST(Names, TestProtocolNames) {
  expect_all({
      // "SV" / "HV": the ego; "POV", "target", "GVT": another vehicle; bare nouns are names.
      {"SV follows POV; POV decelerates to a stop.",
       {R"({"num_vehicles": 2})", R"({"exists": {"start_region": 0, "stopped_at_end": true}})"}},
      {"The target brakes in front of the HV.",
       {R"({"num_vehicles": 2})", R"({"exists": {"start_region": 0, "speed_trend": "decreasing"}})"}},
      {"GVT stationary in lane, VUT approaching at 40 km/h.", {R"({"num_vehicles": 2})"}},
      // ... but "the target speed" is no vehicle.
      {"We keep to the target speed of 50 km/h behind a bus.", {R"({"num_vehicles": 2})"}},
  });
}

TEST(Names, AVehicleNamedByItsPlaceInALine) {
  expect_all({
      {"The leader slows down.", {R"({"num_vehicles": 2})", R"({"exists": {"start_region": 0}})"}},
      {"A tailgater sits close behind us.", {R"({"num_vehicles": 2})", R"({"exists": {"start_region": 3}})"}},
      {"Our follower brakes late.", {R"({"exists": {"start_region": 3}})"}},
  });
}

TEST(Names, BareNounsInTerseNotesAreNames) {
  expect_all({
      {"Truck ahead brakes. Truck stops. Ego stops behind truck.",
       {R"({"num_vehicles": 2})", R"({"exists": {"start_region": 0, "stopped_at_end": true}})"}},
      {"Lead car slows; ego follows lead car.", {R"({"num_vehicles": 2})", R"({"exists": {"start_region": 0}})"}},
  });
}

TEST(Names, IrregularVerbsAreReadNotCorrected) {
  expect_all({
      // "struck" is strike (a collision from behind), not "stuck".
      {"V2 struck V1 from behind.", {R"({"num_vehicles": 2})", R"({"exists": {"start_region": 3}})"}},
      {"A van struck our car in the rear.", {R"({"exists": {"start_region": 3}})"}},
      // "broke down": standing still.
      {"A truck broke down in our lane ahead.", {R"({"exists": {"start_region": 0, "type": 0}})"}},
      {"The bus ahead of us breaks down.", {R"({"exists": {"start_region": 0, "type": 0}})"}},
      // "stalls": stands.
      {"A learner driver stalls at the green light in front of us.", {R"({"exists": {"start_region": 0, "type": 0}})"}},
      // "drew level with": beside.
      {"A car drew level with us.", {R"({"exists": {"start_region": [1, 2, 4, 5]}})"}},
  });
}

TEST(Names, WordsOfAVehiclesNameThatNoListKnows) {
  // Unknown words between a determiner and a vehicle noun are part of its name: one vehicle, placed as said.
  expect_all({
      {"We're behind a bin lorry that keeps stopping.",
       {R"({"num_vehicles": 2})", R"({"exists": {"start_region": 0}})"}},
      {"An ice cream van is parked on our left.", {R"({"num_vehicles": 2})", R"({"exists": {"type": 0}})"}},
      {"Two removals lorries follow us.",
       {R"({"num_vehicles": 3})", R"({"count": {"min": 2, "where": {"start_region": 3}}})"}},
  });
}

TEST(Signals, TheIndicatedSideIsTheSideOfATurnOrLaneChangeLeftOpen) {
  expect_all({
      {"The vehicle ahead signals right and turns into a side road; we carry straight on.",
       {R"({"exists": {"start_region": 0, "type": 3}})", R"({"ego": {"type": 1}})"}},
      {"A car in front indicates right and changes lanes.", {R"({"exists": {"type": 5}})"}},
      {"With its right indicator on, the truck ahead turns at the junction.", {R"({"exists": {"type": 3}})"}},
      {"The bus in front puts its right blinker on and moves over.", {R"({"exists": {"type": 5}})"}},
  });
}

TEST(Spelling, EnglishWordsAreNeverCorrected) {
  // Each was "corrected" into a rule word one edit away ("fails" -> "falls", "carrier" -> "carried").
  for (const char* text : {"The car ahead fails to stop.", "A people carrier is parked ahead.",
                           "There is no chance of a gap; we follow the bus.", "A couple of cars pass us.",
                           "Two streams of traffic merge ahead.", "The lorry rejoins the carriageway ahead of us.",
                           "A van pulls out of a loading bay on our left."}) {
    const auto r = text::interpret_offline(text, {}, {});
    EXPECT_TRUE(r.corrected.empty()) << text << ": " << (r.corrected.empty() ? "" : r.corrected[0]);
  }
  // Typos are still corrected.
  const auto t = text::interpret_offline("The vehical turnes left at the intersecton.", {}, {});
  const std::vector<std::string> want = {"'vehical' read as 'vehicle'", "'turnes' read as 'turns'",
                                         "'intersecton' read as 'intersection'"};
  EXPECT_EQ(t.corrected, want);
  // "fails to stop": it does not stop.
  expect_all({{"The car ahead fails to stop.", {R"({"exists": {"start_region": 0, "stopped_at_end": false}})"}}});
}

TEST(Moves, TowardsTheEgoIsIntoItsLane) {
  expect_all({
      {"The truck in the lane to our right drifts towards us, so we brake.",
       {R"({"exists": {"start_region": [1, 2], "type": 4}})"}},
      {"A car on our left veers toward the ego.", {R"({"exists": {"start_region": [4, 5], "type": 5}})"}},
      {"A van on the left wanders towards our lane.", {R"({"exists": {"start_region": [4, 5], "type": 5}})"}},
  });
}

}  // namespace
}  // namespace itraj::test
