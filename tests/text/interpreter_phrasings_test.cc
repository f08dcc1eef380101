// The kinds of description blind set 3 showed the interpreter missing (issue 14, third round), each
// with phrasings of its own (other word orders, synonyms, spellings, numbers in words, the ego acted
// upon, counts with and without the ego), checked with the blind-suite predicates under seeds 0-4.
// None of these sentences is from a blind set.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "interacttraj/text/blind_suite.h"
#include "interacttraj/text/interpreter.h"
#include "phrasing_check.h"

using namespace itraj;

using itraj::test::expect_all;
using itraj::test::Want;

TEST(Phrasings, LaneNumberingWithoutTheUsualWords) {
  expect_all({
      // "the leftmost / middle (one) of N lanes", "the right lane of three".
      {"We are in the rightmost of three lanes going our way.",
       {R"({"map": {"same_direction_lanes": 3, "ego_lane_from_right": 1}})"}},
      {"The ego drives in the middle one of three lanes heading the same way.",
       {R"({"map": {"same_direction_lanes": 3, "ego_lane_from_right": 2}})"}},
      {"We drive in the right lane of three.", {R"({"map": {"same_direction_lanes": 3, "ego_lane_from_right": 1}})"}},
      // Ordinals counted from a side, with "counting" / "counted", and with no "lane" at all.
      {"I'm in the second lane counting from the left of a three-lane one-way road.",
       {R"({"map": {"same_direction_lanes": 3, "ego_lane_from_right": 2}})"}},
      {"On a five-lane one-way street I am fourth from the left.",
       {R"({"map": {"same_direction_lanes": 5, "ego_lane_from_right": 2}})"}},
      {"Our car occupies lane one counted from the left on a four lane one-way street.",
       {R"({"map": {"same_direction_lanes": 4, "ego_lane_from_right": 4}})"}},
      // Lanes of a compass direction are the ego's; "N for the oncoming traffic".
      {"Of the three southbound lanes we use lane 2 counted from the right.",
       {R"({"map": {"same_direction_lanes": 3, "ego_lane_from_right": 2}})"}},
      {"There are two lanes in our direction and one for the oncoming traffic.",
       {R"({"map": {"same_direction_lanes": 2, "opposite_lanes": 1}})"}},
      {"The junction is 12 m ahead of us and we turn left there.",
       {R"({"ego": {"type": 2}})", R"({"map": {"intersection_distance": 0}})"}},
  });
}

TEST(Phrasings, LaneChangesOfTheEgoAndOfOthers) {
  expect_all({
      {"The ego does a right lane change on a three-lane one-way road.", {R"({"ego": {"type": 5}})"}},
      {"Our car moves one lane further to the right.", {R"({"ego": {"type": 5}})"}},
      // A vehicle placed some lanes over, then changing one lane.
      {"A truck two lanes over to our left moves one lane to the right.",
       {R"({"exists": {"type": 5, "direction": 0, "start_region": [0, 4, 5]}})",
        R"({"map": {"same_direction_lanes": {"min": 3}}})"}},
      {"The van ahead drifts over into the lane on its left.", {R"({"exists": {"type": 4, "start_region": 0}})"}},
      {"An oncoming bus moves over into the lane on its left on a road with two lanes each way.",
       {R"({"exists": {"type": 4, "direction": 1}})"}},
      // "does the same": the previous subject's action, in one sentence.
      {"We change lanes to the left and the truck behind us does the same.",
       {R"({"ego": {"type": 4}})", R"({"exists": {"type": 4, "start_region": [2, 3, 4]}})"}},
      // A follower that follows into the new lane changes lanes too.
      {"A motorbike follows us, and as we move into the right lane it follows us into the new lane.",
       {R"({"ego": {"type": 5}})", R"({"exists": {"type": 5, "start_region": 3}})"}},
  });
}

TEST(Phrasings, CutInsAndRampsActedOnTheEgo) {
  expect_all({
      {"A hatchback darts in front of us from the left.",
       {R"({"exists": {"type": 5, "start_region": [0, 4, 5], "final_region": 0}})"}},
      {"A bus in the lane to our left overtakes us and then cuts in front of us.",
       {R"({"exists": {"type": 5, "start_region": [3, 4, 5], "final_region": 0}})"}},
      // The ego on a ramp: "into the left lane" from a ramp on the left is a move to the right.
      {"We are on the slip road on the left and merge into the left lane of the motorway.",
       {R"({"ego": {"type": 5}})", R"({"map": {"has_intersection": false}})"}},
      {"A lorry coming down the on-ramp on our left joins the main road ahead of us.",
       {R"({"exists": {"type": 5, "start_region": [0, 4, 5], "final_region": 0}})"}},
      {"The ego is rear-ended by a van while it is waiting at the lights.",
       {R"({"ego": {"initial_speed_bin": 0}})", R"({"exists": {"start_region": 3}})"}},
      {"A pickup is sitting on our tail.", {R"({"exists": {"start_region": 3, "direction": 0}})"}},
      // Passing the ego on a motorway: the ego drives slow enough for the passer to get ahead.
      {"On the motorway a lorry overtakes us on the left.",
       {R"({"exists": {"start_region": [3, 4], "final_region": [0, 5]}})"}},
  });
}

TEST(Phrasings, QueuePositionsAndStandingQueues) {
  expect_all({
      {"We wait at a red light, fourth car in the line.",
       {R"({"ego": {"type": 0}})", R"({"count": {"where": {"start_region": 0, "type": 0}, "min": 3, "max": 3}})"}},
      {"I am first in the queue at the lights, with a van waiting behind me.",
       {R"({"ego": {"type": 0}})", R"({"exists": {"start_region": 3, "type": 0}})",
        R"({"map": {"intersection_distance": {"max": 1}}})"}},
      {"We stop at the stop line with three cars stopped behind us.",
       {R"({"count": {"where": {"start_region": 3, "type": 0}, "min": 3}})"}},
      // Two objects of one placement: both ahead, both waiting with the ego.
      {"We wait at the lights behind a van and a lorry.",
       {R"({"ego": {"type": 0}})", R"({"count": {"where": {"start_region": 0, "type": 0}, "min": 2}})"}},
      // "a queue" as a noun is a place, not "queues behind"; "join the back of it": behind the group.
      {"There is a short queue at the lights, four cars, none of them moving, and we slow down to join the back of "
       "it.",
       {R"({"count": {"where": {"start_region": 0, "type": 0}, "min": 4}})",
        R"({"ego": {"speed_trend": "decreasing"}})"}},
  });
}

TEST(Phrasings, CountsWithAndWithoutTheEgo) {
  expect_all({
      {"There are three cars near us.", {R"({"num_vehicles": 4})"}},
      {"There are two trucks around the ego.", {R"({"num_vehicles": 3})"}},
      {"Every car around us - three of them - waits.",
       {R"({"num_vehicles": 4})", R"({"count": {"where": {"type": 0}, "min": 3, "max": 3}})"}},
      {"We are the only car on the road.", {R"({"num_vehicles": 1})"}},
      {"Every car behind us, three in total, slows down.",
       {R"({"num_vehicles": 4})",
        R"({"count": {"where": {"start_region": 3, "speed_trend": "decreasing"}, "min": 3}})"}},
      {"Besides us, the scene has a truck, two vans and a bus.", {R"({"num_vehicles": 5})"}},
      {"Half a dozen cars, ours included, drive along the road.", {R"({"num_vehicles": 6})"}},
      {"Nobody else is on the road and we turn left.", {R"({"num_vehicles": 1})", R"({"ego": {"type": 2}})"}},
      {"We're alone on the motorway.", {R"({"num_vehicles": 1})"}},
      {"The ego drives with no other traffic around.", {R"({"num_vehicles": 1})"}},
      {"A car drives on each side of us.",
       {R"({"num_vehicles": 3})", R"({"exists": {"start_region": [1, 2]}})",
        R"({"exists": {"start_region": [4, 5]}})"}},
      {"At the junction there is cross traffic from both sides.",
       {R"({"exists": {"direction": 2}})", R"({"exists": {"direction": 3}})"}},
      {"We wait at the crossroads while one van comes from the left and another comes from the right.",
       {R"({"exists": {"direction": 2}})", R"({"exists": {"direction": 3}})"}},
      // A number word with its noun left out, before a verb, a place or a participle (found after
      // set 4): "one is behind us", "and two behind", "one on each side"; "in total" stays a count.
      {"One truck is ahead of us and one is behind us.",
       {R"({"num_vehicles": 3})", R"({"exists": {"start_region": 0}})", R"({"exists": {"start_region": 3}})"}},
      {"Three vans are ahead of us and two behind.",
       {R"({"num_vehicles": 6})", R"({"count": {"where": {"start_region": 0}, "min": 3, "max": 3}})",
        R"({"count": {"where": {"start_region": 3}, "min": 2, "max": 2}})"}},
      {"We are hemmed in: one car in front, one behind and one on each side.",
       {R"({"num_vehicles": 5})", R"({"exists": {"start_region": 0}})", R"({"exists": {"start_region": 3}})",
        R"({"exists": {"start_region": [4, 5]}})", R"({"exists": {"start_region": [1, 2]}})"}},
      // A count "besides us" / "apart from me" before a colon: the ego plus them (found after set 4).
      {"Two cars besides ours: a sedan ahead of us and a van behind us.",
       {R"({"num_vehicles": 3})", R"({"exists": {"start_region": 0}})", R"({"exists": {"start_region": 3}})"}},
      {"Three vehicles apart from me in total.", {R"({"num_vehicles": 4})"}},
  });
}

TEST(Phrasings, FollowingAndLeading) {
  expect_all({
      {"We tail a van at 40 km/h.",
       {R"({"ego": {"initial_speed_bin": 4}})", R"({"exists": {"start_region": 0, "initial_speed_bin": 4}})"}},
      {"Three cars in a line: a truck leads and a van follows us.",
       {R"({"num_vehicles": 3})", R"({"exists": {"start_region": 0}})", R"({"exists": {"start_region": 3}})"}},
      {"A bus and a lorry come from the opposite direction. The bus turns left at the junction, while the lorry "
       "carries on.",
       {R"({"exists": {"direction": 1, "type": 2}})", R"({"exists": {"direction": 1, "type": 1}})"}},
      {"There is a car ahead and a van behind us; everyone keeps going straight.",
       {R"({"ego": {"type": 1}})", R"({"count": {"where": {"type": 1}, "min": 2}})"}},
      {"We follow a bus at 30 km/h, both of us holding that speed.",
       {R"({"exists": {"start_region": 0, "initial_speed_bin": 3, "final_speed_bin": 3, "speed_trend": "constant"}})"}},
      // "It then merges": "then" between a subject and its verb.
      {"A van appears on our left. It then moves into our lane in front of us, and we keep going.",
       {R"({"exists": {"type": 5, "final_region": 0}})"}},
      // A speed-up is kept: by an overtaker, and by a vehicle ahead of a fast ego.
      {"A motorbike accelerates past us on the left.",
       {R"({"exists": {"start_region": [3, 4], "final_region": [0, 5], "speed_trend": "increasing"}})"}},
      {"We cruise at 19 m/s and the truck ahead of us speeds up.",
       {R"({"exists": {"start_region": 0, "speed_trend": "increasing"}})"}},
      {"From a standstill our car accelerates to 20 km/h.",
       {R"({"ego": {"initial_speed_bin": 0, "final_speed_bin": 2, "speed_trend": "increasing"}})"}},
      // A speed after "doing" / "going" / "travelling" is its noun's, also when the noun is an
      // object (found after set 4); a bare "at 40 km/h" stays the subject's (the first case above).
      {"Our car is going 90 km/h when it passes a tractor doing 20 km/h.",
       {R"({"ego": {"initial_speed_bin": {"min": 8}}})", R"({"exists": {"initial_speed_bin": 2}})"}},
      {"We overtake a truck travelling at 50 km/h.",
       {R"({"ego": {"initial_speed_bin": {"min": 6}}})", R"({"exists": {"initial_speed_bin": 5}})"}},
      // A follower whose speed changes lends the leader no speed (found after set 4): here the
      // braking read into the ego stays the lorry's too, instead of the lorry holding 60 km/h.
      {"Our car trails a lorry that brakes from 60 km/h to 30 km/h, and we brake behind it.",
       {R"({"exists": {"start_region": 0, "initial_speed_bin": 6, "speed_trend": "decreasing"}})"}},
  });
}

TEST(Phrasings, ShortTyposAndInformalSpellingsAreReadAndReported) {
  expect_all({
      {"teh car in front of me turns lft at the junction", {R"({"exists": {"type": 2, "start_region": 0}})"}},
      {"Im waiting at teh lites", {R"({"ego": {"type": 0}})", R"({"map": {"has_intersection": true}})"}},
      {"gonna change lanes to teh right", {R"({"ego": {"type": 5}})"}},
      // A verb inflected wrongly is that verb; an inflection of a known word is no typo.
      {"The van ahead of us stoped.", {R"({"exists": {"type": 0, "start_region": 0}})"}},
      {"the ego turnes left at the junction", {R"({"ego": {"type": 2}})"}},
      {"Three cars besides ours drive a little closer.", {R"({"num_vehicles": 4})"}},
  });
  EXPECT_TRUE(text::interpret_offline("There is a short queue at the lights.").corrected.empty());
  const auto r = text::interpret_offline("Im waiting at teh lites");
  const std::vector<std::string> want = {"'im' read as 'i am'", "'teh' read as 'the'", "'lites' read as 'lights'"};
  EXPECT_EQ(r.corrected, want);
  // A U-turn is still not read as "you turn".
  EXPECT_FALSE(text::interpret_offline("The ego makes a U-turn.").not_understood.empty());
}

// ---- The kinds of description blind set 5 showed missing (docs/interpreter.md "Fixes after set 5"),
// with sentences of their own (none is from a blind set).

TEST(Phrasings, LaneNumberingOfAndFromEitherSide) {
  expect_all({
      // "lane N of M" / "out of M", counted from the right unless the sentence counts from the left,
      // before or after the lane.
      {"Counting lanes from the left, the ego sits in lane 1 of a three-lane one-way road.",
       {R"({"map": {"same_direction_lanes": 3, "ego_lane_from_right": 3}})"}},
      {"We drive in lane 3 out of 4.", {R"({"map": {"same_direction_lanes": 4, "ego_lane_from_right": 3}})"}},
      {"The test car takes lane one of three, numbering from the left.",
       {R"({"map": {"same_direction_lanes": 3, "ego_lane_from_right": 3}})"}},
      // The count of lanes with its direction between the number and "lanes".
      {"The AV is in the second lane from the left of four same-direction lanes.",
       {R"({"map": {"same_direction_lanes": 4, "ego_lane_from_right": 3}})"}},
      {"Our car is on a road with two lanes our way and two more lanes of oncoming traffic.",
       {R"({"map": {"same_direction_lanes": 2, "opposite_lanes": 2}})"}},
      {"There are three lanes in our direction beside a two-lane opposing carriageway.",
       {R"({"map": {"same_direction_lanes": 3, "opposite_lanes": 2}})"}},
      // A lane word after a verb of place.
      {"Our car occupies the leftmost lane of a one-way road with four lanes.",
       {R"({"map": {"same_direction_lanes": 4, "ego_lane_from_right": 4}})"}},
      // The lanes of the cross street: "on every road", "the side road has ...".
      {"At this crossroads there are two lanes each way on every road, and the ego turns right.",
       {R"({"map": {"perpendicular_up_lanes": 2, "perpendicular_down_lanes": 2}})", R"({"ego": {"type": 3}})"}},
      {"We wait at a junction; the side road has one lane each way.",
       {R"({"map": {"perpendicular_up_lanes": 1, "perpendicular_down_lanes": 1}})"}},
  });
}

TEST(Phrasings, SidewaysMovesWithEveryVerb) {
  expect_all({
      {"The hatchback in front of us swings out to the right.", {R"({"exists": {"type": 5, "start_region": 0}})"}},
      {"A van directly ahead eases over into the lane on its left.", {R"({"exists": {"type": 4, "start_region": 0}})"}},
      {"The ego, in the middle of three lanes, moves over to the leftmost lane.", {R"({"ego": {"type": 4}})"}},
      {"We merge left because our lane is closing.", {R"({"ego": {"type": 4}})"}},
      // The stated direction of a merge with nobody named.
      {"The lane we are in ends, so the ego merges right into the next lane.", {R"({"ego": {"type": 5}})"}},
      // Into the ego's lane with the side of the move: the vehicle comes from the other side.
      {"A taxi on our right moves left into our lane ahead of us.",
       {R"({"exists": {"type": 4, "start_region": [0, 1, 2], "final_region": [0, 1]}})"}},
      {"A coupe slides right into the ego's lane.", {R"({"exists": {"type": 5}})", R"({"ego": {"type": 1}})"}},
      // "right in front of" is where, not a side.
      {"A parked bus pulls out right in front of us.", {R"({"count": {"max": 0, "where": {"type": 5}}})"}},
      // The driver is the vehicle.
      {"A reckless driver behind us swerves into the left lane.",
       {R"({"exists": {"type": 4}})", R"({"num_vehicles": 2})"}},
  });
}

TEST(Phrasings, CountsPartsOfGroupsAndNobody) {
  expect_all({
      {"Six cars including ours are on the road, two of them coming towards us.",
       {R"({"num_vehicles": 6})", R"({"count": {"min": 2, "max": 2, "where": {"direction": 1}}})"}},
      {"Spawn three cars in addition to the ego.", {R"({"num_vehicles": 4})"}},
      // A number with its noun left out before an adverb of degree and a place.
      {"Apart from us there are two other cars: one right behind us and one well ahead.",
       {R"({"num_vehicles": 3})", R"({"exists": {"start_region": 3}})", R"({"exists": {"start_region": 0}})"}},
      {"Two vehicles are present: the ego and a van parked ahead of it.",
       {R"({"num_vehicles": 2})", R"({"exists": {"type": 0, "start_region": 0}})"}},
      {"There are 4 nearby cars around the ego.", {R"({"num_vehicles": 5})"}},
      {"There are five cars on the motorway and no one changes lanes.",
       {R"({"count": {"max": 0, "where": {"type": [4, 5]}}})", R"({"ego": {"type": 1}})"}},
      {"Every car in the scene, ours included, pulls away from a standstill.",
       {R"({"ego": {"initial_speed_bin": 0, "speed_trend": "increasing"}})"}},
  });
}

TEST(Phrasings, FormerLatterAndPronounsWithTheirOwnVerb) {
  expect_all({
      {"A bus and a taxi are ahead of us. The latter turns left at the junction; the former stays stopped.",
       {R"({"exists": {"type": 2}})", R"({"exists": {"type": 0}})"}},
      {"A pickup is ahead of us, and it moves over into the right lane.",
       {R"({"exists": {"type": 5, "start_region": 0}})", R"({"ego": {"type": 1}})"}},
      {"An oncoming van approaches. When it gets to the crossroads, it turns left.",
       {R"({"exists": {"type": 2, "direction": 1}})", R"({"ego": {"type": 1}})"}},
      {"A police car approaches the ego at 30 mph.", {R"({"exists": {"initial_speed_bin": 5}})"}},
      // "stays in the left lane" after its own lane change is where it ends, not where it starts.
      {"A van is behind us. It swings out to the left and overtakes us. Then it stays in the left lane.",
       {R"({"exists": {"type": 4, "start_region": 3, "final_region": [0, 5]}})"}},
      {"We speed up hard from a standstill.", {R"({"ego": {"initial_speed_bin": 0, "speed_trend": "increasing"}})"}},
  });
}

TEST(Phrasings, StandingQueuesAndVehiclesAtTheJunction) {
  expect_all({
      {"Three trucks are lined up ahead of the ego at a stop sign.",
       {R"({"count": {"min": 3, "where": {"type": 0, "start_region": 0}}})"}},
      {"We approach the lights; a van waits at the traffic lights.",
       {R"({"exists": {"type": 0, "start_region": [0, 1, 5]}})"}},
      {"A lorry is parked facing us on the other side of the street.", {R"({"exists": {"type": 0, "direction": 1}})"}},
      // A fast overtaker stays fast when the vehicle it passes is slow or stopped.
      {"We wait at the lights while a sports car in the lane on our left zooms past us at high speed.",
       {R"({"exists": {"initial_speed_bin": {"min": 6}, "final_region": [0, 5]}})", R"({"ego": {"type": 0}})"}},
      {"We drive straight past a parked van at 40 km/h.",
       {R"({"ego": {"type": 1, "initial_speed_bin": 4}})", R"({"exists": {"type": 0}})"}},
  });
}

// The kinds of description blind set 6 showed missing (issue 14, sixth round); sentences of their own.
TEST(Phrasings, LaneCountsOfCarriagewaysAndLanesNamedByOne) {
  expect_all({
      // A carriageway is one direction's half of the road.
      {"The host vehicle drives in the right lane of a 3-lane carriageway.",
       {R"({"map": {"same_direction_lanes": 3, "ego_lane_from_right": 1}})"}},
      {"A dual carriageway with two lanes our way; we are in the left one.",
       {R"({"map": {"same_direction_lanes": 2, "ego_lane_from_right": 2}})"}},
      // "one" after lanes were named is a lane, not a vehicle.
      {"Four lanes heading our way; we're in the second one from the left.",
       {R"({"num_vehicles": 1})", R"({"map": {"same_direction_lanes": 4, "ego_lane_from_right": 3}})"}},
      {"The road has three lanes in our direction and we use the middle one.",
       {R"({"map": {"same_direction_lanes": 3, "ego_lane_from_right": 2}})"}},
      // "N more lanes to its left": that many beside the lane named.
      {"The SUT is in the rightmost lane with two more lanes to its left.",
       {R"({"map": {"same_direction_lanes": 3, "ego_lane_from_right": 1}})"}},
      // A bare "two lanes" whose left and right lanes both carry our traffic.
      {"Two lanes, nothing else around, we drive at 50 km/h in the right one.",
       {R"({"map": {"same_direction_lanes": 2, "ego_lane_from_right": 1}})"}},
      {"A van sits at 15 m/s in the left lane of a two-lane road and the AV, at 10 m/s, is in the right lane.",
       {R"({"map": {"same_direction_lanes": 2}})"}},
  });
}

TEST(Phrasings, CountsSharedOutExactAndTheEgoAmongThem) {
  expect_all({
      // The parts after a comma or a colon that add up to the group are the group's vehicles.
      {"Two trucks follow us, one right behind and one further back.",
       {R"({"num_vehicles": 3})", R"({"count": {"min": 2, "max": 2, "where": {"start_region": 3}}})"}},
      {"Four cars wait ahead of us: two in our lane and two in the right lane.", {R"({"num_vehicles": 5})"}},
      {"Three vans are parked on the right, one ahead of us and two behind.",
       {R"({"num_vehicles": 4})", R"({"count": {"min": 2, "max": 2, "where": {"start_region": [2, 3]}}})"}},
      {"We see two cars, one on each side.", {R"({"num_vehicles": 3})"}},
      // Parts that do not add up to the group are more vehicles.
      {"Four cars ahead of us and two behind.", {R"({"num_vehicles": 7})"}},
      // "exactly", a speaker before the count, "at least" after a vague count.
      {"We want exactly three vehicles: us, a bus ahead and a van behind.", {R"({"num_vehicles": 3})"}},
      {"A group of cars, at least five, pass us in the opposite direction.",
       {R"({"count": {"min": 5, "where": {"direction": 1}}})"}},
      {"A line of cars, at least three, waits ahead of us.", {R"({"num_vehicles": 4})"}},
      // The ego among a group named before it, and the SUT as the ego.
      {"Four cars stopped at the lights, the host vehicle among them.",
       {R"({"num_vehicles": 4})", R"({"ego": {"type": 0}})"}},
      {"Two cars ahead of the SUT and one behind it, nothing else around.",
       {R"({"num_vehicles": 4})", R"({"exists": {"start_region": 3}})"}},
  });
}

TEST(Phrasings, OffRampsAndLaneNumbersWithTheirSide) {
  expect_all({
      // Taking an exit ramp is a lane change to its side (the right unless the text says).
      {"The AV takes the exit ramp on the right.", {R"({"ego": {"type": 5}})"}},
      {"We leave the motorway by the off-ramp on the left.", {R"({"ego": {"type": 4}})"}},
      {"A truck ahead takes the offramp while we continue straight.",
       {R"({"ego": {"type": 1}})", R"({"exists": {"type": 5, "start_region": 0}})"}},
      // "lane 1 (the leftmost / rightmost)" says which side the numbers count from.
      {"On a three-lane one-way road, we move from lane 1 (the rightmost) to lane 2.",
       {R"({"ego": {"type": 4}})", R"({"map": {"same_direction_lanes": 3, "ego_lane_from_right": 1}})"}},
      {"On a one-way street with four lanes the host vehicle shifts from lane 1 (the leftmost one) to lane 2.",
       {R"({"ego": {"type": 5}})", R"({"map": {"same_direction_lanes": 4, "ego_lane_from_right": 4}})"}},
  });
}

// ---- Kinds still missed after the fixes after set 6 (issue 14, seventh round); sentences of their own.
TEST(Phrasings, LaneDropsAndMergesIntoOurLane) {
  expect_all({
      // A lane that ends: its vehicles ("the cars in it") merge into the ego's lane from that side.
      {"The left lane ends ahead and the two vans in it merge right into our lane.",
       {R"({"count": {"min": 2, "where": {"type": 5}}})", R"({"ego": {"type": 1}})"}},
      {"Lane closure: the lane on our right closes, so the three cars in it have to merge into our lane.",
       {R"({"count": {"min": 3, "where": {"type": 4}}})"}},
      {"Roadworks close the right lane and both lorries travelling in it squeeze into the ego's lane.",
       {R"({"count": {"min": 2, "where": {"type": 4}}})"}},
      {"Zipper merge: where the left lane closes, a hatchback from it slots in ahead of us.",
       {R"({"exists": {"type": 5, "final_region": 0}})"}},
      // Ramps: the ego merging behind a lorry, several vehicles merging at a speed.
      {"We are on the on-ramp and merge onto the motorway behind a lorry.",
       {R"({"ego": {"type": 4}})", R"({"exists": {"start_region": [0, 5], "final_region": 0}})"}},
      // The ego from a ramp merges behind a vehicle on the side away from its ramp.
      {"Coming down the on-ramp, the ego merges behind a truck.", {R"({"ego": {"type": 4}})"}},
      {"The AV joins the motorway from the slip road, slotting in behind a lorry.",
       {R"({"ego": {"type": 4}})", R"({"exists": {"start_region": [0, 5]}})"}},
      {"Where the right lane drops, a lorry in it merges into our lane ahead of us.",
       {R"({"exists": {"type": 4, "start_region": [0, 1]}})"}},
      {
          "A pair of vans merge from the access ramp at roughly 40 mph.",
          {R"({"count": {"min": 2, "where": {"type": [4, 5], "initial_speed_bin": {"min": 6, "max": 8}}}})"},
      },
      {"Several vehicles join from the slip road at around 30 km/h.",
       {R"({"count": {"min": 3, "where": {"type": [4, 5], "initial_speed_bin": {"min": 2, "max": 4}}}})"}},
      {"Three vehicles merge onto the highway from the on-ramp, one after the other, at roughly 70 km/h.",
       {R"({"count": {"min": 3, "where": {"type": [4, 5], "initial_speed_bin": {"min": 6, "max": 8}}}})"}},
  });
}

TEST(Phrasings, OvertakesOfGroupsAndPassedThenCutIn) {
  expect_all({
      // Every vehicle of a plural object is passed (a row in the lane, the ego past the last).
      {"The ego overtakes two slow lorries.", {R"({"count": {"min": 2, "where": {"final_region": [2, 3, 4]}}})"}},
      {"We pass a row of four parked cars on a quiet street.",
       {R"({"count": {"min": 4, "where": {"type": 0, "final_region": [2, 3, 4]}}})"}},
      {"My car overtakes three stationary vans.",
       {R"({"count": {"min": 3, "where": {"type": 0, "final_region": [2, 3, 4]}}})"}},
      // Objects joined by "and" are all passed (not when the last one has a verb of its own).
      {"Our car overtakes two trucks and a bus on the motorway.",
       {R"({"count": {"min": 3, "where": {"final_region": [2, 3, 4]}}})"}},
      // Passed on one side, then cutting in ahead: one overtake that ends in the ego's lane.
      {"We are overtaken on the right by a sports car, which then pulls in ahead of us.",
       {R"({"exists": {"start_region": [1, 2, 3], "final_region": 0, "type": 4}})"}},
      {"The test vehicle is passed by a taxi, which cuts in front of it.",
       {R"({"exists": {"start_region": [3, 4, 5], "final_region": 0, "type": 5}})"}},
      {"The host vehicle is passed by a taxi which then cuts in front of it.",
       {R"({"ego": {"type": 1}})", R"({"exists": {"start_region": [3, 4, 5], "final_region": 0, "type": 5}})"}},
      // "undertakes": an overtake on the right; makes of car are vehicles.
      {"A BMW undertakes us and then swerves in front of us.",
       {R"({"exists": {"start_region": [1, 2, 3], "final_region": 0, "type": 4}})"}},
      {"Two Teslas overtake us.",
       {R"({"num_vehicles": 3})", R"({"count": {"min": 2, "where": {"final_region": [0, 1, 5]}}})"}},
      // "passed by X" is the passive, not "passes by".
      {"We get passed by a motorbike.", {R"({"ego": {"type": 1}})", R"({"exists": {"final_region": [0, 1, 5]}})"}},
  });
}

TEST(Phrasings, OvertakeObjectsJoinedByAndStopAtAVerb) {
  // "a lorry slows down" has a verb of its own: only the van is overtaken.
  const auto r = text::interpret_offline("We overtake a van and a lorry slows down.");
  int overtakes = 0;
  for (const auto& n : r.notes) overtakes += n.rfind("overtake:", 0) == 0 ? 1 : 0;
  EXPECT_EQ(overtakes, 1);
}

TEST(Phrasings, TrafficNamedByItsCountAndQueuesAtARedLight) {
  expect_all({
      // "the oncoming traffic, three cars": one group of that traffic.
      {"All the oncoming traffic, four vans, is waiting at the junction.",
       {R"({"count": {"min": 4, "max": 4, "where": {"direction": 1, "type": 0}}})"}},
      {"The oncoming traffic, two buses, drives past us.",
       {R"({"count": {"min": 2, "max": 2, "where": {"direction": 1}}})"}},
      {"Several trucks, at least four, are parked ahead of us.", {R"({"count": {"min": 4, "where": {"type": 0}}})"}},
      {"The oncoming traffic - three lorries - is held at the lights.",
       {R"({"count": {"min": 3, "max": 3, "where": {"direction": 1, "type": 0}}})"}},
      {"Opposite traffic heading towards us: three vans, all at high speed.",
       {R"({"count": {"min": 3, "max": 3, "where": {"direction": 1, "initial_speed_bin": {"min": 6}}}})"}},
      // "traffic" at a place is vehicles there (two, as a bare plural); "heavy traffic" stays a jam.
      {"Traffic ahead is stationary.", {R"({"count": {"min": 2, "where": {"type": 0, "start_region": 0}}})"}},
      {"Traffic in the left lane merges into ours.",
       {R"({"ego": {"type": 1}})", R"({"count": {"min": 1, "where": {"type": 5}}})"}},
      {"We're sat behind a bus at the lights.",
       {R"({"ego": {"type": 0}})", R"({"exists": {"type": 0, "start_region": 0}})"}},
      {"Two cars are ahead of us in the queue at the lights.",
       {R"({"ego": {"type": 0}})", R"({"count": {"min": 2, "max": 2, "where": {"type": 0, "start_region": 0}}})"}},
      // A red light stands the ego and the cars queued ahead of it.
      {"There are two cars ahead of us at the red light.",
       {R"({"ego": {"type": 0}})", R"({"count": {"min": 2, "max": 2, "where": {"type": 0, "start_region": 0}}})"}},
      {"We're the third car waiting at the red light.",
       {R"({"ego": {"type": 0}})", R"({"count": {"min": 2, "where": {"type": 0, "start_region": 0}}})"}},
      // "waiting to turn": standing within the window.
      {"oncoming bus, stopped, waiting to turn left", {R"({"exists": {"direction": 1, "type": 0}})"}},
      {"My car is fourth in line at the stop sign.",
       {R"({"ego": {"type": 0}})", R"({"count": {"min": 3, "where": {"type": 0, "start_region": 0}}})"}},
  });
}

TEST(Phrasings, SpeedWordsAndUTurns) {
  expect_all({
      {"The ego drives at a moderate speed behind a van.", {R"({"ego": {"initial_speed_bin": {"min": 3, "max": 5}}})"}},
      {"A hatchback ahead of us is going at a normal pace.",
       {R"({"exists": {"start_region": 0, "initial_speed_bin": {"min": 3, "max": 5}}})"}},
      {"A lorry moves at walking pace ahead of us.",
       {R"({"exists": {"initial_speed_bin": {"max": 1}, "start_region": 0}})"}},
      {"A tractor trundling up the lane ahead of us.",
       {R"({"exists": {"initial_speed_bin": {"max": 2}, "start_region": 0}})"}},
      {"A tractor is crawling along in front of us.",
       {R"({"exists": {"initial_speed_bin": {"max": 2}, "start_region": 0}})"}},
      {"We drive at motorway speed in the left lane.", {R"({"ego": {"initial_speed_bin": {"min": 6}}})"}},
      {"A sports car goes flat out past us.", {R"({"exists": {"initial_speed_bin": {"min": 6}}})"}},
      // A U-turn is the turn it starts with (the left unless stated), and still reported.
      {"The ego makes a U-turn at the intersection.", {R"({"ego": {"type": 2}})"}},
      {"A taxi ahead of us does a U-turn at the lights.", {R"({"exists": {"type": 2}})"}},
  });
  EXPECT_FALSE(text::interpret_offline("A taxi ahead of us does a U-turn at the lights.").not_understood.empty());
}

TEST(Phrasings, RequestsNotesAndTheEgoThatStays) {
  expect_all({
      // The lane change belongs to the vehicle that makes it when the ego stays in its lane.
      {"A van in front of us moves into the right lane while we stay in our lane.",
       {R"({"ego": {"type": 1}})", R"({"exists": {"type": 5, "start_region": 0}})"}},
      {"The truck ahead moves into the left lane and our vehicle stays put in its lane, maintaining 60 km/h.",
       {R"({"ego": {"type": 1, "initial_speed_bin": 6, "final_speed_bin": 6}})",
        R"({"exists": {"type": 4, "start_region": 0}})"}},
      {"A van ahead of us signals, moves over into the left lane and carries on, while the ego simply stays in the "
       "right lane.",
       {R"({"ego": {"type": 1}})", R"({"exists": {"type": 4, "start_region": 0}})"}},
      {"While the AV holds its lane, a car in front changes lanes to the right.",
       {R"({"ego": {"type": 1}})", R"({"exists": {"type": 5, "start_region": 0}})"}},
      {"On a three-lane road, a bus ahead of the ego indicates, changes to the left lane and drives on, while the "
       "ego keeps its lane and carries on straight.",
       {R"({"ego": {"type": 1}})", R"({"exists": {"type": 4, "start_region": 0}})"}},
      // Terse notes.
      {"ego 50 kph, lead truck brakes hard, van cuts in from left",
       {R"({"ego": {"initial_speed_bin": 5}})", R"({"exists": {"start_region": 0}})", R"({"exists": {"type": 5}})"}},
      {"ego 40 km/h, lead veh slows", {R"({"ego": {"initial_speed_bin": 4}})", R"({"exists": {"start_region": 0}})"}},
      {"ego 30 mph; car behind tailgating; bus oncoming",
       {R"({"ego": {"initial_speed_bin": 5}})", R"({"exists": {"start_region": 3}})",
        R"({"exists": {"direction": 1}})"}},
      // Polite requests, "my car" and "the test vehicle" as the ego.
      {"Could you generate a scene where a bus overtakes us on the left?",
       {R"({"exists": {"start_region": [3, 4], "final_region": [0, 5]}})"}},
      {"Please create a scenario in which the ego turns right at a junction.", {R"({"ego": {"type": 3}})"}},
      {"Can you make a scene where my car follows a truck?",
       {R"({"num_vehicles": 2})", R"({"exists": {"start_region": 0}})"}},
      {"Would you please simulate a situation where a car crosses in front of us from the left?",
       {R"({"exists": {"direction": 3}})"}},
      {"The test vehicle follows a van at 40 km/h.",
       {R"({"ego": {"initial_speed_bin": 4}})", R"({"exists": {"start_region": 0}})"}},
  });
}

TEST(Phrasings, OpeningPlacesBritishLaneNamesAndTurnIdioms) {
  expect_all({
      // A placement that opens the sentence, before a comma, is the first vehicle's (not the ego's).
      {"Ahead, a lorry swings right into a side road.",
       {R"({"num_vehicles": 2})", R"({"exists": {"type": 3, "start_region": 0}})"}},
      {"About 30 m ahead, a car waits.", {R"({"num_vehicles": 2})", R"({"exists": {"type": 0, "start_region": 0}})"}},
      // The outside / offside lane is the fast one, the nearside / inside lane the slow one.
      {"We're in the outside lane of a three-lane motorway.",
       {R"({"map": {"same_direction_lanes": 3, "ego_lane_from_right": 3}})"}},
      {"The ego is in the nearside lane of a dual carriageway.", {R"({"map": {"ego_lane_from_right": 1}})"}},
      // Turn idioms and a move across several lanes.
      {"The car in front of us takes the first right.", {R"({"exists": {"type": 3, "start_region": 0}})"}},
      {"The ego hangs a left at the crossroads.", {R"({"ego": {"type": 2}})"}},
      {"The ego moves across two lanes to the left.", {R"({"ego": {"type": 4}})"}},
      // "blocking our lane" stands; a motorcyclist is a vehicle (a cyclist is not).
      {"A lorry is blocking our lane, so we stop behind it.",
       {R"({"ego": {"stopped_at_end": true}})", R"({"exists": {"type": 0, "start_region": 0}})"}},
      {"A motorcyclist rides ahead of us.", {R"({"num_vehicles": 2})"}},
      // The passive with a place between the verb and "by".
      {"We are hit from behind by a van.", {R"({"exists": {"start_region": 3}})"}},
  });
}

TEST(Phrasings, StandingAtLinesPerfectStopsAndBareSpeeds) {
  expect_all({
      // Standing at a stop line or a junction; "the host" alone is the ego.
      {"Our vehicle, sitting at the stop line, is passed by a bus from the left.", {R"({"ego": {"type": 0}})"}},
      {"The host waits behind a parked lorry.",
       {R"({"num_vehicles": 2})", R"({"ego": {"type": 0}})", R"({"exists": {"type": 0, "start_region": 0}})"}},
      // "has stopped" is the state; "has to stop" is a stop to come.
      {"We drive on; a lorry ahead has stopped.", {R"({"exists": {"type": 0, "initial_speed_bin": 0}})"}},
      {"Cross traffic from the left has stopped, and we drive straight on.",
       {R"({"exists": {"direction": 3, "type": 0}})"}},
      // A vehicle "opposite" faces us.
      {"We turn left; the van opposite is stopped.", {R"({"exists": {"direction": 1, "type": 0}})"}},
      {"A truck opposite us waits at its stop line while we turn right.",
       {R"({"ego": {"type": 3}})", R"({"exists": {"direction": 1, "type": 0}})"}},
      // A bare speed in the unit the text states elsewhere.
      {"A bus comes towards us at 40 mph, we drive at 30.",
       {R"({"ego": {"initial_speed_bin": 5}})", R"({"exists": {"direction": 1, "initial_speed_bin": 7}})"}},
      {"The lead car does 20 mph and we follow at about 25.", {R"({"ego": {"initial_speed_bin": 4}})"}},
      // Two speeds in a terse note: a number before "kph" is a speed, not the vehicle's number.
      {"ego 40 kph; lorry 20 kph ahead",
       {R"({"ego": {"initial_speed_bin": 4}})", R"({"exists": {"start_region": 0, "initial_speed_bin": 2}})"}},
      // Town speeds and the top bin.
      {"We drive at normal city speed behind a taxi.", {R"({"ego": {"initial_speed_bin": [3, 4]}})"}},
      {"The ego goes flat out on an empty motorway.", {R"({"ego": {"initial_speed_bin": 8}})"}},
  });
}

TEST(Phrasings, TheEgoAsOneOfACountedGroup) {
  expect_all({
      {"Ten cars in a jam and we're one of them.", {R"({"num_vehicles": 10})"}},
      {"Six cars, the AV being one of them, cruise along.", {R"({"num_vehicles": 6})"}},
      {"Seven cars on a ring road (the AV counts as one), every one of them cruising.", {R"({"num_vehicles": 7})"}},
      {"Three vehicles, and ours counts as one, wait at the stop line.",
       {R"({"num_vehicles": 3})", R"({"ego": {"type": 0}})", R"({"count": {"min": 2, "where": {"type": 0}}})"}},
  });
}

TEST(Phrasings, LaneChangesNamedByTheirLanesAndByTheirEffect) {
  expect_all({
      // The lane it leaves and the lane it goes to.
      {"The ego moves from the middle lane into the left lane.",
       {R"({"ego": {"type": 4}})", R"({"map": {"same_direction_lanes": 3, "ego_lane_from_right": 2}})"}},
      {"We switch from the right lane to the middle lane at 50 mph.",
       {R"({"ego": {"type": 4}})", R"({"map": {"ego_lane_from_right": 1}})"}},
      // "cut up by" (British) is a cut-in; a start from the kerb moves into the lane beside it.
      {"Our car is cut up by a lorry coming from the right.", {R"({"exists": {"type": 4, "start_region": 1}})"}},
      {"A parked van pulls out from the curb into our lane ahead of us.", {R"({"exists": {"type": 4}})"}},
  });
}

TEST(Phrasings, SignalsThatChangeAndQueuesThatMoveOff) {
  expect_all({
      // "turns green" is the light's (no vehicle turns); the queue that moves off starts from a standstill.
      {"We wait behind two vans at a red light. The light turns green and the queue moves off.",
       {R"({"ego": {"type": 1, "initial_speed_bin": 0, "speed_trend": "increasing"}})",
        R"({"count": {"min": 2, "where": {"start_region": 0, "initial_speed_bin": 0, "speed_trend": "increasing"}}})"}},
      {"The signal changes to green and we turn left.", {R"({"ego": {"type": 2}})"}},
  });
}

TEST(Phrasings, CompoundNamesAndLightsThatStayRed) {
  expect_all({
      // "the pickup" after "a pickup truck" is the same vehicle.
      {"A pickup truck drives ahead of us. The pickup brakes.",
       {R"({"num_vehicles": 2})", R"({"exists": {"start_region": 0, "speed_trend": "decreasing"}})"}},
      // ... but "the car" is not the ego because the ego is "our car".
      {"Our car waits. The car in front doesn't move.", {R"({"num_vehicles": 2})"}},
      // A light that stays red: a junction, and we stand.
      {"The lights stay red the entire time; we wait behind a bus.",
       {R"({"ego": {"type": 0}})", R"({"map": {"has_intersection": true}})"}},
  });
}

TEST(Phrasings, NearsideAndOffsideWhenDrivingOnTheLeft) {
  expect_all({
      // Driving on the left the nearside lane is the left one, and out to the offside is a change right.
      {"On a British dual carriageway, where we drive on the left, our car sits in the nearside lane behind a "
       "lorry and pulls out into the offside lane to pass it.",
       {R"({"ego": {"type": 5}})", R"({"exists": {"start_region": 0}})"}},
      {"Driving on the left: the ego is in the offside lane of a three-lane motorway.",
       {R"({"map": {"ego_lane_from_right": 1}})"}},
      // With no word of the side of the road, the offside lane is still the left one.
      {"We're in the offside lane of a three-lane motorway.", {R"({"map": {"ego_lane_from_right": 3}})"}},
      {"On a dual carriageway our car sits in the slow lane behind a lorry and moves into the fast lane to pass it.",
       {R"({"ego": {"type": 4}})"}},
  });
}

TEST(Phrasings, TheEgosPlaceInALineOfACount) {
  expect_all({
      // The count of the line is the ego and the others, ahead and behind it in its lane.
      {"The ego is third in a line of four cars.",
       {R"({"num_vehicles": 4})", R"({"count": {"min": 2, "max": 2, "where": {"start_region": 0}}})",
        R"({"exists": {"start_region": 3}})"}},
      {"On the motorway we are the second vehicle in a platoon of four lorries, all at 80 km/h.",
       {R"({"num_vehicles": 4})", R"({"ego": {"initial_speed_bin": 8}})"}},
      {"We are the fourth car in the queue.", {R"({"num_vehicles": 4})"}},
  });
}

TEST(Phrasings, BareSpeedsInASpelledOutUnit) {
  expect_all({
      // A unit written out ("metres per second", "kilometres an hour") is the unit of a bare number
      // after "at" / "doing", also with a word or two between ("at roughly", "a steady").
      {"We cruise at twenty metres per second; the truck ahead is doing about ten.",
       {R"({"ego": {"initial_speed_bin": 8}})", R"({"exists": {"start_region": 0, "initial_speed_bin": 4}})"}},
      {"My car drives at sixty kilometres an hour and an oncoming bus at roughly forty.",
       {R"({"ego": {"initial_speed_bin": 6}})", R"({"exists": {"direction": 1, "initial_speed_bin": 4}})"}},
      {"We are going 15 miles per hour behind a van doing a steady ten.",
       {R"({"ego": {"initial_speed_bin": 2}})",
        R"({"exists": {"start_region": 0, "initial_speed_bin": 1, "speed_trend": "constant"}})"}},
  });
}

TEST(Phrasings, SpeedsOfTheVehicleCloseBehind) {
  expect_all({
      // "close / right / directly behind us" takes its object like "behind": the speed after it is the
      // follower's, not the ego's.
      {"We drive at 9 m/s and the lorry close behind us at 13 m/s.",
       {R"({"ego": {"initial_speed_bin": 3}})", R"({"exists": {"start_region": 3, "initial_speed_bin": 5}})"}},
      {"Our car does 30 km/h, and a taxi right behind it goes 50 km/h.",
       {R"({"ego": {"initial_speed_bin": 3}})", R"({"exists": {"start_region": 3, "initial_speed_bin": 5}})"}},
      {"The ego moves at 5 m/s with a bus immediately behind it at 9 m/s.",
       {R"({"ego": {"initial_speed_bin": 2}})", R"({"exists": {"start_region": 3, "initial_speed_bin": 3}})"}},
  });
}

TEST(Phrasings, TheSameSpeedWithAnApproximation) {
  expect_all({
      // "doing the same speed", "at about the same speed (as us)": the ego's speed.
      {"We crawl at 4 m/s; an oncoming van passes at about the same speed.",
       {R"({"ego": {"initial_speed_bin": 1}})", R"({"exists": {"direction": 1, "initial_speed_bin": 1}})"}},
      {"Our car does 90 km/h and a coach in the opposite lane goes roughly the same speed.",
       {R"({"exists": {"direction": 1, "initial_speed_bin": 8}})"}},
      {"Our car is at 60 km/h and an oncoming lorry approaches at roughly the same speed.",
       {R"({"exists": {"direction": 1, "initial_speed_bin": 6}})"}},
  });
}

TEST(Phrasings, PassingAVehicleThatIsInTheNextLane) {
  expect_all({
      // The vehicle passed is already in the next lane (or at the kerb): the ego passes it in its own lane.
      {"Driving in the left lane at 60 km/h, we pass a lorry parked in the right lane.",
       {R"({"ego": {"type": 1, "initial_speed_bin": 6}})",
        R"({"exists": {"type": 0, "start_region": [0, 1], "final_region": [2, 3]}})"}},
      {"A minibus is stationary by the kerb ahead; the ego drives past it at 35 km/h.",
       {R"({"ego": {"type": 1}})", R"({"exists": {"type": 0, "final_region": [2, 3]}})"}},
      {"The ego overtakes a slow tractor in the right lane; the ego is in the left lane.",
       {R"({"ego": {"type": 1}})", R"({"exists": {"start_region": [0, 1], "final_region": [2, 3]}})"}},
  });
}

TEST(Phrasings, TheSideOfACrossingVehicleWithAheadOrBehind) {
  expect_all({
      // The side a crossing vehicle is on stays when "ahead of us" / "in front of us" follows: from the
      // right it moves up (2), from the left down (3).
      {"At the crossroads a van on the side street to our right turns left onto our road in front of us.",
       {R"({"exists": {"direction": 2, "type": 2}})"}},
      {"A bus waiting on the cross street on our right turns left ahead of us.",
       {R"({"exists": {"direction": 2, "type": 2}})"}},
      {"At the junction a taxi on our right drives straight across.", {R"({"exists": {"direction": 2, "type": 1}})"}},
      {"At the lights a motorbike from a side road on our right shoots across in front of us.",
       {R"({"exists": {"direction": 2}})"}},
  });
}

TEST(Phrasings, ATurnWithNoSideKeepsTheSideGivenBefore) {
  expect_all({
      {"We reach the crossroads and turn right. As we turn, a bus waits on the other side.",
       {R"({"ego": {"type": 3}})"}},
      {"My car will turn right at the junction; before turning it lets a van go by.", {R"({"ego": {"type": 3}})"}},
      {"The ego changes lanes to the right. While it changes lanes a car behind keeps its speed.",
       {R"({"ego": {"type": 5}})"}},
  });
}

TEST(Phrasings, TheDistanceOfAnIntersectionAManoeuvreNames) {
  expect_all({
      {"We drive straight through a junction 20 m ahead.",
       {R"({"map": {"has_intersection": true, "intersection_distance": 1}})"}},
      {"The ego continues through the crossroads 40 metres ahead at 40 km/h.",
       {R"({"map": {"intersection_distance": 2}})"}},
      {"Our car passes through an intersection 35 m away.", {R"({"map": {"intersection_distance": 2}})"}},
  });
}

TEST(Phrasings, HowTheTextNumbersItsLanes) {
  expect_all({
      // The numbering the text states: from the median / central reservation (the left), lane 1 named by its
      // side, and on a road that drives on the left lane 1 is the nearside (leftmost) one.
      {"Our car is in lane 1 of 4; lanes are counted from the centre line.",
       {R"({"map": {"same_direction_lanes": 4, "ego_lane_from_right": 4}})"}},
      {"Lane 1 is the leftmost. We drive in lane 1 of 3.",
       {R"({"map": {"same_direction_lanes": 3, "ego_lane_from_right": 3}})"}},
      {"On this British motorway (driving on the left) the host is in lane 1 of 3.",
       {R"({"map": {"same_direction_lanes": 3, "ego_lane_from_right": 3}})"}},
      {"Lanes are numbered from the kerb on this UK motorway; the host is in lane 3 of 3.",
       {R"({"map": {"ego_lane_from_right": 1}})"}},
  });
}

TEST(Phrasings, LaneCountsOfEachDirection) {
  expect_all({
      {"Our car is in the leftmost of four lanes.",
       {R"({"map": {"same_direction_lanes": 4, "ego_lane_from_right": 4}})"}},
      {"The ego drives along a 3+3 motorway in the middle lane.",
       {R"({"map": {"same_direction_lanes": 3, "opposite_lanes": 3, "ego_lane_from_right": 2}})"}},
      {"Two lanes go our way and three lanes are coming the other way; we're in the right lane.",
       {R"({"map": {"same_direction_lanes": 2, "opposite_lanes": 3}})"}},
      {"Leftmost lane of a two-lane street, with no opposing lanes.",
       {R"({"map": {"same_direction_lanes": 2, "opposite_lanes": 0, "ego_lane_from_right": 2}})"}},
  });
}

TEST(Phrasings, FamiliesOfVehicleNames) {
  expect_all({
      // Two-word names, a number that counts wheels, and working vehicles, trams and cars by body.
      {"A fire appliance approaches from the opposite direction.", {R"({"exists": {"direction": 1}})"}},
      {"Two eighteen-wheelers drive ahead of us.",
       {R"({"num_vehicles": 3})", R"({"count": {"min": 2, "max": 2, "where": {"start_region": 0}}})"}},
      {"A double-decker waits ahead, a tram is in the lane to our left and a gritter is behind us.",
       {R"({"num_vehicles": 4})", R"({"exists": {"start_region": 3}})"}},
      {"A police cruiser and a tow truck follow a crossover.", {R"({"num_vehicles": 4})"}},
  });
}

TEST(Phrasings, SpecLinesWithArrowsAndRoles) {
  expect_all({
      // An arrow is a change ("30 -> 45 km/h", "lane 2 -> 1 of 3"); a role before a colon is a vehicle.
      {"ego: 30 km/h -> 45 km/h, straight", {R"({"ego": {"initial_speed_bin": 3, "speed_trend": "increasing"}})"}},
      {"host: lane 2 -> 1 of 3, 50 kph", {R"({"ego": {"type": 5}})", R"({"map": {"same_direction_lanes": 3}})"}},
      {"ego: 60 kph; follower: 15 m behind at 70 kph",
       {R"({"ego": {"initial_speed_bin": 6}})", R"({"exists": {"start_region": 3, "initial_speed_bin": 7}})"}},
      {"AV: 12 m/s; leader: 25 m ahead, decelerating to a stop",
       {R"({"exists": {"start_region": 0, "speed_trend": "decreasing", "stopped_at_end": true}})"}},
      {"SUT performs a lane change right at 40 km/h", {R"({"ego": {"type": 5}})"}},
  });
}

TEST(Phrasings, SpeedsRelativeByAnAmountOrAMultiple) {
  expect_all({
      // "N km/h faster / slower than X" by that much; "twice / half our speed" a multiple of the ego's.
      {"We drive at 40 km/h; a van behind us goes 20 km/h faster than us.",
       {R"({"ego": {"initial_speed_bin": 4}})", R"({"exists": {"start_region": 3, "initial_speed_bin": 6}})"}},
      {"The ego cruises at 15 m/s and a lorry ahead is 6 m/s slower than the ego.",
       {R"({"exists": {"start_region": 0, "initial_speed_bin": 3}})"}},
      {"An oncoming coach travels at about half our speed of 60 km/h.",
       {R"({"ego": {"initial_speed_bin": 6}})", R"({"exists": {"direction": 1, "initial_speed_bin": 3}})"}},
      {"We are doing 8 m/s; a motorbike behind us rides at double our speed.",
       {R"({"exists": {"start_region": 3, "initial_speed_bin": 6}})"}},
  });
}

TEST(Phrasings, NumberedLanesOfOtherVehicles) {
  expect_all({
      // Another vehicle's lane number is read against the ego's numbered lane; "moves into lane N" is a lane
      // change towards that lane.
      {"We are in lane 2 of 3; a bus in lane 3 moves into lane 2 ahead of us.",
       {R"({"exists": {"type": 5, "start_region": [0, 5]}})"}},
      {"Counting from the left, we are in lane 1 of 3; a van in lane 2 changes into lane 1 behind us.",
       {R"({"exists": {"type": 4, "start_region": [2, 3]}})"}},
      {"Our car is in lane 1 of 2 and a pickup 15 m behind it in lane 2 switches to lane 1.",
       {R"({"exists": {"type": 5, "start_region": [3, 4]}})"}},
      {"We are in lane 1 of 3 and a truck is in lane 3.", {R"({"exists": {"start_region": [4, 5, 0]}})"}},
  });
}

TEST(Phrasings, ExitsOntoAnOffRamp) {
  expect_all({
      // Leaving the road by an exit is a lane change onto the ramp; from a stated outermost lane the ramp is
      // the lane beside it.
      {"Our car exits the interstate at 25 m/s.", {R"({"ego": {"type": 5, "initial_speed_bin": 8}})"}},
      {"We take the next exit, braking gently.", {R"({"ego": {"type": 5, "speed_trend": "decreasing"}})"}},
      {"The AV pulls from the rightmost lane into the exit lane on the right.", {R"({"ego": {"type": 5}})"}},
      {"The ego leaves the turnpike at 20 m/s.", {R"({"ego": {"type": 5, "initial_speed_bin": 8}})"}},
  });
}

TEST(Phrasings, APassiveByAfterAnApposition) {
  expect_all({
      // The "by" of a passive verb after an apposition between commas; the side in the apposition is the verb's.
      {"Our car is overtaken, on the right, by a motorbike.",
       {R"({"num_vehicles": 2})", R"({"exists": {"start_region": [2, 3], "final_region": [0, 1]}})"}},
      {"The host gets passed, rather quickly, by a sports car.",
       {R"({"num_vehicles": 2})", R"({"exists": {"start_region": [3, 4], "final_region": [0, 5]}})"}},
      {"My car is undertaken, overtaken on the inside, by an estate car.",
       {R"({"num_vehicles": 2})", R"({"exists": {"start_region": [2, 3], "final_region": [0, 1]}})"}},
  });
}

TEST(Phrasings, StuckBehindAVehicleThenOvertakingIt) {
  expect_all({
      // "stuck / held up behind X at N": following X, which drives at N; a later bare "overtakes" is of X.
      {"We are held up behind a tractor at 15 km/h; then we pull out and overtake, speeding up to 40 km/h.",
       {R"({"num_vehicles": 2})", R"({"ego": {"type": 4}})",
        R"({"exists": {"start_region": 0, "initial_speed_bin": 1, "final_region": [2, 3]}})"}},
      {"The AV is trapped behind a bin lorry doing 10 mph until it overtakes on the left, accelerating to 25 mph.",
       {R"({"num_vehicles": 2})", R"({"exists": {"start_region": 0, "initial_speed_bin": 1}})"}},
      {"Our car, stuck behind a van at 6 m/s, moves into the left lane and overtakes, accelerating to 12 m/s.",
       {R"({"num_vehicles": 2})",
        R"({"exists": {"start_region": 0, "initial_speed_bin": 2, "final_region": [2, 3]}})"}},
      // "Car-following" names the scenario, not a vehicle.
      {"Car-following on a highway: the ego at 20 m/s keeps pace with the lead truck.",
       {R"({"num_vehicles": 2})", R"({"exists": {"start_region": 0}})"}},
  });
}

TEST(Phrasings, PullingOutToPass) {
  expect_all({
      // "pulls out to go around X", "swings out and passes X": the overtaker changes lanes.
      {"A lorry is parked 25 m ahead in the right lane. A van behind it swings out and passes it. We drive in the "
       "left lane.",
       {R"({"exists": {"type": 4, "start_region": [0, 1, 2]}})"}},
      {"A taxi is stopped ahead of a minibus in the right lane; the minibus pulls out to get around it. We are in "
       "the left lane.",
       {R"({"exists": {"type": 4}})"}},
      {"A delivery truck waits 20 m ahead of us; a motorbike between us and the truck eases out to overtake it.",
       {R"({"exists": {"type": 4}})"}},
  });
}

TEST(Phrasings, ComingAlongsideFromTheEgosLane) {
  expect_all({
      // Ending beside the ego ("comes alongside on the left", "draws level on our right") from its lane is a
      // lane change to that side.
      {"A taxi behind us moves out and draws level on our right.", {R"({"exists": {"start_region": 3, "type": 5}})"}},
      {"The van following us pulls out and comes alongside on our left.",
       {R"({"exists": {"start_region": 3, "type": 4}})"}},
      {"We are followed by a motorbike, which then gets alongside on the left.",
       {R"({"exists": {"start_region": 3, "type": 4}})"}},
  });
}

TEST(Phrasings, VerbsOfGoingFast) {
  expect_all({
      // "hurtles along", "races down the road", "belting along": fast (15.5-19.5 m/s), nothing passed.
      {"A truck hurtles along behind us.", {R"({"num_vehicles": 2})", R"({"exists": {"initial_speed_bin": [6, 7]}})"}},
      {"A van is racing down the road ahead of us.",
       {R"({"num_vehicles": 2})", R"({"exists": {"start_region": 0, "initial_speed_bin": [6, 7]}})"}},
      {"An estate car comes belting along in the lane to our left.",
       {R"({"num_vehicles": 2})", R"({"exists": {"initial_speed_bin": [6, 7]}})"}},
  });
}

TEST(Phrasings, GroupReferencesToVehiclesNamedBefore) {
  expect_all({
      // "all three" after a chain of followers: the ego and its two leaders (ahead, in one lane), not three more.
      {"We tail a van, which tails a lorry; all three stay in the left lane.",
       {R"({"num_vehicles": 3})", R"({"count": {"min": 2, "max": 2, "where": {"start_region": 0}}})"}},
      {"My car trails a minibus that trails a coach. All three travel at 50 km/h.",
       {R"({"num_vehicles": 3})", R"({"ego": {"initial_speed_bin": 5}})",
        R"({"count": {"min": 2, "max": 2, "where": {"start_region": 0, "initial_speed_bin": 5}}})"}},
      {"The ego and two trucks are on the road. All three are doing 50 km/h.",
       {R"({"num_vehicles": 3})", R"({"count": {"min": 2, "max": 2, "where": {"initial_speed_bin": 5}}})"}},
      // "the last of them" / "the others": members of the group named before.
      {"Four taxis are parked on the right. The last of them pulls out; the others stay put.",
       {R"({"num_vehicles": 5})", R"({"count": {"min": 3, "max": 3, "where": {"type": 0}}})"}},
      // "One of them is a truck": the vehicle of the count, named again.
      {"Five vehicles in total, ours among them. One of them is a truck parked on the left ahead of us.",
       {R"({"num_vehicles": 5})"}},
      {"Three lorries approach. The second of them is a tanker which slows down.", {R"({"num_vehicles": 4})"}},
  });
}

TEST(Phrasings, CountedVehiclesWithWordsNoListKnows) {
  expect_all({
      // A word no list knows right before the vehicle noun keeps the count (and is still reported).
      {"A caravan of four rusty trucks comes toward us on the other side of the road.",
       {R"({"num_vehicles": 5})", R"({"count": {"min": 4, "max": 4, "where": {"direction": 1}}})"}},
      {"There are three vintage sedans behind us, all at 30 km/h.", {R"({"num_vehicles": 4})"}},
      {"Two camouflaged jeeps drive ahead of us.",
       {R"({"num_vehicles": 3})", R"({"count": {"min": 2, "max": 2, "where": {"start_region": 0}}})"}},
      // A group with no count, named again by a list between commas, is the vehicles of the list.
      {"The entire line of vehicles ahead of us at the lights, two vans and a taxi, moves off when it turns green.",
       {R"({"num_vehicles": 4})",
        R"({"count": {"min": 3, "max": 3, "where": {"start_region": 0, "initial_speed_bin": 0, "speed_trend": "increasing"}}})"}},
      {"A group of cars beside us on the left, a sedan and two SUVs, slows down.",
       {R"({"num_vehicles": 4})", R"({"count": {"min": 3, "max": 3, "where": {"speed_trend": "decreasing"}}})"}},
  });
  const auto r = text::interpret_offline("Two camouflaged jeeps drive ahead of us.", {}, {});
  EXPECT_FALSE(r.not_understood.empty());
}

TEST(Phrasings, SceneCountsThatAreAListAndPassivesWithAPlacement) {
  expect_all({
      // "a scene with N Xs and ...": the first of a list, or a count with words of its own, is those vehicles.
      {"A scenario with four crossing cars and one car behind the ego, please.", {R"({"num_vehicles": 6})"}},
      {"Make a scene with two parked vans and a truck overtaking us.", {R"({"num_vehicles": 4})"}},
      {"Create a scene with three cars and no other traffic.", {R"({"num_vehicles": 3})"}},
      // "is followed at 30 m by X": the passive, with the placement between the verb and "by".
      {"We are being followed at about 30 metres by a lorry.",
       {R"({"num_vehicles": 2})", R"({"exists": {"start_region": 3}})"}},
      {"Our car is closely followed from 5 metres by a motorbike.",
       {R"({"num_vehicles": 2})", R"({"exists": {"start_region": 3, "direction": 0}})"}},
      {"We are followed closely by an SUV.", {R"({"num_vehicles": 2})", R"({"exists": {"start_region": 3}})"}},
  });
}

TEST(Phrasings, TheEgoUnderTestAndWithItsState) {
  expect_all({
      {"The car under test and one other vehicle, which overtakes it on the left.",
       {R"({"num_vehicles": 2})", R"({"exists": {"start_region": [3, 4], "final_region": [0, 5]}})"}},
      {"Two vans cross in front of the waiting AV from the right.",
       {R"({"num_vehicles": 3})", R"({"ego": {"type": 0}})"}},
      {"Our stopped test vehicle is passed by a van on the right.",
       {R"({"num_vehicles": 2})", R"({"ego": {"type": 0}})"}},
  });
}

TEST(Phrasings, TheEgosQueueAsVehiclesTheTextNames) {
  expect_all({
      // "the Nth of M cars": the ego's place and the queue's count, standing when they wait.
      {"Lights are red. We are the second of four cars waiting in the left lane.",
       {R"({"num_vehicles": 4})", R"({"ego": {"type": 0}})",
        R"({"count": {"min": 1, "max": 1, "where": {"start_region": 0, "type": 0}}})",
        R"({"count": {"min": 2, "max": 2, "where": {"start_region": 3, "type": 0}}})"}},
      {"I am the last of three vans stopped at the crossing.",
       {R"({"num_vehicles": 3})", R"({"ego": {"type": 0}})",
        R"({"count": {"min": 2, "max": 2, "where": {"start_region": 0, "type": 0}}})"}},
      // The vehicles of the ego's queue are the ones the text names next.
      {"The ego, third in the queue at the junction, pulls away along with the two vehicles ahead of it once the "
       "signal turns green.",
       {R"({"num_vehicles": 3})",
        R"({"count": {"min": 2, "max": 2, "where": {"start_region": 0, "initial_speed_bin": 0, "speed_trend": "increasing"}}})"}},
      {"Our car is fourth in line at the lights and then the whole line starts to move.",
       {R"({"num_vehicles": 4})",
        R"({"count": {"min": 3, "max": 3, "where": {"start_region": 0, "initial_speed_bin": 0, "speed_trend": "increasing"}}})"}},
  });
}

TEST(Phrasings, ParticiplesOfTheVehiclesWithOrHasNames) {
  expect_all({
      {"Our car waits at the stop line with a taxi queued behind it.",
       {R"({"num_vehicles": 2})", R"({"exists": {"start_region": 3, "type": 0}})"}},
      {"The ego has a van tailgating it on the motorway.",
       {R"({"num_vehicles": 2})", R"({"exists": {"start_region": 3}})"}},
      {"The AV is stopped at the lights with two buses queuing behind it.",
       {R"({"num_vehicles": 3})", R"({"count": {"min": 2, "max": 2, "where": {"start_region": 3, "type": 0}}})"}},
  });
}

TEST(Phrasings, WordsThatNameNoVehicleOrMotion) {
  expect_all({
      // "car-following" is the kind of scenario, not a vehicle.
      {"Car-following test: the ego follows a bus at 40 km/h.", {R"({"num_vehicles": 2})"}},
      {"Motorway car-following with a lorry ahead of us.", {R"({"num_vehicles": 2})"}},
      {"A car-following scenario where we trail a van.", {R"({"num_vehicles": 2})"}},
      // "an approach" (of a junction) is a place: the vehicles standing on it do not move off.
      {"Four vehicles including ours are stopped on the approach to a red light.",
       {R"({"num_vehicles": 4})", R"({"ego": {"type": 0}})", R"({"count": {"min": 3, "where": {"type": 0}}})"}},
      {"Two trucks wait on a two-lane approach at the lights, and we are stopped behind them.",
       {R"({"ego": {"type": 0}})", R"({"count": {"min": 2, "where": {"type": 0}}})"}},
  });
}

TEST(Phrasings, PassedByCrossTrafficWhileStanding) {
  expect_all({
      // "is passed by" a vehicle on the crossing road: it crosses in front; the participle after it is its
      // own, so the standing ego stays standing.
      {"We are stationary at the junction and get passed by a crossing bus coming from the right.",
       {R"({"ego": {"type": 0}})", R"({"exists": {"direction": 2}})"}},
      {"Our car waits at the stop line and is passed by a lorry coming along the cross street.",
       {R"({"ego": {"type": 0}})", R"({"exists": {"direction": [2, 3]}})"}},
      {"The ego is halted at the stop sign and is passed by a taxi coming from the left.",
       {R"({"ego": {"type": 0}})", R"({"exists": {"direction": 3}})"}},
  });
}

TEST(Phrasings, AStopAfterComingUpBehindAVehicle) {
  expect_all({
      // A stop after the subject comes up behind a vehicle in the same clause is a halt from motion.
      {"The van in front is stationary, so I creep in behind it and halt.",
       {R"({"ego": {"speed_trend": "decreasing", "stopped_at_end": true}})"}},
      {"Three cars wait at the red light and the AV glides in behind them and stops.",
       {R"({"ego": {"speed_trend": "decreasing", "stopped_at_end": true}})"}},
      {"A tractor has stopped on the road; our car tucks in behind it and stops as well.",
       {R"({"ego": {"speed_trend": "decreasing", "stopped_at_end": true}})"}},
  });
}

TEST(Phrasings, OneInEachNeighbouringLaneSharesTheGroup) {
  expect_all({
      // "one in each neighbouring lane" after a group: its vehicles, one per lane beside, not one more.
      {"We drive in the centre lane of three. Two lorries follow behind us, one in each adjacent lane.",
       {R"({"num_vehicles": 3})", R"({"count": {"min": 2, "max": 2, "where": {"start_region": [2, 3, 4]}}})"}},
      {"The ego is in the middle lane with three vans ahead, one in each neighbouring lane and one in ours.",
       {R"({"num_vehicles": 4})", R"({"count": {"min": 3, "max": 3, "where": {"start_region": [0, 1, 5]}}})"}},
      {"On a three-lane road we are in the middle lane; two buses travel ahead of us, one in either neighbouring "
       "lane.",
       {R"({"num_vehicles": 3})", R"({"count": {"min": 2, "max": 2, "where": {"start_region": [0, 1, 5]}}})",
        R"({"map": {"same_direction_lanes": 3, "ego_lane_from_right": 2}})"}},
  });
}

TEST(Phrasings, CompoundVehicleNames) {
  expect_all({
      // "an 18-wheeler" is one lorry (not 18 vehicles), "a fire engine" a fire truck.
      {"Two 18-wheelers drive ahead of us on the interstate.",
       {R"({"num_vehicles": 3})", R"({"count": {"min": 2, "max": 2, "where": {"start_region": 0}}})"}},
      {"A fire engine overtakes us on the left.",
       {R"({"num_vehicles": 2})", R"({"exists": {"start_region": [3, 4]}})"}},
      {"An eighteen wheeler is parked behind us.",
       {R"({"num_vehicles": 2})", R"({"exists": {"start_region": 3, "type": 0}})"}},
  });
}

TEST(Phrasings, TheEgoLastInTheQueueNamedBefore) {
  expect_all({
      // "the last one in line" after a queue: behind that queue, standing with it (no vehicles added).
      {"Four lorries are stopped at the red light, and our car is the last vehicle in the queue.",
       {R"({"num_vehicles": 5})", R"({"ego": {"type": 0}})",
        R"({"count": {"min": 4, "max": 4, "where": {"start_region": 0, "type": 0}}})"}},
      {"Two buses stand at the junction; we are the last one in line.",
       {R"({"num_vehicles": 3})", R"({"ego": {"type": 0}})",
        R"({"count": {"min": 2, "max": 2, "where": {"start_region": 0}}})"}},
      {"There is a line of three taxis waiting at the lights and the AV is the last car in line.",
       {R"({"num_vehicles": 4})", R"({"ego": {"type": 0}})",
        R"({"count": {"min": 3, "max": 3, "where": {"start_region": 0, "type": 0}}})"}},
  });
}

TEST(Phrasings, AQueueStandingBehindTheEgoAtAJunction) {
  expect_all({
      // A standing queue right behind the ego at a junction: the ego waits at its head ...
      {"Three vans wait behind the ego at the junction.",
       {R"({"ego": {"type": 0}})", R"({"count": {"min": 3, "max": 3, "where": {"start_region": 3, "type": 0}}})"}},
      {"At the junction two lorries are stopped behind our car.", {R"({"ego": {"type": 0}})"}},
      {"Four motorbikes sit stationary behind the SUT at the crossroads.",
       {R"({"ego": {"type": 0}})", R"({"num_vehicles": 5})"}},
      // ... unless the text gives it its own action.
      {"Three vans wait behind the ego at the red light; the ego turns left.", {R"({"ego": {"type": 2}})"}},
  });
}

TEST(Phrasings, TheEgoJoiningAGroupAtOneEnd) {
  expect_all({
      // "..., plus us at the back": the ego at that end of the group's queue, doing what the group does.
      {"Five cars wait at the stop line, plus the ego at the back.",
       {R"({"num_vehicles": 6})", R"({"ego": {"type": 0}})",
        R"({"count": {"min": 5, "max": 5, "where": {"start_region": 0}}})"}},
      {"Two buses pull away from the light, plus us at the rear.",
       {R"({"num_vehicles": 3})", R"({"ego": {"initial_speed_bin": 0, "speed_trend": "increasing"}})"}},
      {"A group of three vans speeds up on the motorway, plus our car at the front.",
       {R"({"num_vehicles": 4})", R"({"ego": {"speed_trend": "increasing"}})",
        R"({"count": {"min": 3, "max": 3, "where": {"start_region": 3}}})"}},
  });
}

TEST(Phrasings, FollowingAVehicleRoundItsTurn) {
  expect_all({
      // "follows X round (the corner) / through the turn": the follower makes X's turn too.
      {"Two vans ahead of us turn right at the junction and we follow them round the corner.",
       {R"({"ego": {"type": 3}})"}},
      {"The lorry in front turns left; our car follows it round.", {R"({"ego": {"type": 2}})"}},
      {"A taxi ahead of the AV turns right at the crossroads, and the AV follows it through the turn.",
       {R"({"ego": {"type": 3}})"}},
  });
}

TEST(Phrasings, TheStraightThroughLaneIsALane) {
  expect_all({
      // "the straight-ahead / straight-on / straight-through lane" names a lane, not a manoeuvre of the
      // vehicle in it.
      {"At the lights we wait in the straight-ahead lane while a van turns left beside us.",
       {R"({"ego": {"type": 0}})"}},
      {"Our car is stopped in the straight-on lane behind a bus.", {R"({"ego": {"type": 0}})"}},
      {"Three trucks and the AV are in the straight-through lanes; all stopped.",
       {R"({"ego": {"type": 0}})", R"({"count": {"min": 3, "where": {"type": 0}}})"}},
  });
}

TEST(Phrasings, ItAfterAGroupIsNoneOfTheGroup) {
  expect_all({
      // "They ..., and so does it": "it" is not one of the group the clause before was about.
      {"Three vans are parked ahead of the AV. They all stay put and so does it.", {R"({"ego": {"type": 0}})"}},
      {"Two buses wait at the lights in front of the host vehicle. They pull away, and then it pulls away as well.",
       {R"({"num_vehicles": 3})", R"({"ego": {"initial_speed_bin": 0, "speed_trend": "increasing"}})"}},
      {"Four lorries are stopped ahead of the test vehicle. They start moving; after that it starts moving too.",
       {R"({"num_vehicles": 5})", R"({"ego": {"initial_speed_bin": 0, "speed_trend": "increasing"}})"}},
  });
}

TEST(Phrasings, ABareNounInATerseNoteNamesTheVehicleAgain) {
  expect_all({
      // In a terse note a bare noun with no place of its own names the vehicle of that noun named before.
      {"ego 30 mph behind slow van, van turns left at the junction",
       {R"({"num_vehicles": 2})", R"({"exists": {"type": 2, "start_region": 0}})"}},
      {"AV in the left lane; bus ahead in the right lane; bus brakes hard",
       {R"({"num_vehicles": 2})", R"({"exists": {"speed_trend": "decreasing"}})"}},
      {"SUT overtakes tractor on the left, tractor stops",
       {R"({"num_vehicles": 2})", R"({"exists": {"stopped_at_end": true}})"}},
  });
}

TEST(Phrasings, ATurnThatWaitsForOncomingTrafficFirst) {
  expect_all({
      // "waits for X (to pass) first" after a turn: the wait comes first, the turn from it.
      {"The AV turns left at the junction; it waits for an oncoming bus to pass first.",
       {R"({"num_vehicles": 2})", R"({"ego": {"type": 2, "initial_speed_bin": [0, 1, 2]}})"}},
      {"Our car makes a left turn at the lights, but it waits for three oncoming vans to go by first.",
       {R"({"num_vehicles": 4})", R"({"ego": {"type": 2, "initial_speed_bin": [0, 1, 2]}})"}},
      {"We turn left at the crossroads; we wait for the oncoming lorry first.",
       {R"({"num_vehicles": 2})", R"({"ego": {"type": 2, "initial_speed_bin": [0, 1, 2]}})"}},
      // Without "first" the turn stays the action (the wait shows in its speeds).
      {"The AV turns left at the junction and waits for an oncoming bus.", {R"({"ego": {"type": 2}})"}},
  });
}

TEST(Phrasings, AManoeuvreNamedAgainWithoutItsSide) {
  expect_all({
      // "Before it turns", "as it changes lanes": the manoeuvre already named, its side kept.
      {"Our car turns right at the lights. Just before it turns, a lorry passes it going the other way.",
       {R"({"ego": {"type": 3}})"}},
      {"The van ahead changes lanes to the right. As it changes lanes, we brake.", {R"({"exists": {"type": 5}})"}},
      {"The AV will turn right at the junction. While it turns, a bus waits on the cross street.",
       {R"({"ego": {"type": 3}})"}},
  });
}

TEST(Phrasings, ItIsAVehicleWithNothingNamedBefore) {
  expect_all({
      // "It is a bus that ...": with nothing named before, "it" names no vehicle, so the bus is one more.
      {"It is a bus that stops ahead of us.", {R"({"num_vehicles": 2})", R"({"exists": {"start_region": 0}})"}},
      // ... and after a vehicle, "it is a police car" names that vehicle again.
      {"A vehicle approaches from behind. It is a police car.", {R"({"num_vehicles": 2})"}},
      {"Our car is a taxi, and a van follows it.", {R"({"num_vehicles": 2})"}},
  });
}

TEST(Phrasings, AQueueTheTextNamesNoVehiclesOf) {
  expect_all({
      // "the queue" with no vehicle of it named is a few vehicles (standing when it stands) ...
      {"The ego slows to a halt because the queue ahead is stationary.",
       {R"({"count": {"min": 2, "where": {"start_region": 0, "type": 0}}})", R"({"ego": {"stopped_at_end": true}})"}},
      {"We stop behind the tailback, which is not moving.",
       {R"({"count": {"min": 2, "where": {"start_region": 0, "type": 0}}})"}},
      {"As the queue in front of us is standing still, we brake to a stop.",
       {R"({"count": {"min": 2, "where": {"start_region": 0, "type": 0}}})", R"({"ego": {"stopped_at_end": true}})"}},
      // ... but a queue whose vehicles the text names is those vehicles.
      {"There is a long queue at the lights: four cars and a van.", {R"({"num_vehicles": 6})"}},
  });
}

TEST(Phrasings, EachSideGroupCutsInFromItsOwnSide) {
  expect_all({
      // "one on each side" after a group: each member cuts in from the side it was given.
      {"Two vans beside us, one on either side, squeeze in ahead of us.",
       {R"({"exists": {"type": 5, "start_region": [0, 4, 5]}})",
        R"({"exists": {"type": 4, "start_region": [0, 1, 2]}})"}},
      {"Two cars, one on each side of the ego, cut in front of it.",
       {R"({"exists": {"type": 5, "start_region": [0, 4, 5]}})",
        R"({"exists": {"type": 4, "start_region": [0, 1, 2]}})"}},
      {"There are two trucks alongside me, one at each side, and both cut in ahead of me.",
       {R"({"exists": {"type": 5, "start_region": [0, 4, 5]}})",
        R"({"exists": {"type": 4, "start_region": [0, 1, 2]}})"}},
  });
}

TEST(Phrasings, WhichAfterTheEgoNamedByANoun) {
  expect_all({
      // ", which ..." after the ego named by a noun ("the ego", "our car") is the ego's clause.
      {"A van tails the ego, which tails a bus.",
       {R"({"exists": {"start_region": 3, "direction": 0}})", R"({"exists": {"start_region": 0, "direction": 0}})"}},
      {"A pickup sits right behind our car, which is following a tractor.",
       {R"({"exists": {"start_region": 3, "direction": 0}})", R"({"exists": {"start_region": 0, "direction": 0}})"}},
      {"A taxi is close behind the AV, which is stuck behind a slow bus.",
       {R"({"exists": {"start_region": 3, "direction": 0}})", R"({"exists": {"start_region": 0, "direction": 0}})"}},
  });
}

TEST(Phrasings, PullingUpBesideIsAPlaceNotAStop) {
  expect_all({
      // "pulls up beside / alongside / next to X": comes alongside; it stops only at a light or line.
      {"We drive in the left lane. A van draws up alongside us on the right, then accelerates and cuts in front of "
       "us.",
       {R"({"exists": {"start_region": [1, 2], "final_region": 0, "speed_trend": "increasing"}})"}},
      {"The AV keeps to the left lane. A taxi comes up next to it on its right; that taxi then speeds up and pulls in "
       "ahead of the AV.",
       {R"({"exists": {"start_region": [1, 2], "final_region": 0, "speed_trend": "increasing"}})"}},
      {"Our car is in the left lane. A bus rolls up beside us on the right and then speeds up.",
       {R"({"exists": {"start_region": [1, 2], "speed_trend": "increasing"}})"}},
      {"A car pulls up beside us at the red light.", {R"({"exists": {"stopped_at_end": true}})"}},
  });
}

TEST(Phrasings, WithTheEgoAtOneEndOfTheGroup) {
  expect_all({
      // "..., with the ego at the front / (very) back" later in the sentence: the ego is one of the count.
      {"Five trucks queue at the lights, with the ego at the front.",
       {R"({"num_vehicles": 5})", R"({"count": {"min": 4, "where": {"start_region": 3}}})"}},
      {"A convoy of four vans drives down the lane, with us at the rear.",
       {R"({"num_vehicles": 4})", R"({"count": {"min": 3, "where": {"start_region": 0}}})"}},
      {"Seven vehicles are stuck in a jam on a one-lane road with my car at the far end.",
       {R"({"num_vehicles": 7})", R"({"count": {"min": 6, "where": {"start_region": 0}}})"}},
  });
}

TEST(Phrasings, LanesTheVehiclesAreSpreadOver) {
  expect_all({
      // "N lanes" the vehicles are spread over / occupy: lanes of one direction, not a two-way road's total.
      {"Five trucks are distributed across three lanes ahead of us.", {R"({"map": {"same_direction_lanes": 3}})"}},
      {"Six cars ahead of the ego, split between two lanes, all at 40 km/h.",
       {R"({"map": {"same_direction_lanes": 2}})"}},
      {"Heavy traffic fills two lanes on a two-way street.",
       {R"({"map": {"same_direction_lanes": 2, "opposite_lanes": {"min": 1}}})"}},
  });
}

TEST(Phrasings, PassivesOfTheEgoWhoseVerbNoRuleInverts) {
  expect_all({
      // "the ego is approached from behind by X (at 80 km/h) and ...": X approaches the ego from behind, and
      // what follows "and" is still the ego's; a vehicle the ego lets by from behind is no crossing one.
      {"Our car is approached from behind by a motorbike at 80 km/h.",
       {R"({"num_vehicles": 2})", R"({"exists": {"start_region": 3, "direction": 0, "initial_speed_bin": 8}})"}},
      {"The ego was approached from behind by a lorry and slowed down.",
       {R"({"exists": {"start_region": 3, "direction": 0}})", R"({"ego": {"speed_trend": "decreasing"}})"}},
      {"I am approached from behind by a speeding van and change to the right lane.",
       {R"({"exists": {"start_region": 3, "direction": 0}})", R"({"ego": {"type": 5}})"}},
      {"We are approached from behind by a fire engine and move to the left to let it pass.",
       {R"({"exists": {"start_region": [2, 3, 4], "direction": 0}})", R"({"ego": {"type": 4}})"}},
  });
}

TEST(Phrasings, HitOnOneSideByACrossingVehicle) {
  expect_all({
      // "hit on its right side / on the left side by a crossing X": a passive with its side; X crosses from there.
      {"Our car is hit on the left side by a van crossing the junction.",
       {R"({"map": {"has_intersection": true}})", R"({"exists": {"direction": 3, "start_region": [0, 4, 5]}})"}},
      {"We were hit on the right by a crossing bus at the intersection.",
       {R"({"exists": {"direction": 2, "start_region": [0, 1, 2]}})"}},
      {"The test car gets struck on its left side by a lorry crossing the crossroads.",
       {R"({"exists": {"direction": 3, "start_region": [0, 4, 5]}})"}},
  });
}

TEST(Phrasings, BehindAVehicleAheadIsBetweenItAndTheEgo) {
  expect_all({
      // Behind a vehicle that is ahead in the ego's lane: between the two, not behind the ego.
      {"A lorry and a van are ahead of us. The lorry is slow. The van is behind the lorry.",
       {R"({"num_vehicles": 3})", R"({"count": {"min": 2, "where": {"start_region": [0, 1, 5]}}})"}},
      {"Ahead of the AV are a tractor and a pickup. The pickup sits behind the tractor and then moves into the left "
       "lane.",
       {R"({"exists": {"type": 4, "start_region": [0, 1, 5]}})",
        R"({"count": {"min": 2, "where": {"start_region": [0, 1, 5]}}})"}},
      {"A bus and a taxi are in front of the ego. The former crawls along; the latter waits behind it.",
       {R"({"count": {"min": 2, "where": {"start_region": [0, 1, 5]}}})"}},
  });
}

TEST(Phrasings, FollowingAVehicleAheadIsBetweenItAndTheEgo) {
  expect_all({
      // One that follows a vehicle ahead in the ego's lane is between the two, not behind the ego.
      {"Two trucks are ahead of us. The first one brakes, and the second one follows it.",
       {R"({"num_vehicles": 3})", R"({"count": {"min": 2, "where": {"start_region": [0, 1, 5]}}})"}},
      {"I see a bus and a van ahead; the van follows the bus through the junction.",
       {R"({"count": {"min": 2, "where": {"start_region": [0, 1, 5]}}})"}},
      {"We are behind a taxi and a lorry; the lorry follows the taxi at the same speed.",
       {R"({"count": {"min": 2, "where": {"start_region": [0, 1, 5]}}})"}},
  });
}

TEST(Phrasings, HighwaySpeedIsTheTopSpeedBin) {
  expect_all({
      // "at highway / motorway / freeway speed" is at least 20 m/s (the top bin), also for a vehicle
      // that passes a standing ego.
      {"We sit parked on the shoulder as a van races past at freeway speed.",
       {R"({"ego": {"type": 0}})", R"({"exists": {"initial_speed_bin": 8}})"}},
      {"Our car is stopped; a coach whizzes by on the left at highway speeds.",
       {R"({"exists": {"initial_speed_bin": 8}})"}},
      {"The ego travels behind a bus at motorway speed.", {R"({"ego": {"initial_speed_bin": 8}})"}},
  });
}

TEST(Phrasings, ACrossingParticipleKeepsItsSideAndSpeed) {
  expect_all({
      // "with a car crossing from left to right at 9 m/s": the side and the speed after the
      // participle are the crossing vehicle's, not the subject's.
      {"We approach the crossroads at 12 m/s with a truck crossing from right to left at 4 m/s.",
       {R"({"ego": {"initial_speed_bin": 4}})", R"({"exists": {"direction": 2, "initial_speed_bin": 1}})"}},
      {"Our car drives towards the junction at 5 m/s, with a van crossing from the right at 11 m/s.",
       {R"({"ego": {"initial_speed_bin": 2}})", R"({"exists": {"direction": 2, "initial_speed_bin": 4}})"}},
      {"At the intersection there is a bus crossing from left to right at 6 m/s, and we drive at 14 m/s.",
       {R"({"ego": {"initial_speed_bin": 5}})", R"({"exists": {"direction": 3, "initial_speed_bin": 2}})"}},
  });
}

TEST(Phrasings, LaneCountsByCompassAndByCrossingSide) {
  expect_all({
      // Lanes named by compass: the heading opposite the ego's (or the first lanes named) is the
      // opposite direction's.
      {"We drive north. There are three southbound lanes and two northbound lanes.",
       {R"({"map": {"same_direction_lanes": 2, "opposite_lanes": 3}})"}},
      {"Three westbound lanes and one eastbound lane; the ego heads west in the right lane.",
       {R"({"map": {"same_direction_lanes": 3, "opposite_lanes": 1}})"}},
      {"The truck is in one of two southbound lanes, and there are four northbound lanes; we drive south.",
       {R"({"map": {"same_direction_lanes": 2, "opposite_lanes": 4}})"}},
      // The cross street's lanes by the side they come from.
      {"At the crossroads, three lanes run from left to right and one from right to left; we go straight.",
       {R"({"map": {"has_intersection": true, "perpendicular_up_lanes": 1, "perpendicular_down_lanes": 3}})"}},
      {"The cross street has one lane coming from the right, and two from the left. We turn right.",
       {R"({"map": {"has_intersection": true, "perpendicular_up_lanes": 1, "perpendicular_down_lanes": 2}})"}},
      {"At the junction, two lanes flow from right to left and three from left to right.",
       {R"({"map": {"has_intersection": true, "perpendicular_up_lanes": 2, "perpendicular_down_lanes": 3}})"}},
  });
}

TEST(Phrasings, ABareTwoLaneHighwayHasBothLanesOurWay) {
  expect_all({
      // "a two-lane highway" with no oncoming traffic: both lanes in the ego's direction.
      {"AV at 25 m/s on a two-lane highway, going straight.", {R"({"map": {"same_direction_lanes": 2}})"}},
      {"A bus drives ahead of us on a 2-lane interstate.", {R"({"map": {"same_direction_lanes": 2}})"}},
      {"We follow a van along a two lane highway.", {R"({"map": {"same_direction_lanes": 2}})"}},
      // ... an oncoming vehicle makes it one lane each way.
      {"On a two-lane highway an oncoming bus passes us.",
       {R"({"map": {"same_direction_lanes": 1, "opposite_lanes": 1}})"}},
  });
}

TEST(Phrasings, LanesCountedFromTheRoadsEdges) {
  expect_all({
      // The kerb / shoulder is on the right, the median / central reservation on the left (the other
      // way round when driving on the left).
      {"On a four-lane motorway we are in the third lane from the kerb.",
       {R"({"map": {"same_direction_lanes": 4, "ego_lane_from_right": 3}})"}},
      {"We drive in the second lane from the central reservation of a four-lane motorway.",
       {R"({"map": {"same_direction_lanes": 4, "ego_lane_from_right": 3}})"}},
      {"Left-hand traffic: the ego is in the first lane from the kerb on a three-lane motorway.",
       {R"({"map": {"same_direction_lanes": 3, "ego_lane_from_right": 3}})"}},
      {"The AV drives in the lane closest to the median on a three-lane interstate.",
       {R"({"map": {"same_direction_lanes": 3, "ego_lane_from_right": 3}})"}},
      {"eight-lane road, four each way; ego: 3rd lane from the shoulder",
       {R"({"map": {"same_direction_lanes": 4, "opposite_lanes": 4, "ego_lane_from_right": 3}})"}},
  });
}

TEST(Phrasings, JoiningOurLaneFromASlipRoad) {
  expect_all({
      // "joins / enters our lane" is a merge next to the ego, from the side of the slip road it comes off.
      {"Driving on the left: a car comes off the slip road to our left and enters our lane in front of us.",
       {R"({"exists": {"type": 5, "start_region": [0, 5]}})"}},
      {"A lorry from the on-ramp on our right joins our lane ahead of us.",
       {R"({"exists": {"type": 4, "start_region": [0, 1]}})"}},
      {"A bus in the lane to our left joins our lane behind us.", {R"({"exists": {"type": 5}})"}},
  });
}

TEST(Phrasings, ALeftOrARightAsANounIsATurn) {
  expect_all({
      // "makes a right (on red)", "does a quick left": a turn; "a right lane change" stays a lane change.
      {"We make a right on red while a van waits behind us.",
       {R"({"ego": {"type": 3}})", R"({"map": {"has_intersection": true}})"}},
      {"The bus in front of us does a quick left at the junction.", {R"({"exists": {"type": 2, "start_region": 0}})"}},
      {"At the lights the taxi ahead of the AV makes a left.", {R"({"exists": {"type": 2, "start_region": 0}})"}},
      {"A taxi makes a right lane change.", {R"({"ego": {"type": 5}})"}},
  });
}

TEST(Phrasings, ADriverNamedByWhatTheWriterThinksIsAVehicle) {
  expect_all({
      // "some idiot", "a speeder": the driver's vehicle.
      {"On the interstate, a speeder undertook the AV.",
       {R"({"num_vehicles": 2})", R"({"exists": {"start_region": [1, 2], "final_region": [0, 1]}})"}},
      {"A maniac overtakes us on the left.", {R"({"num_vehicles": 2})", R"({"exists": {"start_region": [4, 5]}})"}},
      {"Some lunatic tailgates the ego.", {R"({"num_vehicles": 2})", R"({"exists": {"start_region": 3}})"}},
  });
}

TEST(Phrasings, NeitherOfUsIsEveryVehicleNegated) {
  expect_all({
      // "neither of us / none of them / neither vehicle" + action: the action negated for every vehicle.
      {"We drive next to a bus on the left; neither of us changes lanes.",
       {R"({"ego": {"type": 1}})", R"({"count": {"where": {"type": [4, 5]}, "max": 0}})"}},
      {"A van follows the ego and none of them turns at the junction.",
       {R"({"ego": {"type": 1}})", R"({"count": {"where": {"type": [2, 3]}, "max": 0}})"}},
      {"The AV trails a coach along the dual carriageway, neither vehicle changing lane.",
       {R"({"ego": {"type": 1}})", R"({"count": {"where": {"type": [4, 5]}, "max": 0}})"}},
  });
}

TEST(Phrasings, DoingTheSameAfterASpeedIsThatSpeed) {
  expect_all({
      // "... doing the same" after a speed is the same speed; after an action, the same action.
      {"We travel at 40 km/h; the van beside us is going the same.",
       {R"({"exists": {"initial_speed_bin": 4, "start_region": [1, 4, 5]}})"}},
      {"A bus ahead of us does 12 m/s and the truck behind it does the same.",
       {R"({"count": {"min": 2, "where": {"initial_speed_bin": 4}}})"}},
      {"Our car was doing 25 mph and the pickup in front was doing the same.",
       {R"({"exists": {"initial_speed_bin": 4, "start_region": 0}})"}},
      {"We change lanes to the left and the truck behind us does the same.", {R"({"exists": {"type": 4}})"}},
  });
}

TEST(Phrasings, AStandstillAfterADecelerationIsAStopThatFollowsMotion) {
  expect_all({
      // "decelerates until it stands still": a deceleration to 0 (not a vehicle standing all along).
      {"A van ahead slows down until it is stationary.",
       {R"({"exists": {"start_region": 0, "speed_trend": "decreasing", "stopped_at_end": true}})"}},
      {"The bus in front of us at 12 m/s brakes until it is standing still.",
       {R"({"exists": {"initial_speed_bin": 4, "speed_trend": "decreasing", "stopped_at_end": true}})"}},
      {"The lead car travels in the subject vehicle's lane at 14 m/s and then decelerates until it stands still.",
       {R"({"num_vehicles": 2})",
        R"({"exists": {"start_region": 0, "initial_speed_bin": 5, "speed_trend": "decreasing", "stopped_at_end": true}})"}},
  });
}

TEST(Phrasings, WhereAVehicleEndsByTheMotionThatTakesItThere) {
  expect_all({
      // "pulls / draws ahead of us", "drops back behind us": the end placement; the start stays where the
      // text puts it.
      {"A car in the right lane accelerates from 20 km/h to 60 km/h and pulls ahead of us.",
       {R"({"exists": {"start_region": [1, 2], "initial_speed_bin": 2, "final_speed_bin": 6}})"}},
      {"The van on our left speeds up and draws ahead of the ego.", {R"({"exists": {"start_region": [4, 5]}})"}},
      {"A motorbike beside us on the right slows and drops back behind us.",
       {R"({"exists": {"start_region": [1, 2], "speed_trend": "decreasing"}})"}},
  });
}

TEST(Phrasings, AWrongWayVehicleIsOncoming) {
  expect_all({
      // "wrong-way", "the wrong way", "coming straight at us": oncoming; "driving straight at a constant
      // speed" is not.
      {"A truck drives the wrong way down our lane, heading right at us.",
       {R"({"exists": {"direction": 1, "start_region": 0}})"}},
      {"There is a wrong-way motorist on the motorway ahead of the ego.", {R"({"exists": {"direction": 1}})"}},
      {"A van comes straight at the AV in its lane.", {R"({"exists": {"direction": 1, "start_region": 0}})"}},
      {"A lorry ahead of us keeps driving straight at a constant speed.",
       {R"({"exists": {"direction": 0, "start_region": 0}})"}},
  });
}

TEST(Phrasings, ItAfterATrafficLightIsTheLight) {
  expect_all({
      // "the light turns amber; the car ahead runs it at 60 km/h": "it" is the light, the speed the car's.
      {"The signal changes to red, but the van in front of us jumps it at 50 km/h and we stop.",
       {R"({"exists": {"start_region": 0, "initial_speed_bin": 5}})", R"({"map": {"has_intersection": true}})"}},
      {"As the lights go yellow, a taxi ahead of the ego runs them at 14 m/s.",
       {R"({"exists": {"start_region": 0, "initial_speed_bin": 5}})", R"({"map": {"has_intersection": true}})"}},
      {"The light turns red. A lorry in front of us runs it at 40 km/h.",
       {R"({"num_vehicles": 2})", R"({"exists": {"start_region": 0, "initial_speed_bin": 4}})"}},
  });
}

TEST(Phrasings, AnOvertakerAtAStatedTopSpeedStillPasses) {
  expect_all({
      // The overtaker's stated speed clipped to the top bin: the ego (no speed of its own) drives slower,
      // so that the overtaker ends ahead.
      {"On the motorway a van overtakes us on the left at 80 mph.",
       {R"({"exists": {"start_region": [3, 4], "final_region": [0, 5], "initial_speed_bin": 8}})"}},
      {"A coach passes the ego on the highway at 25 m/s.",
       {R"({"exists": {"start_region": [3, 4], "final_region": [0, 5]}})"}},
      {"A sports car at 130 km/h overtakes the AV on the freeway.",
       {R"({"exists": {"start_region": [3, 4], "final_region": [0, 5]}})"}},
  });
}

TEST(Phrasings, WhereAMergeEndsAcrossAComma) {
  expect_all({
      // "moves left into our lane, behind us": the merge ends behind the ego (the comma does not make
      // it a start placement).
      {"A white saloon in the lane to our right pulls left into our lane, behind us.",
       {R"({"exists": {"type": 4, "start_region": [1, 2, 3]}})"}},
      {"A van on our left merges into our lane, in front of us.",
       {R"({"exists": {"type": 5, "start_region": [0, 5]}})"}},
      {"The lorry to our left moves right into our lane, behind the ego.",
       {R"({"exists": {"type": 5, "start_region": [3, 4]}})"}},
  });
}

TEST(Phrasings, CollectiveNounsAreCounts) {
  expect_all({
      // "a pair / couple / trio / quartet (of)": that many vehicles, the noun after "of" or left out; a
      // count placed in the scene ("a scene with a pair of cars ahead") is those vehicles, not the total.
      {"A trio of lorries is ahead of us and a couple of vans follow behind.",
       {R"({"num_vehicles": 6})", R"({"count": {"min": 3, "max": 3, "where": {"start_region": 0}}})",
        R"({"count": {"min": 2, "max": 2, "where": {"start_region": 3}}})"}},
      {"Two cars drive in front of the ego and a trio behind it.",
       {R"({"num_vehicles": 6})", R"({"count": {"min": 3, "max": 3, "where": {"start_region": 3}}})"}},
      {"Build a scene with a quartet of vehicles ahead of the AV, all in one lane.",
       {R"({"num_vehicles": 5})", R"({"count": {"min": 4, "max": 4, "where": {"start_region": 0}}})"}},
      {"We have a pair ahead of us on a single-lane road.",
       {R"({"num_vehicles": 3})", R"({"count": {"min": 2, "max": 2, "where": {"start_region": 0}}})"}},
  });
}

TEST(Phrasings, AbbreviationsByTheirSkeleton) {
  expect_all({
      // A word no list knows whose letters are a traffic word's, in order ("trns", "bhnd", "jct", "intersxn",
      // "rndbt", "brks"), is read as that word (and reported as corrected).
      {"The car ahd of us trns rt at the jct.", {R"({"exists": {"start_region": 0, "type": 3}})"}},
      {"We go strt through the intersxn while a bus on our lt waits.",
       {R"({"ego": {"type": 1}})", R"({"exists": {"start_region": [4, 5], "type": 0}})",
        R"({"map": {"has_intersection": true}})"}},
      {"Near the rndbt, the truck in front brks hard.",
       {R"({"exists": {"start_region": 0, "speed_trend": "decreasing"}})"}},
  });
}

TEST(Phrasings, CannotNegatesAndSoItIsTheSubjectACauseExplains) {
  expect_all({
      // "cannot / unable to" + action negates it; in "X cannot ... because Y ..., so it ...", "it" is X (the
      // subject the cause explains), not Y (the cause's subject).
      {"The AV is unable to turn left because an oncoming lorry is in the way, so it stops.",
       {R"({"ego": {"type": 1, "speed_trend": "decreasing"}})"}},
      {"The test vehicle cannot merge because a coach sits beside it in the right lane, so it slows down.",
       {R"({"ego": {"type": 1, "speed_trend": "decreasing"}})",
        R"({"exists": {"start_region": [1, 2], "speed_trend": "constant"}})"}},
      {"The test car cannot change lanes since a motorbike is alongside on the left, so it brakes.",
       {R"({"ego": {"type": 1, "speed_trend": "decreasing"}})",
        R"({"exists": {"start_region": [4, 5], "speed_trend": "constant"}})"}},
  });
}

TEST(Phrasings, ATurnNamingAPlaceIsNoTurn) {
  expect_all({
      // "left-turn / right-turn" before a queue, an arrow, a signal, a pocket ...: a place at a junction, no
      // turn of the vehicle's.
      {"We wait at the left-turn signal behind a taxi.",
       {R"({"ego": {"type": 0}})", R"({"map": {"has_intersection": true}})"}},
      {"A right-turn queue has formed and the ego waits at the back of it, everyone stationary.",
       {R"({"ego": {"type": 0}})", R"({"exists": {"start_region": 0, "type": 0}})"}},
      {"The AV sits in a left-turn pocket behind two stopped vans.",
       {R"({"ego": {"type": [0, 1]}})", R"({"count": {"min": 2, "where": {"start_region": 0, "type": 0}}})"}},
  });
}

TEST(Phrasings, TheEgosPlaceInTheLineOfItsLane) {
  expect_all({
      // "the ego is the Nth car / vehicle in the <...> lane": N - 1 vehicles ahead of it in its lane (the lane
      // read by the lane rules).
      {"I am the fourth car in the right-hand lane at the red light.",
       {R"({"count": {"min": 3, "max": 3, "where": {"start_region": 0, "type": 0}}})"}},
      {"Our car is the third vehicle in the middle lane of three, everyone waiting.",
       {R"({"count": {"min": 2, "max": 2, "where": {"start_region": 0}}})"}},
      {"The test car is the sixth vehicle in the bus lane.",
       {R"({"num_vehicles": 6})", R"({"count": {"min": 5, "where": {"start_region": 0}}})"}},
  });
}

TEST(Phrasings, VehiclesNamedWhereAQueuePositionPutsThemAreThoseVehicles) {
  expect_all({
      // "third in line ..., with two cars ahead of us": the cars named ahead of the ego are the ones its place in
      // the queue implies, not more.
      {"The SUT is fourth in line at the junction, three cars in front of the SUT and a bus behind it.",
       {R"({"num_vehicles": 5})", R"({"count": {"min": 3, "max": 3, "where": {"start_region": 0}}})"}},
      {"I am second in the queue at the red light with one car ahead of me.",
       {R"({"num_vehicles": 2})", R"({"exists": {"start_region": 0, "type": 0}})"}},
      {"Our car is second in line at the stop line with a bus ahead of us and two vans behind.",
       {R"({"num_vehicles": 4})", R"({"count": {"min": 2, "max": 2, "where": {"start_region": 3}}})"}},
  });
}

TEST(Phrasings, ARoadKindBeforeTheVehicleNounKeepsTheCount) {
  expect_all({
      // "three motorway vehicles", "four highway trucks": the road's kind between a count and the vehicle noun
      // is the road (a motorway / highway), the count and the noun kept.
      {"Four highway trucks ahead of us slow down.",
       {R"({"num_vehicles": 5})",
        R"({"count": {"min": 4, "where": {"start_region": 0, "speed_trend": "decreasing"}}})"}},
      {"Two freeway coaches pass us on the left.", {R"({"num_vehicles": 3})"}},
      {"Three motorway lorries are in front of us.",
       {R"({"num_vehicles": 4})", R"({"count": {"min": 3, "max": 3, "where": {"start_region": 0}}})"}},
  });
}

TEST(Phrasings, AVehicleNamedByItsPlaceIsNeverTheEgo) {
  expect_all({
      // "the lead / front / following vehicle" after the ego is named: another vehicle (it was read as the ego when
      // its noun matched the ego's, so no vehicle was made).
      {"We stay 20 m behind the lead vehicle.", {R"({"num_vehicles": 2})", R"({"exists": {"start_region": 0}})"}},
      {"Our car is ahead of the following vehicle by 10 m.",
       {R"({"num_vehicles": 2})", R"({"exists": {"start_region": 3}})"}},
      {"The SUT keeps pace with the front vehicle, both doing 50 km/h.",
       {R"({"num_vehicles": 2})", R"({"exists": {"start_region": 0}})"}},
  });
}

TEST(Phrasings, SlowingInAJamShowsInTheSpeedBins) {
  expect_all({
      // A vehicle that slows down in a jam starts in the jam's upper speeds (4.2-4.9 m/s), so that its slowing
      // crosses a 2.5 m/s bin (from 1.5-4 m/s, half the speed stayed in bin 0).
      {"We are stuck in a traffic jam and the car ahead of us slows down.",
       {R"({"exists": {"start_region": 0, "speed_trend": "decreasing"}})"}},
      {"In rush-hour traffic the ego and four other cars all slow down.",
       {R"({"ego": {"speed_trend": "decreasing"}})",
        R"({"count": {"min": 4, "where": {"speed_trend": "decreasing"}}})"}},
      {"During a traffic jam the lorry in front of us gradually slows.",
       {R"({"exists": {"start_region": 0, "speed_trend": "decreasing"}})"}},
  });
}

TEST(Phrasings, AVehicleOnASideRoadIsOnTheCrossingRoad) {
  expect_all({
      // "at the junction / crossroads on our right", "out of / in a side road / street on the left": a vehicle
      // there is on the crossing road, coming from that side (it was placed beside us, going our way).
      {"The delivery truck pulls out of a side road on the left in front of the ego.",
       {R"({"exists": {"direction": 3}})", R"({"map": {"has_intersection": true}})"}},
      {"An SUV is stopped at the crossroads to my right, then pulls out in front of me.",
       {R"({"exists": {"direction": 2, "initial_speed_bin": 0}})"}},
      {"A hatchback is waiting at the junction on the left.", {R"({"exists": {"direction": 3, "type": 0}})"}},
      {"A pickup is parked at the junction on our right and then drives off.", {R"({"exists": {"direction": 2}})"}},
  });
}

TEST(Phrasings, ASidewaysVerbWithASideAtAJunctionIsATurn) {
  expect_all({
      // "swings / veers / bears / cuts left at the junction / crossroads / lights": a turn there, not a lane change.
      {"The van ahead veers right at the junction.",
       {R"({"exists": {"start_region": 0, "type": 3}})", R"({"map": {"has_intersection": true}})"}},
      {"A taxi in front of us bears right at the intersection.", {R"({"exists": {"start_region": 0, "type": 3}})"}},
      {"The coach ahead of the AV swung left at the lights while we carried straight on.",
       {R"({"exists": {"start_region": 0, "type": 2}})"}},
  });
}

TEST(Phrasings, AProtectedOrUnprotectedTurnIsATurnAtAJunction) {
  expect_all({
      // "an unprotected left", "a protected right": the turn, at a junction (the words were not read).
      {"Our car attempts an unprotected left across the oncoming traffic.",
       {R"({"ego": {"type": 2}})", R"({"map": {"has_intersection": true}})"}},
      {"The AV has a protected left on a green arrow.",
       {R"({"ego": {"type": 2}})", R"({"map": {"has_intersection": true}})"}},
      {"Protected right for the test car, nobody else around.",
       {R"({"ego": {"type": 3}})", R"({"map": {"has_intersection": true}})"}},
  });
}

TEST(Phrasings, TheEgoBeingAtOneEndOfTheGroup) {
  expect_all({
      // "(a group of N), <the ego> being / is the last / first one": the ego is one of the N, at that end; "the
      // host / test / subject <vehicle noun>" is the ego.
      {"A convoy of four lorries on the motorway, the test lorry being the last one.",
       {R"({"num_vehicles": 4})", R"({"count": {"min": 3, "max": 3, "where": {"start_region": 0}}})"}},
      {"Five cars drive in a column, the ego being the first one.",
       {R"({"num_vehicles": 5})", R"({"count": {"min": 4, "max": 4, "where": {"start_region": 3}}})"}},
      {"Three vans travel in a line, the subject van being the rearmost one.",
       {R"({"num_vehicles": 3})", R"({"count": {"min": 2, "max": 2, "where": {"start_region": 0}}})"}},
  });
}

TEST(Phrasings, OfACountAfterALaneIsTheLanesOfOurDirection) {
  expect_all({
      // "the rightmost lane of three", "lane 1, the nearside lane, of three": "of N" after a lane (an
      // appositive between them or not) counts the lanes of the ego's direction.
      {"The ego drives in the leftmost lane of four.",
       {R"({"map": {"same_direction_lanes": 4, "ego_lane_from_right": 4}})"}},
      {"My car is in the middle lane of 3, and a bus is ahead of us.",
       {R"({"map": {"same_direction_lanes": 3, "ego_lane_from_right": 2}})"}},
      {"Driving on the left, the test vehicle is in lane 2, the offside lane, of two.",
       {R"({"map": {"same_direction_lanes": 2}})"}},
      {"Rightmost lane of five, that's where we are.",
       {R"({"map": {"same_direction_lanes": 5, "ego_lane_from_right": 1}})"}},
  });
}

TEST(Phrasings, PassingAndOvertakingLanesAreTheFastLane) {
  expect_all({
      // "passing" and "overtaking" read as lane words (their lemmas are the verbs "pass", "overtake").
      {"We cruise in the overtaking lane of a three-lane motorway.",
       {R"({"map": {"same_direction_lanes": 3, "ego_lane_from_right": 3}})"}},
      {"The AV is in the passing lane; the road has two lanes in our direction.",
       {R"({"map": {"same_direction_lanes": 2, "ego_lane_from_right": 2}})"}},
      {"Keep the subject vehicle in the passing lane of a highway with three lanes each way.",
       {R"({"map": {"same_direction_lanes": 3, "ego_lane_from_right": 3}})"}},
  });
}

TEST(Phrasings, AVehicleInEachNeighbouringLaneIsTwo) {
  expect_all({
      // "a car in each neighbouring lane": one per lane beside, two in all, as "a car on each side".
      {"We are in the centre lane with a lorry in each adjacent lane.",
       {R"({"num_vehicles": 3})", R"({"exists": {"start_region": [0, 1, 2]}})",
        R"({"exists": {"start_region": [3, 4, 5]}})"}},
      {"A motorbike rides in either neighbouring lane while the AV holds the middle lane.", {R"({"num_vehicles": 3})"}},
      {"The host vehicle is in the middle of three lanes, one van in each flanking lane.", {R"({"num_vehicles": 3})"}},
  });
}

TEST(Phrasings, TheObjectOfAVerbIsNotItsSubject) {
  expect_all({
      // "the vehicle" names the last vehicle of that noun, but the object of the subject's own verb or
      // placement is another one ("the ego follows the vehicle ahead": two vehicles).
      {"The ego follows the vehicle ahead at 15 m/s.",
       {R"({"num_vehicles": 2})", R"({"exists": {"start_region": 0}})"}},
      {"We drove 25 metres behind the leading vehicle.",
       {R"({"num_vehicles": 2})", R"({"exists": {"start_region": 0}})"}},
      {"The test car is tailing the front vehicle on a motorway.", {R"({"num_vehicles": 2})"}},
  });
}

TEST(Phrasings, ABareSpeedAfterDoInTheTextsUnit) {
  expect_all({
      // "while we do 70": a bare number after "do" (any form) is a speed in the unit the text uses.
      {"A bus passes us in the other direction at 60 km/h while we do 40.", {R"({"ego": {"initial_speed_bin": 4}})"}},
      {"I did about 30 mph and the taxi in front did 20.",
       {R"({"exists": {"start_region": 0, "initial_speed_bin": 3}})"}},
      {"The truck ahead does 15 m/s; the ego does 12.", {R"({"ego": {"initial_speed_bin": 4}})"}},
  });
}

TEST(Phrasings, SpeedLostAndCoasting) {
  expect_all({
      // Speed as a thing lost ("loses / sheds / bleeds off speed") and coasting are a deceleration.
      {"The ego slowly loses speed on the incline.", {R"({"ego": {"speed_trend": "decreasing"}})"}},
      {"Our car freewheels down the road, shedding momentum.", {R"({"ego": {"speed_trend": "decreasing"}})"}},
      {"The test vehicle coasts towards the junction while a bus waits on the right.",
       {R"({"ego": {"speed_trend": "decreasing"}})"}},
      {"A lorry ahead of us bleeds off speed.", {R"({"exists": {"start_region": 0, "speed_trend": "decreasing"}})"}},
  });
}

TEST(Phrasings, KeepingPaceIsTheSameSpeed) {
  expect_all({
      // "keeps pace with / stays level with X at S": the same speed as X; the speed stated for one is the
      // other's too.
      {"A taxi to our right stays level with us at 50 km/h.",
       {R"({"ego": {"initial_speed_bin": 5}})", R"({"exists": {"start_region": [1, 2], "initial_speed_bin": 5}})"}},
      {"The motorbike on our left keeps abreast of the ego at 12 m/s.", {R"({"ego": {"initial_speed_bin": 4}})"}},
      {"The ego keeps pace with the bus in front of it.",
       {R"({"exists": {"start_region": 0}})", R"({"num_vehicles": 2})"}},
  });
}

TEST(Phrasings, ItInAPlacementOfTheObjectIsTheSubject) {
  expect_all({
      // "(the subject) ... the sedan in front of it": "it" is the subject, not the sedan itself.
      {"The test vehicle drives at the same speed as the sedan in front of it.",
       {R"({"exists": {"start_region": 0}})"}},
      {"The AV is at the same speed as the van ahead of it.", {R"({"exists": {"start_region": 0}})"}},
      {"Our car goes at the same pace as a coach directly in front of it.", {R"({"exists": {"start_region": 0}})"}},
  });
}

TEST(Phrasings, DoingATonIsAHundredMph) {
  expect_all({
      {"A sports car doing a ton flies past us on the motorway.", {R"({"exists": {"initial_speed_bin": 8}})"}},
      {"We were at a ton in the outside lane when a van pulled out.", {R"({"ego": {"initial_speed_bin": 8}})"}},
      {"The BMW behind is doing well over a ton.", {R"({"exists": {"initial_speed_bin": 8, "start_region": 3}})"}},
  });
}

TEST(Phrasings, GettingAheadFromBehindIsAPass) {
  expect_all({
      // "gets ahead of / noses in front of X" is where the vehicle ends; from behind or beside the ego it
      // passes the ego (an overtake).
      {"A motorbike behind us swings into the right lane and gets ahead of the ego.",
       {R"({"exists": {"start_region": [2, 3, 4], "final_region": [0, 1, 5]}})"}},
      {"A sports car comes up behind the AV, pulls out to the left and gets in front of it.",
       {R"({"exists": {"start_region": [2, 3, 4], "final_region": [0, 1, 5]}})"}},
      {"The taxi behind me moves into the left lane and noses ahead of me.",
       {R"({"exists": {"start_region": [3, 4], "final_region": [0, 5]}})"}},
  });
}

TEST(Phrasings, ASpeedSetIsNotASpeedReached) {
  expect_all({
      // "set X's initial speed to S", "its starting speed to S": the speed X starts at, not one it reaches.
      {"Set the ego's starting speed to 14 m/s and the truck ahead's to 8 m/s.",
       {R"({"ego": {"initial_speed_bin": 5, "speed_trend": "constant"}})",
        R"({"exists": {"start_region": 0, "initial_speed_bin": 3}})"}},
      {"The test vehicle's initial velocity is set to 20 km/h; a van is behind it.",
       {R"({"ego": {"initial_speed_bin": 2, "speed_trend": "constant"}})"}},
      {"We set the AV's speed to 40 km/h on an empty road.", {R"({"ego": {"initial_speed_bin": 4}})"}},
  });
}

TEST(Phrasings, FromOneTrafficLaneIntoAnother) {
  expect_all({
      // "from the slow lane into the fast lane": the lanes by their traffic words, swapped when driving on
      // the left.
      {"The ego moves from the slow lane to the fast lane of a two-lane expressway.",
       {R"({"ego": {"type": 4}})", R"({"map": {"ego_lane_from_right": 1}})"}},
      {"In the UK we went from the nearside lane into the offside lane on a two-lane dual carriageway.",
       {R"({"ego": {"type": 5}})", R"({"map": {"ego_lane_from_right": 2}})"}},
      {"The AV shifts from the passing lane over to the curb lane.", {R"({"ego": {"type": 5}})"}},
  });
}

TEST(Phrasings, SidesWrittenWithWard) {
  expect_all({
      // "leftward(s)", "rightward(s)": the side.
      {"A coach ahead of us makes a rightward lane change.", {R"({"exists": {"type": 5, "start_region": 0}})"}},
      {"The ego drifts leftwards into the next lane.", {R"({"ego": {"type": 4}})"}},
      {"The test car swerves rightward to avoid a pothole.", {R"({"ego": {"type": 5}})"}},
  });
}

TEST(Phrasings, ARegionOfTheEgoByThePossessive) {
  expect_all({
      // "at the ego's front-right", "in our rear left": the region of the ego named by the possessive;
      // "ends directly / right ahead of": where it ends.
      {"A delivery van at the AV's rear left keeps going.", {R"({"exists": {"start_region": 4}})"}},
      {"There is a taxi at our front left.", {R"({"exists": {"start_region": 5}})"}},
      {"A bus at the ego's front-right moves over and ends right in front of the ego.",
       {R"({"exists": {"start_region": 1, "type": 4}})"}},
  });
}

TEST(Phrasings, AnOrdinalLaneWithNoVerbOfPlace) {
  expect_all({
      // "Second lane from the left, that's where the AV is": the ordinal lane in a note with no "in" / "on".
      {"Third lane from the right of a four-lane one-way street: that is our car.",
       {R"({"map": {"ego_lane_from_right": 3}})"}},
      {"Second lane counted from the left, five lanes our way: the SUT.",
       {R"({"map": {"ego_lane_from_right": 4, "same_direction_lanes": 5}})"}},
      {"Ego: 2nd lane from the right, four lanes one way.", {R"({"map": {"ego_lane_from_right": 2}})"}},
  });
}

TEST(Phrasings, LanesEachWayOnTheCrossStreet) {
  expect_all({
      // "N lanes in each direction / each way on the cross street": the cross street's lanes, both ways.
      {"We turn left at a junction that has three lanes each way on the side road.",
       {R"({"map": {"has_intersection": true, "perpendicular_up_lanes": 3, "perpendicular_down_lanes": 3}})"}},
      {"The ego goes straight over a junction with two lanes each way on the intersecting road.",
       {R"({"map": {"has_intersection": true, "perpendicular_up_lanes": 2, "perpendicular_down_lanes": 2}})"}},
      {"The AV waits at a red light, two lanes in both directions on the cross road.",
       {R"({"map": {"has_intersection": true, "perpendicular_up_lanes": 2, "perpendicular_down_lanes": 2}})"}},
  });
}

TEST(Phrasings, TheEgoLaneAsACompound) {
  expect_all({
      // "into the ego lane" (no "'s"): the ego's lane; a speed after it is the mover's, not the ego's.
      {"A lorry on our right makes a left lane change into the ego lane at 50 km/h.",
       {R"({"exists": {"type": 4, "initial_speed_bin": 5}})", R"({"num_vehicles": 2})"}},
      {"From the left, a white van performs a lane change into the AV lane at 12 m/s.",
       {R"({"exists": {"initial_speed_bin": 4}})", R"({"num_vehicles": 2})"}},
      {"Target car moves over into the SUT lane at 30 mph, ahead of it.",
       {R"({"exists": {"initial_speed_bin": 5}})", R"({"num_vehicles": 2})"}},
  });
}

TEST(Phrasings, DriftingOverALineTowardsUs) {
  expect_all({
      // "drifts over the centre line towards us": towards the ego's lane across the marking; an oncoming
      // vehicle stays oncoming, ahead (the merge is reported as ignored).
      {"A van in the lane to our left drifts across the white line towards us.",
       {R"({"exists": {"type": 5, "start_region": [0, 4, 5]}})"}},
      {"The lorry on our right veers over the dividing line toward our lane.",
       {R"({"exists": {"type": 4, "start_region": [0, 1, 2]}})"}},
      {"An oncoming bus wanders over the center line towards me.",
       {R"({"exists": {"direction": 1, "start_region": [0, 5]}})"}},
  });
}

TEST(Phrasings, PullingAwayAtAStatedSpeed) {
  expect_all({
      // "a coach doing 25 km/h pulls away": moving at its stated speed, it draws away (a speed-up from that
      // speed), not a start from rest; "pulls away at 20 km/h" from the lights stays a start.
      {"The taxi ahead, doing 30 mph, drives off and leaves us behind.",
       {R"({"exists": {"start_region": 0, "initial_speed_bin": 5}})"}},
      {"A motorbike travelling at 10 m/s in front of the ego pulls away.",
       {R"({"exists": {"start_region": 0, "initial_speed_bin": 4}})"}},
      {"Doing 40 km/h, the lorry in front of us moves off into the distance.",
       {R"({"exists": {"start_region": 0, "initial_speed_bin": 4}})"}},
  });
}

TEST(Phrasings, AtTheFrontOfAQueueAndAChangingSignal) {
  expect_all({
      // "at the front / head of the queue": ahead of it (as "at the back of" is behind it); "when the lights /
      // signal change(s)": a signal, so a junction.
      {"The ego waits at the front of the queue.",
       {R"({"ego": {"type": 0}})", R"({"count": {"min": 3, "where": {"start_region": 3}}})"}},
      {"The AV sits at the head of a queue of four cars.", {R"({"count": {"min": 3, "where": {"start_region": 3}}})"}},
      {"The test car is at the front of a line of three lorries.",
       {R"({"count": {"min": 2, "where": {"start_region": 3}}})"}},
      {"When the signal changes, the van ahead of us moves off.", {R"({"map": {"has_intersection": true}})"}},
      {"As the lights change, we pull away.",
       {R"({"map": {"has_intersection": true}})", R"({"ego": {"initial_speed_bin": 0, "speed_trend": "increasing"}})"}},
  });
}

TEST(Phrasings, ASidewaysMoveByAnUnknownVerb) {
  expect_all({
      // "over / across (a lane) to the left / right" right after a verb no rule knows: a lane change to that
      // side (the verb is still reported).
      {"The ego scoots over to the left.", {R"({"ego": {"type": 4}})"}},
      {"A taxi ahead of us wriggles across one lane to the right.", {R"({"exists": {"type": 5, "start_region": 0}})"}},
      {"We jink over a lane towards the right.", {R"({"ego": {"type": 5}})"}},
  });
}

TEST(Phrasings, ALaneAfterIntoIsWhereTheVehicleGoes) {
  expect_all({
      // "into / onto the left lane", "into the fast lane", "into the leftmost of three lanes": where the
      // vehicle goes, whatever the verb (a lane change), when its clause has no action of its own.
      {"The ego eventually squirms into the right lane.", {R"({"ego": {"type": 5}})"}},
      {"A motorbike behind us zips onto the fast lane.", {R"({"exists": {"type": 4, "start_region": 3}})"}},
      {"We glide from the centre lane into the rightmost of the three lanes.",
       {R"({"ego": {"type": 5}})", R"({"map": {"same_direction_lanes": 3, "ego_lane_from_right": 2}})"}},
      {"A bus in front of us lurches into the lane to its left.", {R"({"exists": {"type": 4, "start_region": 0}})"}},
  });
}

TEST(Phrasings, ChangingIntoTheEgosLaneToEndAheadIsAMerge) {
  expect_all({
      // A vehicle in a lane beside the ego that changes lanes towards it and ends ahead of it merges in front
      // of the ego (it was read as an overtake on the other side, and could end behind).
      {"A sedan in the lane to our left changes lanes to the right, finishing ahead of us.",
       {R"({"exists": {"type": 5, "start_region": [0, 4, 5], "final_region": 0}})"}},
      {"The lorry in the left lane changes lanes to the right and ends up in front of the ego.",
       {R"({"exists": {"type": 5, "start_region": [0, 4, 5], "final_region": 0}})"}},
      {"A pickup in the lane on my right switches lanes to the left, ending up just ahead of me.",
       {R"({"exists": {"type": 4, "start_region": [0, 1, 2], "final_region": 0}})"}},
  });
}

TEST(Phrasings, AMergeIntoANamedLaneIsALaneChange) {
  expect_all({
      // "merges left / right into the <named> lane" (not the ego's): a lane change to that side out of the
      // vehicle's own lane (it was a merge into the ego's lane from the other side).
      {"Far ahead of us, a van merges rightward into the kerb lane.",
       {R"({"exists": {"type": 5, "start_region": 0}})"}},
      {"The lorry 20 m in front of us merges left into the overtaking lane.",
       {R"({"exists": {"type": 4, "start_region": 0}})"}},
      {"Our lead vehicle merges left into the passing lane.", {R"({"exists": {"type": 4, "start_region": 0}})"}},
  });
}

TEST(Phrasings, VerbsOfMannerOfMotionGiveTheSpeed) {
  expect_all({
      // Verbs of fast or slow motion with "along / down / through", every form: a speed class.
      {"A BMW behind us is pelting along.", {R"({"exists": {"start_region": 3, "initial_speed_bin": {"min": 6}}})"}},
      {"We are in the left lane and a saloon car in the right lane tanks down the dual carriageway.",
       {R"({"exists": {"start_region": [0, 1, 2], "initial_speed_bin": {"min": 6}}})"}},
      {"In front of us a camper van pootles along.",
       {R"({"exists": {"start_region": 0, "initial_speed_bin": {"max": 1}}})"}},
      {"Ahead, a tractor moseyed down the lane.",
       {R"({"exists": {"start_region": 0, "initial_speed_bin": {"max": 1}}})"}},
  });
}

TEST(Phrasings, PullingOutOfAStopIsAStartIntoTheLaneBeside) {
  expect_all({
      // "pulls out of / from the (bus / tram / taxi) stop, rank, stand": a start from rest at the kerb, into the
      // lane beside it (towards the road).
      {"A coach ahead of us eases out of the bus stop.",
       {R"({"exists": {"start_region": [0, 1], "initial_speed_bin": {"max": 1}, "type": 4}})"}},
      {"Ahead of us a minibus pulls out of the tram stop on the left.",
       {R"({"exists": {"start_region": [0, 5], "initial_speed_bin": {"max": 1}, "type": 5}})"}},
      {"A taxi in front of the ego edges out from the taxi rank.",
       {R"({"exists": {"start_region": [0, 1], "initial_speed_bin": {"max": 1}, "type": 4}})"}},
  });
}

TEST(Phrasings, ALaneCountWithTheWordLanesLeftOut) {
  expect_all({
      // After "N lanes <direction>", a number with the direction words "N lanes" takes ("one the other way",
      // "three going the opposite way", "two heading our way") is lanes too.
      {"A two-way street with three lanes heading north and two going the opposite way.",
       {R"({"map": {"same_direction_lanes": 3, "opposite_lanes": 2}})"}},
      {"There are two lanes in the oncoming direction and three our way.",
       {R"({"map": {"same_direction_lanes": 3, "opposite_lanes": 2}})"}},
      {"Undivided street: four lanes our way, one the other way, and a taxi ahead.",
       {R"({"map": {"same_direction_lanes": 4, "opposite_lanes": 1}})"}},
  });
}

TEST(Phrasings, LanesNumberedByAListAndOccupied) {
  expect_all({
      // A list of lane numbers from 1 ("lanes numbered 1, 2, 3") is the lanes of the ego's direction; "left to
      // right" / "right to left" after a numbering word is the side numbered from; "all one direction" is a
      // one-way road; "occupies / uses the <lane word> lane" is the lane it is in.
      {"Lanes are numbered right to left: 1, 2 and 3. The AV sits in lane 1.",
       {R"({"map": {"same_direction_lanes": 3, "ego_lane_from_right": 1}})"}},
      {"Lanes numbered left to right: 1, 2, 3, 4, 5, all one direction; we are in lane 2.",
       {R"({"map": {"same_direction_lanes": 5, "ego_lane_from_right": 4, "opposite_lanes": 0}})"}},
      {"The ego uses the kerb lane of a road with three lanes our way.",
       {R"({"map": {"same_direction_lanes": 3, "ego_lane_from_right": 1}})"}},
      {"We occupy the outside lane; two lanes each way.",
       {R"({"map": {"same_direction_lanes": 2, "ego_lane_from_right": 2}})"}},
  });
}

TEST(Phrasings, IntoTheOncomingLaneIsTheOvertakersWay) {
  expect_all({
      // "overtakes / passes X by <any verb> into the oncoming lane": the way the overtaker goes, not the lane X
      // is in (X was put in the oncoming lane, driving towards us).
      {"The ego overtakes a stopped bin lorry by pulling briefly into the opposite lane.",
       {R"({"exists": {"type": 0, "start_region": 0, "final_region": [2, 3]}})", R"({"num_vehicles": 2})"}},
      {"A taxi behind us passes us by nipping out into the oncoming lane.",
       {R"({"exists": {"start_region": [3, 4], "final_region": [0, 1, 5], "direction": 0}})"}},
      {"The AV passes a parked car by edging into the oncoming lane.",
       {R"({"exists": {"type": 0, "start_region": 0, "final_region": [2, 3], "direction": 0}})"}},
      {"I overtook the stationary bus by weaving into the opposing lane.",
       {R"({"exists": {"type": 0, "start_region": 0, "final_region": [2, 3], "direction": 0}})"}},
  });
}

TEST(Phrasings, ANegatedMotionOfEveryoneIsAStandstill) {
  expect_all({
      // "nobody is moving", "nobody moving", "no one moves": every vehicle (the ego among them) stands
      // still; after "with ... and", the clause about everyone is a new subject, not one more vehicle "with"
      // names.
      {"Three vans sit in front of us. Nobody is moving.",
       {R"({"ego": {"type": 0}})", R"({"count": {"min": 3, "where": {"type": 0, "start_region": 0}}})"}},
      {"We are boxed in on a motorway with four lorries around us and nobody is moving.",
       {R"({"ego": {"type": 0}})", R"({"count": {"min": 4, "where": {"type": 0}}})"}},
      {"Five cars ahead of me at the lights, nobody moving.",
       {R"({"ego": {"type": 0}})", R"({"count": {"min": 5, "where": {"type": 0}}})"}},
      {"The ego is behind two buses, and no one moves.",
       {R"({"ego": {"type": 0}})", R"({"count": {"min": 2, "where": {"type": 0}}})"}},
  });
}

TEST(Phrasings, CountsAsRangesPartsAndParticiples) {
  expect_all({
      // A range of counts ("two or three", "four to six") is read as its lower end (the range's words read).
      {"Two or three lorries are parked ahead.", {R"({"num_vehicles": [3, 4]})"}},
      {"We are followed by four to six cars.", {R"({"num_vehicles": [5, 7]})"}},
      {"Five or six vans wait at the lights in front of us.", {R"({"num_vehicles": [6, 7]})"}},
      // "two of which / whom / them": a part of the group named last, a subject of its own.
      {"We drive with six lorries around us, three of which are parked.",
       {R"({"num_vehicles": 7})", R"({"count": {"min": 3, "max": 3, "where": {"type": 0}}})",
        R"({"ego": {"type": 1}})"}},
      {"Seven vehicles share the road with us, four of whom are coming the other way.",
       {R"({"num_vehicles": 8})", R"({"count": {"min": 4, "max": 4, "where": {"direction": 1}}})"}},
      {"Our car and five others, two of which are parked, are on a two-lane road.",
       {R"({"num_vehicles": 6})", R"({"count": {"min": 2, "max": 2, "where": {"type": 0}}})"}},
      // A number with its noun left out before a participle and a place: the participle is the vehicles' verb.
      {"We have a van ahead and two trailing behind us.",
       {R"({"num_vehicles": 4})", R"({"count": {"min": 2, "where": {"start_region": 3}}})"}},
      {"One car sits ahead, three following close behind.",
       {R"({"num_vehicles": 5})", R"({"count": {"min": 3, "where": {"start_region": 3}}})"}},
      {"Four vehicles around us: two cruising ahead and two idling behind.",
       {R"({"num_vehicles": 5})", R"({"count": {"min": 2, "max": 2, "where": {"start_region": 0}}})"}},
      // "N vehicles on the road / in the scene counting / including ours": the ego one of them.
      {"Four cars on the road counting ours.", {R"({"num_vehicles": 4})"}},
      {"Three trucks on the road, counting us, wait at the lights.", {R"({"num_vehicles": 3})"}},
      {"Five cars on the street, including ours, wait at the red light.", {R"({"num_vehicles": 5})"}},
  });
}

TEST(Phrasings, HedgedCountsAndOthersBesidesTheEgoAreRead) {
  // "maybe ten", "perhaps six", "roughly 8": the hedge is part of the count; "N others besides us / apart
  // from me": the ego not among them. Nothing of either is left unread.
  for (const char* t :
       {"Perhaps six vans sit behind the ego.", "Possibly seven cars queue ahead of us.",
        "There are maybe four trucks in front.", "There are two others besides me: one ahead and one behind.",
        "Four others apart from us are on the road.", "We see three others besides us, all parked."}) {
    const auto r = text::interpret_offline(t, {}, {});
    EXPECT_TRUE(r.not_understood.empty()) << t << ": " << (r.not_understood.empty() ? "" : r.not_understood[0]);
  }
  expect_all({
      {"Perhaps six vans sit behind the ego.", {R"({"num_vehicles": 7})"}},
      {"There are two others besides me: one ahead and one behind.",
       {R"({"num_vehicles": 3})", R"({"exists": {"start_region": 0}})", R"({"exists": {"start_region": 3}})"}},
  });
}

TEST(Phrasings, NoBeforeAnActionNounAndTheEgoPlusACount) {
  expect_all({
      // "no turns", "no turning", "no overtaking": "no" before an action noun negates the action (it was the action).
      {"The van ahead drives straight on; no turns.", {R"({"count": {"max": 0, "where": {"type": [2, 3]}}})"}},
      {"We follow the bus ahead with no overtaking.", {R"({"ego": {"type": 1}})"}},
      {"A car ahead of us at the junction, no turning.", {R"({"count": {"max": 0, "where": {"type": [2, 3]}}})"}},
      // "ego + 5", "ego plus 4", "the AV + 2": that many vehicles besides the ego.
      {"Test setup: ego plus 4, all in one lane.", {R"({"num_vehicles": 5})"}},
      {"The AV + 2 behind it.", {R"({"num_vehicles": 3})", R"({"count": {"min": 2, "where": {"start_region": 3}}})"}},
      {"Ego + 3, all parked behind it.", {R"({"num_vehicles": 4})", R"({"count": {"min": 3, "where": {"type": 0}}})"}},
  });
}

TEST(Phrasings, AGenericCountWithTheEgoAfterNamedVehiclesIsTheTotal) {
  expect_all({
      // After other vehicles are named, "N vehicles / cars, ours included / counting mine" with nothing of its
      // own after it is the scene's total (it added N - 1 more vehicles).
      {"A bus is behind us; four vehicles in total, ours included.", {R"({"num_vehicles": 4})"}},
      {"Two vans ahead of the ego. Five cars including ours.", {R"({"num_vehicles": 5})"}},
      {"One lorry in front of me, so two vehicles on the road counting mine.", {R"({"num_vehicles": 2})"}},
  });
}

TEST(Phrasings, JoiningTheBackOfAStandingQueue) {
  expect_all({
      // A vehicle that joins the back of a queue that stands comes up behind it and stops; "with X joining the
      // back" puts X (not the queue) behind the queue.
      {"Three trucks are stopped ahead. We join the end of the line.",
       {R"({"ego": {"speed_trend": "decreasing", "stopped_at_end": true}})"}},
      {"Two buses wait at the red light and we join the back of the queue.",
       {R"({"ego": {"speed_trend": "decreasing", "stopped_at_end": true}})"}},
      {"Four vans stand at the lights, with our car joining the back.",
       {R"({"count": {"min": 4, "where": {"start_region": 0}}})"}},
      {"A queue of four cars is parked ahead, with the ego joining the back.",
       {R"({"count": {"min": 4, "where": {"start_region": 0, "type": 0}}})",
        R"({"ego": {"speed_trend": "decreasing", "stopped_at_end": true}})"}},
  });
}

TEST(Phrasings, AGroupPlacedByTheEgoIsNotTheEgos) {
  expect_all({
      // "N cars in front of us ..., us included": a group placed by the ego does not count the ego; the ego joins
      // it at that end and does what it does.
      {"Three trucks behind me slow down, me included.",
       {R"({"num_vehicles": 4})", R"({"count": {"min": 3, "where": {"start_region": 3}}})",
        R"({"ego": {"speed_trend": "decreasing"}})"}},
      {"Two vans ahead of the ego brake hard, the ego included.",
       {R"({"num_vehicles": 3})", R"({"count": {"min": 2, "where": {"start_region": 0}}})"}},
      {"The line of five cars in front of me pulls away from the lights, mine included.",
       {R"({"num_vehicles": 6})", R"({"count": {"min": 5, "where": {"start_region": 0, "speed_trend": "increasing"}}})",
        R"({"ego": {"speed_trend": "increasing"}})"}},
  });
}

TEST(Phrasings, StopLinesAndBoundedJunctionDistances) {
  expect_all({
      // Standing at / on a stop or give-way line: right at the junction (the longer waiting rule lost it).
      {"Two lorries cross ahead of us as we sit at the stop line.",
       {R"({"map": {"has_intersection": true, "intersection_distance": [0, 1]}})"}},
      {"The ego waits on the give way line while a bus crosses from the left.",
       {R"({"map": {"has_intersection": true, "intersection_distance": [0, 1]}})"}},
      {"Our car idles at the stop line as three vans pass across from the right.",
       {R"({"map": {"has_intersection": true, "intersection_distance": [0, 1]}})"}},
      // "under / less than / within N m": inside the bound; after a comma it is still the junction's distance.
      {"An intersection less than 30 m ahead.", {R"({"map": {"has_intersection": true, "intersection_distance": 1}})"}},
      {"Junction ahead, under 15 m away.", {R"({"map": {"has_intersection": true, "intersection_distance": 0}})"}},
      {"The crossroads, within 20 m.", {R"({"map": {"has_intersection": true, "intersection_distance": 0}})"}},
  });
}

TEST(Phrasings, BothAfterACommaIsTheEgoAndTheVehicleNamed) {
  expect_all({
      // "(a vehicle placed by the ego), both at / doing / going <speed>": the speed of both of them.
      {"A van is 30 m in front of us, both doing 50 km/h.",
       {R"({"ego": {"initial_speed_bin": 5}})", R"({"exists": {"start_region": 0, "initial_speed_bin": 5}})"}},
      {"The truck is ahead of the ego by 25 m, both cruising at 90 km/h.", {R"({"ego": {"initial_speed_bin": 8}})"}},
      {"A hatchback sits 15 m behind us, both going 40 mph.",
       {R"({"ego": {"initial_speed_bin": 7}})", R"({"exists": {"start_region": 3, "initial_speed_bin": 7}})"}},
  });
}

TEST(Phrasings, SoIsTheOtherAndTheSameSpeed) {
  expect_all({
      // "So is / are / does X", "X is too": what the clause before said, the stated speed among it.
      {"We are doing 50 mph. So is the van behind.", {R"({"exists": {"start_region": 3, "initial_speed_bin": 8}})"}},
      {"The bus ahead travels at 40 km/h; so does the taxi behind us.",
       {R"({"exists": {"start_region": 3, "initial_speed_bin": 4}})"}},
      {"The taxi in front goes at 12 m/s. So does the motorbike behind us.",
       {R"({"exists": {"start_region": 3, "initial_speed_bin": 4}})"}},
  });
}

TEST(Phrasings, PartiesNamedByTheirRole) {
  expect_all({
      // The ego's names in reports and lessons ("the insured", "my pupil"); another party's ("the claimant");
      // a party's vehicle is the party, a party's side the side of it.
      {"The claimant's van overtook our insured on the left.",
       {R"({"num_vehicles": 2})", R"({"exists": {"start_region": 4, "final_region": [0, 5]}})"}},
      {"Our insured's white hatchback was doing 30 mph when the claimant's truck came up behind it.",
       {R"({"num_vehicles": 2})", R"({"ego": {"initial_speed_bin": 5}})"}},
      {"My pupil stopped at the red light; a bus waited to the learner's left.",
       {R"({"num_vehicles": 2})", R"({"ego": {"stopped_at_end": true}})"}},
      {"POV2 is parked to the right of the ego.", {R"({"num_vehicles": 2})"}},
      {"The insured was stopped at the lights when the claimant's pickup hit it from behind.",
       {R"({"num_vehicles": 2})", R"({"exists": {"start_region": 3}})"}},
      {"Our insured drove at 40 mph; the claimant's sedan was parked to the insured's right.",
       {R"({"num_vehicles": 2})", R"({"exists": {"start_region": [1, 2], "type": 0}})"}},
  });
}

TEST(Phrasings, PassiveWithNoAgent) {
  expect_all({
      // "we were overtaken", "the ego got rear-ended": someone unnamed acts on the subject.
      {"We were overtaken on the motorway.",
       {R"({"num_vehicles": 2})", R"({"exists": {"start_region": [2, 3, 4], "final_region": [0, 1, 5]}})"}},
      {"Our van was passed on the left while cruising.",
       {R"({"exists": {"start_region": 4, "final_region": [0, 5]}})"}},
      {"The ego got rear-ended at the lights.", {R"({"exists": {"start_region": 3}})"}},
      {"My car was hit from behind as it slowed.", {R"({"num_vehicles": 2})", R"({"exists": {"start_region": 3}})"}},
  });
}

TEST(Phrasings, DriversAsPronounsAndTheWaiterActsNext) {
  expect_all({
      // "she" / "he": the driver named before ("my pupil", "a learner"), its vehicle; "a learner" is a vehicle.
      {"My pupil followed a learner for a mile. She then overtook it.",
       {R"({"num_vehicles": 2})", R"({"exists": {"start_region": 0, "final_region": [2, 3, 4]}})"}},
      {"My student sat at the give way line. He waited for a gap in the traffic and then turned left.",
       {R"({"ego": {"type": 2}})"}},
      // "X waited for / let Y ..., then <verb>": the clause after is X's again.
      {"We waited for the lorry to pass, then turned right.", {R"({"ego": {"type": 3}})"}},
      {"The ego let a taxi go first and then turned left.", {R"({"ego": {"type": 2}})"}},
  });
}

TEST(Phrasings, CountsBesidesTheEgoAndAllOfThem) {
  expect_all({
      // "ego plus N <describing words> vehicles": N besides the ego.
      {"Us plus five waiting cars at the lights.", {R"({"num_vehicles": 6})"}},
      {"The ego plus 3 red trucks on a motorway.", {R"({"num_vehicles": 4})"}},
      // "a scene with N vehicles around / behind the ego": placed by the ego, so N besides it.
      {"Build a scene with eight vehicles surrounding us.", {R"({"num_vehicles": 9})"}},
      {"Make a scenario with six cars behind the ego.", {R"({"num_vehicles": 7})"}},
      // "all cars" / "all the vehicles" after vehicles were named: every one of them, no more.
      {"Four vans sit ahead of us; all vehicles are stationary.", {R"({"num_vehicles": 5})"}},
      {"There are six cars, ours among them. All the cars head north.", {R"({"num_vehicles": 6})"}},
  });
}

TEST(Phrasings, CountsOfUsAndIncludingTheEgo) {
  expect_all({
      // "N of us", "the N of us", "N including ego" (no noun): N vehicles, the ego one of them.
      {"The four of us queued at the lights.", {R"({"num_vehicles": 4})"}},
      {"All three of us turned left at the junction.", {R"({"num_vehicles": 3})"}},
      {"Five including us travel on the motorway.", {R"({"num_vehicles": 5})"}},
      {"Six of us were crawling along in the rain.", {R"({"num_vehicles": 6})"}},
  });
}

TEST(Phrasings, BareSpeedNumbersOnMilesAnHourRoadsAreMph) {
  expect_all({
      // No unit in the text, but a road (or vehicle) named where speeds are in mph: a bare speed is in mph.
      {"We cruise along the freeway at sixty.", {R"({"ego": {"initial_speed_bin": 8}})"}},
      {"On the dual carriageway the lorry ahead of us sits at forty.",
       {R"({"exists": {"start_region": 0, "initial_speed_bin": 7}})"}},
      {"A coach behind us on the motorway is doing roughly 30.",
       {R"({"exists": {"start_region": 3, "initial_speed_bin": 5}})"}},
      {"The interstate is empty and I am going about 25.", {R"({"ego": {"initial_speed_bin": 4}})"}},
  });
}

TEST(Phrasings, BareSpeedAfterAChangeVerbAndToIsTheSpeedReached) {
  expect_all({
      // "<verb of a speed change> ... to (about) N": the speed at the end, in the text's unit, and a
      // linking word after the number ("as", "when", "because") is no unit.
      {"On the motorway we slow down to 30 because of fog.",
       {R"({"ego": {"final_speed_bin": 5, "speed_trend": "decreasing"}})"}},
      {"Doing 30 mph, I accelerate to 50 and then hold it.",
       {R"({"ego": {"final_speed_bin": 8, "speed_trend": "increasing"}})"}},
      {"On the freeway the truck ahead of us slows to 25 as the lanes narrow.",
       {R"({"exists": {"start_region": 0, "final_speed_bin": 4, "speed_trend": "decreasing"}})"}},
      {"The lorry in front, doing 40, brakes to about 10 when the lights change.",
       {R"({"exists": {"start_region": 0, "final_speed_bin": 1, "speed_trend": "decreasing"}})"}},
  });
}

TEST(Phrasings, ProgressiveStopsAndAdverbsBeforeToAStandstill) {
  expect_all({
      // "is stopping": a stop under way (moving, then at rest), not a vehicle stopped all along.
      {"The van ahead of us is stopping quickly.",
       {R"({"exists": {"start_region": 0, "speed_trend": "decreasing", "stopped_at_end": true}})"}},
      {"A taxi in front of the ego is halting.",
       {R"({"exists": {"start_region": 0, "speed_trend": "decreasing", "stopped_at_end": true}})"}},
      // "<verb> <adverb> to a standstill / halt / stop": the adverb does not break the stop.
      {"The bus in front slows sharply to a standstill.",
       {R"({"exists": {"start_region": 0, "speed_trend": "decreasing", "stopped_at_end": true}})"}},
      {"The lorry ahead comes gradually to a halt.",
       {R"({"exists": {"start_region": 0, "speed_trend": "decreasing", "stopped_at_end": true}})"}},
      {"The car ahead is stopping.",
       {R"({"exists": {"start_region": 0, "speed_trend": "decreasing", "stopped_at_end": true}})"}},
      {"The pickup in front eases gently to a standstill.",
       {R"({"exists": {"start_region": 0, "speed_trend": "decreasing", "stopped_at_end": true}})"}},
  });
}

TEST(Phrasings, MostLeftOrRightAfterTheLaneIsTheOuterLane) {
  expect_all({
      // "the lane most left / (the) most right": the superlative after its noun is leftmost / rightmost.
      {"Our car is in the lane most left of four.",
       {R"({"map": {"same_direction_lanes": 4, "ego_lane_from_right": 4}})"}},
      {"Three lanes go our way and the ego takes the lane most left.",
       {R"({"map": {"same_direction_lanes": 3, "ego_lane_from_right": 3}})"}},
      {"On a four-lane motorway we sit in the lane the most right.",
       {R"({"map": {"same_direction_lanes": 4, "ego_lane_from_right": 1}})"}},
  });
}
