// The decoder's training step (issue 9): forward + loss + backward + gradient clipping + AdamW,
// train mode (dropout on), as train::train() runs it, with the baselines measured in the same run.
//
//   1. samples/s of the PAPER-size decoder (d_model 256, map_dim 128, 5 MCG layers, 2 decoder
//      layers, 4 heads, 8 fusion heads, ffn 1024, head_hidden 512, pe_dim 32, 5 components,
//      variant full) on a random but well-formed batch of 16 windows x 32 vehicles x 384 segments
//      (fixed seed, codes in their ranges, types 0..5, every mask true), at each --threads-list
//      count; the time split into forward / loss / backward / clip + AdamW;
//   2. the step's achieved GFLOP/s against torch::mm of 1024x1024 floats at the same thread count
//      (timed before and after the steps, and for 0.25 s after every timed step: the per-step
//      ratios' median and range). The step's FLOPs are counted analytically from the
//      shapes (flop_count() below: only matrix products, 2*in*out per token for a Linear, x3 for
//      forward + backward, x2 where the input needs no gradient, the attention QK^T and AV bmm's
//      x3; element-wise work, softmax, LayerNorm and AdamW are not counted); --profile checks the
//      count against the autograd profiler's FLOPs of aten::mm/addmm/bmm, prints the ops that
//      take the time, and replays the profiled step's matrix products alone at their shapes (the
//      GFLOP/s its GEMMs reach by themselves, against the same run's torch::mm);
//   3. --python-peer: the same network, loss and step in PyTorch eager (bench/decoder_reference.py,
//      Debian's python3-torch, the same libtorch underneath) in this run, in lockstep: a Python
//      process at the same thread count runs one timed step after each timed C++ step, so that a
//      load that changes within seconds (a shared machine) hits both; the C++/PyTorch ratio of
//      the totals and the median of the per-pair ratios; before that, an
//      equivalence check: this model's weights and a small batch are written to a temporary
//      directory, the Python network loads them by parameter name (every name and shape must
//      match) and its eval-mode loss and gradient norm are compared with the C++ ones;
//   4. --data DIR: real batches (tensor::Loader, batch 16) timed as collated (padding to the
//      batch maximum) and padded to 384 segments / 32 vehicles, same model, same batches,
//      interleaved step by step; then the loader alone (workers 1 and 2, a fresh dataset each,
//      so Psi runs for every window, as in a run's first epoch) against the step's batches/s,
//      and a live run (loader with 2 workers feeding steps) with the time next() waited
//      (--steps 0 skips 1-3 and gives these figures only);
//   5. the process's peak memory (getrusage ru_maxrss) and the Python peer's.
//
//   build-bench/bin/bench_train_step [--steps 10] [--warmup 3] [--threads-list 1,2] [--batch 16]
//        [--python-peer] [--python /usr/bin/python3] [--script bench/decoder_reference.py]
//        [--data data/sumo/train] [--real-batches 8] [--loader-batches 40] [--real-threads 2]
//        [--profile] [--seed 0]
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>
#include <torch/csrc/autograd/profiler_legacy.h>
#include <torch/torch.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "bench_args.h"
#include "interacttraj/codes/code_book.h"
#include "interacttraj/io/shard.h"
#include "interacttraj/model/batched_matmul.h"
#include "interacttraj/model/decoder.h"
#include "interacttraj/model/loss.h"
#include "interacttraj/tensor/batch.h"
#include "interacttraj/tensor/loader.h"
#include "interacttraj/train/fused_adamw.h"
#include "interacttraj/train/trainer.h"

#ifndef ITRAJ_BENCH_SOURCE_DIR
#define ITRAJ_BENCH_SOURCE_DIR "bench"
#endif

using namespace itraj;
using Clock = std::chrono::steady_clock;
using torch::Tensor;

namespace {

double seconds(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

long peak_rss_kb(int who = RUSAGE_SELF) {
  struct rusage u {};
  getrusage(who, &u);
  return u.ru_maxrss;
}

// ---- the step ------------------------------------------------------------------------------

struct Phases {
  double forward = 0, loss = 0, backward = 0, optimizer = 0;
  int64_t steps = 0, samples = 0;
  [[nodiscard]] double total() const { return forward + loss + backward + optimizer; }
  void add(const Phases& o) {
    forward += o.forward, loss += o.loss, backward += o.backward, optimizer += o.optimizer;
    steps += o.steps, samples += o.samples;
  }
};

constexpr double kGradClip = 1.0;  // TrainingConfig's default

// One training step as train::train() runs it (without its logging): zero_grad, forward, loss
// (its value read, as the trainer checks it for being finite), backward, clip, AdamW.
double train_step(model::Decoder& m, torch::optim::Optimizer& opt, const tensor::Batch& b, const model::LossWeights& w,
                  Phases* ph) {
  const auto t0 = Clock::now();
  opt.zero_grad();
  const model::DecoderOutput out = m(b.input);
  const auto t1 = Clock::now();
  const model::LossTerms lt = model::compute_loss(out, b.input, b.target, w, m->options().variant);
  const double loss = lt.total.item<double>();
  const auto t2 = Clock::now();
  lt.total.backward();
  const auto t3 = Clock::now();
  const double norm = torch::nn::utils::clip_grad_norm_(m->parameters(), kGradClip);
  opt.step();
  const auto t4 = Clock::now();
  if (!std::isfinite(loss) || !std::isfinite(norm)) {
    std::fprintf(stderr, "bench_train_step: non-finite loss %g / gradient norm %g\n", loss, norm);
    std::exit(1);
  }
  if (ph) {
    ph->forward += seconds(t0, t1);
    ph->loss += seconds(t1, t2);
    ph->backward += seconds(t2, t3);
    ph->optimizer += seconds(t3, t4);
    ph->steps += 1;
    ph->samples += b.size();
  }
  return loss;
}

std::unique_ptr<torch::optim::AdamW> make_optimizer(model::Decoder& m, bool stock) {
  // TrainingConfig's defaults; train()'s optimizer (train/fused_adamw.h) unless --stock-adamw.
  const auto o = torch::optim::AdamWOptions(3e-4).betas({0.9, 0.999}).eps(1e-8).weight_decay(1e-4);
  if (!stock) return std::make_unique<train::FusedAdamW>(m->parameters(), o);
  return std::make_unique<torch::optim::AdamW>(m->parameters(), o);
}

model::DecoderOptions paper_options() {
  model::DecoderOptions o;  // the defaults are the paper's sizes; spelled out for the record
  o.variant = model::Variant::kFull;
  o.d_model = 256;
  o.map_dim = 128;
  o.mcg_layers = 5;
  o.num_layers = 2;
  o.num_heads = 4;
  o.fusion_heads = 8;
  o.ffn_dim = 1024;
  o.dropout = 0.1;
  o.pe_dim = 32;
  o.head_hidden = 512;
  o.gmm_components = 5;
  o.slot_query = true;
  o.max_vehicles = 32;
  o.future_steps = 49;
  o.validate();
  return o;
}

// ---- the synthetic batch -------------------------------------------------------------------

// B windows x N vehicles x S segments, F future steps, from torch's global generator (seeded by
// the caller). Codes in their ranges (default CodeOptions): vehicle [region -1 for the ego /
// 0..5, distance bin 0..3, direction 0..3, six speed bins 0..8, type 0..5]; interaction
// [five distance bins 0..3, five regions 0..5]. Every mask true.
tensor::Batch synthetic_batch(int64_t B, int64_t N, int64_t S, int64_t F) {
  const auto f32 = torch::TensorOptions().dtype(torch::kFloat32);
  const auto i64 = torch::TensorOptions().dtype(torch::kInt64);
  tensor::Batch b;
  tensor::DecoderInput& in = b.input;
  in.segments = torch::rand({B, S, 4}, f32) * 2 - 1;
  in.segment_type = torch::randint(0, 8, {B, S}, i64);
  in.segment_signal = torch::randint(0, 4, {B, S}, i64);
  in.segment_mask = torch::ones({B, S}, torch::kBool);
  Tensor vc = torch::cat({torch::randint(0, 6, {B, N, 1}, i64), torch::randint(0, 4, {B, N, 2}, i64),
                          torch::randint(0, 9, {B, N, 6}, i64), torch::randint(0, 6, {B, N, 1}, i64)},
                         -1);
  vc.select(1, 0).select(-1, 0).fill_(codes::kEgoRegion);
  in.vehicle_code = vc.to(torch::kFloat32);
  in.interaction_code =
      torch::cat({torch::randint(0, 4, {B, N, 5}, i64), torch::randint(0, 6, {B, N, 5}, i64)}, -1).to(torch::kFloat32);
  in.vehicle_mask = torch::ones({B, N}, torch::kBool);
  in.type = vc.select(-1, codes::kVehicleCodeLength - 1).contiguous();
  tensor::Targets& t = b.target;
  t.start_segment = torch::randint(0, S, {B, N}, i64);
  t.position = torch::randn({B, N, 2}, f32);
  t.heading = torch::randn({B, N}, f32) * 0.2;
  t.speed = torch::rand({B, N}, f32) * 15;
  t.velocity_heading = torch::randn({B, N}, f32) * 0.05;
  t.box = torch::stack({4 + torch::rand({B, N}, f32), 1.7 + 0.4 * torch::rand({B, N}, f32)}, -1);
  t.pose0 = torch::stack({torch::rand({B, N}, f32) * 80 - 40, torch::rand({B, N}, f32) * 80 - 40,
                          torch::rand({B, N}, f32) * 2 * M_PI - M_PI},
                         -1);
  const Tensor vel = torch::randn({B, N, 1, 2}, f32) * 5 + torch::randn({B, N, F, 2}, f32) * 0.3;
  t.future = torch::cat({(vel * 0.1).cumsum(2), (torch::randn({B, N, F, 1}, f32) * 0.01).cumsum(2), vel}, -1);
  t.future_mask = torch::ones({B, N, F}, torch::kBool);
  for (int64_t i = 0; i < B; ++i) b.scenario_ids.push_back("synthetic@" + std::to_string(i));
  return b;
}

// ---- padding to fixed sizes (what batch-maximum padding saves) ------------------------------

Tensor pad_dim1(const Tensor& t, int64_t size, double value) {
  if (t.size(1) == size) return t;
  auto shape = t.sizes().vec();
  shape[1] = size;
  Tensor out = torch::full(shape, value, t.options());
  out.narrow(1, 0, t.size(1)).copy_(t);
  return out;
}

// Pads a collated batch to S segments and N vehicle rows with batch.h's padding values.
tensor::Batch pad_batch(const tensor::Batch& b, int64_t S, int64_t N) {
  tensor::Batch p = b;
  tensor::DecoderInput& in = p.input;
  in.segments = pad_dim1(in.segments, S, 0);
  in.segment_type = pad_dim1(in.segment_type, S, 0);
  in.segment_signal = pad_dim1(in.segment_signal, S, 0);
  in.segment_mask = pad_dim1(in.segment_mask, S, 0);
  in.vehicle_code = pad_dim1(in.vehicle_code, N, codes::kPadding);
  in.interaction_code = pad_dim1(in.interaction_code, N, codes::kPadding);
  in.vehicle_mask = pad_dim1(in.vehicle_mask, N, 0);
  in.type = pad_dim1(in.type, N, 1);
  tensor::Targets& t = p.target;
  for (Tensor* x : {&t.start_segment, &t.position, &t.heading, &t.speed, &t.velocity_heading, &t.box, &t.pose0,
                    &t.future, &t.future_mask}) {
    *x = pad_dim1(*x, N, 0);
  }
  return p;
}

// ---- FLOPs -----------------------------------------------------------------------------------

// Matrix-product FLOPs of one training step (forward + backward), from the shapes:
//   Linear(in -> out) over T tokens: forward 2*T*in*out; backward 2*T*in*out for the weight's
//   gradient + 2*T*in*out for the input's (left out where the input needs no gradient: the
//   first layers of the map, vehicle and interaction MLPs, which read data);
//   bmm [b, m, k] x [b, k, n]: forward 2*b*m*k*n, backward twice that (both operands).
// Tm = B*S map tokens, Tv = B*N vehicle tokens, D = d_model, hh = head_hidden, F = future steps:
//   map      MLP 4->m->2m->m and 5 blocks m->m over Tm (m = map_dim)
//   embed    MLP 320->D->D over Tv, twice (vehicle and interaction codes; 10 fields x pe_dim)
//   decoder  per layer and branch (2 x 2): self-attention in-proj D->3D + out-proj D->D over Tv,
//            QK^T and AV bmm's of 2*B*N*N*D each; cross-attention q D->D and out D->D over Tv,
//            k/v D->2D over Tm, QK^T and AV 2*B*N*S*D each; FFN D->ffn->D over Tv
//   fusion   q D->D, k/v D->2D, out D->D over Tv, QK^T and AV 2*B*N*N*D each
//   heads    segment query D->hh->D over Tv, segment key D->hh->D over Tm, logits bmm
//            2*B*N*S*D; position, box D->hh->6K; heading D->hh->3K; speed, velocity heading
//            D->hh->1; trajectory D->hh->hh/2->5F over Tv (every row, padding included, goes
//            through exactly one type's head)
// Not counted: element-wise work, softmax, LayerNorm, GELU, the loss, AdamW (memory-bound, and
// together < 1% of the FLOPs).
struct Flops {
  double forward = 0, step = 0;
};

Flops flop_count(const model::DecoderOptions& o, int64_t B, int64_t N, int64_t S) {
  Flops f;
  const double Tm = static_cast<double>(B * S), Tv = static_cast<double>(B * N);
  const double D = static_cast<double>(o.d_model), m = static_cast<double>(o.map_dim);
  const double hh = static_cast<double>(o.head_hidden), K = static_cast<double>(o.gmm_components);
  const double F = static_cast<double>(o.future_steps);
  auto lin = [&](double T, double in, double out, bool grad_in = true) {
    const double fwd = 2 * T * in * out;
    f.forward += fwd;
    f.step += fwd * (grad_in ? 3 : 2);
  };
  auto bmm = [&](double b, double mm, double k, double n) {
    const double fwd = 2 * b * mm * k * n;
    f.forward += fwd;
    f.step += 3 * fwd;
  };
  auto attention = [&](double Lq, double Lk) {  // heads * head_dim = D
    bmm(static_cast<double>(B), Lq, D, Lk);     // QK^T
    bmm(static_cast<double>(B), Lq, Lk, D);     // AV
  };
  const double n = static_cast<double>(N), s = static_cast<double>(S);
  // map
  lin(Tm, 4, m, false);
  lin(Tm, m, 2 * m);
  lin(Tm, 2 * m, m);
  for (int64_t i = 0; i < o.mcg_layers; ++i) lin(Tm, m, m);
  // code embeddings
  const double pe_in = static_cast<double>(codes::kVehicleCodeLength * o.pe_dim);
  for (int k = 0; k < 2; ++k) {
    lin(Tv, pe_in, D, false);
    lin(Tv, D, D);
  }
  // transformer decoders
  for (int64_t l = 0; l < 2 * o.num_layers; ++l) {
    lin(Tv, D, 3 * D);
    attention(n, n);
    lin(Tv, D, D);
    lin(Tv, D, D);
    lin(Tm, D, 2 * D);
    attention(n, s);
    lin(Tv, D, D);
    lin(Tv, D, static_cast<double>(o.ffn_dim));
    lin(Tv, static_cast<double>(o.ffn_dim), D);
  }
  // fusion
  lin(Tv, D, D);
  lin(Tv, D, 2 * D);
  attention(n, n);
  lin(Tv, D, D);
  // heads
  lin(Tv, D, hh), lin(Tv, hh, D);
  lin(Tm, D, hh), lin(Tm, hh, D);
  bmm(static_cast<double>(B), n, D, s);
  for (double out : {6 * K, 6 * K, 3 * K, 1.0, 1.0}) lin(Tv, D, hh), lin(Tv, hh, out);
  lin(Tv, D, hh), lin(Tv, hh, hh / 2), lin(Tv, hh / 2, 5 * F);
  return f;
}

// ---- the matmul baseline ---------------------------------------------------------------------

double matmul_gflops(double min_seconds = 0.5, int64_t m = 1024, int64_t k = 1024, int64_t n = 1024) {
  torch::manual_seed(1);
  const Tensor a = torch::randn({m, k}), b = torch::randn({k, n});
  Tensor c;
  for (int i = 0; i < 3; ++i) c = torch::mm(a, b);
  int reps = 0;
  const auto t0 = Clock::now();
  double dt = 0;
  while (reps < 5 || dt < min_seconds) {
    c = torch::mm(a, b);
    ++reps;
    dt = seconds(t0, Clock::now());
  }
  return 2.0 * static_cast<double>(m * k * n) * reps / dt / 1e9;
}

// ---- the Python peer -------------------------------------------------------------------------

struct PeerResult {
  bool ok = false;
  std::map<std::string, double> values;  // from its "RESULT key value" lines
};

PeerResult run_peer(const std::string& python, const std::string& script, const std::string& args) {
  PeerResult r;
  const std::string cmd = python + " " + script + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) {
    std::printf("  [pytorch] cannot start: %s\n", cmd.c_str());
    return r;
  }
  char line[4096];
  while (std::fgets(line, sizeof line, p)) {
    std::string s(line);
    if (s.rfind("RESULT ", 0) == 0) {
      std::istringstream in(s.substr(7));
      std::string key;
      double v = 0;
      if (in >> key >> v) r.values[key] = v;
    } else {
      std::printf("  [pytorch] %s", s.c_str());
    }
  }
  const int rc = pclose(p);
  r.ok = rc == 0;
  if (!r.ok) std::printf("  [pytorch] exited with status %d: %s\n", rc, cmd.c_str());
  std::fflush(stdout);
  return r;
}

// The peer in --serve mode, stepping in lockstep with the C++ steps (one C++ step, one PyTorch
// step, ...), so that both sides see the same load even when it changes within seconds.
class LockstepPeer {
 public:
  LockstepPeer(const std::string& python, const std::vector<std::string>& args) {
    int to_child[2], from_child[2];
    if (pipe(to_child) != 0 || pipe(from_child) != 0) return;
    pid_ = fork();
    if (pid_ == 0) {
      dup2(to_child[0], 0);
      dup2(from_child[1], 1);
      dup2(from_child[1], 2);
      close(to_child[0]), close(to_child[1]), close(from_child[0]), close(from_child[1]);
      std::vector<char*> argv = {const_cast<char*>(python.c_str())};
      for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
      argv.push_back(nullptr);
      execv(python.c_str(), argv.data());
      _exit(127);
    }
    close(to_child[0]);
    close(from_child[1]);
    to_ = fdopen(to_child[1], "w");
    from_ = fdopen(from_child[0], "r");
    ok_ = pid_ > 0 && to_ && from_ && wait_for("READY").has_value();
  }
  ~LockstepPeer() { finish(); }
  [[nodiscard]] bool ok() const { return ok_; }
  /// One timed step; its seconds, or a negative value when the peer failed.
  double step() {
    if (!ok_) return -1;
    std::fputs("step\n", to_);
    std::fflush(to_);
    const auto v = wait_for("RESULT step_s ");
    if (!v) ok_ = false;
    return v ? std::atof(v->c_str()) : -1;
  }
  /// Ends the peer; its other "RESULT key value" lines.
  std::map<std::string, double> finish() {
    std::map<std::string, double> r;
    if (pid_ <= 0) return r;
    if (to_) {
      std::fputs("quit\n", to_);
      std::fclose(to_);
      to_ = nullptr;
    }
    char line[4096];
    while (from_ && std::fgets(line, sizeof line, from_)) {
      const std::string s(line);
      if (s.rfind("RESULT ", 0) == 0) {
        std::istringstream in(s.substr(7));
        std::string key;
        double v = 0;
        if (in >> key >> v) r[key] = v;
      } else {
        std::printf("  [pytorch] %s", s.c_str());
      }
    }
    if (from_) std::fclose(from_);
    from_ = nullptr;
    int status = 0;
    waitpid(pid_, &status, 0);
    pid_ = -1;
    return r;
  }

 private:
  // Reads lines (echoing the others) until one starts with `prefix`; the rest of that line.
  std::optional<std::string> wait_for(const std::string& prefix) {
    char line[4096];
    while (std::fgets(line, sizeof line, from_)) {
      const std::string s(line);
      if (s.rfind(prefix, 0) == 0) return s.substr(prefix.size());
      std::printf("  [pytorch] %s", s.c_str());
    }
    return std::nullopt;
  }
  pid_t pid_ = -1;
  FILE* to_ = nullptr;
  FILE* from_ = nullptr;
  bool ok_ = false;
};

// Raw little-endian dump: manifest.txt ("name dtype ndim d0 d1 ...", in data.bin order) + data.bin.
void dump_tensors(const std::filesystem::path& dir, const std::vector<std::pair<std::string, Tensor>>& tensors) {
  std::filesystem::create_directories(dir);
  std::ofstream man(dir / "manifest.txt"), bin(dir / "data.bin", std::ios::binary);
  for (const auto& [name, t0] : tensors) {
    Tensor t = t0.detach().contiguous();
    const char* dt = "f32";
    if (t.scalar_type() == torch::kInt64) {
      dt = "i64";
    } else if (t.scalar_type() == torch::kBool) {
      dt = "u8";
      t = t.to(torch::kUInt8);
    } else {
      t = t.to(torch::kFloat32);
    }
    man << name << " " << dt << " " << t.dim();
    for (int64_t d : t.sizes()) man << " " << d;
    man << "\n";
    bin.write(static_cast<const char*>(t.data_ptr()), static_cast<std::streamsize>(t.nbytes()));
  }
}

std::vector<std::pair<std::string, Tensor>> batch_tensors(const tensor::Batch& b) {
  const tensor::DecoderInput& i = b.input;
  const tensor::Targets& t = b.target;
  return {{"in.segments", i.segments},
          {"in.segment_type", i.segment_type},
          {"in.segment_signal", i.segment_signal},
          {"in.segment_mask", i.segment_mask},
          {"in.vehicle_code", i.vehicle_code},
          {"in.interaction_code", i.interaction_code},
          {"in.vehicle_mask", i.vehicle_mask},
          {"in.type", i.type},
          {"tg.start_segment", t.start_segment},
          {"tg.position", t.position},
          {"tg.heading", t.heading},
          {"tg.speed", t.speed},
          {"tg.velocity_heading", t.velocity_heading},
          {"tg.box", t.box},
          {"tg.pose0", t.pose0},
          {"tg.future", t.future},
          {"tg.future_mask", t.future_mask}};
}

// Eval-mode (no dropout) loss, terms and gradient norm of one batch; leaves the gradients zeroed.
struct EvalCheck {
  double loss = 0, grad_norm = 0;
  std::map<std::string, double> terms;
};

EvalCheck eval_check(model::Decoder& m, const tensor::Batch& b) {
  m->eval();
  m->zero_grad();
  const model::DecoderOutput out = m(b.input);
  const model::LossTerms lt = model::compute_loss(out, b.input, b.target, model::LossWeights{}, m->options().variant);
  lt.total.backward();
  EvalCheck r;
  r.loss = lt.total.item<double>();
  for (const auto& [k, v] : lt.terms) r.terms[k] = v.item<double>();
  double sq = 0;
  for (const auto& p : m->parameters()) {
    if (p.grad().defined()) sq += p.grad().pow(2).sum().item<double>();
  }
  r.grad_norm = std::sqrt(sq);
  m->zero_grad();
  m->train();
  return r;
}

// ---- profiling (--profile) -------------------------------------------------------------------

// The kind of an ATen op for the profile's summary: matrix products, copies, element-wise,
// LayerNorm, softmax, dropout's draws, reductions, indexing (the loss, the trajectory heads),
// fills, views and the rest.
std::string op_kind(const std::string& name) {
  auto in = [&](std::initializer_list<const char*> names) {
    for (const char* n : names) {
      if (name == std::string("aten::") + n) return true;
    }
    return false;
  };
  if (in({"mm", "addmm", "bmm", "baddbmm", "addmm_", "matmul"})) return "matrix products";
  if (in({"copy_", "cat", "stack", "clone", "contiguous", "_to_copy", "to"})) return "copies and cat";
  if (in({"native_layer_norm", "native_layer_norm_backward", "layer_norm"})) return "LayerNorm";
  if (in({"_softmax", "_softmax_backward_data", "softmax", "_log_softmax", "_log_softmax_backward_data", "logsumexp"}))
    return "softmax";
  if (in({"bernoulli_", "dropout"})) return "dropout draws";
  if (in({"amax", "sum", "mean", "norm", "linalg_vector_norm", "max", "argmax", "cumsum", "stack"}))
    return "reductions";
  if (in({"index", "index_select", "index_copy", "nonzero", "gather", "scatter", "index_add_", "masked_select",
          "embedding", "embedding_dense_backward", "embedding_backward", "nll_loss_forward", "nll_loss_backward"}))
    return "indexing, embedding, NLL";
  if (in({"zero_", "fill_", "zeros", "zeros_like", "empty", "empty_like", "full", "ones", "empty_strided"}))
    return "allocation and fills";
  if (in({"select",   "as_strided",     "view",    "reshape", "transpose",    "t",      "narrow",    "slice",
          "expand",   "unsqueeze",      "squeeze", "permute", "resolve_conj", "unbind", "split",     "split_with_sizes",
          "chunk",    "_reshape_alias", "detach",  "alias",   "unsafe_split", "conj",   "expand_as", "view_as",
          "unflatten"}))
    return "views";
  if (name.rfind("aten::", 0) == 0) return "element-wise and other";
  return "autograd and other";
}

// The matrix products of the profiled step (aten::mm, addmm, bmm, baddbmm, the outermost ones:
// not bmm's per-item addmm_), by their input shapes.
struct Product {
  std::string name;
  std::vector<std::vector<int64_t>> shapes;
};

// model::batched_matmul's products (a [B, M, K] or [M, K], b [B, K, N]) and the summed gradient of
// its shared operand (g [B, M, K], c [B, K, N]: the same products, added over the items).
bool is_own_product(const std::string& name) {
  return name == "itraj::batched_matmul" || name == "itraj::batched_matmul_sum";
}

bool is_product(const std::string& name) {
  return name == "aten::mm" || name == "aten::addmm" || name == "aten::bmm" || name == "aten::baddbmm" ||
         is_own_product(name);
}

// 2 M K N (times B when batched) for the operand shapes a, b of a product.
double product_flop(const std::vector<int64_t>& a, const std::vector<int64_t>& b) {
  if (b.size() == 3) return 2.0 * static_cast<double>(b[0] * a[a.size() - 2] * a.back() * b[2]);
  return 2.0 * static_cast<double>(a[0] * a[1] * b[1]);
}

// Runs every product of the step again, alone, on fresh contiguous operands of the same shapes
// (--profile): the GFLOP/s the step's GEMMs reach by themselves, its ceiling if nothing else
// took time. Prints it against the 1024^2 matmul of the same run (mm_gflops).
void replay_products(const std::vector<Product>& products, double mm_gflops, double step_gflops) {
  std::vector<std::vector<Tensor>> args;
  double flop = 0;
  for (const Product& p : products) {
    const bool own = is_own_product(p.name);
    const bool batched = own || p.name == "aten::bmm" || p.name == "aten::baddbmm";
    const size_t first = own || p.name == "aten::mm" || p.name == "aten::bmm" ? 0 : 1;  // addmm / baddbmm: self first
    if (p.shapes.size() < first + 2) continue;
    const auto& a = p.shapes[first];
    const auto& bm = p.shapes[first + 1];
    if (own ? !(bm.size() == 3 && (a.size() == 2 || a.size() == 3))
            : a.size() != (batched ? 3u : 2u) || bm.size() != a.size())
      continue;
    std::vector<Tensor> t;
    if (first == 1) t.push_back(torch::randn(p.shapes[0].empty() ? std::vector<int64_t>{1} : p.shapes[0]));
    t.push_back(torch::randn(a));
    t.push_back(torch::randn(bm));
    args.push_back(std::move(t));
    flop += product_flop(a, bm);
  }
  auto run_all = [&] {
    for (const auto& t : args) {
      if (t.size() == 2) {
        Tensor r = t[1].dim() == 3 ? model::batched_matmul(t[0], t[1]) : torch::mm(t[0], t[1]);
      } else {
        Tensor r = t[1].dim() == 3 ? torch::baddbmm(t[0], t[1], t[2]) : torch::addmm(t[0], t[1], t[2]);
      }
    }
  };
  run_all();  // warm-up: the allocator's blocks, the pages
  double best = 1e30;
  for (int rep = 0; rep < 3; ++rep) {
    const auto t0 = Clock::now();
    run_all();
    best = std::min(best, seconds(t0, Clock::now()));
  }
  const double gf = flop / best / 1e9;
  // The same products grouped by name and shapes, each group timed alone (best of 3): where they
  // fall short of the square matmul at this thread count.
  struct Group {
    std::vector<size_t> items;
    double flop = 0, seconds = 0;
  };
  std::map<std::string, Group> groups;
  {
    size_t k = 0;
    for (const auto& t : args) {
      std::string key =
          t.size() == 2 ? (t[1].dim() == 3 ? "batched_matmul" : "mm") : (t[1].dim() == 3 ? "baddbmm" : "addmm");
      for (size_t j = t.size() - 2; j < t.size(); ++j) key += " " + c10::str(t[j].sizes());
      const Tensor& a = t[t.size() - 2];
      const Tensor& bm = t.back();
      Group& g = groups[key];
      g.items.push_back(k++);
      g.flop += product_flop(a.sizes().vec(), bm.sizes().vec());
    }
  }
  for (auto& [key, g] : groups) {
    g.seconds = 1e30;
    for (int rep = 0; rep < 4; ++rep) {  // the first a warm-up
      const auto t0 = Clock::now();
      for (size_t i : g.items) {
        const auto& t = args[i];
        Tensor r = t.size() == 2
                       ? (t[1].dim() == 3 ? model::batched_matmul(t[0], t[1]) : torch::mm(t[0], t[1]))
                       : (t[1].dim() == 3 ? torch::baddbmm(t[0], t[1], t[2]) : torch::addmm(t[0], t[1], t[2]));
      }
      if (rep > 0) g.seconds = std::min(g.seconds, seconds(t0, Clock::now()));
    }
  }
  std::vector<std::pair<std::string, Group>> grows(groups.begin(), groups.end());
  // By the time lost against the square matmul's rate.
  auto lost = [&](const Group& g) { return g.seconds - g.flop / (mm_gflops * 1e9); };
  std::sort(grows.begin(), grows.end(), [&](const auto& x, const auto& y) { return lost(x.second) > lost(y.second); });
  std::printf("    the replayed products by shape, most time lost against torch::mm 1024x1024 first:\n");
  for (size_t i = 0; i < grows.size() && i < 10; ++i) {
    const Group& g = grows[i].second;
    std::printf("      %-52s %4zu calls %7.1f ms  %6.1f GFLOP/s  lost %6.1f ms\n", grows[i].first.c_str(),
                g.items.size(), 1e3 * g.seconds, g.flop / g.seconds / 1e9, 1e3 * lost(g));
  }
  std::printf(
      "    the step's %zu matrix products replayed alone (same shapes, contiguous operands, best of 3): %.2f GFLOP in"
      " %.3f s = %.1f GFLOP/s = %.0f%% of torch::mm 1024x1024 (%.1f); the step's %.1f GFLOP/s is %.0f%% of that\n",
      args.size(), flop / 1e9, best, gf, 100 * gf / mm_gflops, mm_gflops, step_gflops, 100 * step_gflops / gf);
}

void profile_step(model::Decoder& m, torch::optim::Optimizer& opt, const tensor::Batch& b, const Flops& analytic,
                  double mm_gflops, double step_gflops) {
  namespace prof = torch::autograd::profiler;
  using torch::profiler::impl::ProfilerConfig;
  using torch::profiler::impl::ProfilerState;
  const model::LossWeights w;
  prof::enableProfilerLegacy(ProfilerConfig(ProfilerState::CPU, /*report_input_shapes=*/true, false, false,
                                            /*with_flops=*/true));
  const auto t0 = Clock::now();
  train_step(m, opt, b, w, nullptr);
  const double wall = seconds(t0, Clock::now());
  prof::thread_event_lists lists = prof::disableProfilerLegacy();
  struct Agg {
    double self_us = 0, total_us = 0;
    int64_t calls = 0;
    double flops = 0;
  };
  std::map<std::string, Agg> agg, by_shape;  // by_shape: copies, cat, mul, add and products by input shapes
  double gemm_flops = 0, gemm_us = 0;
  std::vector<Product> products;
  for (auto& list : lists) {
    std::vector<std::pair<prof::LegacyEvent*, double>> stack;  // event, children's time
    for (auto& e : list) {
      if (e.kind() == prof::EventKind::PushRange) {
        stack.emplace_back(&e, 0.0);
      } else if (e.kind() == prof::EventKind::PopRange && !stack.empty()) {
        auto [start, children] = stack.back();
        stack.pop_back();
        const double us = start->cpuElapsedUs(e);
        Agg& a = agg[start->name()];
        a.total_us += us;
        a.self_us += us - children;
        a.calls += 1;
        a.flops += static_cast<double>(start->flops());
        const std::string name = start->name();
        if (is_product(name) &&
            std::none_of(stack.begin(), stack.end(), [](const auto& e) { return is_product(e.first->name()); })) {
          products.push_back({name, start->shapes()});
        }
        if (name == "aten::copy_" || name == "aten::cat" || name == "aten::mul" || name == "aten::add" ||
            is_product(name)) {
          std::string key = name;
          for (const auto& shape : start->shapes()) {
            key += " [";
            for (size_t d = 0; d < shape.size(); ++d) key += (d ? "," : "") + std::to_string(shape[d]);
            key += "]";
          }
          Agg& s = by_shape[key];
          s.self_us += us - children;
          s.calls += 1;
        }
        if (name == "aten::mm" || name == "aten::addmm" || name == "aten::bmm") {
          gemm_flops += static_cast<double>(start->flops());
          gemm_us += us;
        } else if (is_own_product(name) && start->shapes().size() >= 2) {  // no FLOPs from the profiler
          gemm_flops += product_flop(start->shapes()[0], start->shapes()[1]);
          gemm_us += us;
        }
        if (!stack.empty()) stack.back().second += us;
      }
    }
  }
  std::printf("  profile of one step (legacy autograd profiler, %.3f s under the profiler):\n", wall);
  std::printf(
      "    matrix products (aten::mm, addmm, bmm, itraj::batched_matmul): %.2f GFLOP by the profiler vs %.2f GFLOP "
      "analytic (%.3fx),"
      " %.3f s = %.0f%% of the step, %.1f GFLOP/s while in them\n",
      gemm_flops / 1e9, analytic.step / 1e9, gemm_flops / std::max(1.0, analytic.step), gemm_us / 1e6,
      100 * gemm_us / 1e6 / wall, gemm_flops / std::max(1e-9, gemm_us / 1e6) / 1e9);
  std::vector<std::pair<std::string, Agg>> rows(agg.begin(), agg.end());
  std::sort(rows.begin(), rows.end(), [](const auto& a, const auto& b) { return a.second.self_us > b.second.self_us; });
  // Self time by kind of op (every op, not only the top ones).
  std::map<std::string, double> kinds;
  for (const auto& [name, a] : rows) kinds[op_kind(name)] += a.self_us;
  std::vector<std::pair<std::string, double>> kind_rows(kinds.begin(), kinds.end());
  std::sort(kind_rows.begin(), kind_rows.end(), [](const auto& a, const auto& b) { return a.second > b.second; });
  std::printf("    self time by kind of op:");
  for (const auto& [k, us] : kind_rows)
    std::printf(" %s %.0f ms (%.1f%%);", k.c_str(), us / 1e3, 100 * us / 1e6 / wall);
  std::printf("\n");
  std::printf("    top ops by self time:\n");
  for (size_t i = 0; i < rows.size() && i < 18; ++i) {
    std::printf("      %-44s %6lld calls  self %7.1f ms (%4.1f%%)\n", rows[i].first.c_str(),
                static_cast<long long>(rows[i].second.calls), rows[i].second.self_us / 1e3,
                100 * rows[i].second.self_us / 1e6 / wall);
  }
  std::vector<std::pair<std::string, Agg>> shaped(by_shape.begin(), by_shape.end());
  std::sort(shaped.begin(), shaped.end(),
            [](const auto& a, const auto& b) { return a.second.self_us > b.second.self_us; });
  std::printf("    copies, cat, mul, add and products by input shapes, top by self time:\n");
  for (size_t i = 0; i < shaped.size() && i < 16; ++i) {
    std::printf("      %-70s %5lld calls  self %7.1f ms (%4.1f%%)\n", shaped[i].first.c_str(),
                static_cast<long long>(shaped[i].second.calls), shaped[i].second.self_us / 1e3,
                100 * shaped[i].second.self_us / 1e6 / wall);
  }
  replay_products(products, mm_gflops, step_gflops);
}

void print_phases(const char* indent, const Phases& p) {
  const double t = std::max(1e-12, p.total());
  std::printf(
      "%ssplit: forward %.0f%%, loss %.0f%%, backward %.0f%%, clip + AdamW %.0f%% (%.0f / %.0f / %.0f / %.0f ms)\n",
      indent, 100 * p.forward / t, 100 * p.loss / t, 100 * p.backward / t, 100 * p.optimizer / t,
      1e3 * p.forward / p.steps, 1e3 * p.loss / p.steps, 1e3 * p.backward / p.steps, 1e3 * p.optimizer / p.steps);
}

}  // namespace

int main(int argc, char** argv) {
  int steps = 10, warmup = 3, batch = 16, real_batches = 8, loader_batches = 40, real_threads = 2;
  uint64_t seed = 0;
  std::vector<int> threads_list = {1, 2};
  bool python_peer = false, profile = false, default_malloc = false, stock_adamw = false;
  std::string python = "/usr/bin/python3", script = std::string(ITRAJ_BENCH_SOURCE_DIR) + "/decoder_reference.py";
  std::string data;
  itraj::bench::Args args("bench_train_step", argc, argv);
  for (; args.more(); args.step()) {
    if (args.is("--steps"))
      steps = args.int_value(0);
    else if (args.is("--warmup"))
      warmup = args.int_value(0);
    else if (args.is("--threads-list"))
      threads_list = args.int_list(1);
    else if (args.is("--batch"))
      batch = args.int_value(1);
    else if (args.is("--seed"))
      seed = args.u64_value();
    else if (args.is("--python-peer"))
      python_peer = true;
    else if (args.is("--python"))
      python = args.value();
    else if (args.is("--script"))
      script = args.value();
    else if (args.is("--data"))
      data = args.value();
    else if (args.is("--real-batches"))
      real_batches = args.int_value(1);
    else if (args.is("--loader-batches"))
      loader_batches = args.int_value(1);
    else if (args.is("--real-threads"))
      real_threads = args.int_value(1);
    else if (args.is("--profile"))
      profile = true;
    else if (args.is("--default-malloc"))
      default_malloc = true;
    else if (args.is("--stock-adamw"))
      stock_adamw = true;
    else if (args.is("--help")) {
      std::printf(
          "usage: bench_train_step [--steps N] [--warmup N] [--threads-list 1,2] [--batch 16] [--seed S]\n"
          "         [--python-peer] [--python /usr/bin/python3] [--script bench/decoder_reference.py]\n"
          "         [--data DIR] [--real-batches 8] [--loader-batches 40] [--real-threads 2] [--profile]\n"
          "         [--default-malloc] [--stock-adamw]\n");
      return 0;
    } else {
      args.unknown("see --help");
    }
  }
  if (steps < 0 || warmup < 0 || batch < 1 || threads_list.empty()) {
    std::fprintf(stderr, "bench_train_step: bad arguments\n");
    return 2;
  }
  train::set_threads(threads_list.front());
  // As apps/train's main does (unless --default-malloc: glibc's default thresholds, for
  // comparison). An application's call: the library (train()) leaves the allocator alone.
  const bool reuse = !default_malloc && train::keep_freed_memory_for_reuse();
  std::printf("malloc: %s\n",
              reuse ? "freed memory kept for reuse (train::keep_freed_memory_for_reuse(), as apps/train's main does)"
                    : "the C library's default thresholds");

  const model::DecoderOptions o = paper_options();
  const int64_t S = 384, N = 32, F = o.future_steps;
  torch::manual_seed(seed);
  model::Decoder decoder(o);
  decoder->train();
  auto opt = make_optimizer(decoder, stock_adamw);
  const model::LossWeights weights;
  const int64_t params = model::parameter_count(*decoder);
  torch::manual_seed(seed + 1);
  const tensor::Batch syn = synthetic_batch(batch, N, S, F);
  const Flops fl = flop_count(o, batch, N, S);
  std::printf("decoder (paper size, variant full): %lld parameters\n", static_cast<long long>(params));
  std::printf("synthetic batch: %d windows x %lld vehicles x %lld segments, %lld future steps, seed %llu\n", batch,
              static_cast<long long>(N), static_cast<long long>(S), static_cast<long long>(F),
              static_cast<unsigned long long>(seed));
  std::printf("analytic matrix-product FLOPs: forward %.2f GFLOP, training step %.2f GFLOP\n", fl.forward / 1e9,
              fl.step / 1e9);
  std::fflush(stdout);

  if (python_peer) {
    // Equivalence: the same weights and a 2-window batch through the Python network.
    const auto dir = std::filesystem::temp_directory_path() / ("itraj_bench_peer_" + std::to_string(getpid()));
    torch::manual_seed(seed + 2);
    const tensor::Batch small = synthetic_batch(2, N, 64, F);
    std::vector<std::pair<std::string, Tensor>> all;
    for (const auto& p : decoder->named_parameters()) all.emplace_back("param." + p.key(), p.value());
    for (const auto& t : batch_tensors(small)) all.push_back(t);
    dump_tensors(dir, all);
    const EvalCheck c = eval_check(decoder, small);
    std::printf(
        "equivalence check (eval mode, the C++ weights, 2 x 32 x 64 batch): C++ loss %.6f, gradient norm %.6f\n",
        c.loss, c.grad_norm);
    std::fflush(stdout);
    const PeerResult r = run_peer(python, script, "--check " + dir.string());
    if (r.ok && r.values.count("check_loss")) {
      const double pl = r.values.at("check_loss"), pg = r.values.at("check_grad_norm");
      std::printf("  PyTorch loss %.6f (rel. diff %.1e), gradient norm %.6f (rel. diff %.1e), parameters %.0f\n", pl,
                  std::abs(pl - c.loss) / std::abs(c.loss), pg, std::abs(pg - c.grad_norm) / c.grad_norm,
                  r.values.count("parameters") ? r.values.at("parameters") : -1.0);
      double worst = 0;
      std::string worst_name;
      for (const auto& [k, v] : c.terms) {
        const auto it = r.values.find("check_term_" + k);
        if (it == r.values.end()) continue;
        const double d = std::abs(it->second - v) / std::max(1e-6, std::abs(v));
        if (d >= worst) worst = d, worst_name = k;
      }
      std::printf("  largest relative difference of a loss term: %.1e (%s)\n", worst, worst_name.c_str());
    }
    std::filesystem::remove_all(dir);
  }

  // ---- 1 + 2 (+ 3): synthetic paper-size steps at each thread count ----
  // torch::mm, the warm-up, then --steps timed C++ steps, each followed (--python-peer) by one timed
  // step of the PyTorch peer at the same thread count (started beforehand, warmed up the same), then
  // torch::mm again: both sides and the baseline see the same load.
  for (int threads : threads_list) {
    if (steps == 0) break;  // --steps 0: the real-batch figures only
    train::set_threads(threads);
    std::printf("\n== %d intra-op thread(s) (at::get_num_threads() = %d) ==\n", threads, at::get_num_threads());
    std::fflush(stdout);
    const double mm_before = matmul_gflops();
    // The peer starts before the C++ warm-up: fork() write-protects this process's pages, and the
    // first C++ step after it took 2.2 s instead of 0.7 (forward 1.4 s; every run, 1 and 2 threads,
    // 2026-12-22; an idle pause of 20 s instead of the peer cost nothing), so the warm-up pays it.
    std::unique_ptr<LockstepPeer> peer;
    if (python_peer) {
      peer = std::make_unique<LockstepPeer>(
          python, std::vector<std::string>{script, "--serve", "--threads", std::to_string(threads), "--warmup",
                                           std::to_string(warmup), "--batch", std::to_string(batch), "--seed",
                                           std::to_string(seed)});
      if (!peer->ok()) std::printf("  [pytorch] the peer did not start (%s %s)\n", python.c_str(), script.c_str());
    }
    for (int i = 0; i < warmup; ++i) train_step(decoder, *opt, syn, weights, nullptr);
    Phases ph;
    double py_total = 0;
    int py_steps = 0;
    std::vector<double> ratios;     // per pair: PyTorch step time / C++ step time
    std::vector<double> mm_ratios;  // per step: the step's GFLOP/s / torch::mm's, timed right after it
    std::string listing;            // per step: C++ seconds (forward / backward / clip + AdamW), PyTorch seconds
    for (int i = 0; i < steps; ++i) {
      Phases one;
      train_step(decoder, *opt, syn, weights, &one);
      ph.add(one);
      char buf[96];
      std::snprintf(buf, sizeof buf, " %.3f (%.0f/%.0f/%.0f ms)", one.total(), 1e3 * one.forward, 1e3 * one.backward,
                    1e3 * one.optimizer);
      listing += buf;
      // The matmul baseline in lockstep too (0.25 s after every step): on a shared machine whose
      // load changes within seconds, the before / after figures can be minutes from a step.
      mm_ratios.push_back(fl.step / one.total() / 1e9 / matmul_gflops(0.25));
      if (peer && peer->ok()) {
        const double py = peer->step();
        if (py > 0) {
          py_total += py;
          ++py_steps;
          ratios.push_back(py / one.total());
          std::snprintf(buf, sizeof buf, " | py %.3f;", py);
          listing += buf;
        }
      }
    }
    std::sort(mm_ratios.begin(), mm_ratios.end());
    const double mm_after = matmul_gflops();
    const double mm = 0.5 * (mm_before + mm_after);
    const double t = ph.total() / ph.steps;
    const double gf = fl.step / t / 1e9;
    const double sps = ph.samples / ph.total();
    std::printf("C++ training step: %.3f s/step, %.2f samples/s (%d warm-up + %d timed steps)\n", t, sps, warmup,
                steps);
    print_phases("  ", ph);
    std::printf("  each step, s (forward / backward / clip + AdamW):%s\n", listing.c_str());
    std::printf(
        "  achieved %.1f GFLOP/s (%.2f GFLOP/step) vs torch::mm 1024x1024 %.1f GFLOP/s (%.1f before, %.1f"
        " after) = %.0f%% of the matmul\n",
        gf, fl.step / 1e9, mm, mm_before, mm_after, 100 * gf / mm);
    if (!mm_ratios.empty()) {
      std::printf(
          "  per step, against torch::mm 1024x1024 timed right after it: median %.0f%% of the matmul (range "
          "%.0f..%.0f%%, %zu steps)\n",
          100 * mm_ratios[mm_ratios.size() / 2], 100 * mm_ratios.front(), 100 * mm_ratios.back(), mm_ratios.size());
    }
    // A second, small baseline: one head's attention product (32 x 64 by 64 x 384), the size of the
    // per-batch-item GEMMs that the attention bmm's are made of.
    std::printf("  small GEMM baseline, torch::mm 32x64 by 64x384 (one attention head's QK^T): %.1f GFLOP/s\n",
                matmul_gflops(0.3, 32, 64, 384));
    if (peer) {
      const std::map<std::string, double> r = peer->finish();
      if (py_steps > 0) {
        const double py_sps = batch * py_steps / py_total;
        std::sort(ratios.begin(), ratios.end());
        std::printf(
            "PyTorch eager training step, in lockstep: %.3f s/step, %.2f samples/s (%.0f parameters) -> C++ /"
            " PyTorch = %.2fx (per step pair: median %.2fx, range %.2f..%.2f)\n",
            py_total / py_steps, py_sps, r.count("parameters") ? r.at("parameters") : -1.0, sps / py_sps,
            ratios[ratios.size() / 2], ratios.front(), ratios.back());
        if (r.count("parameters") && static_cast<int64_t>(r.at("parameters")) != params) {
          std::printf("  WARNING: the parameter counts differ (C++ %lld)\n", static_cast<long long>(params));
        }
      }
    }
    if (profile) profile_step(decoder, *opt, syn, fl, mm, gf);
    std::printf("peak RSS so far: %.0f MiB\n", peak_rss_kb() / 1024.0);
    std::fflush(stdout);
  }

  // ---- 4: real SUMO batches ----
  if (!data.empty()) {
    std::vector<std::string> shards;
    try {
      shards = io::list_shards(data);
    } catch (const std::exception& e) {
      std::printf("\n--data %s: %s\n", data.c_str(), e.what());
    }
    if (shards.empty()) {
      std::printf("\n--data %s: no shard, real-batch figures skipped\n", data.c_str());
    } else {
      train::set_threads(real_threads);
      int num_steps = 0;
      {
        io::ShardReader r(shards.front());
        num_steps = r.read(0).num_steps;
      }
      const tensor::SampleOptions so = train::sample_options(config::DataConfig{}, num_steps);
      const codes::CodeOptions co;
      auto make_set = [&] { return std::make_shared<tensor::WindowDataset>(shards, so, co, /*skip_bad_shards=*/true); };
      auto set = make_set();
      std::printf("\n== real batches: %zu shard(s) in %s, %lld windows, %d steps a window; %d thread(s) ==\n",
                  shards.size(), data.c_str(), static_cast<long long>(set->size()), num_steps, real_threads);
      tensor::LoaderOptions lo;
      lo.batch_size = batch;
      lo.workers = 2;
      lo.seed = seed;
      std::vector<tensor::Batch> real;
      {
        tensor::Loader loader(set, lo);
        for (int i = 0; i < real_batches; ++i) real.push_back(loader.next());
      }
      std::vector<tensor::Batch> padded;
      double s_sum = 0, n_sum = 0, fl_coll = 0, fl_pad = 0, windows = 0;
      for (const auto& b : real) {
        padded.push_back(pad_batch(b, S, N));
        s_sum += static_cast<double>(b.input.segments.size(1));
        n_sum += static_cast<double>(b.input.vehicle_code.size(1));
        fl_coll += flop_count(o, b.size(), b.input.vehicle_code.size(1), b.input.segments.size(1)).step;
        fl_pad += flop_count(o, b.size(), N, S).step;
        windows += static_cast<double>(b.size());
      }
      double real_seg = 0, real_veh = 0;
      for (const auto& b : real) {
        real_seg += b.input.segment_mask.sum().item<double>();
        real_veh += b.input.vehicle_mask.sum().item<double>();
      }
      std::printf(
          "%zu batches of %d: batch-max padding to %.0f segments x %.1f vehicles on average (real entries: %.0f"
          " segments, %.1f vehicles a window); fixed padding 384 x 32\n",
          real.size(), batch, s_sum / real.size(), n_sum / real.size(), real_seg / windows, real_veh / windows);
      {
        const EvalCheck a = eval_check(decoder, real.front()), b = eval_check(decoder, padded.front());
        std::printf("  same loss either way (eval mode, first batch): %.6f collated vs %.6f padded (rel. diff %.1e)\n",
                    a.loss, b.loss, std::abs(a.loss - b.loss) / std::abs(a.loss));
      }
      train_step(decoder, *opt, real.front(), weights, nullptr);  // warm-up
      train_step(decoder, *opt, padded.front(), weights, nullptr);
      // Interleaved: batch i as collated, then batch i padded, twice over the batches.
      Phases pc, pp;
      std::vector<double> pair;  // padded step time / collated step time, per batch and round
      for (int round = 0; round < 2; ++round) {
        for (size_t i = 0; i < real.size(); ++i) {
          Phases c1, p1;
          train_step(decoder, *opt, real[i], weights, &c1);
          train_step(decoder, *opt, padded[i], weights, &p1);
          pc.add(c1);
          pp.add(p1);
          pair.push_back(p1.total() / c1.total());
        }
      }
      std::sort(pair.begin(), pair.end());
      const double sps_c = pc.samples / pc.total(), sps_p = pp.samples / pp.total();
      std::printf("batch-max padding (as collated): %.2f samples/s, %.3f s/step, %.1f GFLOP/s\n", sps_c,
                  pc.total() / pc.steps, 2 * fl_coll / pc.total() / 1e9);
      print_phases("  ", pc);
      std::printf("padded to 384 x 32 (baseline):   %.2f samples/s, %.3f s/step, %.1f GFLOP/s\n", sps_p,
                  pp.total() / pp.steps, 2 * fl_pad / pp.total() / 1e9);
      print_phases("  ", pp);
      std::printf(
          "  gain of batch-max padding: %.2fx samples/s (per batch pair: median %.2fx, range %.2f..%.2f;"
          " analytic FLOPs ratio %.2fx); each of the %zu batches stepped collated then padded, twice\n",
          sps_c / sps_p, pair[pair.size() / 2], pair.front(), pair.back(), fl_pad / fl_coll, real.size());
      const double step_bps = pc.steps / pc.total();
      std::fflush(stdout);

      // ---- loader alone ----
      for (int workers : {1, 2}) {
        tensor::LoaderOptions l = lo;
        l.workers = workers;
        auto fresh = make_set();
        const auto t0 = Clock::now();
        tensor::Loader loader(fresh, l);
        int64_t got = 0, wins = 0;
        for (int i = 0; i < loader_batches; ++i) {
          const tensor::Batch b = loader.next();
          ++got;
          wins += b.size();
        }
        const double dt = seconds(t0, Clock::now());
        const tensor::LoaderStats st = loader.stats();
        std::printf(
            "loader alone, %d worker(s), batch %d, first epoch (Psi runs for each window): %.1f batches/s"
            " (%lld batches, %lld windows, %lld skipped) vs the step's %.2f batches/s (batch-max padding, %d"
            " threads) = %.0fx\n",
            workers, batch, got / dt, static_cast<long long>(got), static_cast<long long>(wins),
            static_cast<long long>(st.windows_skipped), step_bps, real_threads, got / dt / step_bps);
        std::fflush(stdout);
      }
      // ---- live: the loader feeding steps, as train() does ----
      {
        tensor::LoaderOptions l = lo;
        l.workers = 2;
        auto fresh = make_set();
        tensor::Loader loader(fresh, l, tensor::LoaderPosition{0, 0});
        (void)loader.next();  // the first batch: start-up, not steady state
        const double wait0 = loader.stats().wait_s;
        Phases pl;
        const auto t0 = Clock::now();
        for (int i = 0; i < real_batches; ++i) {
          const tensor::Batch b = loader.next();
          train_step(decoder, *opt, b, weights, &pl);
        }
        const double dt = seconds(t0, Clock::now());
        const double waited = loader.stats().wait_s - wait0;
        std::printf(
            "live (loader with 2 workers feeding %d steps, %d threads): %.2f samples/s, next() waited %.3f s"
            " of %.2f s (%.1f%%)\n",
            real_batches, real_threads, pl.samples / dt, waited, dt, 100 * waited / dt);
      }
    }
  }
  std::printf("\npeak RSS (getrusage ru_maxrss): this process %.0f MiB", peak_rss_kb() / 1024.0);
  if (python_peer) std::printf(", largest Python peer %.0f MiB", peak_rss_kb(RUSAGE_CHILDREN) / 1024.0);
  std::printf("\n");
  return 0;
}
