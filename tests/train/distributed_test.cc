// Data-parallel training on c10d (train/distributed.h): the launcher environment, two ranks
// against one process on the concatenated batches, exact resume of both ranks, a rank killed
// mid-run, a rank that never arrives. Ranks are separate `train` processes on 127.0.0.1 with a
// port chosen at test time.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

#include "interacttraj/config/train_config.h"
#include "interacttraj/core/error.h"
#include "interacttraj/train/checkpoint.h"
#include "interacttraj/train/distributed.h"
#include "interacttraj/train/trainer.h"
#include "test_util/paths.h"
#include "test_util/process.h"
#include "test_util/synthetic_windows.h"

namespace itraj::train {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// ---- the environment --------------------------------------------------------------------------

DistEnv env_of(const std::map<std::string, std::string>& vars) {
  return read_dist_env([&](const char* name) -> const char* {
    const auto it = vars.find(name);
    return it == vars.end() ? nullptr : it->second.c_str();
  });
}

std::string env_error(const std::map<std::string, std::string>& vars) {
  try {
    (void)env_of(vars);
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(DistEnv, NoVariablesIsOneProcess) {
  const DistEnv e = env_of({});
  EXPECT_EQ(e.world_size, 1);
  EXPECT_EQ(e.rank, 0);
  EXPECT_FALSE(e.distributed());
  EXPECT_FALSE(env_of({{"WORLD_SIZE", "1"}, {"RANK", "0"}}).distributed());
}

TEST(DistEnv, ReadsTheLauncherVariables) {
  const DistEnv e = env_of(
      {{"WORLD_SIZE", "4"}, {"RANK", "3"}, {"LOCAL_RANK", "1"}, {"MASTER_ADDR", "10.0.0.7"}, {"MASTER_PORT", "29400"}});
  EXPECT_TRUE(e.distributed());
  EXPECT_EQ(e.world_size, 4);
  EXPECT_EQ(e.rank, 3);
  EXPECT_EQ(e.local_rank, 1);
  EXPECT_EQ(e.master_addr, "10.0.0.7");
  EXPECT_EQ(e.master_port, 29400);
  // LOCAL_RANK defaults to RANK.
  EXPECT_EQ(env_of({{"WORLD_SIZE", "2"}, {"RANK", "1"}, {"MASTER_ADDR", "h"}, {"MASTER_PORT", "1"}}).local_rank, 1);
}

TEST(DistEnv, MissingOrInconsistentVariablesNameTheVariable) {
  const std::map<std::string, std::string> ok = {{"MASTER_ADDR", "127.0.0.1"}, {"MASTER_PORT", "29500"}};
  auto with = [&](std::map<std::string, std::string> m) {
    for (const auto& [k, v] : ok) m.emplace(k, v);
    return m;
  };
  std::string e = env_error(with({{"WORLD_SIZE", "2"}}));
  EXPECT_NE(e.find("environment variable RANK: expected a whole number in [0, 1] (WORLD_SIZE=2), found it unset"),
            std::string::npos)
      << e;
  e = env_error(with({{"WORLD_SIZE", "2"}, {"RANK", "2"}}));
  EXPECT_NE(e.find("RANK: expected a whole number in [0, 1] (WORLD_SIZE=2), found '2'"), std::string::npos) << e;
  e = env_error(with({{"WORLD_SIZE", "two"}, {"RANK", "0"}}));
  EXPECT_NE(e.find("WORLD_SIZE: expected a whole number >= 1, found 'two'"), std::string::npos) << e;
  e = env_error(with({{"WORLD_SIZE", "0"}}));
  EXPECT_NE(e.find("WORLD_SIZE: expected a whole number >= 1, found '0'"), std::string::npos) << e;
  e = env_error(with({{"WORLD_SIZE", "2"}, {"RANK", "1x"}}));
  EXPECT_NE(e.find("RANK: expected"), std::string::npos) << e;
  EXPECT_NE(e.find("found '1x'"), std::string::npos) << e;
  e = env_error({{"RANK", "1"}});
  EXPECT_NE(e.find("WORLD_SIZE: expected the number of ranks"), std::string::npos) << e;
  e = env_error(with({{"WORLD_SIZE", "2"}, {"RANK", "0"}, {"LOCAL_RANK", "5"}}));
  EXPECT_NE(e.find("LOCAL_RANK: expected a whole number in [0, 1]"), std::string::npos) << e;
  e = env_error({{"WORLD_SIZE", "2"}, {"RANK", "0"}, {"MASTER_PORT", "29500"}});
  EXPECT_NE(e.find("MASTER_ADDR: expected the host of rank 0"), std::string::npos) << e;
  e = env_error({{"WORLD_SIZE", "2"}, {"RANK", "0"}, {"MASTER_ADDR", "h"}, {"MASTER_PORT", "70000"}});
  EXPECT_NE(e.find("MASTER_PORT: expected a TCP port in [1, 65535], found '70000'"), std::string::npos) << e;
  e = env_error({{"WORLD_SIZE", "1"}, {"RANK", "1"}});
  EXPECT_NE(e.find("RANK: expected 0 with WORLD_SIZE=1"), std::string::npos) << e;
}

TEST(DistBatch, GlobalBatchMustDivideAmongTheRanks) {
  config::TrainingConfig t;
  t.batch_size = 12;
  EXPECT_EQ(per_rank_batch_size(t, 4, "c.yaml"), 12);  // per_rank: as given
  t.batch_size_is = "global";
  EXPECT_EQ(per_rank_batch_size(t, 4, "c.yaml"), 3);
  EXPECT_EQ(per_rank_batch_size(t, 1, "c.yaml"), 12);
  try {
    (void)per_rank_batch_size(t, 5, "c.yaml");
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("train.batch_size is 12 with train.batch_size_is = global, which does not "
                                         "divide among WORLD_SIZE = 5 ranks"),
              std::string::npos)
        << e.what();
  }
}

TEST(GradientAverager, PacksParametersInReverseIntoBucketsOfTheGivenSize) {
  // Four float parameters of 1000, 1000, 3000 and 10 elements (4000, 4000, 12000, 40 bytes) and
  // 8000-byte buckets, taken last first: {p3}, then {p2} (alone larger than a bucket: a bucket
  // of its own), then {p1, p0} (exactly 8000 bytes).
  std::vector<torch::Tensor> p = {
      torch::zeros({1000}, torch::requires_grad()), torch::zeros({1000}, torch::requires_grad()),
      torch::zeros({3000}, torch::requires_grad()), torch::zeros({10}, torch::requires_grad())};
  GradientAverager a(p, 8000);
  EXPECT_EQ(a.num_buckets(), 3u);
  EXPECT_EQ(a.bytes(), 4 * (1000 + 1000 + 3000 + 10));
  GradientAverager one(p, 25 << 20);
  EXPECT_EQ(one.num_buckets(), 1u);
  // A world of one leaves the gradients as they are.
  p[0].mutable_grad() = torch::ones({1000});
  Communicator solo;
  one.average(solo, "test");
  EXPECT_TRUE(torch::equal(p[0].grad(), torch::ones({1000})));
  EXPECT_FALSE(p[1].grad().defined());
}

// ---- processes ----------------------------------------------------------------------------------

int free_port() {
  const int p = test::free_loopback_port();
  EXPECT_GT(p, 0) << "no loopback socket could be bound";
  return p;
}

// Starts `train args...` with the launcher variables (an empty value unsets it), output to `log`.
pid_t spawn_train(const std::vector<std::string>& args, const std::map<std::string, std::string>& env,
                  const std::string& log) {
  return test::spawn(ITRAJ_TRAIN_BIN, args, env, log);
}

// Waits for pid up to `limit`; returns the exit status (-signal when killed, -1000 on timeout,
// after which the process is killed).
int wait_for(pid_t pid, std::chrono::seconds limit, double* seconds = nullptr) {
  const auto t0 = Clock::now();
  int st = 0;
  while (true) {
    const pid_t r = waitpid(pid, &st, WNOHANG);
    if (r == pid) break;
    if (Clock::now() - t0 > limit) {
      kill(pid, SIGKILL);
      waitpid(pid, &st, 0);
      return -1000;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (seconds != nullptr) *seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  return WIFEXITED(st) ? WEXITSTATUS(st) : -WTERMSIG(st);
}

std::string slurp(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

std::map<std::string, std::string> rank_env(int rank, int world, int port) {
  return {{"RANK", std::to_string(rank)},
          {"LOCAL_RANK", std::to_string(rank)},
          {"WORLD_SIZE", std::to_string(world)},
          {"MASTER_ADDR", "127.0.0.1"},
          {"MASTER_PORT", std::to_string(port)}};
}

// Runs `world` ranks of train to the end; returns each rank's (status, output).
std::vector<std::pair<int, std::string>> run_ranks(int world, const std::vector<std::string>& args,
                                                   const std::string& dir, const std::string& tag) {
  const int port = free_port();
  std::vector<pid_t> pids;
  for (int r = 0; r < world; ++r) {
    pids.push_back(spawn_train(args, rank_env(r, world, port), dir + "/" + tag + "-rank" + std::to_string(r) + ".txt"));
  }
  std::vector<std::pair<int, std::string>> out;
  for (int r = 0; r < world; ++r) {
    const int st = wait_for(pids[static_cast<size_t>(r)], std::chrono::seconds(300));
    out.emplace_back(st, slurp(dir + "/" + tag + "-rank" + std::to_string(r) + ".txt"));
  }
  return out;
}

// A tiny-model config on synthetic shards (windows of 2-5 other vehicles: the ranks' shares have
// different vehicle counts).
std::string write_config(const std::string& dir, int n_train, int max_steps, double dropout,
                         const std::string& train_extra = "") {
  test::write_synthetic_shard(dir + "/train.h5", n_train, 21);
  std::ostringstream y;
  y << "data:\n  train: " << dir << "/train.h5\n  val: " << dir << "/train.h5\n  val_windows: 8\n"
    << "  workers: 1\n  prefetch_batches: 2\n"
    << "model:\n  d_model: 32\n  map_dim: 16\n  mcg_layers: 2\n  num_layers: 1\n  num_heads: 2\n  fusion_heads: 2\n"
    << "  ffn_dim: 64\n  pe_dim: 8\n  head_hidden: 64\n  gmm_components: 2\n  dropout: " << dropout << "\n"
    << "train:\n  lr: 3.0e-3\n  warmup_steps: 2\n  max_steps: " << max_steps << "\n  min_lr_ratio: 0.1\n"
    << "  threads: 1\n  log_every: 2\n  val_every: " << max_steps << "\n  checkpoint_every: " << max_steps
    << "\n  keep_checkpoints: 10\n  dist_timeout_s: 30\n"
    << train_extra;
  const std::string path = dir + "/cfg.yaml";
  std::ofstream(path) << y.str();
  return path;
}

std::vector<std::pair<std::string, torch::Tensor>> weights_of(const std::string& ckpt) {
  model::Decoder d = load_decoder(ckpt, nullptr);
  std::vector<std::pair<std::string, torch::Tensor>> w;
  for (const auto& p : d->named_parameters()) w.emplace_back(p.key(), p.value().detach().clone());
  return w;
}

std::string csv_column_last(const std::string& path, const std::string& column) {
  std::ifstream f(path);
  std::string header, line, last;
  std::getline(f, header);
  while (std::getline(f, line)) last = line;
  auto split = [](const std::string& s) {
    std::vector<std::string> v;
    std::stringstream ss(s);
    std::string c;
    while (std::getline(ss, c, ',')) v.push_back(c);
    return v;
  };
  const auto h = split(header), l = split(last);
  for (size_t i = 0; i < h.size() && i < l.size(); ++i) {
    if (h[i] == column) return l[i];
  }
  return "";
}

TEST(DistributedTrain, TwoRanksEqualOneProcessOnTheConcatenatedBatches) {
  const std::string dir = test::make_temp_dir("dp_equal");
  // Dropout 0: the two runs draw different masks otherwise. Per-rank batch 3 on two ranks against
  // batch 6 in one process: the same global order (tensor/loader.h), so the same global batches.
  // AdamW's eps 1e-3 instead of 1e-8: Adam divides by sqrt(v) + eps, so a parameter whose true
  // gradient is zero (the key bias of attention is one: softmax ignores a constant added to every
  // logit) otherwise takes steps of size lr driven by rounding noise alone, which differs between
  // any two summation orders (measured with eps 1e-8: relative difference 0.5 in the key bias,
  // 4e-8 in the median parameter). A larger eps keeps the noise from being amplified, so the
  // comparison tests the gradient averaging, not the rounding.
  const int steps = 8;
  const std::string cfg = write_config(dir, 24, steps, 0.0, "  eps: 1.0e-3\n");
  const std::vector<std::string> common = {"--config", cfg};
  auto dp_args = common;
  for (const char* a : {"--set", "train.batch_size=3", "--run-dir"}) dp_args.push_back(a);
  dp_args.push_back(dir + "/dp");
  const auto ranks = run_ranks(2, dp_args, dir, "dp");
  ASSERT_EQ(ranks[0].first, 0) << ranks[0].second;
  ASSERT_EQ(ranks[1].first, 0) << ranks[1].second;
  EXPECT_NE(ranks[0].second.find("the parameters and buffers of all 2 ranks were identical at step 8"),
            std::string::npos)
      << ranks[0].second;
  EXPECT_NE(ranks[1].second.find("rank 1 of 2 finished at step 8"), std::string::npos) << ranks[1].second;

  auto one_args = common;
  for (const char* a : {"--set", "train.batch_size=6", "--run-dir"}) one_args.push_back(a);
  one_args.push_back(dir + "/one");
  const auto one = run_ranks(1, one_args, dir, "one");
  ASSERT_EQ(one[0].first, 0) << one[0].second;

  const auto a = weights_of(dir + "/dp/ckpt-00000008"), b = weights_of(dir + "/one/ckpt-00000008");
  ASSERT_EQ(a.size(), b.size());
  double worst = 0;
  std::string worst_name;
  for (size_t i = 0; i < a.size(); ++i) {
    const double diff = (a[i].second - b[i].second).norm().item<double>();
    const double ref = b[i].second.norm().item<double>();
    const double rel = diff / std::max(ref, 1e-12);
    if (rel > worst) {
      worst = rel;
      worst_name = a[i].first;
    }
  }
  EXPECT_LE(worst, 1e-5) << "worst parameter " << worst_name;
  // The logged (all-reduced) loss is the loss of the concatenated batch.
  const double loss_dp = std::stod(csv_column_last(dir + "/dp/train_log.csv", "loss"));
  const double loss_one = std::stod(csv_column_last(dir + "/one/train_log.csv", "loss"));
  EXPECT_NEAR(loss_dp, loss_one, 1e-4 * std::abs(loss_one));
  // Validation split over the ranks gives one process's mADE (per vehicle, so batching-independent).
  const double made_dp = std::stod(csv_column_last(dir + "/dp/val_log.csv", "val_made_m"));
  const double made_one = std::stod(csv_column_last(dir + "/one/val_log.csv", "val_made_m"));
  EXPECT_NEAR(made_dp, made_one, 1e-4 * std::abs(made_one));
  EXPECT_EQ(csv_column_last(dir + "/dp/val_log.csv", "windows"), "8");
}

TEST(DistributedTrain, ResumeAfterKillingBothRanksGivesTheSameWeights) {
  const std::string dir = test::make_temp_dir("dp_resume");
  // Dropout on: each rank's own generator state must come back from the checkpoint.
  const std::string cfg = write_config(dir, 24, 160, 0.1);
  const std::vector<std::string> full_args = {
      "--config", cfg, "--set", "train.batch_size=2", "--set", "train.checkpoint_every=20", "--run-dir", dir + "/full"};
  const auto full = run_ranks(2, full_args, dir, "full");
  ASSERT_EQ(full[0].first, 0) << full[0].second;
  ASSERT_EQ(full[1].first, 0) << full[1].second;

  // Killed with SIGKILL (both ranks) once a middle checkpoint exists, then resumed.
  const std::string killed = dir + "/killed";
  const std::vector<std::string> args = {
      "--config", cfg, "--set", "train.batch_size=2", "--set", "train.checkpoint_every=20", "--run-dir", killed};
  const int port = free_port();
  const pid_t r0 = spawn_train(args, rank_env(0, 2, port), dir + "/k0.txt");
  const pid_t r1 = spawn_train(args, rank_env(1, 2, port), dir + "/k1.txt");
  const auto t0 = Clock::now();
  while (!fs::exists(killed + "/ckpt-00000040") && Clock::now() - t0 < std::chrono::seconds(120)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  kill(r0, SIGKILL);
  kill(r1, SIGKILL);
  const int s0 = wait_for(r0, std::chrono::seconds(30)), s1 = wait_for(r1, std::chrono::seconds(30));
  ASSERT_EQ(s0, -SIGKILL) << "the run ended before it could be killed; make it longer: " << slurp(dir + "/k0.txt");
  ASSERT_EQ(s1, -SIGKILL) << slurp(dir + "/k1.txt");
  ASSERT_FALSE(fs::exists(killed + "/ckpt-00000160"));
  const std::vector<std::string> resume_args = {"--resume", "--run-dir", killed};
  const auto resumed = run_ranks(2, resume_args, dir, "resumed");
  ASSERT_EQ(resumed[0].first, 0) << resumed[0].second;
  ASSERT_EQ(resumed[1].first, 0) << resumed[1].second;
  EXPECT_NE(resumed[0].second.find("resumed from"), std::string::npos) << resumed[0].second;
  const auto a = weights_of(dir + "/full/ckpt-00000160"), b = weights_of(killed + "/ckpt-00000160");
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) EXPECT_TRUE(torch::equal(a[i].second, b[i].second)) << a[i].first;

  // Resuming with another world size is refused, naming both.
  const auto one = run_ranks(1, resume_args, dir, "resume-one");
  EXPECT_EQ(one[0].first, 2) << one[0].second;
  EXPECT_NE(one[0].second.find("trained by 2 rank(s)"), std::string::npos) << one[0].second;
}

TEST(DistributedTrain, AKilledRankMakesTheOtherExitWithinTheTimeout) {
  const std::string dir = test::make_temp_dir("dp_kill");
  const double timeout_s = 10;
  const std::string cfg = write_config(dir, 24, 100000, 0.0, "");
  for (int victim : {1, 0}) {
    const std::string run = dir + "/run" + std::to_string(victim);
    const std::vector<std::string> args = {
        "--config", cfg, "--set", "train.dist_timeout_s=10", "--set", "train.batch_size=2", "--run-dir", run};
    const int port = free_port();
    std::vector<pid_t> pids = {spawn_train(args, rank_env(0, 2, port), run + "-r0.txt"),
                               spawn_train(args, rank_env(1, 2, port), run + "-r1.txt")};
    const auto t0 = Clock::now();
    while (!fs::exists(run + "/train_log.csv") && Clock::now() - t0 < std::chrono::seconds(120)) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    ASSERT_TRUE(fs::exists(run + "/train_log.csv")) << slurp(run + "-r0.txt");
    kill(pids[static_cast<size_t>(victim)], SIGKILL);
    EXPECT_EQ(wait_for(pids[static_cast<size_t>(victim)], std::chrono::seconds(30)), -SIGKILL);
    const int survivor = 1 - victim;
    double took = 0;
    const int st = wait_for(pids[static_cast<size_t>(survivor)], std::chrono::seconds(60), &took);
    const std::string out = slurp(run + "-r" + std::to_string(survivor) + ".txt");
    EXPECT_EQ(st, kExitDistributed) << out;
    EXPECT_LE(took, timeout_s + 10) << "the survivor took " << took << " s";
    EXPECT_NE(out.find(format("rank %d of 2", survivor)), std::string::npos) << out;
    EXPECT_NE(out.find("lost the process group during"), std::string::npos) << out;
    EXPECT_NE(out.find("train.dist_timeout_s = 10 s"), std::string::npos) << out;
  }
}

TEST(DistributedTrain, ARankThatNeverArrivesIsAnErrorAfterTheTimeout) {
  const std::string dir = test::make_temp_dir("dp_alone");
  const std::string cfg = write_config(dir, 8, 4, 0.0);
  const int port = free_port();
  for (int rank : {0, 1}) {  // the store's server waiting for a worker; a worker waiting for the server
    const std::string log = dir + "/alone" + std::to_string(rank) + ".txt";
    const pid_t p = spawn_train(
        {"--config", cfg, "--set", "train.dist_timeout_s=3", "--run-dir", dir + "/run" + std::to_string(rank)},
        rank_env(rank, 2, port), log);
    double took = 0;
    const int st = wait_for(p, std::chrono::seconds(60), &took);
    const std::string out = slurp(log);
    EXPECT_EQ(st, kExitDistributed) << out;
    EXPECT_GE(took, 2.5) << out;
    EXPECT_LE(took, 3 + 15) << out;
    EXPECT_NE(out.find(format("rank %d of 2 (MASTER_ADDR:MASTER_PORT = 127.0.0.1:%d)", rank, port)), std::string::npos)
        << out;
    EXPECT_NE(out.find("train.dist_timeout_s = 3 s"), std::string::npos) << out;
  }
}

TEST(DistributedTrain, InconsistentLauncherVariablesExitTwoNamingTheVariable) {
  const std::string dir = test::make_temp_dir("dp_env");
  const std::string cfg = write_config(dir, 8, 2, 0.0);
  struct Case {
    std::map<std::string, std::string> env;
    std::vector<std::string> extra;
    std::string expected;
  };
  const std::vector<Case> cases = {
      {{{"WORLD_SIZE", "2"}, {"MASTER_ADDR", "127.0.0.1"}, {"MASTER_PORT", "29500"}}, {}, "RANK: expected"},
      {{{"WORLD_SIZE", "2"}, {"RANK", "2"}, {"MASTER_ADDR", "127.0.0.1"}, {"MASTER_PORT", "29500"}}, {}, "found '2'"},
      {{{"WORLD_SIZE", "2"}, {"RANK", "0"}, {"MASTER_ADDR", "127.0.0.1"}}, {}, "MASTER_PORT: expected"},
      {{{"WORLD_SIZE", "x"}}, {}, "WORLD_SIZE: expected a whole number >= 1, found 'x'"},
      {{{"RANK", "1"}}, {}, "WORLD_SIZE: expected the number of ranks"},
      {{{"WORLD_SIZE", "2"}, {"RANK", "0"}, {"MASTER_ADDR", "127.0.0.1"}, {"MASTER_PORT", "29500"}},
       {"--set", "train.batch_size=5", "--set", "train.batch_size_is=global"},
       "train.batch_size is 5 with train.batch_size_is = global"},
  };
  int i = 0;
  for (const Case& c : cases) {
    std::vector<std::string> args = {"--config", cfg, "--run-dir", dir + "/run" + std::to_string(i)};
    args.insert(args.end(), c.extra.begin(), c.extra.end());
    const std::string log = dir + "/env" + std::to_string(i++) + ".txt";
    const int st = wait_for(spawn_train(args, c.env, log), std::chrono::seconds(60));
    const std::string out = slurp(log);
    EXPECT_EQ(st, 2) << out;
    EXPECT_NE(out.find(c.expected), std::string::npos) << "expected '" << c.expected << "' in: " << out;
  }
}

}  // namespace
}  // namespace itraj::train
