// corpus-report: what a corpus of windows (shards) holds: windows per split, vehicles per window,
// counts of lane changes, turns, stops, following, merging and crossing, and how often a window
// has an interaction (a lane change, a merge or a junction conflict involving the ego or one of
// its vehicles). Reads DIR/{train,val,test}/*.h5, or DIR/*.h5 when DIR has no split folders.
//
// Definitions (per window; labels are those stored in the shard, see scene/scene.h):
//   lane changes   LaneChangeLabel count;  turns: JunctionPassageLabel with direction != straight
//   stops          a vehicle whose speed stays below 0.5 m/s for >= 1 s (10 steps) inside the
//                  window after moving faster than that (one per vehicle and window at most)
//   following      FollowLabel count;  merging / crossing / SSM following: ConflictLabel by type
//   interactive    >= 1 lane change or merging or crossing conflict among the window's agents
//                  (the window holds only labels whose agents are in it, so every label involves
//                  the ego or one of its vehicles); "ego-involved" counts those with the ego.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "common/cli.h"
#include "interacttraj/core/progress.h"
#include "interacttraj/io/shard.h"

namespace fs = std::filesystem;
using itraj::scene::Scene;

namespace {

struct Tally {
  int64_t windows = 0, vehicles = 0, agents = 0, lane_changes = 0, turns = 0, turns_left = 0,
          turns_right = 0, turnarounds = 0, stops = 0, follows = 0, merging = 0, crossing = 0,
          ssm_following = 0, with_lane_change = 0, with_merge = 0, with_crossing = 0,
          interactive = 0, interactive_ego = 0;
  nlohmann::json to_json() const {
    auto pct = [&](int64_t n) { return windows ? 100.0 * static_cast<double>(n) / static_cast<double>(windows) : 0.0; };
    return {{"windows", windows},
            {"vehicles_per_window", windows ? static_cast<double>(vehicles) / static_cast<double>(windows) : 0.0},
            {"agents_per_window", windows ? static_cast<double>(agents) / static_cast<double>(windows) : 0.0},
            {"lane_changes", lane_changes}, {"turns", turns}, {"turns_left", turns_left},
            {"turns_right", turns_right}, {"turnarounds", turnarounds}, {"stops", stops},
            {"following", follows}, {"merging", merging}, {"crossing", crossing},
            {"ssm_following", ssm_following},
            {"pct_windows_with_lane_change", pct(with_lane_change)},
            {"pct_windows_with_merge", pct(with_merge)},
            {"pct_windows_with_crossing", pct(with_crossing)},
            {"pct_windows_interactive", pct(interactive)},
            {"pct_windows_interactive_ego", pct(interactive_ego)}};
  }
};

void add(const Scene& s, Tally* t) {
  ++t->windows;
  t->agents += static_cast<int64_t>(s.agents.size());
  for (const auto& a : s.agents) {
    if (!a.is_vehicle()) continue;
    ++t->vehicles;
    bool moved = false;
    int slow = 0;
    for (const auto& st : a.states) {
      if (!st.valid) {
        slow = 0;
        continue;
      }
      if (st.speed_mps() >= 0.5) {
        moved = true;
        slow = 0;
      } else if (moved && ++slow == 10) {
        ++t->stops;
        break;
      }
    }
  }
  const auto& L = s.labels;
  bool lc = !L.lane_changes.empty(), merge = false, cross = false, ego = false;
  t->lane_changes += static_cast<int64_t>(L.lane_changes.size());
  for (const auto& l : L.lane_changes) ego = ego || l.agent == s.ego_index;
  for (const auto& p : L.junction_passages) {
    using itraj::scene::TurnDirection;
    if (p.direction == TurnDirection::kStraight) continue;
    ++t->turns;
    if (p.direction == TurnDirection::kLeft || p.direction == TurnDirection::kPartlyLeft) ++t->turns_left;
    if (p.direction == TurnDirection::kRight || p.direction == TurnDirection::kPartlyRight) ++t->turns_right;
    if (p.direction == TurnDirection::kTurnaround) ++t->turnarounds;
  }
  t->follows += static_cast<int64_t>(L.follows.size());
  for (const auto& c : L.conflicts) {
    using itraj::scene::ConflictType;
    const bool with_ego = c.agent_a == s.ego_index || c.agent_b == s.ego_index;
    if (c.type == ConflictType::kMerging) {
      ++t->merging;
      merge = true;
      ego = ego || with_ego;
    } else if (c.type == ConflictType::kCrossing) {
      ++t->crossing;
      cross = true;
      ego = ego || with_ego;
    } else if (c.type == ConflictType::kFollowing) {
      ++t->ssm_following;
    }
  }
  t->with_lane_change += lc;
  t->with_merge += merge;
  t->with_crossing += cross;
  t->interactive += lc || merge || cross;
  t->interactive_ego += ego;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Counts windows, vehicles and interactions in a corpus of shards.\n"
               "  corpus-report CORPUS_DIR [--json report.json] [--markdown]"};
  std::string dir, json_path;
  bool markdown = false;
  app.add_option("dir", dir, "corpus directory (with train/ val/ test/, or shards directly)")->required();
  app.add_option("--json", json_path, "also write the report as JSON");
  app.add_flag("--markdown", markdown, "print a Markdown table (for docs/datasets.md)");
  return itraj::apps::run(app, argc, argv, [&] {
    std::vector<std::pair<std::string, std::vector<std::string>>> splits;
    for (const char* name : {"train", "val", "test"}) {
      if (fs::is_directory(fs::path(dir) / name)) splits.push_back({name, itraj::io::list_shards((fs::path(dir) / name).string())});
    }
    if (splits.empty()) splits.push_back({"all", itraj::io::list_shards(dir)});
    int64_t total = 0;
    for (const auto& [name, files] : splits) {
      for (const auto& f : files) total += itraj::io::ShardReader(f).num_scenes();
    }
    ITRAJ_CHECK(total > 0, "corpus-report: no scenes in the shards under '%s'", dir.c_str());
    itraj::ProgressBar bar("corpus-report", total, "win");
    std::map<std::string, Tally> tallies;
    Tally all;
    for (const auto& [name, files] : splits) {
      Tally& t = tallies[name];
      for (const auto& f : files) {
        itraj::io::ShardReader r(f);
        for (int64_t i = 0; i < r.num_scenes(); ++i) {
          const Scene s = r.read(i);
          add(s, &t);
          add(s, &all);
          bar.add();
        }
      }
    }
    bar.finish();
    nlohmann::json j;
    for (const auto& [name, t] : tallies) j["splits"][name] = t.to_json();
    j["all"] = all.to_json();
    if (!json_path.empty()) std::ofstream(json_path) << j.dump(2) << "\n";
    const char* rows[][2] = {{"windows", "windows"}, {"vehicles_per_window", "vehicles / window"},
                             {"lane_changes", "lane changes"}, {"turns", "turns (l, r, t)"},
                             {"stops", "stops"}, {"following", "following (leader-follower pairs)"},
                             {"merging", "merging conflicts (SSM)"}, {"crossing", "crossing conflicts (SSM)"},
                             {"pct_windows_with_lane_change", "% windows with a lane change"},
                             {"pct_windows_with_merge", "% windows with a merge"},
                             {"pct_windows_with_crossing", "% windows with a junction conflict"},
                             {"pct_windows_interactive", "% windows with any of the three"},
                             {"pct_windows_interactive_ego", "% ... with the ego involved"}};
    std::vector<std::string> cols;
    for (const auto& [name, t] : tallies) cols.push_back(name);
    if (tallies.size() > 1) cols.push_back("all");
    auto value = [&](const std::string& col, const char* key) {
      const nlohmann::json& v = col == "all" ? j["all"] : j["splits"][col];
      return v[key].is_number_float() ? itraj::format("%.1f", v[key].get<double>())
                                      : itraj::format("%lld", static_cast<long long>(v[key].get<int64_t>()));
    };
    if (markdown) {
      std::printf("| |");
      for (const auto& c : cols) std::printf(" %s |", c.c_str());
      std::printf("\n|---|");
      for (size_t k = 0; k < cols.size(); ++k) std::printf("---:|");
      std::printf("\n");
      for (const auto& r : rows) {
        std::printf("| %s |", r[1]);
        for (const auto& c : cols) std::printf(" %s |", value(c, r[0]).c_str());
        std::printf("\n");
      }
    } else {
      std::printf("%-36s", "");
      for (const auto& c : cols) std::printf(" %10s", c.c_str());
      std::printf("\n");
      for (const auto& r : rows) {
        std::printf("%-36s", r[1]);
        for (const auto& c : cols) std::printf(" %10s", value(c, r[0]).c_str());
        std::printf("\n");
      }
    }
    return 0;
  });
}
