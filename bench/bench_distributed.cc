// Data-parallel training (issue 11): samples/s of 2 ranks x 1 thread (c10d, Gloo over 127.0.0.1)
// against 1 process x 2 threads, the same model, the same global batch, in the same run, and the
// share of the data-parallel step spent in collectives (all-reduce of the gradients, of the loss
// counts and of the loss; rank 0's train_log.csv column collective_share).
//
// Both configurations run the real `train` binary on configs/sumo.yaml's model and optimiser
// (d_model 128, 5 MCG layers, ...), global batch --batch (default 32; 16 a rank), on windows from
// --data DIR (e.g. data/sumo/train) or, without it, on synthetic shards (tests/test_util: a
// straight 3-lane road, 2-5 vehicles). They alternate --rounds times (A B A B ...) so that a
// load that changes over minutes hits both; samples/s is the median of the logged intervals
// after the first (warm-up) one.
//
//   build/bin/bench_distributed [--steps 20] [--log-every 5] [--batch 32] [--rounds 2]
//        [--data DIR] [--windows 512] [--keep DIR]
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "interacttraj/config/train_config.h"
#include "interacttraj/model/decoder.h"
#include "interacttraj/train/trainer.h"
#include "test_util/process.h"
#include "test_util/synthetic_windows.h"
#include "bench_args.h"

namespace fs = std::filesystem;

namespace {

int free_port() {
  const int p = itraj::test::free_loopback_port();
  return p > 0 ? p : 29500;
}

pid_t spawn(const std::vector<std::string>& args, const std::map<std::string, std::string>& env,
            const std::string& log) {
  return itraj::test::spawn(ITRAJ_TRAIN_BIN, args, env, log);
}

int wait_status(pid_t p) {
  int st = 0;
  waitpid(p, &st, 0);
  return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
}

std::vector<std::map<std::string, double>> read_log(const std::string& path) {
  std::ifstream f(path);
  std::string line;
  std::vector<std::string> header;
  std::vector<std::map<std::string, double>> rows;
  auto split = [](const std::string& s) {
    std::vector<std::string> v;
    std::stringstream ss(s);
    std::string c;
    while (std::getline(ss, c, ',')) v.push_back(c);
    return v;
  };
  if (!std::getline(f, line)) return rows;
  header = split(line);
  while (std::getline(f, line)) {
    const auto c = split(line);
    std::map<std::string, double> r;
    for (size_t i = 0; i < c.size() && i < header.size(); ++i) r[header[i]] = std::atof(c[i].c_str());
    rows.push_back(r);
  }
  return rows;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

std::string slurp(const std::string& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

struct Figures {
  std::vector<double> samples_per_s, collective_share;
  double wall_s = 0;
};

}  // namespace

int main(int argc, char** argv) {
  int steps = 20, log_every = 5, batch = 32, rounds = 2, windows = 512;
  std::string data, keep;
  itraj::bench::Args args("bench_distributed", argc, argv);
  for (; args.more(); args.step()) {
    if (args.is("--steps"))
      steps = args.int_value(1);
    else if (args.is("--log-every"))
      log_every = args.int_value(1);
    else if (args.is("--batch"))
      batch = args.int_value(2);
    else if (args.is("--rounds"))
      rounds = args.int_value(1);
    else if (args.is("--windows"))
      windows = args.int_value(1);
    else if (args.is("--data"))
      data = args.value();
    else if (args.is("--keep"))
      keep = args.value();
    else if (args.is("--help")) {
      std::printf(
          "usage: bench_distributed [--steps N] [--log-every N] [--batch N] [--rounds N] [--data DIR] "
          "[--windows N] [--keep DIR]\n");
      return 0;
    } else {
      args.unknown("see --help");
    }
  }
  if (batch % 2 != 0 || steps < 2 * log_every) {
    std::fprintf(stderr, "bench_distributed: --batch must be even and --steps >= 2 * --log-every\n");
    return 1;
  }
  const fs::path dir =
      keep.empty() ? fs::temp_directory_path() / ("bench_distributed_" + std::to_string(getpid())) : fs::path(keep);
  fs::create_directories(dir);
  if (data.empty()) {
    data = (dir / "train.h5").string();
    itraj::test::write_synthetic_shard(data, windows, 7);
  }
  const std::string config = std::string(ITRAJ_BENCH_SOURCE_DIR) + "/../configs/sumo.yaml";
  const itraj::config::TrainConfig cfg = itraj::config::load_train_config(config, {"data.train=[" + data + "]"});
  itraj::model::Decoder model(itraj::train::decoder_options(cfg, 50));
  const int64_t params = itraj::model::parameter_count(*model);
  std::vector<std::string> common = {"--config", config,
                                     "--set",    "data.train=[" + data + "]",
                                     "--set",    "data.val=[]",
                                     "--set",    "data.val_windows=0",
                                     "--set",    "train.max_steps=" + std::to_string(steps),
                                     "--set",    "train.log_every=" + std::to_string(log_every),
                                     "--set",    "train.checkpoint_every=1000000",
                                     "--set",    "train.val_every=1000000",
                                     "--set",    "train.warmup_steps=5",
                                     "--set",    "train.batch_size=" + std::to_string(batch),
                                     "--set",    "train.batch_size_is=global",
                                     "--set",    "data.workers=1"};
  std::printf(
      "bench_distributed: configs/sumo.yaml model (%lld parameters, %.2f MB of fp32 gradients), global batch "
      "%d, %d steps a run (log every %d), %d round(s), data %s\n",
      static_cast<long long>(params), params * 4 / 1e6, batch, steps, log_every, rounds, data.c_str());
  std::fflush(stdout);

  Figures one, two;
  for (int round = 0; round < rounds; ++round) {
    for (int which = 0; which < 2; ++which) {
      const fs::path run = dir / ((which == 0 ? "one-" : "two-") + std::to_string(round));
      fs::remove_all(run);
      auto args = common;
      args.push_back("--run-dir");
      args.push_back(run.string());
      const auto t0 = std::chrono::steady_clock::now();
      bool ok = true;
      if (which == 0) {
        auto a = args;
        a.push_back("--threads");
        a.push_back("2");
        const pid_t p = spawn(a, {{"OMP_NUM_THREADS", "2"}}, run.string() + ".txt");
        ok = wait_status(p) == 0;
      } else {
        auto a = args;
        a.push_back("--threads");
        a.push_back("1");
        const int port = free_port();
        std::vector<pid_t> pids;
        for (int r = 0; r < 2; ++r) {
          pids.push_back(spawn(a,
                               {{"RANK", std::to_string(r)},
                                {"LOCAL_RANK", std::to_string(r)},
                                {"WORLD_SIZE", "2"},
                                {"MASTER_ADDR", "127.0.0.1"},
                                {"MASTER_PORT", std::to_string(port)},
                                {"OMP_NUM_THREADS", "1"}},
                               run.string() + "-rank" + std::to_string(r) + ".txt"));
        }
        for (pid_t p : pids) ok = wait_status(p) == 0 && ok;
      }
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (!ok) {
        std::fprintf(stderr, "bench_distributed: the %s run failed:\n%s\n", which == 0 ? "1-process" : "2-rank",
                     slurp(run.string() + (which == 0 ? ".txt" : "-rank0.txt")).c_str());
        return 1;
      }
      Figures& f = which == 0 ? one : two;
      f.wall_s += wall;
      const auto rows = read_log((run / "train_log.csv").string());
      for (size_t i = 1; i < rows.size(); ++i) {  // the first interval holds the warm-up
        f.samples_per_s.push_back(rows[i].at("samples_per_s"));
        if (rows[i].count("collective_share")) f.collective_share.push_back(rows[i].at("collective_share"));
      }
      std::printf("  round %d %-22s %.1f s wall; samples/s by interval:", round,
                  which == 0 ? "1 process x 2 threads" : "2 ranks x 1 thread", wall);
      for (size_t i = 1; i < rows.size(); ++i) std::printf(" %.2f", rows[i].at("samples_per_s"));
      if (which == 1) {
        std::printf("; collective share:");
        for (size_t i = 1; i < rows.size(); ++i) std::printf(" %.3f", rows[i].at("collective_share"));
      }
      std::printf("\n");
      std::fflush(stdout);
    }
  }
  const double s1 = median(one.samples_per_s), s2 = median(two.samples_per_s), share = median(two.collective_share);
  std::printf("1 process x 2 threads: %.2f samples/s (median of %zu intervals), %.3f s a step of %d\n", s1,
              one.samples_per_s.size(), batch / s1, batch);
  std::printf("2 ranks x 1 thread:    %.2f samples/s (median of %zu intervals), %.3f s a step of %d; ratio %.2f\n", s2,
              two.samples_per_s.size(), batch / s2, batch, s2 / s1);
  std::printf("share of the 2-rank step in collectives (rank 0, median): %.3f (%.3f s a step)\n", share,
              share * batch / s2);
  if (keep.empty()) fs::remove_all(dir);
  return 0;
}
