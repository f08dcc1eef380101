// train: trains the code-to-trajectory decoder from a config (docs/model.md, docs/config.md).
//
//   train --config womd.yaml [--run-dir runs/NAME] [--resume] [--set k=v ...] [--threads N] [--device cpu|cuda]
//         [--on-bad-shard error|skip]
//
// Data-parallel: started by scripts/train-distributed.sh, torchrun --no-python or srun (the
// variables RANK, WORLD_SIZE, LOCAL_RANK, MASTER_ADDR, MASTER_PORT; docs/distributed.md).
//
// Exit status: 0 done; 1 bad flags; 2 bad input (config key, data path, checkpoint, launcher
// variable, an unreadable shard: named in the message); 3 finished, but --on-bad-shard skip left
// shards or windows out (listed); 5 the loss or gradient became non-finite (the last good
// checkpoint is kept); 6 the process group failed (a rank died, did not arrive or did not answer
// within train.dist_timeout_s); 130 interrupted by SIGINT after writing a checkpoint (continue
// with --resume).
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "common/cli.h"
#include "interacttraj/config/train_config.h"
#include "interacttraj/core/error.h"
#include "interacttraj/train/trainer.h"

int main(int argc, char** argv) {
  CLI::App app{"Trains the InteractTraj code-to-trajectory decoder (LibTorch, CPU) from a YAML config."};
  app.name("train");
  std::string config_name, run_dir, device, on_bad_shard;
  std::vector<std::string> sets;
  bool resume = false;
  int threads = 0;
  app.add_option("--config", config_name,
                 "config file, or a bare name looked up under configs/ (womd, nuplan, sumo, ci); optional with "
                 "--resume (the run's own config.yaml is used)");
  app.add_option("--run-dir", run_dir, "run directory (logs, pictures, checkpoints); default runs/<config name>");
  app.add_flag("--resume", resume, "continue from the newest checkpoint in --run-dir");
  app.add_option("--set", sets, "override one key, e.g. --set train.lr=1e-4 (repeatable)");
  app.add_option("--threads", threads, "intra-op threads (overrides train.threads)")->check(CLI::PositiveNumber);
  app.add_option("--device", device, "cpu or cuda (overrides train.device)")->check(CLI::IsMember({"cpu", "cuda"}));
  app.add_option("--on-bad-shard", on_bad_shard,
                 "error (default): a shard that cannot be read stops the run; skip: it is left out, listed "
                 "(stderr and the checkpoints' state.json \"skipped\"), and train exits with status 3 "
                 "(overrides train.on_bad_shard)")
      ->check(CLI::IsMember({"error", "skip"}));
  return itraj::apps::run(app, argc, argv, [&] {
    namespace fs = std::filesystem;
    std::string path;
    if (config_name.empty()) {
      ITRAJ_CHECK(resume && !run_dir.empty(), "train: --config is required (or --resume with --run-dir)");
      path = (fs::path(run_dir) / "config.yaml").string();
    } else {
      path = itraj::config::resolve_config_path(config_name);
    }
    if (threads > 0) sets.push_back("train.threads=" + std::to_string(threads));
    if (!device.empty()) sets.push_back("train.device=" + device);
    if (!on_bad_shard.empty()) sets.push_back("train.on_bad_shard=" + on_bad_shard);
    const itraj::config::TrainConfig cfg = itraj::config::load_train_config(path, sets);
    if (run_dir.empty()) run_dir = (fs::path("runs") / fs::path(path).stem()).string();
    itraj::train::RunOptions run;
    run.run_dir = run_dir;
    run.resume = resume;
    run.dist = itraj::train::read_dist_env();
    for (int i = 0; i < argc; ++i) run.command_line += (i ? " " : "") + std::string(argv[i]);
    // A process-wide allocator setting, so the application's choice, not the library's
    // (train/trainer.h; docs/performance.md, "Decoder training step").
    itraj::train::keep_freed_memory_for_reuse();
    try {
      const itraj::train::TrainResult r = itraj::train::train(cfg, run);
      if (run.dist.distributed() && run.dist.rank != 0) {
        std::printf("train: rank %d of %d %s at step %lld in %.1f s (%.1f s in collectives)\n", run.dist.rank,
                    run.dist.world_size, r.interrupted ? "interrupted" : "finished", static_cast<long long>(r.step),
                    r.wall_s, r.collective_s);
        return r.interrupted ? itraj::train::kExitInterrupted : 0;
      }
      if (r.replicas_checked) {
        std::printf(
            "train: the parameters and buffers of all %d ranks were identical at step %lld; %.1f s in "
            "collectives on rank 0\n",
            r.world_size, static_cast<long long>(r.step), r.collective_s);
      }
      std::printf(
          "train: %s at step %lld in %.1f s; last loss %.4g; validation mADE %.3f m, mFDE %.3f m; checkpoint %s\n",
          r.interrupted ? "interrupted" : "finished", static_cast<long long>(r.step), r.wall_s, r.last_loss,
          r.last_validation.made_m, r.last_validation.mfde_m, r.last_checkpoint.c_str());
      if (r.interrupted) return itraj::train::kExitInterrupted;
      if (!r.skipped.empty()) {
        std::printf(
            "train: %zu shard(s) left out (train.on_bad_shard = skip); %lld training window(s) skipped "
            "in all:\n",
            r.skipped.size(), static_cast<long long>(r.windows_skipped));
        for (const auto& k : r.skipped) std::printf("  skipped shard %s: %s\n", k.file.c_str(), k.reason.c_str());
        return itraj::train::kExitSkipped;
      }
      return 0;
    } catch (const itraj::train::DivergedError& e) {
      std::fprintf(stderr, "train: error: %s\n", e.what());
      return itraj::train::kExitDiverged;
    } catch (const itraj::train::DistributedError& e) {
      std::fprintf(stderr, "train: error: %s\n", e.what());
      std::fflush(nullptr);
      // Leave at once: the process group of a failed run may block in its destructor.
      std::_Exit(itraj::train::kExitDistributed);
    }
  });
}
