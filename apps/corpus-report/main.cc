// corpus-report: what a corpus of windows (shards) holds: windows per split, vehicles per window,
// counts of lane changes, turns, stops, following, merging and crossing, and how often a window
// has an interaction (a lane change, a merge or a junction conflict involving the ego or one of
// its vehicles). Reads DIR/{train,val,test}/*.h5, or DIR/*.h5 when DIR has no split folders.
//
// The counts and their definitions (what a "stop" is, when a window is interactive) are
// dataprep::CorpusTally's (dataprep/corpus_tally.h).
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "common/cli.h"
#include "interacttraj/core/progress.h"
#include "interacttraj/dataprep/corpus_tally.h"
#include "interacttraj/io/shard.h"

namespace fs = std::filesystem;
using itraj::scene::Scene;

namespace {

nlohmann::json to_json(const itraj::dataprep::CorpusTally& t) {
  auto per_window = [&](int64_t n) {
    return t.windows ? static_cast<double>(n) / static_cast<double>(t.windows) : 0.0;
  };
  auto pct = [&](int64_t n) {
    return t.windows ? 100.0 * static_cast<double>(n) / static_cast<double>(t.windows) : 0.0;
  };
  return {{"windows", t.windows},
          {"vehicles_per_window", per_window(t.vehicles)},
          {"agents_per_window", per_window(t.agents)},
          {"lane_changes", t.lane_changes},
          {"turns", t.turns},
          {"turns_left", t.turns_left},
          {"turns_right", t.turns_right},
          {"turnarounds", t.turnarounds},
          {"stops", t.stops},
          {"following", t.follows},
          {"merging", t.merging},
          {"crossing", t.crossing},
          {"ssm_following", t.ssm_following},
          {"pct_windows_with_lane_change", pct(t.with_lane_change)},
          {"pct_windows_with_merge", pct(t.with_merge)},
          {"pct_windows_with_crossing", pct(t.with_crossing)},
          {"pct_windows_interactive", pct(t.interactive)},
          {"pct_windows_interactive_ego", pct(t.interactive_ego)}};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Counts windows, vehicles and interactions in a corpus of shards.\n"
      "  corpus-report CORPUS_DIR [--json report.json] [--markdown]"};
  std::string dir, json_path;
  bool markdown = false;
  app.add_option("dir", dir, "corpus directory (with train/ val/ test/, or shards directly)")->required();
  app.add_option("--json", json_path, "also write the report as JSON");
  app.add_flag("--markdown", markdown, "print a Markdown table (for docs/datasets.md)");
  return itraj::apps::run(app, argc, argv, [&] {
    std::vector<std::pair<std::string, std::vector<std::string>>> splits;
    for (const char* name : {"train", "val", "test"}) {
      if (fs::is_directory(fs::path(dir) / name))
        splits.push_back({name, itraj::io::list_shards((fs::path(dir) / name).string())});
    }
    if (splits.empty()) splits.push_back({"all", itraj::io::list_shards(dir)});
    int64_t total = 0;
    for (const auto& [name, files] : splits) {
      for (const auto& f : files) total += itraj::io::ShardReader(f).num_scenes();
    }
    ITRAJ_CHECK(total > 0, "corpus-report: no scenes in the shards under '%s'", dir.c_str());
    itraj::ProgressBar bar("corpus-report", total, "win");
    std::map<std::string, itraj::dataprep::CorpusTally> tallies;
    itraj::dataprep::CorpusTally all;
    for (const auto& [name, files] : splits) {
      itraj::dataprep::CorpusTally& t = tallies[name];
      for (const auto& f : files) {
        itraj::io::ShardReader r(f);
        for (int64_t i = 0; i < r.num_scenes(); ++i) {
          const Scene s = r.read(i);
          t.add(s);
          all.add(s);
          bar.add();
        }
      }
    }
    bar.finish();
    nlohmann::json j;
    for (const auto& [name, t] : tallies) j["splits"][name] = to_json(t);
    j["all"] = to_json(all);
    if (!json_path.empty()) std::ofstream(json_path) << j.dump(2) << "\n";
    const char* rows[][2] = {{"windows", "windows"},
                             {"vehicles_per_window", "vehicles / window"},
                             {"lane_changes", "lane changes"},
                             {"turns", "turns (l, r, t)"},
                             {"stops", "stops"},
                             {"following", "following (leader-follower pairs)"},
                             {"merging", "merging conflicts (SSM)"},
                             {"crossing", "crossing conflicts (SSM)"},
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
