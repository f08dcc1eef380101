// Training: overfitting a few windows, checkpoints, exact resume after kill -9, config errors,
// divergence, device refusal.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "interacttraj/config/train_config.h"
#include "interacttraj/core/error.h"
#include "interacttraj/train/checkpoint.h"
#include "interacttraj/train/trainer.h"
#include "test_util/paths.h"
#include "test_util/shard_damage.h"
#include "test_util/synthetic_windows.h"

namespace itraj::train {
namespace {

namespace fs = std::filesystem;

// A tiny-model config on synthetic shards in `dir` (train: `n_train` windows; val: the same).
std::string tiny_yaml(const std::string& dir, int n_train, int max_steps, const std::string& extra = "") {
  test::write_synthetic_shard(dir + "/train.h5", n_train, 21);
  std::ostringstream y;
  y << "data:\n  train: " << dir << "/train.h5\n  val: " << dir << "/train.h5\n  val_windows: " << n_train
    << "\n  workers: 1\n  prefetch_batches: 2\n"
    << "model:\n  d_model: 64\n  map_dim: 32\n  mcg_layers: 2\n  num_layers: 1\n  num_heads: 2\n  fusion_heads: 2\n"
    << "  ffn_dim: 128\n  pe_dim: 8\n  head_hidden: 128\n  gmm_components: 2\n  dropout: 0.0\n"
    << "train:\n  batch_size: " << std::min(n_train, 8)
    << "\n  lr: 3.0e-3\n  warmup_steps: 20\n  max_steps: " << max_steps
    << "\n  min_lr_ratio: 0.1\n  threads: 1\n  log_every: 10\n  val_every: " << max_steps
    << "\n  checkpoint_every: " << max_steps << "\n  keep_checkpoints: 2\n"
    << extra;
  return y.str();
}

double nonnegative_terms(const ValidationResult& v) {
  double s = 0;
  for (const char* k : {"start_segment", "speed", "velocity_heading", "trajectory", "trajectory_heading",
                        "trajectory_velocity", "relative_distance"}) {
    s += v.terms.at(k);
  }
  return s;
}

TEST(Train, TinyModelOverfitsEightWindows) {
  const std::string dir = test::make_temp_dir("overfit");
  config::TrainConfig cfg = config::parse_train_config(tiny_yaml(dir, 8, 1000), "overfit.yaml");
  // Before: validation of the untrained model.
  RunOptions zero;
  zero.run_dir = dir + "/run0";
  zero.handle_sigint = false;
  config::TrainConfig cfg0 = cfg;
  cfg0.train.max_steps = 1;
  cfg0.train.lr = 1e-12;
  const TrainResult r0 = train(cfg0, zero);
  RunOptions run;
  run.run_dir = dir + "/run";
  run.handle_sigint = false;
  const TrainResult r = train(cfg, run);
  const double before = nonnegative_terms(r0.last_validation), after = nonnegative_terms(r.last_validation);
  EXPECT_GT(before, 10.0 * after) << "before " << before << ", after " << after;
  EXPECT_LT(r.last_validation.loss, r0.last_validation.loss);
  EXPECT_LT(r.last_validation.made_m, 0.5) << "mADE of the overfitted windows";
  EXPECT_EQ(r.last_validation.windows, 8);
  EXPECT_TRUE(fs::exists(dir + "/run/train_log.csv"));
  EXPECT_TRUE(fs::exists(dir + "/run/val_log.csv"));
  EXPECT_TRUE(fs::exists(dir + "/run/loss_curve.png"));
  EXPECT_TRUE(fs::exists(dir + "/run/config.yaml"));
  EXPECT_TRUE(fs::exists(dir + "/run/best"));
  // Checkpoint round trip: the loaded decoder gives the same validation figures.
  config::TrainConfig loaded_cfg;
  CheckpointMeta meta;
  model::Decoder d = load_decoder(dir + "/run", &loaded_cfg, &meta, &cfg.codes);
  EXPECT_EQ(meta.step, 1000);
  EXPECT_EQ(loaded_cfg.model.d_model, 64);
  tensor::WindowDataset ds({dir + "/train.h5"}, sample_options(cfg.data, 50), cfg.codes);
  tensor::ReaderCache readers;
  std::vector<tensor::WindowSample> samples;
  for (int i = 0; i < 8; ++i) samples.push_back(ds.build(i, &readers));
  std::vector<const tensor::WindowSample*> ptrs;
  for (auto& s : samples) ptrs.push_back(&s);
  const ValidationResult v = validate(d, {tensor::collate(ptrs, 50.0)}, loss_weights(cfg.loss));
  EXPECT_NEAR(v.made_m, r.last_validation.made_m, 1e-5);
  EXPECT_NEAR(v.loss, r.last_validation.loss, 1e-4);
}

TEST(Checkpoint, AnotherCodeBookIsRefused) {
  const std::string dir = test::make_temp_dir("codebook");
  config::TrainConfig cfg = config::parse_train_config(tiny_yaml(dir, 4, 2), "cb.yaml");
  RunOptions run;
  run.run_dir = dir + "/run";
  run.handle_sigint = false;
  (void)train(cfg, run);
  codes::CodeOptions other = cfg.codes;
  other.interaction_distance_gap_m = 10.0;
  try {
    (void)load_decoder(dir + "/run", nullptr, nullptr, &other);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("interaction_distance_gap_m"), std::string::npos) << e.what();
  }
}

TEST(Train, CudaIsRefusedOnACpuBuild) {
  if (torch::cuda::is_available()) GTEST_SKIP() << "this LibTorch has CUDA";
  const std::string dir = test::make_temp_dir("cuda");
  config::TrainConfig cfg = config::parse_train_config(tiny_yaml(dir, 4, 2), "cuda.yaml");
  cfg.train.device = "cuda";
  RunOptions run;
  run.run_dir = dir + "/run";
  run.handle_sigint = false;
  try {
    (void)train(cfg, run);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("no CUDA"), std::string::npos) << e.what();
  }
}

// ---- the app --------------------------------------------------------------------------------

struct Proc {
  int status = -1;
  std::string output;
};

Proc run_app(const std::string& args) {
  const std::string out = test::make_temp_dir("app_out") + "/out.txt";
  const std::string cmd = std::string(ITRAJ_TRAIN_BIN) + " " + args + " > " + out + " 2>&1";
  const int rc = std::system(cmd.c_str());
  Proc p;
  p.status = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  std::ifstream f(out);
  std::stringstream ss;
  ss << f.rdbuf();
  p.output = ss.str();
  return p;
}

std::string write_file(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
  return path;
}

TEST(TrainApp, BadConfigsExitTwoNamingTheKey) {
  const std::string dir = test::make_temp_dir("badcfg");
  const std::string base = tiny_yaml(dir, 4, 2);
  const Proc unknown =
      run_app("--config " + write_file(dir + "/u.yaml", base + "  learning_rate: 0.1\n") + " --run-dir " + dir + "/r1");
  EXPECT_EQ(unknown.status, 2) << unknown.output;
  EXPECT_NE(unknown.output.find("learning_rate"), std::string::npos) << unknown.output;
  const Proc type =
      run_app("--config " + write_file(dir + "/t.yaml", base) + " --set train.lr=fast --run-dir " + dir + "/r2");
  EXPECT_EQ(type.status, 2) << type.output;
  EXPECT_NE(type.output.find("train.lr"), std::string::npos) << type.output;
  std::string missing = base;
  missing.replace(missing.find(dir + "/train.h5"), (dir + "/train.h5").size(), dir + "/no_such_dir");
  const Proc nodata = run_app("--config " + write_file(dir + "/m.yaml", missing) + " --run-dir " + dir + "/r3");
  EXPECT_EQ(nodata.status, 2) << nodata.output;
  EXPECT_NE(nodata.output.find("data.train"), std::string::npos) << nodata.output;
  EXPECT_NE(nodata.output.find("no_such_dir"), std::string::npos) << nodata.output;
  const Proc help = run_app("--help");
  EXPECT_EQ(help.status, 0);
  EXPECT_NE(help.output.find("--resume"), std::string::npos);
}

TEST(TrainApp, DivergingRunStopsWithTheDocumentedError) {
  const std::string dir = test::make_temp_dir("diverge");
  const std::string cfg = write_file(dir + "/d.yaml", tiny_yaml(dir, 8, 200));
  const Proc p =
      run_app("--config " + cfg + " --set train.lr=1e12 --set train.warmup_steps=0 --set train.grad_clip=0 --run-dir " +
              dir + "/run");
  EXPECT_EQ(p.status, kExitDiverged) << p.output;
  EXPECT_NE(p.output.find("at step"), std::string::npos) << p.output;
  EXPECT_NE(p.output.find("synthetic-21-"), std::string::npos) << "scenario ids of the batch: " << p.output;
}

// The newest checkpoint's state.json of a run.
nlohmann::json final_meta(const std::string& run_dir) {
  std::ifstream in(fs::path(latest_checkpoint(run_dir)) / "state.json");
  return nlohmann::json::parse(in);
}

TEST(TrainApp, AnUnopenableShardStopsTheRunOrIsSkippedListedAndExitsThree) {
  const std::string dir = test::make_temp_dir("badshard");
  fs::create_directories(dir + "/data");
  std::string yaml = tiny_yaml(dir, 8, 4);
  fs::rename(dir + "/train.h5", dir + "/data/a.h5");
  std::ofstream(dir + "/data/b.h5") << "not an HDF5 file";
  yaml.replace(yaml.find(dir + "/train.h5"), (dir + "/train.h5").size(), dir + "/data");
  yaml.replace(yaml.find(dir + "/train.h5"), (dir + "/train.h5").size(), dir + "/data/a.h5");  // val
  const std::string cfg = write_file(dir + "/c.yaml", yaml);
  const Proc stop = run_app("--config " + cfg + " --run-dir " + dir + "/r1");
  EXPECT_EQ(stop.status, 2) << stop.output;
  EXPECT_NE(stop.output.find(dir + "/data/b.h5"), std::string::npos) << stop.output;
  EXPECT_NE(stop.output.find("--on-bad-shard skip"), std::string::npos) << stop.output;
  EXPECT_FALSE(fs::exists(dir + "/r1/train_log.csv"));
  const Proc skip = run_app("--config " + cfg + " --on-bad-shard skip --run-dir " + dir + "/r2");
  EXPECT_EQ(skip.status, kExitSkipped) << skip.output;
  EXPECT_NE(skip.output.find("skipped shard " + dir + "/data/b.h5"), std::string::npos) << skip.output;
  EXPECT_NE(skip.output.find("finished at step 4"), std::string::npos) << skip.output;
  const nlohmann::json meta = final_meta(dir + "/r2");
  const nlohmann::json extra = meta.at("extra");
  ASSERT_EQ(extra.at("skipped").size(), 1u) << extra.dump();
  EXPECT_EQ(extra["skipped"][0]["file"], dir + "/data/b.h5");
  EXPECT_FALSE(extra["skipped"][0]["reason"].get<std::string>().empty());
  EXPECT_EQ(extra.at("train_windows"), 8);
}

TEST(TrainApp, AChecksumMismatchStopsTheRunOrLeavesTheShardsWindowsOut) {
  const std::string dir = test::make_temp_dir("damaged");
  fs::create_directories(dir + "/data");
  std::string yaml = tiny_yaml(dir, 8, 4);
  test::write_synthetic_shard(dir + "/data/a.h5", 8, 22);
  // The same windows with one bit of their states flipped on disk: the shard opens and counts
  // its windows, but none of them can be read.
  fs::copy_file(dir + "/train.h5", dir + "/data/b.h5");
  test::damage_first_chunk(dir + "/data/b.h5", "states/state", 100);
  yaml.replace(yaml.find(dir + "/train.h5"), (dir + "/train.h5").size(), dir + "/data");
  yaml.replace(yaml.find(dir + "/train.h5"), (dir + "/train.h5").size(), dir + "/data/a.h5");  // val
  const std::string cfg = write_file(dir + "/c.yaml", yaml);
  const Proc stop = run_app("--config " + cfg + " --set train.batch_size=4 --run-dir " + dir + "/r1");
  EXPECT_EQ(stop.status, 2) << stop.output;
  EXPECT_NE(stop.output.find(dir + "/data/b.h5 scene"), std::string::npos) << stop.output;
  EXPECT_NE(stop.output.find("checksum mismatch"), std::string::npos) << stop.output;
  const Proc skip =
      run_app("--config " + cfg + " --set train.batch_size=4 --on-bad-shard skip --run-dir " + dir + "/r2");
  EXPECT_EQ(skip.status, kExitSkipped) << skip.output;
  EXPECT_NE(skip.output.find("skipped shard " + dir + "/data/b.h5"), std::string::npos) << skip.output;
  EXPECT_NE(skip.output.find("could not be read"), std::string::npos) << skip.output;
  const nlohmann::json extra = final_meta(dir + "/r2").at("extra");
  ASSERT_EQ(extra.at("skipped").size(), 1u) << extra.dump();
  EXPECT_EQ(extra["skipped"][0]["file"], dir + "/data/b.h5");
  EXPECT_NE(extra["skipped"][0]["reason"].get<std::string>().find("checksum mismatch"), std::string::npos);
  EXPECT_GT(extra.at("windows_skipped").get<int64_t>(), 0);
}

std::vector<torch::Tensor> weights_of(const std::string& ckpt) {
  model::Decoder d = load_decoder(ckpt, nullptr);
  std::vector<torch::Tensor> w;
  for (const auto& p : d->named_parameters()) w.push_back(p.value().clone());
  return w;
}

TEST(TrainApp, ResumeAfterKillNineGivesTheSameWeights) {
  const std::string dir = test::make_temp_dir("resume");
  const std::string cfg = write_file(dir + "/r.yaml", tiny_yaml(dir, 12, 240) + "");
  const std::string sets =
      " --set train.batch_size=4 --set train.checkpoint_every=20 --set train.val_every=60 --set model.dropout=0.1";
  // Uninterrupted.
  const Proc full = run_app("--config " + cfg + sets + " --run-dir " + dir + "/full");
  ASSERT_EQ(full.status, 0) << full.output;
  // Killed with SIGKILL once a middle checkpoint exists, then resumed.
  const std::string killed_dir = dir + "/killed";
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const std::string cmd = std::string(ITRAJ_TRAIN_BIN) + " --config " + cfg + sets + " --run-dir " + killed_dir +
                            " > " + dir + "/killed.txt 2>&1";
    execl("/bin/sh", "sh", "-c", ("exec " + cmd).c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  const auto t0 = std::chrono::steady_clock::now();
  while (!fs::exists(killed_dir + "/ckpt-00000060") &&
         std::chrono::steady_clock::now() - t0 < std::chrono::seconds(120)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  kill(pid, SIGKILL);
  int st = 0;
  waitpid(pid, &st, 0);
  ASSERT_TRUE(WIFSIGNALED(st)) << "the run ended before it could be killed; make it longer";
  ASSERT_FALSE(fs::exists(killed_dir + "/ckpt-00000240"));
  const Proc resumed = run_app("--resume --run-dir " + killed_dir);
  ASSERT_EQ(resumed.status, 0) << resumed.output;
  EXPECT_NE(resumed.output.find("resumed from"), std::string::npos) << resumed.output;
  const auto a = weights_of(dir + "/full/ckpt-00000240"), b = weights_of(killed_dir + "/ckpt-00000240");
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) EXPECT_TRUE(torch::equal(a[i], b[i])) << "parameter " << i;
  // The log has each step once.
  std::ifstream log(killed_dir + "/train_log.csv");
  std::string line;
  std::set<std::string> steps;
  int rows = 0;
  std::getline(log, line);
  while (std::getline(log, line)) {
    ++rows;
    steps.insert(line.substr(0, line.find(',')));
  }
  EXPECT_EQ(rows, 24);
  EXPECT_EQ(steps.size(), 24u);
}

}  // namespace
}  // namespace itraj::train
