// How the interpreter names vehicles: the ego's many names, and vehicles labelled by letter as
// accident reports write them ("Vehicle A", "car B").
#include <gtest/gtest.h>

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

}  // namespace
}  // namespace itraj::test
