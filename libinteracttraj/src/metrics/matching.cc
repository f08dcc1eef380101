#include "interacttraj/metrics/matching.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "interacttraj/core/error.h"

namespace itraj::metrics {

const char* to_string(MatchMode m) {
  switch (m) {
    case MatchMode::kByIndex:
      return "by_index";
    case MatchMode::kById:
      return "by_id";
    case MatchMode::kHungarianInitialPosition:
      return "hungarian_initial_position";
    case MatchMode::kHungarianAde:
      return "hungarian_ade";
  }
  return "invalid";
}

double hungarian(const double* cost, int rows, int cols, std::vector<int>* row_to_col, HungarianWorkspace* workspace) {
  ITRAJ_ASSERT(row_to_col != nullptr);
  ITRAJ_CHECK(rows >= 0 && cols >= 0, "hungarian: matrix shape must be non-negative, found %d x %d", rows, cols);
  row_to_col->assign(static_cast<size_t>(rows), -1);
  if (rows == 0 || cols == 0) return 0.0;
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      const double v = cost[static_cast<size_t>(r) * cols + c];
      ITRAJ_CHECK(std::isfinite(v), "hungarian: cost[%d][%d] must be finite, found %g", r, c, v);
    }
  }
  HungarianWorkspace local;
  HungarianWorkspace& ws = workspace ? *workspace : local;

  // Work on an n x m matrix a with n <= m (transpose a tall matrix).
  const bool transpose = rows > cols;
  const int n = transpose ? cols : rows, m = transpose ? rows : cols;
  const double* a = cost;
  if (transpose) {
    ws.transposed.resize(static_cast<size_t>(n) * m);
    for (int r = 0; r < rows; ++r) {
      for (int c = 0; c < cols; ++c)
        ws.transposed[static_cast<size_t>(c) * rows + r] = cost[static_cast<size_t>(r) * cols + c];
    }
    a = ws.transposed.data();
  }
  auto A = [&](int i, int j) { return a[static_cast<size_t>(i - 1) * m + (j - 1)]; };  // 1-based

  constexpr double kInf = std::numeric_limits<double>::infinity();
  // Dual potentials u (rows), v (columns); p[j]: the row matched to column j (0 = none);
  // column 0 is a virtual column holding the row being inserted.
  ws.u.assign(static_cast<size_t>(n) + 1, 0.0);
  ws.v.assign(static_cast<size_t>(m) + 1, 0.0);
  ws.p.assign(static_cast<size_t>(m) + 1, 0);
  ws.way.assign(static_cast<size_t>(m) + 1, 0);
  auto& u = ws.u;
  auto& v = ws.v;
  auto& p = ws.p;
  auto& way = ws.way;
  for (int i = 1; i <= n; ++i) {
    // Insert row i: grow a tree of tight edges from the virtual column 0 (Dijkstra on reduced
    // costs) until it reaches a free column, then flip the path.
    p[0] = i;
    int j0 = 0;
    ws.minv.assign(static_cast<size_t>(m) + 1, kInf);
    ws.used.assign(static_cast<size_t>(m) + 1, 0);
    auto& minv = ws.minv;
    auto& used = ws.used;
    do {
      used[j0] = 1;
      const int i0 = p[j0];
      double delta = kInf;
      int j1 = 0;
      for (int j = 1; j <= m; ++j) {
        if (used[j]) continue;
        const double cur = A(i0, j) - u[i0] - v[j];
        if (cur < minv[j]) {
          minv[j] = cur;
          way[j] = j0;
        }
        if (minv[j] < delta) {
          delta = minv[j];
          j1 = j;
        }
      }
      ITRAJ_ASSERT(j1 != 0);
      for (int j = 0; j <= m; ++j) {
        if (used[j]) {
          u[p[j]] += delta;
          v[j] -= delta;
        } else {
          minv[j] -= delta;
        }
      }
      j0 = j1;
    } while (p[j0] != 0);
    do {
      const int j1 = way[j0];
      p[j0] = p[j1];
      j0 = j1;
    } while (j0 != 0);
  }

  double total = 0.0;
  for (int j = 1; j <= m; ++j) {
    if (p[j] == 0) continue;
    total += A(p[j], j);
    if (transpose) {
      (*row_to_col)[static_cast<size_t>(j - 1)] = p[j] - 1;
    } else {
      (*row_to_col)[static_cast<size_t>(p[j] - 1)] = j - 1;
    }
  }
  return total;
}

std::vector<int> hungarian(const std::vector<double>& cost, int rows, int cols) {
  ITRAJ_CHECK(cost.size() == static_cast<size_t>(rows) * static_cast<size_t>(cols),
              "hungarian: cost has %zu elements, expected rows*cols = %d*%d", cost.size(), rows, cols);
  std::vector<int> out;
  hungarian(cost.data(), rows, cols, &out);
  return out;
}

namespace {
int first_valid(const scene::TrajectorySet& s, int row) {
  const uint8_t* v = s.valid.data() + s.at(row, 0);
  for (int t = 0; t < s.num_steps; ++t) {
    if (v[t]) return t;
  }
  return -1;
}
}  // namespace

void match_agents(const scene::TrajectorySet& real, const scene::TrajectorySet& gen, const MatchOptions& o,
                  std::vector<AgentMatch>* out, MatchWorkspace* workspace) {
  ITRAJ_ASSERT(out != nullptr);
  out->clear();
  const int nr = real.num_agents, ng = gen.num_agents;
  if (nr == 0 || ng == 0) return;
  switch (o.mode) {
    case MatchMode::kByIndex:
      for (int i = 0; i < std::min(nr, ng); ++i) out->push_back({i, i});
      return;
    case MatchMode::kById:
      for (int i = 0; i < nr; ++i) {
        for (int j = 0; j < ng; ++j) {
          if (gen.id[static_cast<size_t>(j)] == real.id[static_cast<size_t>(i)]) {
            out->push_back({i, j});
            break;
          }
        }
      }
      return;
    case MatchMode::kHungarianInitialPosition:
    case MatchMode::kHungarianAde:
      break;
  }
  ITRAJ_CHECK(real.num_steps == gen.num_steps,
              "match_agents: real has %d steps, generated %d: they must share the time grid", real.num_steps,
              gen.num_steps);
  MatchWorkspace local;
  MatchWorkspace& ws = workspace ? *workspace : local;
  ws.cost.resize(static_cast<size_t>(nr) * ng);
  for (int i = 0; i < nr; ++i) {
    const int ti = first_valid(real, i);
    for (int j = 0; j < ng; ++j) {
      double c = kNoOverlapCost;
      if (o.mode == MatchMode::kHungarianInitialPosition) {
        const int tj = first_valid(gen, j);
        if (ti >= 0 && tj >= 0) {
          const size_t a = real.at(i, ti), b = gen.at(j, tj);
          c = std::hypot(real.x[a] - gen.x[b], real.y[a] - gen.y[b]);
        }
      } else {
        const AgentDisplacement d = displacement(real.view(i), gen.view(j), o.ade_cost);
        if (d.scored()) c = d.ade;
      }
      ws.cost[static_cast<size_t>(i) * ng + j] = c;
    }
  }
  hungarian(ws.cost.data(), nr, ng, &ws.assignment, &ws.hungarian);
  for (int i = 0; i < nr; ++i) {
    const int j = ws.assignment[static_cast<size_t>(i)];
    if (j >= 0) out->push_back({i, j});
  }
}

}  // namespace itraj::metrics
