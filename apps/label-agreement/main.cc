// label-agreement: Psi's trajectory types against SUMO's own manoeuvre labels, as a confusion
// matrix (eval/label_agreement.h states the label rules).
//
//   label-agreement --data corpus --split test [--max-scenes N]
#include <cmath>
#include <cstdio>

#include "common/cli.h"
#include "interacttraj/core/progress.h"
#include "interacttraj/eval/evaluate.h"
#include "interacttraj/eval/label_agreement.h"
#include "interacttraj/io/shard.h"

int main(int argc, char** argv) {
  CLI::App app{
      "Confusion matrix of Psi's trajectory types against SUMO's labels (lane changes, "
      "junction passages, stationary vehicles) on a corpus split. SUMO traffic is simulated."};
  app.name("label-agreement");
  std::string data, split;
  long long max_scenes = -1;
  itraj::eval::LabelAgreementOptions o;
  app.add_option("--data", data, "corpus directory (DIR/SPLIT/*.h5), a shard directory or a shard")->required();
  app.add_option("--split", split, "train, val or test (omit for a plain shard directory)");
  app.add_option("--max-scenes", max_scenes, "stop after this many windows");
  app.add_option("--edge-margin-s", o.edge_margin_s, "lane changes this close to a window end are not scored")
      ->capture_default_str();
  return itraj::apps::run(app, argc, argv, [&] {
    const auto shards = itraj::eval::resolve_shards(data, split);
    int64_t total = 0;
    for (const auto& s : shards) total += itraj::io::ShardReader(s).num_scenes();
    if (max_scenes >= 0 && max_scenes < total) total = max_scenes;
    itraj::ProgressBar bar("label-agreement", total, "windows");
    itraj::eval::ConfusionMatrix m;
    const itraj::codes::CodeOptions codes;
    int64_t done = 0;
    for (const auto& path : shards) {
      const itraj::io::ShardReader reader(path);
      for (int64_t i = 0; i < reader.num_scenes() && done < total; ++i, ++done) {
        itraj::eval::add_label_agreement(reader.read(i), codes, o, &m);
        bar.add(1);
      }
    }
    bar.finish();
    std::printf("%lld windows from %zu shard(s) of '%s'%s%s (SUMO traffic is simulated)\n\n%s",
                static_cast<long long>(m.windows), shards.size(), data.c_str(), split.empty() ? "" : ", split ",
                split.c_str(), m.to_markdown().c_str());
    return 0;
  });
}
