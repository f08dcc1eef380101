// preprocess: raw WOMD / SUMO / nuPlan files -> windows -> HDF5 shards + manifest.json.
// Exit status: 0 all converted, 3 some records skipped (listed in the manifest), 1 bad flags,
// 2 bad input (message names the file).
#include <cstdio>

#include "common/cli.h"
#include "interacttraj/dataprep/preprocess.h"

int main(int argc, char** argv) {
  CLI::App app{
      "Convert driving data into interacttraj shards: windows of --window-s seconds in the ego's "
      "frame, at most --max-agents vehicles within --range-m of the ego.\n"
      "  preprocess --source womd --input 'training_20s/*.tfrecord*' --output data/womd\n"
      "  preprocess --source sumo --net n.net.xml --fcd fcd.xml.gz [--lanechanges lc.xml] [--ssm ssm.xml] --output "
      "DIR\n"
      "  preprocess --source nuplan --db LOG.db --map MAP.gpkg --output DIR",
      "preprocess"};
  itraj::dataprep::PreprocessOptions o;
  app.add_option("--source", o.source, "womd | sumo | nuplan")->required();
  app.add_option("--input", o.inputs, "WOMD TFRecord files or glob patterns");
  app.add_option("--net", o.sumo_net, "SUMO network (.net.xml)");
  app.add_option("--fcd", o.sumo_fcd, "SUMO FCD output (.xml or .xml.gz)");
  app.add_option("--lanechanges", o.sumo_lanechanges, "SUMO --lanechange-output file");
  app.add_option("--ssm", o.sumo_ssm, "SUMO SSM device output file");
  app.add_option("--routes", o.sumo_routes, "SUMO route file with the vTypes (vehicle sizes)");
  app.add_option("--db", o.nuplan_db, "nuPlan log database (.db)");
  app.add_option("--map", o.nuplan_map, "nuPlan map GeoPackage (.gpkg)");
  app.add_option("--output", o.output_dir, "output directory")->required();
  app.add_option("--window-s", o.window.window_s, "window length in seconds")->capture_default_str();
  app.add_option("--stride-s", o.window.stride_s, "seconds between window starts")->capture_default_str();
  app.add_option("--max-agents", o.window.max_vehicles, "vehicles per window, the ego included")->capture_default_str();
  app.add_option("--range-m", o.window.range_m, "half-width of the selection box around the ego")
      ->capture_default_str();
  app.add_option("--threads", o.threads, "input files converted in parallel")->capture_default_str();
  app.add_option("--scenes-per-shard", o.scenes_per_shard, "windows per shard file")->capture_default_str();
  app.add_flag("--overwrite", o.overwrite, "replace an existing manifest.json in --output");
  for (int i = 0; i < argc; ++i) o.command_line += (i ? " " : "") + std::string(argv[i]);

  return itraj::apps::run(app, argc, argv, [&] {
    const auto r = itraj::dataprep::preprocess(o);
    std::printf(
        "preprocess: %lld records read, %lld source scenes, %lld windows written to %zu "
        "shard(s) in %s (%.2f s); %zu skipped\n",
        static_cast<long long>(r.records_read), static_cast<long long>(r.source_scenes),
        static_cast<long long>(r.scenes_written), r.shards.size(), o.output_dir.c_str(), r.seconds, r.skipped.size());
    for (const auto& s : r.skipped) {
      std::fprintf(stderr, "  skipped: %s @ %lld: %s\n", s.file.c_str(), static_cast<long long>(s.offset),
                   s.reason.c_str());
    }
    return r.skipped.empty() ? 0 : 3;
  });
}
