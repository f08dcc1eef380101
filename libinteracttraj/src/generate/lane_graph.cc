#include "generate/lane_graph.h"

#include <algorithm>
#include <cmath>

namespace itraj::generate::detail {

LaneGraph::LaneGraph(const Map& m) : map(&m), table(m) {
  const size_t n = m.lanes.size();
  usable_.assign(n, 0);
  end_heading_.assign(n, 0.0);
  for (size_t i = 0; i < n; ++i) {
    const auto& c = m.lanes[i].centerline;
    end_heading_[i] = geometry::end_heading(c, false);
    if (c.size() < 2 || !(length(i) > 1e-6)) continue;
    if (!geometry::all_finite(c)) continue;
    // The first usable lane of its id: no usable lane before it shares the id.
    bool first = true;
    for (int j = table.index_of(m.lanes[i].id); j >= 0 && static_cast<size_t>(j) < i; j = table.next_with_same_id(j)) {
      if (usable_[static_cast<size_t>(j)]) first = false;
    }
    if (!first) continue;
    usable_[i] = 1;
  }
}

int turn_class(double dh, double threshold) {
  if (dh >= threshold) return 1;
  if (dh <= -threshold) return -1;
  return 0;
}

int wanted_turn(int type) {
  if (type == static_cast<int>(TrajectoryType::kLeftTurn)) return 1;
  if (type == static_cast<int>(TrajectoryType::kRightTurn)) return -1;
  return 0;
}

std::vector<std::vector<size_t>> enumerate_routes(const LaneGraph& g, size_t start, double first_len, double needed_m,
                                                  int want, double threshold, size_t max_routes) {
  struct Node {
    std::vector<size_t> seq;
    double acc;
    bool turned;
  };
  std::vector<std::vector<size_t>> out;
  std::vector<Node> stack{{{start}, first_len, false}};
  int expansions = 0;
  while (!stack.empty() && out.size() < max_routes && expansions < 4096) {
    Node n = std::move(stack.back());
    stack.pop_back();
    ++expansions;
    const size_t cur = n.seq.back();
    std::vector<size_t> succ;
    for (const size_t s : g.successors(cur)) {
      if (std::find(n.seq.begin(), n.seq.end(), s) == n.seq.end()) succ.push_back(s);
    }
    if (n.acc >= needed_m || succ.empty() || n.seq.size() >= 400) {
      out.push_back(std::move(n.seq));
      continue;
    }
    auto score = [&](size_t s) {
      const double dh = g.turn(cur, s);
      if (want != 0 && !n.turned && turn_class(dh, threshold) == want) {
        return std::fabs(dh - want * kPi / 2) - 10.0;  // the wanted turn before anything else
      }
      return std::fabs(dh);
    };
    std::stable_sort(succ.begin(), succ.end(), [&](size_t a, size_t b) { return score(a) < score(b); });
    for (auto it = succ.rbegin(); it != succ.rend(); ++it) {  // the preferred one on top
      Node next{n.seq, n.acc + g.length(*it),
                n.turned || (want != 0 && turn_class(g.turn(cur, *it), threshold) == want)};
      next.seq.push_back(*it);
      stack.push_back(std::move(next));
    }
  }
  return out;
}
}  // namespace itraj::generate::detail
