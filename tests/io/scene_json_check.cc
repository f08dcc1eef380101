// scene_json_check FILE [N]: reads a scene.json with the project's reader (io/scene_export.h),
// validates the scene (scene::validate: finite states, consistent lengths), checks that every
// agent has a valid first state and, when N is given, that there are N agents. Exit 0 when all
// holds, 1 otherwise (the reason on stderr). Used by the install test of examples/codes_to_scene.
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <sstream>

#include "interacttraj/io/scene_export.h"

int main(int argc, char** argv) {
  if (argc < 2 || argc > 3) {
    std::fprintf(stderr, "usage: scene_json_check FILE [N]\n");
    return 1;
  }
  try {
    std::ifstream in(argv[1]);
    if (!in) {
      std::fprintf(stderr, "scene_json_check: cannot open %s\n", argv[1]);
      return 1;
    }
    std::stringstream ss;
    ss << in.rdbuf();
    const itraj::scene::Scene s = itraj::io::scene_from_scenario_json(ss.str(), argv[1]);
    itraj::scene::validate(s, argv[1]);
    for (size_t i = 0; i < s.agents.size(); ++i) {
      if (s.agents[i].states.empty() || !s.agents[i].states.front().valid) {
        std::fprintf(stderr, "scene_json_check: %s: agent %zu has no valid first state\n", argv[1], i);
        return 1;
      }
    }
    if (argc == 3 && static_cast<long>(s.agents.size()) != std::atol(argv[2])) {
      std::fprintf(stderr, "scene_json_check: %s: %zu agents, expected %s\n", argv[1], s.agents.size(), argv[2]);
      return 1;
    }
    std::printf("scene_json_check: %s: %zu agents, %d steps, %zu lanes: valid\n", argv[1], s.agents.size(), s.num_steps,
                s.map.lanes.size());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "scene_json_check: %s\n", e.what());
    return 1;
  }
}
