// sumo-corpus: one simulated SUMO run (net + FCD + lane changes + SSM) -> interaction-rich
// training windows -> HDF5 shards, and a JSON summary. Used by scripts/make-sumo-corpus.sh. The
// pipeline is the library's (dataprep/sumo_run.h, the one `preprocess --source sumo` uses): the
// conversion rules are in docs/data-format.md, "SUMO conversion rules", and which windows are cut
// in dataprep/ego_selection.h; this app adds the run's options, the shard names and the summary.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "common/cli.h"
#include "interacttraj/core/progress.h"
#include "interacttraj/core/version.h"
#include "interacttraj/io/shard.h"
#include "interacttraj/dataprep/corpus_tally.h"
#include "interacttraj/dataprep/ego_selection.h"
#include "interacttraj/dataprep/sumo_run.h"
#include "interacttraj/io/shard_sequence.h"
#include "interacttraj/sources/sumo_reader.h"

namespace fs = std::filesystem;
using itraj::format;

int main(int argc, char** argv) {
  CLI::App app{
      "Converts one SUMO run into interaction-rich windows written as HDF5 shards.\n"
      "  sumo-corpus --net n.net.xml --fcd fcd.xml.gz --lanechanges lc.xml --ssm ssm.xml\n"
      "              --vtypes routes.rou.xml --output DIR --run-id grid3-s1"};
  itraj::sources::SumoInputs in;
  itraj::sources::SumoReadOptions ro;
  itraj::dataprep::EgoSelectionOptions eo;
  itraj::scene::WindowOptions wo;
  std::string output, run_id, summary_path;
  int scenes_per_shard = 5000, compression = 1;
  ro.segment_s = 120.0;
  app.add_option("--net", in.net, "SUMO network (.net.xml[.gz])")->required();
  app.add_option("--fcd", in.fcd, "SUMO --fcd-output (.xml or .xml.gz)")->required();
  app.add_option("--lanechanges", in.lanechanges, "SUMO --lanechange-output file");
  app.add_option("--ssm", in.ssm, "SUMO SSM device output file");
  app.add_option("--vtypes", in.vtypes, "route/additional files with the <vType>s (vehicle sizes)");
  app.add_option("--tls-states", in.tls_states, "SUMO SaveTLSStates output (else static programs)");
  app.add_option("--output", output, "output directory (created)")->required();
  app.add_option("--run-id", run_id, "run name: shard prefix and provenance.scenario_id (default: FCD file name)");
  app.add_option("--window-s", wo.window_s, "window length in seconds")->capture_default_str();
  app.add_option("--max-vehicles", wo.max_vehicles, "vehicles per window, ego included")->capture_default_str();
  app.add_option("--range-m", wo.range_m, "half-width of the selection box around the ego")->capture_default_str();
  app.add_option("--stride-s", eo.stride_s, "candidate window starts every STRIDE seconds")->capture_default_str();
  app.add_option("--max-windows-per-vehicle", eo.max_windows_per_vehicle, "windows per ego vehicle")
      ->capture_default_str();
  app.add_option("--min-gap-s", eo.min_gap_s, "minimum time between two windows of one ego")->capture_default_str();
  app.add_option("--max-egos-per-start", eo.max_egos_per_start, "windows starting at the same step")
      ->capture_default_str();
  app.add_option("--plain-fraction", eo.plain_fraction, "non-interactive windows per interactive one")
      ->capture_default_str();
  app.add_option("--seed", eo.seed, "tie-break seed of the ego selection")->capture_default_str();
  app.add_option("--segment-s", ro.segment_s, "read the run in segments of this length (memory bound)")
      ->capture_default_str();
  app.add_option("--follow-min-steps", ro.follow_min_steps, "shortest follow label in steps")->capture_default_str();
  app.add_option("--scenes-per-shard", scenes_per_shard, "windows per shard file")->capture_default_str();
  app.add_option("--compression", compression, "deflate level of the shards (0-9)")->capture_default_str();
  app.add_option("--summary", summary_path, "write a JSON summary of the run here");

  return itraj::apps::run(app, argc, argv, [&] {
    using Clock = std::chrono::steady_clock;
    const auto t_start = Clock::now();
    ITRAJ_CHECK(scenes_per_shard >= 1, "--scenes-per-shard must be >= 1, found %d", scenes_per_shard);
    wo.validate();
    eo.validate();
    if (run_id.empty()) run_id = fs::path(in.fcd).filename().string();
    ro.run_id = run_id;
    fs::create_directories(output);

    std::string command;
    for (int i = 0; i < argc; ++i) command += (i ? " " : "") + std::string(argv[i]);
    itraj::io::ShardInfo info;
    info.source = "sumo";
    info.window = wo;
    info.window.stride_s = eo.stride_s;
    info.converter_version = itraj::kVersion;
    info.created_by = command;

    itraj::dataprep::SumoRunOptions run;
    run.inputs = in;
    run.read = ro;
    run.window = wo;
    run.selection = eo;
    itraj::io::ShardSequence shards(output, run_id, info, scenes_per_shard, compression);
    itraj::dataprep::CorpusTally labels;  // the label counts of the windows written
    int64_t windows = 0, interactive = 0;
    double seconds_cut = 0, seconds_write = 0;
    itraj::ProgressBar bar("sumo-corpus " + run_id, 0, "win");
    const itraj::sources::SumoReadStats stats =
        itraj::dataprep::for_each_sumo_segment(run, [&](itraj::dataprep::SegmentWindows&& seg) {
          const auto t1 = Clock::now();
          for (size_t i = 0; i < seg.windows.size(); ++i) {
            shards.write(seg.windows[i]);
            labels.add(seg.windows[i]);
            ++windows;
            interactive += seg.picks[i].interactive ? 1 : 0;
          }
          bar.add(static_cast<int64_t>(seg.windows.size()));
          seconds_cut += seg.cut_seconds;
          seconds_write += std::chrono::duration<double>(Clock::now() - t1).count();
        });
    shards.close();
    bar.finish();
    const double seconds = std::chrono::duration<double>(Clock::now() - t_start).count();

    nlohmann::json j;
    j["run_id"] = run_id;
    j["inputs"] = {{"net", in.net}, {"fcd", in.fcd},       {"lanechanges", in.lanechanges},
                   {"ssm", in.ssm}, {"vtypes", in.vtypes}, {"tls_states", in.tls_states}};
    j["windows"] = windows;
    j["interactive_windows"] = interactive;
    j["shards"] = nlohmann::json::array();
    for (const auto& e : shards.shards()) j["shards"].push_back(e.name);
    j["agents_in_windows"] = labels.agents;
    j["labels_in_windows"] = {{"lane_changes", labels.lane_changes}, {"turns", labels.turns},
                              {"follows", labels.follows},           {"conflicts_following", labels.ssm_following},
                              {"conflicts_merging", labels.merging}, {"conflicts_crossing", labels.crossing}};
    j["run"] = {{"timesteps", stats.timesteps},
                {"vehicle_states", stats.vehicle_states},
                {"person_states", stats.person_states},
                {"agents", stats.agents},
                {"unknown_types", stats.unknown_types},
                {"lane_changes", stats.lane_changes},
                {"junction_passages", stats.junction_passages},
                {"follows", stats.follows},
                {"conflicts", stats.conflicts},
                {"conflicts_duplicate", stats.conflicts_duplicate},
                {"labels_dropped", stats.labels_dropped},
                {"segments", stats.segments}};
    j["seconds"] = {{"total", seconds},
                    {"choose_and_cut", seconds_cut},
                    {"write", seconds_write},
                    {"read", seconds - seconds_cut - seconds_write}};
    j["options"] = {{"window_s", wo.window_s},
                    {"max_vehicles", wo.max_vehicles},
                    {"range_m", wo.range_m},
                    {"stride_s", eo.stride_s},
                    {"max_windows_per_vehicle", eo.max_windows_per_vehicle},
                    {"min_gap_s", eo.min_gap_s},
                    {"max_egos_per_start", eo.max_egos_per_start},
                    {"plain_fraction", eo.plain_fraction},
                    {"seed", eo.seed},
                    {"segment_s", ro.segment_s},
                    {"follow_min_steps", ro.follow_min_steps}};
    if (!summary_path.empty()) {
      std::ofstream f(summary_path);
      ITRAJ_CHECK(f.good(), "--summary: cannot write '%s'", summary_path.c_str());
      f << j.dump(2) << "\n";
    }
    std::printf(
        "sumo-corpus %s: %lld windows (%lld interactive) in %zu shard(s), %lld vehicle states, "
        "%.1f s (read %.1f, cut %.1f, write %.1f)\n",
        run_id.c_str(), static_cast<long long>(windows), static_cast<long long>(interactive), shards.shards().size(),
        static_cast<long long>(stats.vehicle_states), seconds, seconds - seconds_cut - seconds_write, seconds_cut,
        seconds_write);
    if (stats.unknown_types > 0) {
      std::fprintf(stderr,
                   "sumo-corpus %s: %lld agent(s) had a type found in no --vtypes file: SUMO's "
                   "passenger size 5.0 x 1.8 m was used\n",
                   run_id.c_str(), static_cast<long long>(stats.unknown_types));
    }
    return 0;
  });
}
