// The training loop (train/trainer.h).
#include "interacttraj/train/trainer.h"

#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <mutex>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "interacttraj/core/progress.h"
#include "interacttraj/core/version.h"
#include "interacttraj/model/generate.h"
#include "interacttraj/tensor/loader.h"
#include "interacttraj/train/checkpoint.h"
#include "interacttraj/train/fused_adamw.h"
#include "interacttraj/viz/plot.h"

namespace itraj::train {

namespace fs = std::filesystem;
using torch::Tensor;

namespace {

std::atomic<bool> g_interrupt{false};
extern "C" void on_sigint(int) { g_interrupt.store(true); }

double now_s() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : line) {
    if (c == ',') {
      out.push_back(cur);
      cur.clear();
    } else if (c != '\r') {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

// Keeps the header and the rows whose first column (step) is <= max_step; returns the kept text.
void truncate_csv(const fs::path& p, int64_t max_step) {
  if (!fs::exists(p)) return;
  std::ifstream in(p);
  std::string line, kept;
  bool header = true;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    if (header) {
      kept += line + "\n";
      header = false;
      continue;
    }
    const auto cols = split_csv_line(line);
    char* end = nullptr;
    const long long step = std::strtoll(cols[0].c_str(), &end, 10);
    if (end != cols[0].c_str() && step <= max_step) kept += line + "\n";
  }
  in.close();
  std::ofstream out(p, std::ios::trunc);
  out << kept;
}

// One column of a CSV written by this file, by header name, as (step, value) pairs.
viz::Series read_series(const fs::path& p, const std::string& column, const std::string& name) {
  viz::Series s;
  s.name = name;
  std::ifstream in(p);
  std::string line;
  int col = -1;
  bool header = true;
  while (std::getline(in, line)) {
    const auto cols = split_csv_line(line);
    if (header) {
      for (size_t i = 0; i < cols.size(); ++i) {
        if (cols[i] == column) col = static_cast<int>(i);
      }
      header = false;
      if (col < 0) return s;
      continue;
    }
    if (static_cast<int>(cols.size()) <= col) continue;
    s.x.push_back(std::atof(cols[0].c_str()));
    s.y.push_back(std::atof(cols[static_cast<size_t>(col)].c_str()));
  }
  return s;
}

void plot_curves(const fs::path& run) {
  const fs::path train_csv = run / "train_log.csv", val_csv = run / "val_log.csv";
  std::vector<viz::Series> loss = {read_series(train_csv, "loss", "train loss")};
  if (fs::exists(val_csv)) loss.push_back(read_series(val_csv, "val_loss", "validation loss"));
  viz::PlotOptions o;
  o.title = "training loss (" + run.filename().string() + ")";
  o.y_label = "loss";
  o.log_y = false;
  viz::plot_png(loss, (run / "loss_curve.png").string(), o);
  if (fs::exists(val_csv)) {
    std::vector<viz::Series> made = {read_series(val_csv, "val_made_m", "validation mADE (m)"),
                                     read_series(val_csv, "val_mfde_m", "validation mFDE (m)")};
    viz::PlotOptions m;
    m.title = "validation reconstruction error (" + run.filename().string() + ")";
    m.y_label = "metres";
    m.log_y = false;
    viz::plot_png(made, (run / "val_curve.png").string(), m);
  }
}

void append_line(const fs::path& p, const std::string& header, const std::string& row) {
  const bool fresh = !fs::exists(p) || fs::file_size(p) == 0;
  std::ofstream f(p, std::ios::app);
  ITRAJ_CHECK(f.good(), "train: cannot write %s", p.c_str());
  if (fresh) f << header << "\n";
  f << row << "\n";
  f.flush();
}

std::string join_ids(const std::vector<std::string>& ids, size_t max) {
  std::string s;
  for (size_t i = 0; i < ids.size() && i < max; ++i) s += (i ? ", " : "") + ids[i];
  if (ids.size() > max) s += format(", ... (%zu in all)", ids.size());
  return s;
}

}  // namespace

void set_threads(int threads) {
  static std::once_flag once;
  std::call_once(once, [] {
    try {
      at::set_num_interop_threads(1);
    } catch (const c10::Error&) {
      // already set by someone else in this process
    }
  });
  at::set_num_threads(threads);
}

bool keep_freed_memory_for_reuse() {
#if defined(__GLIBC__)
  static const bool applied = mallopt(M_MMAP_THRESHOLD, 32 * 1024 * 1024) == 1 &&
                              mallopt(M_TRIM_THRESHOLD, std::numeric_limits<int>::max()) == 1;
  return applied;
#else
  return false;
#endif
}

model::DecoderOptions decoder_options(const config::TrainConfig& c, int num_steps) {
  model::DecoderOptions o;
  o.variant = model::parse_variant(c.model.variant);
  o.d_model = c.model.d_model;
  o.map_dim = c.model.map_dim;
  o.mcg_layers = c.model.mcg_layers;
  o.num_layers = c.model.num_layers;
  o.num_heads = c.model.num_heads;
  o.fusion_heads = c.model.fusion_heads;
  o.ffn_dim = c.model.ffn_dim;
  o.dropout = c.model.dropout;
  o.pe_dim = c.model.pe_dim;
  o.head_hidden = c.model.head_hidden;
  o.gmm_components = c.model.gmm_components;
  o.lctgen_modes = c.model.lctgen_modes;
  o.slot_query = c.model.slot_query;
  o.max_vehicles = c.codes.max_vehicles;
  o.future_steps = num_steps - 1;
  o.validate();
  return o;
}

model::LossWeights loss_weights(const config::LossConfig& l) {
  model::LossWeights w;
  w.start_segment = l.start_segment;
  w.position = l.position;
  w.heading = l.heading;
  w.box = l.box;
  w.speed = l.speed;
  w.velocity_heading = l.velocity_heading;
  w.trajectory = l.trajectory;
  w.trajectory_heading = l.trajectory_heading;
  w.trajectory_velocity = l.trajectory_velocity;
  w.relative_distance = l.relative_distance;
  w.mode_classification = l.mode_classification;
  return w;
}

tensor::SampleOptions sample_options(const config::DataConfig& d, int num_steps) {
  tensor::SampleOptions s;
  s.max_segments = d.max_segments;
  s.segment_length_m = d.segment_length_m;
  s.range_m = d.range_m;
  s.num_steps = num_steps;
  return s;
}

double learning_rate(const config::TrainingConfig& t, int64_t step) {
  if (t.warmup_steps > 0 && step < t.warmup_steps) return t.lr * static_cast<double>(step + 1) / t.warmup_steps;
  const double span = std::max<int64_t>(1, t.max_steps - t.warmup_steps);
  const double progress = std::clamp(static_cast<double>(step - t.warmup_steps) / span, 0.0, 1.0);
  const double cosine = 0.5 * (1.0 + std::cos(M_PI * progress));
  return t.lr * (t.min_lr_ratio + (1.0 - t.min_lr_ratio) * cosine);
}

namespace {

// Validation sums of a share of the batches (so that ranks can add theirs).
struct ValidationSums {
  double loss = 0, ade = 0, fde = 0;
  std::map<std::string, double> terms;
  int64_t windows = 0, vehicles = 0;
};

ValidationSums validation_sums(model::Decoder& decoder, const std::vector<tensor::Batch>& batches,
                               const model::LossWeights& weights, int rank, int world_size) {
  ValidationSums s;
  const bool was_training = decoder->is_training();
  decoder->eval();
  torch::NoGradGuard no_grad;
  for (size_t i = static_cast<size_t>(rank); i < batches.size(); i += static_cast<size_t>(world_size)) {
    const tensor::Batch& b = batches[i];
    const model::DecoderOutput out = decoder(b.input);
    const model::LossTerms lt = model::compute_loss(out, b.input, b.target, weights, decoder->options().variant);
    const double n = static_cast<double>(b.size());
    s.loss += lt.total.item<double>() * n;
    for (const auto& [k, v] : lt.terms) s.terms[k] += v.item<double>() * n;
    const model::DecodedAgents agents = model::decode_agents(out, b.input);
    const model::ReconstructionErrors e = model::reconstruction_errors(agents, b.input, b.target);
    const Tensor m = e.valid.to(torch::kFloat64);
    s.ade += (e.ade.to(torch::kFloat64) * m).sum().item<double>();
    s.fde += (e.fde.to(torch::kFloat64) * m).sum().item<double>();
    s.vehicles += e.valid.sum().item<int64_t>();
    s.windows += b.size();
  }
  if (was_training) decoder->train();
  return s;
}

ValidationResult finish_validation(const ValidationSums& s) {
  ValidationResult r;
  r.windows = s.windows;
  r.vehicles = s.vehicles;
  r.terms = s.terms;
  if (r.windows > 0) {
    r.loss = s.loss / r.windows;
    for (auto& [k, v] : r.terms) v /= static_cast<double>(r.windows);
  }
  if (r.vehicles > 0) {
    r.made_m = s.ade / r.vehicles;
    r.mfde_m = s.fde / r.vehicles;
  }
  return r;
}

// The world size and per-rank batch a checkpoint was trained with (older checkpoints: one process).
std::pair<int64_t, int64_t> checkpoint_world(const std::string& extra_json, int64_t fallback_batch) {
  const auto j = nlohmann::json::parse(extra_json.empty() ? "{}" : extra_json, nullptr, false);
  int64_t w = 1, b = fallback_batch;
  if (j.is_object() && j.contains("world_size") && j["world_size"].is_number_integer())
    w = j["world_size"].get<int64_t>();
  if (j.is_object() && j.contains("batch_size_per_rank") && j["batch_size_per_rank"].is_number_integer()) {
    b = j["batch_size_per_rank"].get<int64_t>();
  }
  return {w, b};
}

}  // namespace

ValidationResult validate(model::Decoder& decoder, const std::vector<tensor::Batch>& batches,
                          const model::LossWeights& weights) {
  return finish_validation(validation_sums(decoder, batches, weights, /*rank=*/0, /*world_size=*/1));
}

int per_rank_batch_size(const config::TrainingConfig& t, int world_size, const std::string& where) {
  if (t.batch_size_is == "per_rank") return t.batch_size;
  ITRAJ_CHECK(t.batch_size % world_size == 0,
              "%s: train.batch_size is %d with train.batch_size_is = global, which does not divide among WORLD_SIZE = "
              "%d ranks; expected a multiple of %d (or batch_size_is: per_rank)",
              where.c_str(), t.batch_size, world_size, world_size);
  return t.batch_size / world_size;
}

TrainResult train(const config::TrainConfig& cfg, const RunOptions& run) {
  const double t_start = now_s();
  ITRAJ_CHECK(!run.run_dir.empty(), "train: a run directory is required");
  const config::TrainingConfig& tc = cfg.train;
  const std::string where = cfg.source_path.empty() ? std::string("config") : cfg.source_path;
  if (tc.device == "cuda") {
    ITRAJ_CHECK(torch::cuda::is_available(),
                "%s: train.device is 'cuda', but this LibTorch build has no CUDA device (Debian's libtorch-dev "
                "is CPU only); use train.device=cpu",
                where.c_str());
  }
  const torch::Device device(tc.device == "cuda" ? torch::kCUDA : torch::kCPU);
  set_threads(tc.threads);
  const fs::path run_dir(run.run_dir);
  const int world = run.dist.world_size, rank = run.dist.rank;
  ITRAJ_CHECK(world >= 1 && rank >= 0 && rank < world, "train: rank %d of a world of %d", rank, world);
  const bool lead = rank == 0;  // the only rank that writes logs, pictures and checkpoints
  const int batch_per_rank = per_rank_batch_size(tc, world, where);

  // Resume: the newest checkpoint of the run (every rank reads the same one: a shared filesystem).
  std::string resume_from;
  if (run.resume) {
    resume_from = latest_checkpoint(run.run_dir);
    ITRAJ_CHECK(!resume_from.empty(), "train --resume: %s holds no checkpoint to resume from", run.run_dir.c_str());
  } else {
    ITRAJ_CHECK(latest_checkpoint(run.run_dir).empty(),
                "train: %s already holds checkpoints; pass --resume to continue it or choose another --run-dir",
                run.run_dir.c_str());
  }
  fs::create_directories(run_dir);

  // The process group (a world of one without a launcher).
  std::unique_ptr<Communicator> comm_owner;
  if (run.dist.distributed()) {
    CommunicatorOptions co;
    co.timeout_s = tc.dist_timeout_s;
    co.backend = tc.device == "cuda" ? DistBackend::kNccl : DistBackend::kGloo;
    comm_owner = std::make_unique<Communicator>(run.dist, co);
  } else {
    comm_owner = std::make_unique<Communicator>();
  }
  Communicator& comm = *comm_owner;

  // Data.
  const bool skip_bad = tc.on_bad_shard == "skip";
  const std::vector<std::string> train_shards = config::expand_shards(cfg.data.train, "train", where);
  ITRAJ_CHECK(!train_shards.empty(), "%s: data.train names no shard", where.c_str());
  // The window length comes from the first shard that reads (with skip, bad ones are passed
  // over here and listed by the dataset below).
  int num_steps = 0;
  for (size_t i = 0; i < train_shards.size() && num_steps == 0; ++i) {
    try {
      const io::ShardReader r(train_shards[i]);
      ITRAJ_CHECK(r.num_scenes() > 0, "%s: the training shard %s holds no window", where.c_str(),
                  train_shards[i].c_str());
      num_steps = r.read(0).num_steps;
    } catch (const Error& e) {
      if (!skip_bad) {
        ITRAJ_FAIL(
            "%s: cannot read training shard %s: %s (train.on_bad_shard = skip, or --on-bad-shard skip, "
            "trains on the other shards)",
            where.c_str(), train_shards[i].c_str(), e.what());
      }
    }
  }
  ITRAJ_CHECK(num_steps > 0, "%s: none of the %zu training shards could be read (train.on_bad_shard = skip)",
              where.c_str(), train_shards.size());
  const tensor::SampleOptions so = sample_options(cfg.data, num_steps);
  // A shard that does not open: the error names it, with the way around it.
  auto open_dataset = [&](const std::vector<std::string>& shards) {
    try {
      return std::make_shared<tensor::WindowDataset>(shards, so, cfg.codes, skip_bad);
    } catch (const Error& e) {
      ITRAJ_FAIL("%s: %s (train.on_bad_shard = skip, or --on-bad-shard skip, trains on the other shards)",
                 where.c_str(), e.what());
    }
  };
  auto train_set = open_dataset(train_shards);
  std::vector<tensor::SkippedItem> skipped_at_open = train_set->skipped_shards();
  // Validation batches: the same on every rank; rank r evaluates batches r, r + W, ... and the
  // sums are added, so the figures are those of one process.
  std::vector<tensor::Batch> val_batches;
  int64_t val_skipped = 0;
  if (!cfg.data.val.empty() && cfg.data.val_windows > 0) {
    const auto val_shards = config::expand_shards(cfg.data.val, "val", where);
    const auto val_owner = open_dataset(val_shards);
    const tensor::WindowDataset& val_set = *val_owner;
    for (const auto& k : val_set.skipped_shards()) skipped_at_open.push_back(k);
    std::vector<int64_t> idx(static_cast<size_t>(val_set.size()));
    for (size_t i = 0; i < idx.size(); ++i) idx[i] = static_cast<int64_t>(i);
    std::mt19937_64 rng(0x5eedULL);
    for (size_t i = idx.size(); i > 1; --i) std::swap(idx[i - 1], idx[rng() % i]);
    if (static_cast<int>(idx.size()) > cfg.data.val_windows) idx.resize(static_cast<size_t>(cfg.data.val_windows));
    std::sort(idx.begin(), idx.end());
    tensor::ReaderCache readers;
    std::vector<tensor::WindowSample> samples;
    for (int64_t i : idx) {
      try {
        samples.push_back(val_set.build(i, &readers));
      } catch (const tensor::ShardReadError& e) {
        if (!skip_bad) throw;
        ++val_skipped;
        const bool listed = std::any_of(skipped_at_open.begin(), skipped_at_open.end(),
                                        [&](const tensor::SkippedItem& k) { return k.file == e.file(); });
        if (!listed) skipped_at_open.push_back({e.file(), e.scene(), e.what()});
      } catch (const Error& e) {
        ++val_skipped;
        if (lead) std::fprintf(stderr, "train: validation window left out: %s\n", e.what());
      }
    }
    const size_t vb = static_cast<size_t>(batch_per_rank);
    for (size_t i = 0; i < samples.size(); i += vb) {
      std::vector<const tensor::WindowSample*> ptrs;
      for (size_t j = i; j < std::min(samples.size(), i + vb); ++j) ptrs.push_back(&samples[j]);
      tensor::Batch b = tensor::collate(ptrs, so.range_m);
      b.input = b.input.to(device);
      b.target = b.target.to(device);
      val_batches.push_back(std::move(b));
    }
  }

  // Model and optimizer. Every rank initialises from train.seed; rank 0's weights are then
  // broadcast anyway. Dropout: in a data-parallel run each rank's generator is reseeded with
  // rank_seed(seed, rank) (its own masks), and --resume restores each rank's own state.
  torch::manual_seed(tc.seed);
  model::Decoder decoder(decoder_options(cfg, num_steps));
  decoder->to(device);
  if (comm.distributed()) torch::manual_seed(rank_seed(tc.seed, rank));
  const model::LossWeights weights = loss_weights(cfg.loss);
  // AdamW's arithmetic and state, one pass per parameter (train/fused_adamw.h).
  FusedAdamW optimizer(
      decoder->parameters(),
      torch::optim::AdamWOptions(tc.lr).betas({tc.beta1, tc.beta2}).eps(tc.eps).weight_decay(tc.weight_decay));
  CheckpointMeta meta;
  meta.model = decoder->options();
  meta.num_steps = num_steps;
  int64_t last_saved_step = -1;
  if (!resume_from.empty()) {
    config::TrainConfig saved;
    const CheckpointMeta m = read_checkpoint_meta(resume_from, &saved);
    ITRAJ_CHECK(config::to_yaml(config::TrainConfig{"", {}, saved.codes, saved.model, {}, {}}) ==
                    config::to_yaml(config::TrainConfig{"", {}, cfg.codes, cfg.model, {}, {}}),
                "train --resume: the model or codes section of %s differs from the checkpoint %s (resume with the "
                "run's own config.yaml)",
                where.c_str(), resume_from.c_str());
    const auto [saved_world, saved_batch] = checkpoint_world(m.extra_json, saved.train.batch_size);
    ITRAJ_CHECK(saved_world == world && saved_batch == batch_per_rank,
                "train --resume: the checkpoint %s was trained by %lld rank(s) of %lld windows a step each; this run "
                "has WORLD_SIZE = %d with %d a rank. Resume with the same number of ranks and batch size (the loader "
                "position and each rank's generator state depend on them)",
                resume_from.c_str(), static_cast<long long>(saved_world), static_cast<long long>(saved_batch), world,
                batch_per_rank);
    load_checkpoint_state(resume_from, *decoder, &optimizer, /*restore_rng=*/true, rank);
    meta = m;
    last_saved_step = meta.step;
    if (lead) {
      truncate_csv(run_dir / "train_log.csv", meta.step);
      truncate_csv(run_dir / "val_log.csv", meta.step);
      std::fprintf(stderr, "train: resumed from %s (step %lld)\n", resume_from.c_str(),
                   static_cast<long long>(meta.step));
    }
  }
  broadcast_module(*decoder, comm);
  // Every parameter has a gradient from the start (zeros until a backward pass reaches it), so
  // AdamW updates every parameter at every step, and what it does depends on the step only.
  // Otherwise a rarely used part (the trajectory head of a vehicle type that no batch after a
  // resume contains yet) would be skipped by AdamW after --resume but decayed and moved by its
  // momentum in the uninterrupted run, and resume would not be exact.
  for (torch::Tensor& p : decoder->parameters()) {
    if (!p.grad().defined()) p.mutable_grad() = torch::zeros_like(p);
  }
  GradientAverager averager(decoder->parameters(), static_cast<int64_t>(tc.dist_bucket_mb * 1024.0 * 1024.0));
  if (lead) {
    std::ofstream f(run_dir / "config.yaml", std::ios::trunc);
    f << "# resolved config of this run (interacttraj " << kVersion << ")\n" << config::to_yaml(cfg);
  }
  if (lead && comm.distributed()) {
    std::fprintf(stderr,
                 "train: data-parallel on %d ranks: %d windows a rank, %d a step; %zu gradient bucket(s), %.2f MB "
                 "all-reduced a step\n",
                 world, batch_per_rank, batch_per_rank * world, averager.num_buckets(), averager.bytes() / 1e6);
  }

  tensor::LoaderOptions lo;
  lo.batch_size = batch_per_rank;
  lo.workers = cfg.data.workers;
  lo.prefetch_batches = cfg.data.prefetch_batches;
  lo.seed = tc.seed;
  lo.rank = rank;
  lo.world_size = world;
  tensor::Loader loader(train_set, lo, meta.loader);

  nlohmann::json extra = {{"train_shards", train_shards.size()},
                          {"train_windows", train_set->size()},
                          {"val_windows", val_batches.empty() ? 0 : cfg.data.val_windows},
                          {"val_windows_left_out", val_skipped},
                          {"command_line", run.command_line},
                          {"config_file", cfg.source_path},
                          {"parameters", model::parameter_count(*decoder)},
                          {"world_size", world},
                          {"batch_size_per_rank", batch_per_rank}};
  if (const char* commit = std::getenv("ITRAJ_COMMIT")) extra["commit"] = commit;
  if (lead) {
    for (const auto& k : skipped_at_open) {
      std::fprintf(stderr, "train: skipped shard %s: %s\n", k.file.c_str(), k.reason.c_str());
    }
  }
  // What was left out, as of now (before every checkpoint and at the end).
  auto skipped_now = [&] {
    std::vector<tensor::SkippedItem> all = skipped_at_open;
    for (auto& [file, what] : loader.stats().bad_shards.summaries("window")) all.push_back({file, -1, what});
    return all;
  };
  auto skipped_json = [](const std::vector<tensor::SkippedItem>& items) {
    nlohmann::json a = nlohmann::json::array();
    for (const auto& k : items) a.push_back({{"file", k.file}, {"reason", k.reason}});
    return a;
  };

  struct sigaction old_action {};
  if (run.handle_sigint) {
    g_interrupt.store(false);
    struct sigaction sa {};
    sa.sa_handler = on_sigint;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old_action);
  }

  TrainResult result;
  result.world_size = world;
  decoder->train();
  std::unique_ptr<ProgressBar> bar;
  if (lead) {
    bar = std::make_unique<ProgressBar>("train", tc.max_steps, "step");
    bar->add(meta.step);
  }
  std::vector<std::string> term_names;
  std::map<std::string, double> interval_sum;
  int64_t interval_steps = 0, interval_samples = 0;
  double interval_t0 = now_s(), grad_norm_sum = 0, interval_collective0 = comm.collective_s();
  int64_t steps_this_process = 0;
  double train_wall = 0;
  if (meta.extra_json.size() > 2) {
    const auto j = nlohmann::json::parse(meta.extra_json, nullptr, false);
    if (j.is_object() && j.contains("train_wall_s") && j["train_wall_s"].is_number())
      train_wall = j["train_wall_s"].get<double>();
  }
  double wall_mark = now_s();
  bool stop_agreed = false;  // distributed: some rank saw SIGINT (agreed on through the step's statistics)

  // A collective: every rank calls it at the same steps; rank 0 writes.
  auto save = [&](bool final_save) {
    const std::vector<Tensor> states = gather_generator_states(comm);
    meta.loader = loader.position();
    meta.model = decoder->options();
    train_wall += now_s() - wall_mark;
    wall_mark = now_s();
    extra["train_wall_s"] = train_wall;
    extra["final"] = final_save;
    extra["skipped"] = skipped_json(skipped_now());
    extra["windows_skipped"] = loader.stats().windows_skipped;
    meta.extra_json = extra.dump();
    const int64_t differ = count_replica_mismatches(*decoder, comm);
    if (differ > 0) {
      throw DistributedError(
          format("train: at step %lld the parameters of %lld rank(s) differ from rank 0's; the "
                 "replicas diverged (a bug: please report it)",
                 static_cast<long long>(meta.step), static_cast<long long>(differ)));
    }
    if (lead) {
      result.last_checkpoint = write_checkpoint(run.run_dir, *decoder, &optimizer, cfg, meta,
                                                std::vector<Tensor>(states.begin() + 1, states.end()));
      prune_checkpoints(run.run_dir, tc.keep_checkpoints);
    } else {
      result.last_checkpoint = (run_dir / format("ckpt-%08lld", static_cast<long long>(meta.step))).string();
    }
    last_saved_step = meta.step;
    result.replicas_checked = comm.distributed();
  };
  auto run_validation = [&] {
    if (val_batches.empty()) return;
    ValidationSums s = validation_sums(decoder, val_batches, weights, rank, world);
    if (comm.distributed()) {
      // term_names is known: validation runs after a training step of this process.
      std::vector<double> v = {s.loss, s.ade, s.fde, static_cast<double>(s.windows), static_cast<double>(s.vehicles)};
      for (const std::string& k : term_names) v.push_back(s.terms.count(k) ? s.terms.at(k) : 0.0);
      std::vector<Tensor> t = {torch::tensor(v, torch::kFloat64)};
      comm.allreduce_sum(t, format("the validation at step %lld", static_cast<long long>(meta.step)));
      const auto a = t[0].accessor<double, 1>();
      s.loss = a[0];
      s.ade = a[1];
      s.fde = a[2];
      s.windows = static_cast<int64_t>(std::llround(a[3]));
      s.vehicles = static_cast<int64_t>(std::llround(a[4]));
      s.terms.clear();
      for (size_t i = 0; i < term_names.size(); ++i) s.terms[term_names[i]] = a[static_cast<int64_t>(5 + i)];
    }
    const ValidationResult v = finish_validation(s);
    result.last_validation = v;
    meta.metrics = {{"val_loss", v.loss}, {"val_made_m", v.made_m}, {"val_mfde_m", v.mfde_m}};
    if (lead) {
      std::string header = "step,val_loss,val_made_m,val_mfde_m,windows,vehicles";
      std::string row = format("%lld,%.6g,%.6g,%.6g,%lld,%lld", static_cast<long long>(meta.step), v.loss, v.made_m,
                               v.mfde_m, static_cast<long long>(v.windows), static_cast<long long>(v.vehicles));
      for (const auto& [k, val] : v.terms) {
        header += ",val_" + k;
        row += format(",%.6g", val);
      }
      append_line(run_dir / "val_log.csv", header, row);
    }
    if (v.made_m < meta.best_made_m) {
      meta.best_made_m = v.made_m;
      meta.best_step = meta.step;
      save(false);
      if (lead) {
        std::ofstream(run_dir / "best", std::ios::trunc)
            << fs::path(result.last_checkpoint).filename().string() << "\n";
      }
    }
    if (lead) plot_curves(run_dir);
  };

  while (meta.step < tc.max_steps) {
    const bool interrupt = comm.distributed() ? stop_agreed : g_interrupt.load();
    if (interrupt || (run.stop_after_steps > 0 && steps_this_process >= run.stop_after_steps)) {
      result.interrupted = true;
      break;
    }
    const std::string step_name = format("step %lld", static_cast<long long>(meta.step + 1));
    tensor::Batch batch = loader.next();
    const tensor::DecoderInput in = batch.input.to(device);
    const tensor::Targets tg = batch.target.to(device);
    const double lr = learning_rate(tc, meta.step);
    for (auto& group : optimizer.param_groups()) static_cast<torch::optim::AdamWOptions&>(group.options()).lr(lr);
    optimizer.zero_grad();
    // Distributed: every term is normalised by the counts of the whole global batch (model/loss.h),
    // so the averaged gradient is the gradient of the concatenated batch.
    model::LossNormalisation norm;
    if (comm.distributed()) {
      std::vector<Tensor> counts = {model::loss_denominators(in, tg)};
      comm.allreduce_sum(counts, "the loss counts of " + step_name);
      norm.denominators = counts[0];
      norm.scale = static_cast<double>(world);
    }
    const model::DecoderOutput out = decoder(in);
    const model::LossTerms lt =
        model::compute_loss(out, in, tg, weights, decoder->options().variant, comm.distributed() ? &norm : nullptr);
    double loss = lt.total.item<double>();
    std::map<std::string, double> terms;
    for (const auto& [k, v] : lt.terms) terms[k] = v.item<double>();
    int64_t step_samples = batch.size();
    if (comm.distributed()) {
      // One small all-reduce: the global loss and terms (the mean of the ranks' scaled values),
      // the global sample count and whether any rank was interrupted.
      std::vector<double> v = {loss};
      for (const auto& [k, x] : terms) v.push_back(x);
      v.push_back(static_cast<double>(step_samples));
      v.push_back(g_interrupt.load() ? 1.0 : 0.0);
      std::vector<Tensor> t = {torch::tensor(v, torch::kFloat64)};
      comm.allreduce_sum(t, "the loss of " + step_name);
      const auto a = t[0].accessor<double, 1>();
      loss = a[0] / world;
      int64_t i = 1;
      for (auto& [k, x] : terms) x = a[i++] / world;
      step_samples = static_cast<int64_t>(std::llround(a[i++]));
      stop_agreed = a[i] > 0;
    }
    if (!std::isfinite(loss)) {
      std::string term_text;
      for (const auto& [k, v] : terms) term_text += format(" %s=%g", k.c_str(), v);
      const std::string last_ckpt = latest_checkpoint(run.run_dir);
      throw DivergedError(format(
          "train: the loss is %g at step %lld (terms:%s; lr %g) in the batch of windows %s%s; stopped; the last good "
          "checkpoint is %s",
          loss, static_cast<long long>(meta.step + 1), term_text.c_str(), lr, join_ids(batch.scenario_ids, 16).c_str(),
          comm.distributed() ? format(" (rank %d's share)", rank).c_str() : "",
          last_ckpt.empty() ? "(none yet)" : last_ckpt.c_str()));
    }
    lt.total.backward();
    averager.average(comm, "the all-reduce of the gradients of " + step_name);
    double grad_norm = 0;
    if (tc.grad_clip > 0) {
      grad_norm = torch::nn::utils::clip_grad_norm_(decoder->parameters(), tc.grad_clip);
    }
    if (!std::isfinite(grad_norm)) {
      const std::string last_ckpt = latest_checkpoint(run.run_dir);
      throw DivergedError(format(
          "train: the gradient norm is %g at step %lld (loss %g; lr %g) in the batch of windows %s; stopped; the "
          "last good checkpoint is %s",
          grad_norm, static_cast<long long>(meta.step + 1), loss, lr, join_ids(batch.scenario_ids, 16).c_str(),
          last_ckpt.empty() ? "(none yet)" : last_ckpt.c_str()));
    }
    optimizer.step();
    ++meta.step;
    ++steps_this_process;
    if (bar) bar->add(1);
    result.last_loss = loss;
    if (term_names.empty()) {
      for (const auto& [k, v] : terms) term_names.push_back(k);
    }
    interval_sum["loss"] += loss;
    for (const auto& [k, v] : terms) interval_sum[k] += v;
    grad_norm_sum += grad_norm;
    ++interval_steps;
    interval_samples += step_samples;
    if (meta.step % tc.log_every == 0 || meta.step == tc.max_steps) {
      const double dt = std::max(1e-9, now_s() - interval_t0);
      const double sps = interval_samples / dt;
      const double share = (comm.collective_s() - interval_collective0) / dt;
      if (lead) {
        std::string header = "step,epoch,lr,loss";
        std::string row =
            format("%lld,%lld,%.6g,%.6g", static_cast<long long>(meta.step),
                   static_cast<long long>(loader.position().epoch), lr, interval_sum["loss"] / interval_steps);
        for (const std::string& k : term_names) {
          header += "," + k;
          row += format(",%.6g", interval_sum[k] / interval_steps);
        }
        header += ",grad_norm,samples_per_s";
        row += format(",%.6g,%.4g", grad_norm_sum / interval_steps, sps);
        if (comm.distributed()) {
          header += ",collective_share";
          row += format(",%.4f", share);
        }
        append_line(run_dir / "train_log.csv", header, row);
        bar->set_status(format("loss %.3f  %.1f samples/s", interval_sum["loss"] / interval_steps, sps));
      }
      interval_sum.clear();
      grad_norm_sum = 0;
      interval_steps = interval_samples = 0;
      interval_t0 = now_s();
      interval_collective0 = comm.collective_s();
    }
    if (meta.step % tc.val_every == 0 || meta.step == tc.max_steps) run_validation();
    if (meta.step % tc.checkpoint_every == 0 && last_saved_step != meta.step) save(false);
  }
  if (bar) bar->finish();
  if (run.handle_sigint) sigaction(SIGINT, &old_action, nullptr);
  if (last_saved_step != meta.step) save(!result.interrupted);
  if (lead && !val_batches.empty() && fs::exists(run_dir / "train_log.csv")) plot_curves(run_dir);
  // Nobody leaves before rank 0 has written the last checkpoint and pictures.
  comm.barrier("the end of the run");
  result.step = meta.step;
  result.wall_s = now_s() - t_start;
  result.collective_s = comm.collective_s();
  result.skipped = skipped_now();
  result.windows_skipped = loader.stats().windows_skipped;
  if (!comm.distributed() && g_interrupt.load()) result.interrupted = true;
  return result;
}

}  // namespace itraj::train
