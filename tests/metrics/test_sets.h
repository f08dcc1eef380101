// Small helpers for the metrics tests: TrajectorySets written inline.
#pragma once

#include <functional>

#include "interacttraj/scene/trajectory_set.h"

namespace itraj::metrics::test {

struct Pose {
  double x = 0.0, y = 0.0, heading = 0.0;
};

/// Row `agent` of `s` gets pose f(t) at every step t, all valid, with the given box size.
inline void fill_agent(scene::TrajectorySet* s, int agent, const std::function<Pose(int)>& f, double length = 4.5,
                       double width = 2.0) {
  for (int t = 0; t < s->num_steps; ++t) {
    const Pose p = f(t);
    const size_t k = s->at(agent, t);
    s->x[k] = p.x;
    s->y[k] = p.y;
    s->heading[k] = p.heading;
    s->valid[k] = 1;
  }
  s->length[static_cast<size_t>(agent)] = length;
  s->width[static_cast<size_t>(agent)] = width;
  s->id[static_cast<size_t>(agent)] = agent;
}

/// A one-agent set following f.
inline scene::TrajectorySet one_agent(int steps, const std::function<Pose(int)>& f) {
  scene::TrajectorySet s;
  s.resize(1, steps);
  fill_agent(&s, 0, f);
  return s;
}

}  // namespace itraj::metrics::test
