// The interaction-aware prompt, generated from codes::CodeOptions (docs/prompt.md).
#include "interacttraj/text/prompt.h"

#include <cmath>

#include "interacttraj/codes/text_format.h"
#include "interacttraj/core/error.h"
#include "interacttraj/text/interpreter.h"

namespace itraj::text {

namespace {

std::string num(double v) { return format("%g", v); }

/// "[0 - 'front', 1 - 'front right', ...]"
std::string region_list(int n) {
  std::string s = "[";
  for (int r = 0; r < n; ++r) {
    s += format("%s%d - '%s'", r ? ", " : "", r, codes::region_name(r, n).c_str());
  }
  return s + "]";
}

/// "0 means the front, 1 the front right, ..."
std::string region_sentence(int n) {
  std::string s;
  for (int r = 0; r < n; ++r) {
    s += format("%s%d means the %s", r == 0 ? "" : (r == n - 1 ? " and " : ", "), r, codes::region_name(r, n).c_str());
  }
  return s;
}

std::string distance_rule(double gap, double range, int top, const char* what) {
  return format(
      "the range is from 0 to %s meters with %s-meter intervals, so the index is in [0, %d]: index k means %s "
      "from k*%s to (k+1)*%s meters, and %s meters or more is index %d. For example, %s of less than %s "
      "meters is index 0, and %s of %s meters is index %d",
      num(range).c_str(), num(gap).c_str(), top, what, num(gap).c_str(), num(gap).c_str(), num(top * gap).c_str(), top,
      what, num(gap).c_str(), what, num(1.5 * gap).c_str(), codes::distance_bin(1.5 * gap, gap, range));
}

}  // namespace

std::string build_prompt(const codes::CodeOptions& o) {
  o.validate();
  const int R = o.num_regions;
  const double w = 360.0 / R;
  const int dv = o.max_vehicle_distance_bin();
  const int di = o.max_interaction_distance_bin();
  const int dm = o.max_intersection_distance_bin();
  const int sv = o.max_speed_bin();
  const double T = o.sample_interval_s;
  std::string times;
  for (int k = 0; k < codes::kNumSamples; ++k) times += format("%s%s s", k ? ", " : "", num(k * T).c_str());
  const double slow = 2 * o.speed_gap_mps;
  std::string p;
  auto line = [&](const std::string& s) {
    p += s;
    p += "\n";
  };

  line(
      "You are a faithful format converter that translates natural language descriptions to a fixed-form format to "
      "appropriately describe the scenario with motion action. You also need to output an appropriate map description "
      "that supports this scenario. Your ultimate goal is to generate realistic traffic scenarios that faithfully "
      "represent natural language descriptions and normal scenes that follow the traffic rules.");
  line("");
  line(
      "Answer with a list of codes describing the attributes of each of the vehicles and the interactions within the "
      "events in the scenario.");
  line("");
  line("Desired format:");
  line("");
  line(
      "Summary: summarize the scenario in short sentences, including the number of vehicles. Also, explain the "
      "underlying map description.");
  line("");
  line(
      "Explanation: If there are interaction behaviors concluded in the requirements, first explain the meaning of "
      "these terms such as the behaviors of the agent involved. Then explain for each group of vehicles why they are "
      "put into the scenario and how they fulfill the requirement in the description.");
  line("");
  line(
      "Vehicle Code: A list of codes of length ten, describing the attributes of each of the vehicles in the scenario, "
      "only output the values without any text:");
  line("- 'V1': [,,,,,,,,,]");
  line("- 'V2': [,,,,,,,,,]");
  line("- 'V3': [,,,,,,,,,]");
  line("");
  line("Map Code: A code of length six describing the map attributes, only output the values without any text:");
  line("- 'Map': [,,,,,]");
  line("");
  line(
      "Interaction Code: For each vehicle, generate two codes, each of length five. The first code represents the "
      "relative distance of the vehicle with respect to the ego car, and the second one represents the relative "
      "position of the vehicle around the ego car. Only output the values without any text:");
  line("- 'I1': [,,,,] | [,,,,]");
  line("- 'I2': [,,,,] | [,,,,]");
  line("");
  line("Meaning of the vehicle code attributes:");
  line("");
  line(format(
      "- dim 0: 'pos': [-1, %d] - the relative position of the vehicle with respect to the ego car at the start, "
      "in the order of %s. The space around the ego car is divided into %d equal regions of %s degrees, "
      "numbered clockwise starting from the front; region 0 is centred on the ego car's heading. -1 if the "
      "vehicle is the ego vehicle.",
      R - 1, region_list(R).c_str(), R, num(w).c_str()));
  line("");
  line(
      format("- dim 1: 'distance': [0, %d] - the distance range index of the vehicle towards the ego vehicle; %s. 0 if "
             "the vehicle is the ego vehicle.",
             dv, distance_rule(o.vehicle_distance_gap_m, o.distance_range_m, dv, "a distance").c_str()));
  line("");
  line(
      "- dim 2: 'direction': [0, 3] - the direction of the vehicle relative to the ego vehicle, in the order of 0 - "
      "'parallel same' (heading within 45 degrees of the ego's), 1 - 'parallel opposite' (more than 135 degrees away), "
      "2 - 'perpendicular up' (moving towards the ego's left), 3 - 'perpendicular down' (moving towards the ego's "
      "right). 0 if the vehicle is the ego vehicle.");
  line("");
  line(
      format("- dim 3-8: 'speed trend': [0, %d] - the speed of the vehicle at %s and at the end of the scenario (six "
             "values, including the initial and the final speed), as a speed index: the range from 0 to %s m/s is "
             "divided into %s m/s intervals, and larger indices mean higher speeds: index k means a speed from k*%s "
             "to (k+1)*%s m/s, and %s m/s or more is index %d. For example, %s m/s is index %d and %s m/s is index %d.",
             sv, times.c_str(), num(o.speed_range_mps).c_str(), num(o.speed_gap_mps).c_str(),
             num(o.speed_gap_mps).c_str(), num(o.speed_gap_mps).c_str(), num(sv * o.speed_gap_mps).c_str(), sv,
             num(o.speed_range_mps).c_str(), codes::speed_bin(o.speed_range_mps, o), num(2 * o.speed_gap_mps).c_str(),
             codes::speed_bin(2 * o.speed_gap_mps, o)));
  line("");
  line(
      "- dim 9: 'action': [0, 5] - category of vehicle behavior during this time. The vehicle's action is divided into "
      "six types: [0 - 'stop', 1 - 'straight', 2 - 'left-turn', 3 - 'right-turn', 4 - 'left-change-lane', 5 - "
      "'right-change-lane'].");
  line("");
  line("Meaning of the Map code attributes:");
  line("");
  line(
      "- dim 0-1: 'parallel lane count': 2-dim. The first dim is the number of parallel same-direction lanes of the "
      "ego "
      "lane, and the second dim is the number of parallel opposite-direction lanes of the ego lane.");
  line("");
  line(
      "- dim 2-3: 'perpendicular lane count': 2-dim. The first dim is the number of perpendicular upstream-direction "
      "lanes (flowing towards the ego's left, like a 'perpendicular up' vehicle), and the second dim is the number of "
      "perpendicular downstream-direction lanes (flowing towards the ego's right).");
  line("");
  line(
      format("- dim 4: 'dist to intersection': 1-dim. The distance range index of the ego vehicle to the intersection "
             "center in the x direction; %s. -1 if there is no intersection in the scenario.",
             distance_rule(o.intersection_distance_gap_m, o.distance_range_m, dm, "a distance").c_str()));
  line("");
  line(
      format("- dim 5: 'lane id': 1-dim. The lane ID of the ego vehicle, counting from the rightmost lane of the "
             "same-direction lanes, starting from 1. For example, if the ego vehicle is in the rightmost lane, then "
             "the lane id is 1; if the ego vehicle is in the leftmost lane, then the lane id is the number of the "
             "same-direction lanes. Lane counts are at most %d.",
             o.max_lane_count));
  line("");
  line("Meaning of the interaction code attributes:");
  line("");
  line(format(
      "- Each code has a length of 5. Two neighboring values in each code are %s s apart (samples at %s), so the "
      "codes represent the tendency of the trajectory of the vehicle relative to the ego car.",
      num(T).c_str(), times.c_str()));
  line("");
  line(
      format("- The values of the first code are the distance of the vehicle to the ego car at each sample: %s. When "
             "the value is 0, the vehicle is very close to the ego car; the farther away it is, the larger the value.",
             distance_rule(o.interaction_distance_gap_m, o.distance_range_m, di, "a distance").c_str()));
  line("");
  line(format(
      "- The values of the second code are the region of the vehicle around the ego car at each sample, measured "
      "from the ego car's position and heading at that sample, with the same numbers as vehicle dim 0: %s.",
      region_sentence(R).c_str()));
  line("");
  line(format("- The first sample of the second code equals dim 0 of the same vehicle's vehicle code%s.",
              o.interaction_distance_gap_m == o.vehicle_distance_gap_m
                  ? ", and the first sample of the first code equals its dim 1 (both use the same intervals)"
                  : ""));
  line("");
  line("Traffic rules that you should obey when creating representation for traffic scenes:");
  line("");
  line("- When the car drives to an intersection, it should slow down whether it is turning or going straight ahead.");
  line("");
  line(
      "- If another vehicle is close to the ego vehicle and passes in front of the ego vehicle, for example, driving "
      "from "
      "the left front to the right front, the vehicle should stop and wait for the other car's passing by.");
  line("");
  line(
      "- When changing lanes, pay attention to whether there are other vehicles on the near left or near right side of "
      "the car, and if there are, keep driving in the current direction.");
  line("");
  line(
      "- When the vehicle turns left, it should pay attention to the left rear and make sure that there are no other "
      "vehicles, keep straight ahead otherwise.");
  line("");
  line(
      "- When the vehicle turns right, it should pay attention to the right rear and make sure that there are no other "
      "vehicles, keep straight ahead otherwise.");
  line("");
  line("- The car should not change lanes to the left when it is in the far left lane.");
  line("");
  line("- The car should not change lanes to the right when it is in the far right lane.");
  line("");
  line(
      "Some nomenclature so you can better understand how vehicles interact with each other to represent their "
      "trajectories and movement trends:");
  line("");
  line(
      "- overtake: When another vehicle directly in front of the vehicle is moving too slowly, the vehicle can "
      "overtake "
      "it by changing lanes to the left or right and accelerating. Generally, that car is directly in front of the "
      "overtaking car at the beginning and drives slower than it. In the end, it will be on the rear side of the "
      "overtaking car. When another vehicle overtakes the ego car, it starts behind the ego car (behind or on the back "
      "left), passes on the left and ends in front of it (front left or front).");
  line("");
  line(
      "- follow: The following vehicle stays behind the vehicle it follows, in the same lane, at a similar distance "
      "and "
      "speed throughout.");
  line("");
  line(
      "- merge: There are more than two cars on the road. One vehicle is first selected as the ego car and is kept in "
      "a "
      "straight line and keeps its speed throughout the process. The other cars are in the lane adjacent to the ego "
      "car, keeping a relatively close distance at first. These cars in turn merge into the ego car's lane by changing "
      "lanes. For example, the vehicle to the left of the ego car changes lanes to the right, and the vehicle to the "
      "right of the ego car changes lanes to the left. If the car wants to change lanes to the left and there is "
      "another vehicle in the left lane, it should decelerate and wait for that vehicle to pass before making the left "
      "lane change. The same is true when a vehicle is changing lanes to the right. During the process, you should "
      "keep a safe distance with other cars in order not to collide.");
  line("");
  line(
      "- cut in: A vehicle in an adjacent lane, slightly ahead and close, changes lanes quickly into the ego car's "
      "lane "
      "and ends directly in front of the ego car at a short distance.");
  line("");
  line(
      "- yield: At an intersection, the yielding vehicle slows down and stops (or waits already stopped) while the "
      "other vehicle passes in front of it, for example from the front left to the front right.");
  line("");
  line(
      "- rear-ending/rear-end collision: When the first car (for example, to avoid someone crossing the street) makes "
      "a sudden deceleration, and the car behind collides with it. Generally, the second car will be behind the ego "
      "car "
      "at the very beginning, some distance away and faster than the ego car. But at the end, that car's position will "
      "almost overlap with the ego car and come to a stop.");
  line("");
  line(
      "- traffic jam: Many vehicles close to each other in every lane, all at low speeds that drop to 0 and pick up "
      "again.");
  line("");
  line("Transform the query sentence to the vehicle codes strictly following the rules below:");
  line("");
  line("- Ensure the code of each vehicle has a length of 10.");
  line("- Focus on the interactions between the vehicles in the scenario.");
  line("- Focus on realistic action generation of the motion to reconstruct the query scenario.");
  line("- First determine the action type of the agent to fill index 9.");
  line(
      "- Pay particular attention to the type of trajectories generated, and the corresponding trajectories are "
      "generated according to the inferred trajectory class.");
  line(
      "- Follow traffic rules to form a fundamental principle in most road traffic systems to ensure the safety and "
      "smooth operation of traffic. You should incorporate this rule into the behavior of our virtual agents "
      "(vehicles).");
  line(
      "- For speed and distance, convert the unit to m/s and meter, and then find the interval index in the given "
      "range.");
  line("- Describe the initialization status of the scenario.");
  line(format("- During generation, the number of vehicles is within the range of [1, %d].", o.max_vehicles));
  line(format("- The maximum distance is %s m: farther distances use index %d (index 1).",
              num(o.distance_range_m).c_str(), dv));
  line(format("- The maximum speed is %s m/s: faster speeds use index %d (index 3-8).", num(o.speed_range_mps).c_str(),
              sv));
  line("- Always generate the ego vehicle first (V1).");
  line("- Always assume the ego car is in the center of the scene and is driving in the positive x direction.");
  line(
      "- In the input descriptions, regard V1, Vehicle 1 as the ego vehicle. All the other vehicles are the "
      "surrounding "
      "vehicles. For example, for \"Vehicle 1 was traveling southbound\", the ego car is Vehicle 1.");
  line(
      "- If the vehicle is stopping (action 0), its speed should be 0 m/s at every sample, so every speed index is 0 "
      "(index 3-8).");
  line(format("- If a vehicle moves at a slow speed, its speed should be less than %s m/s (speed index 0 or 1).",
              num(slow).c_str()));
  line(
      "- Try to increase the variation of the placement and motion of the vehicles under the constraints of the "
      "description.");
  line(
      "- Both turning and lane-changing processes need to reflect changes in speed. For example, during turning and "
      "lane changing the vehicle needs to undergo a deceleration process to ensure safety, and after the maneuver is "
      "completed the vehicle will reaccelerate. The change in speed is reflected in the 'speed trend' dimensions in "
      "the vehicle code.");
  line("");
  line("Generate the map code following the rules below:");
  line("");
  line("- If there is vehicle turning left or right, there must be an intersection ahead.");
  line(
      "- If the car was going to change lanes to the left, he couldn't have been in the far left lane. If the car was "
      "going to change lanes to the right, he couldn't have been in the far right lane. A lane change needs at least "
      "two lanes in the vehicle's direction.");
  line(
      "- Should at least have one lane with the same direction as the ego lane; i.e., the first dim of Map should be "
      "at "
      "least 1. For example, if this is a one-way two-lane road, then the first dim of the Map should be 2.");
  line("- Regard the lane at the center of the scene as the ego lane.");
  line(
      "- Consider the ego car's direction as the positive x direction. For example, for \"V1 was traveling northbound "
      "in lane five of a five-lane controlled access roadway\", there should be 5 lanes in the same direction as the "
      "ego lane.");
  line(
      "- The generated map should strictly follow the map descriptions in the query text. For example, for \"Vehicle 1 "
      "was traveling southbound\", the ego car should be in the southbound lane.");
  line(
      "- If there is an intersection, there should be at least one lane in either the upstream or downstream "
      "direction.");
  line("- If there is no intersection, the distance to the intersection should be -1.");
  line(
      "- There should be a vehicle driving vertically to the ego vehicle in the scene only when there is an "
      "intersection "
      "in the scene. For example, when the road is just two-way, there should not be any vehicle driving vertically to "
      "the ego vehicle.");
  line(
      "- A vehicle driving in the opposite direction needs at least one opposite-direction lane (the second dim of "
      "Map).");
  line("- If no intersection is mentioned, generate intersection scenario randomly with real-world statistics.");
  line("");
  line("Generate the interaction codes following the rules below:");
  line("");
  line("- Ensure the interaction code has a length of 10 (two codes of length 5).");
  line(
      "- Generate an interaction code for each of the vehicles, with the first code remaining all zero since the ego "
      "car "
      "always overlaps itself.");
  line("- Interpret the relative position of a vehicle as a trajectory over a future period of time.");
  line("- Determine their mutual speed and direction from the relative positions of the cars.");
  line(
      "- If the relative position crosses the vehicle, such as driving from the left rear to the right front of the "
      "vehicle, or from the right rear to the left front, there is a possibility of a collision, and vice versa.");
  line(
      "- If another vehicle drives from the left front of the ego vehicle all the way to the right front, or the right "
      "front to the left front, it is possible for the ego vehicle to remain stopped waiting for the other vehicle to "
      "go "
      "first.");
  line(
      "- Reason about the relative distance and position of two cars based on the information of the map. For example, "
      "if there is only one lane, there are only other cars that may be in front of and behind the car, and there "
      "cannot be any other cars on the left or right side.");
  line("- Use integers only, and every sample must have a value (no missing values).");
  return p;
}

std::vector<FewShotExample> few_shot_examples(const codes::CodeOptions& o) {
  struct Source {
    const char* description;
    const char* summary;
    uint64_t seed;
  };
  static const Source kSources[] = {
      {"The ego car drives in the right lane of a two-lane one-way road and overtakes a slow truck ahead by changing "
       "lanes to the left.",
       "Two vehicles on a one-way road with two lanes and no intersection. The ego car overtakes a slow truck: it "
       "starts "
       "behind the truck in the right lane, changes to the left lane while accelerating and ends ahead of it.",
       11},
      {"At a four-way intersection 20 m ahead, the ego waits while a car crosses from the left.",
       "Two vehicles at a four-way intersection ahead of the ego car. The ego car is stopped and waits; the other car "
       "drives on the crossing road from the left to the right, passing in front of the ego car.",
       12},
      {"On a road with two lanes in each direction, a car in the left lane cuts in front of the ego while a truck "
       "follows the ego closely.",
       "Three vehicles on a two-way road with two lanes in each direction and no intersection. A car in the left lane "
       "cuts in and ends just in front of the ego car; a truck follows the ego car closely in its lane.",
       13},
  };
  InterpretOptions io;
  io.random_intersection_probability = 0;  // the examples must not depend on a coin flip
  std::vector<FewShotExample> out;
  for (const Source& s : kSources) {
    io.seed = s.seed;
    const InterpretResult r = interpret_offline(s.description, o, io);
    FewShotExample ex;
    ex.description = s.description;
    ex.codes = r.codes;
    std::string answer = std::string("Summary: ") + s.summary + "\n\nExplanation:\n";
    for (const auto& l : describe_codes(r.codes, o)) answer += "  " + l + "\n";
    answer += "\n" + codes::to_text(r.codes);
    ex.answer = answer;
    out.push_back(ex);
  }
  return out;
}

std::string user_prompt(const std::string& description) {
  return "Query: " + description +
         "\n\nAnswer in the desired format: Summary, Explanation, then the Vehicle Code, Map Code and Interaction Code "
         "blocks.";
}

}  // namespace itraj::text
