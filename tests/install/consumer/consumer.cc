// A user's program: builds a two-vehicle scene with the installed headers, cuts a window.
#include <cstdio>

#include <interacttraj/scene/window.h>

int main() {
  using namespace itraj::scene;
  Scene s;
  s.num_steps = 60;
  for (int k = 0; k < 2; ++k) {
    Agent a;
    a.id = k;
    a.type = AgentType::kVehicle;
    a.length_m = 4.5;
    a.width_m = 2.0;
    for (int t = 0; t < s.num_steps; ++t) {
      AgentState st;
      st.x_m = 1000.0 + 10.0 * k + 0.5 * t;
      st.y_m = -200.0;
      st.vx_mps = 5.0;
      st.valid = true;
      a.states.push_back(st);
    }
    s.agents.push_back(a);
  }
  const Scene w = cut_window(s, 0, WindowOptions{});
  std::printf("window agents=%zu ego=(%g,%g)\n", w.agents.size(), w.agents[0].states[0].x_m, w.agents[0].states[0].y_m);
  return 0;
}
