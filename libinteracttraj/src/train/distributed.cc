// Data-parallel training on c10d (train/distributed.h). The only file that includes c10d: it is
// compiled with USE_DISTRIBUTED and USE_C10D_GLOO (module.cmake; without them Debian's
// ProcessGroupGloo.hpp is empty), and with USE_C10D_NCCL under ITRAJ_WITH_NCCL.
#include "interacttraj/train/distributed.h"

#include <arpa/inet.h>
#include <netdb.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <torch/csrc/distributed/c10d/ProcessGroupGloo.hpp>
#include <torch/csrc/distributed/c10d/TCPStore.hpp>
#ifdef ITRAJ_WITH_NCCL
#include <torch/csrc/distributed/c10d/ProcessGroupNCCL.hpp>
#endif

#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <map>

namespace itraj::train {

namespace {

double now_s() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

// A whole number from an environment variable; `found` is the raw text for the message.
int parse_int(const char* name, const char* text, const char* expected) {
  const std::string s(text);
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(s.c_str(), &end, 10);
  ITRAJ_CHECK(!s.empty() && end == s.c_str() + s.size() && errno == 0 && v >= INT32_MIN && v <= INT32_MAX,
              "train: environment variable %s: expected %s, found '%s'", name, expected, s.c_str());
  return static_cast<int>(v);
}

bool is_loopback(const std::string& host) { return host == "localhost" || host.rfind("127.", 0) == 0 || host == "::1"; }

// The local address from which this machine reaches the master (the interface the route to
// MASTER_ADDR goes through): a UDP socket "connected" to it sends nothing, and getsockname gives
// the source address the kernel would use. Empty when it cannot be found.
std::string local_address_towards(const std::string& host, int port) {
  addrinfo hints{};
  hints.ai_family = AF_INET;
  hints.ai_socktype = SOCK_DGRAM;
  addrinfo* res = nullptr;
  if (getaddrinfo(host.c_str(), std::to_string(port).c_str(), &hints, &res) != 0 || res == nullptr) return "";
  std::string out;
  const int fd = socket(AF_INET, SOCK_DGRAM, 0);
  if (fd >= 0) {
    if (connect(fd, res->ai_addr, res->ai_addrlen) == 0) {
      sockaddr_in local{};
      socklen_t len = sizeof local;
      char buf[INET_ADDRSTRLEN] = {0};
      if (getsockname(fd, reinterpret_cast<sockaddr*>(&local), &len) == 0 &&
          inet_ntop(AF_INET, &local.sin_addr, buf, sizeof buf) != nullptr) {
        out = buf;
      }
    }
    close(fd);
  }
  freeaddrinfo(res);
  return out;
}

std::string describe(const std::exception& e) {
  std::string s = e.what();
  // c10::Error carries a C++ backtrace after the first line; keep the message.
  if (const auto* c = dynamic_cast<const c10::Error*>(&e)) s = c->what_without_backtrace();
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ' || s.back() == '.')) s.pop_back();
  return s;
}

}  // namespace

// ---- the environment ----------------------------------------------------------------------------

DistEnv read_dist_env(const std::function<const char*(const char*)>& getenv_fn) {
  auto get = [&](const char* name) -> const char* {
    const char* v = getenv_fn ? getenv_fn(name) : std::getenv(name);
    return (v != nullptr && *v != '\0') ? v : nullptr;
  };
  const char* world = get("WORLD_SIZE");
  const char* rank = get("RANK");
  const char* local = get("LOCAL_RANK");
  const char* addr = get("MASTER_ADDR");
  const char* port = get("MASTER_PORT");
  DistEnv env;
  if (world == nullptr) {
    ITRAJ_CHECK(rank == nullptr && local == nullptr,
                "train: environment variable WORLD_SIZE: expected the number of ranks (RANK=%s, LOCAL_RANK=%s are "
                "set), found it unset; a launcher sets all of RANK, WORLD_SIZE, LOCAL_RANK, MASTER_ADDR, MASTER_PORT "
                "(docs/distributed.md)",
                rank ? rank : "(unset)", local ? local : "(unset)");
    return env;
  }
  env.world_size = parse_int("WORLD_SIZE", world, "a whole number >= 1");
  ITRAJ_CHECK(env.world_size >= 1, "train: environment variable WORLD_SIZE: expected a whole number >= 1, found '%s'",
              world);
  if (env.world_size == 1) {
    if (rank != nullptr) {
      ITRAJ_CHECK(parse_int("RANK", rank, "0 (WORLD_SIZE=1)") == 0,
                  "train: environment variable RANK: expected 0 with WORLD_SIZE=1, found '%s'", rank);
    }
    return env;
  }
  ITRAJ_CHECK(rank != nullptr,
              "train: environment variable RANK: expected a whole number in [0, %d] (WORLD_SIZE=%d), found it unset; "
              "start the ranks with scripts/train-distributed.sh or torchrun --no-python, which set it",
              env.world_size - 1, env.world_size);
  const std::string range = format("a whole number in [0, %d] (WORLD_SIZE=%d)", env.world_size - 1, env.world_size);
  env.rank = parse_int("RANK", rank, range.c_str());
  ITRAJ_CHECK(env.rank >= 0 && env.rank < env.world_size, "train: environment variable RANK: expected %s, found '%s'",
              range.c_str(), rank);
  env.local_rank = env.rank;
  if (local != nullptr) {
    env.local_rank = parse_int("LOCAL_RANK", local, range.c_str());
    ITRAJ_CHECK(env.local_rank >= 0 && env.local_rank < env.world_size,
                "train: environment variable LOCAL_RANK: expected %s, found '%s'", range.c_str(), local);
  }
  ITRAJ_CHECK(addr != nullptr,
              "train: environment variable MASTER_ADDR: expected the host of rank 0 (WORLD_SIZE=%d), found it unset",
              env.world_size);
  env.master_addr = addr;
  ITRAJ_CHECK(port != nullptr,
              "train: environment variable MASTER_PORT: expected a TCP port in [1, 65535] (WORLD_SIZE=%d), found it "
              "unset",
              env.world_size);
  env.master_port = parse_int("MASTER_PORT", port, "a TCP port in [1, 65535]");
  ITRAJ_CHECK(env.master_port >= 1 && env.master_port <= 65535,
              "train: environment variable MASTER_PORT: expected a TCP port in [1, 65535], found '%s'", port);
  return env;
}

bool nccl_compiled_in() {
#ifdef ITRAJ_WITH_NCCL
  return true;
#else
  return false;
#endif
}

uint64_t rank_seed(uint64_t seed, int rank) {
  // splitmix64 of (seed, rank): distinct, well-mixed streams per rank.
  uint64_t z = seed + 0x9E3779B97F4A7C15ULL * (static_cast<uint64_t>(rank) + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

// ---- the communicator ----------------------------------------------------------------------------

struct Communicator::Impl {
  c10::intrusive_ptr<c10d::Store> store;
  c10::intrusive_ptr<c10d::ProcessGroup> group;
  std::string where;  // "rank 1 of 2 (MASTER_ADDR:MASTER_PORT)"
};

Communicator::Communicator() = default;

Communicator::Communicator(const DistEnv& env, CommunicatorOptions options)
    : rank_(env.rank), world_size_(env.world_size), timeout_s_(options.timeout_s) {
  if (env.world_size <= 1) return;
  ITRAJ_CHECK(options.timeout_s > 0, "train.dist_timeout_s: expected > 0, found %g", options.timeout_s);
  if (options.backend == DistBackend::kNccl) {
    ITRAJ_CHECK(nccl_compiled_in(),
                "train: train.device is 'cuda' with WORLD_SIZE=%d, which needs ProcessGroupNCCL, but this build has "
                "no NCCL (configure a CUDA LibTorch with -DITRAJ_WITH_NCCL=ON; Debian's libtorch-dev is CPU only: "
                "use train.device=cpu and Gloo)",
                env.world_size);
  }
  std::signal(SIGPIPE, SIG_IGN);
  impl_ = std::make_unique<Impl>();
  impl_->where = format("rank %d of %d (MASTER_ADDR:MASTER_PORT = %s:%d)", env.rank, env.world_size,
                        env.master_addr.c_str(), env.master_port);
  const auto timeout = std::chrono::milliseconds(static_cast<int64_t>(options.timeout_s * 1000.0));
  try {
    c10d::TCPStoreOptions so;
    so.port = static_cast<uint16_t>(env.master_port);
    so.isServer = env.rank == 0;
    so.numWorkers = static_cast<size_t>(env.world_size);
    so.waitWorkers = true;
    so.timeout = timeout;
    impl_->store = c10::make_intrusive<c10d::TCPStore>(env.master_addr, so);
  } catch (const std::exception& e) {
    throw DistributedError(format(
        "train: %s: the rendezvous failed: %s. Every rank must start within train.dist_timeout_s = %g s and reach "
        "rank 0 at MASTER_ADDR:MASTER_PORT (is the port free on rank 0's host, and rank 0 running?)",
        impl_->where.c_str(), describe(e).c_str(), options.timeout_s));
  }
  try {
    if (options.backend == DistBackend::kNccl) {
#ifdef ITRAJ_WITH_NCCL
      // Blocking waits make the NCCL timeout apply to every collective (as Gloo's does).
      setenv("NCCL_BLOCKING_WAIT", "1", 0);
      auto o = c10d::ProcessGroupNCCL::Options::create();
      o->timeout = timeout;
      impl_->group = c10::make_intrusive<c10d::ProcessGroupNCCL>(impl_->store, env.rank, env.world_size, o);
#endif
    } else {
      auto o = c10d::ProcessGroupGloo::Options::create(timeout);
      // The device: GLOO_SOCKET_IFNAME names an interface (as in PyTorch); otherwise the loopback
      // when the master is this machine, else the address this machine reaches the master from.
      if (const char* ifname = std::getenv("GLOO_SOCKET_IFNAME"); ifname != nullptr && *ifname != '\0') {
        o->devices.push_back(c10d::ProcessGroupGloo::createDeviceForInterface(ifname));
      } else if (is_loopback(env.master_addr)) {
        o->devices.push_back(c10d::ProcessGroupGloo::createDeviceForHostname("127.0.0.1"));
      } else {
        const std::string local = local_address_towards(env.master_addr, env.master_port);
        o->devices.push_back(local.empty() ? c10d::ProcessGroupGloo::createDefaultDevice()
                                           : c10d::ProcessGroupGloo::createDeviceForHostname(local));
      }
      o->threads = 2;
      impl_->group = c10::make_intrusive<c10d::ProcessGroupGloo>(impl_->store, env.rank, env.world_size, o);
    }
  } catch (const std::exception& e) {
    throw DistributedError(format("train: %s: joining the process group failed: %s (train.dist_timeout_s = %g s)",
                                  impl_->where.c_str(), describe(e).c_str(), options.timeout_s));
  }
}

Communicator::~Communicator() = default;

namespace {
[[noreturn]] void fail(const std::string& where, const std::string& what, const std::exception& e, double timeout_s) {
  throw DistributedError(
      format("train: %s: lost the process group during %s: %s. Another rank died, or did not answer within "
             "train.dist_timeout_s = %g s; its own output says why",
             where.c_str(), what.c_str(), describe(e).c_str(), timeout_s));
}
}  // namespace

void Communicator::broadcast(std::vector<torch::Tensor>& tensors, int root, const std::string& what) {
  if (!distributed() || tensors.empty()) return;
  const double t0 = now_s();
  try {
    c10d::BroadcastOptions o;
    o.rootRank = root;
    std::vector<c10::intrusive_ptr<c10d::Work>> works;
    for (torch::Tensor& t : tensors) {
      std::vector<at::Tensor> one = {t};
      works.push_back(impl_->group->broadcast(one, o));
    }
    for (auto& w : works) w->wait();
  } catch (const std::exception& e) {
    fail(impl_->where, what, e, timeout_s_);
  }
  collective_s_ += now_s() - t0;
}

void Communicator::allreduce_sum(std::vector<torch::Tensor>& tensors, const std::string& what) {
  if (!distributed() || tensors.empty()) return;
  const double t0 = now_s();
  try {
    std::vector<c10::intrusive_ptr<c10d::Work>> works;
    for (torch::Tensor& t : tensors) {
      std::vector<at::Tensor> one = {t};
      works.push_back(impl_->group->allreduce(one));
    }
    for (auto& w : works) w->wait();
  } catch (const std::exception& e) {
    fail(impl_->where, what, e, timeout_s_);
  }
  collective_s_ += now_s() - t0;
}

void Communicator::barrier(const std::string& what) {
  if (!distributed()) return;
  const double t0 = now_s();
  try {
    impl_->group->barrier()->wait();
  } catch (const std::exception& e) {
    fail(impl_->where, what, e, timeout_s_);
  }
  collective_s_ += now_s() - t0;
}

// ---- gradients, parameters, generators ------------------------------------------------------------

GradientAverager::GradientAverager(std::vector<torch::Tensor> parameters, int64_t bucket_bytes)
    : params_(std::move(parameters)) {
  ITRAJ_CHECK(bucket_bytes > 0, "train.dist_bucket_mb: expected > 0, found %lld bytes",
              static_cast<long long>(bucket_bytes));
  int64_t in_bucket = 0;
  for (size_t k = params_.size(); k-- > 0;) {
    const torch::Tensor& p = params_[k];
    const int64_t b = p.numel() * static_cast<int64_t>(p.element_size());
    bytes_ += b;
    if (buckets_.empty() || (in_bucket > 0 && in_bucket + b > bucket_bytes)) {
      buckets_.emplace_back();
      in_bucket = 0;
    }
    buckets_.back().push_back(k);
    in_bucket += b;
  }
}

void GradientAverager::average(Communicator& comm, const std::string& what) {
  if (!comm.distributed() || params_.empty()) return;
  torch::NoGradGuard no_grad;
  const auto opts = params_.front().options();
  // Which ranks produced a gradient for each parameter, reduced with the buckets.
  torch::Tensor present = torch::zeros({static_cast<int64_t>(params_.size())}, torch::kFloat32);
  for (size_t k = 0; k < params_.size(); ++k) {
    if (params_[k].grad().defined()) present[static_cast<int64_t>(k)] = 1.0f;
  }
  std::vector<torch::Tensor> flat;
  flat.reserve(buckets_.size() + 1);
  for (const auto& bucket : buckets_) {
    std::vector<torch::Tensor> parts;
    for (size_t k : bucket) {
      const torch::Tensor& g = params_[k].grad();
      parts.push_back(g.defined() ? g.reshape(-1) : torch::zeros({params_[k].numel()}, opts));
    }
    flat.push_back(torch::cat(parts));
  }
  flat.push_back(present.to(opts.device()));
  comm.allreduce_sum(flat, what);
  const torch::Tensor ranks_with_grad = flat.back().cpu();
  const double inv = 1.0 / comm.world_size();
  for (size_t b = 0; b < buckets_.size(); ++b) {
    flat[b].mul_(inv);
    int64_t offset = 0;
    for (size_t k : buckets_[b]) {
      torch::Tensor& p = params_[k];
      const int64_t n = p.numel();
      if (ranks_with_grad[static_cast<int64_t>(k)].item<float>() > 0) {
        const torch::Tensor src = flat[b].narrow(0, offset, n).view_as(p);
        if (p.grad().defined()) {
          p.mutable_grad().copy_(src);
        } else {
          p.mutable_grad() = src.clone();
        }
      }
      offset += n;
    }
  }
}

void broadcast_module(torch::nn::Module& module, Communicator& comm) {
  if (!comm.distributed()) return;
  torch::NoGradGuard no_grad;
  std::vector<torch::Tensor> tensors;
  for (const torch::Tensor& p : module.parameters()) tensors.push_back(p);
  for (const torch::Tensor& b : module.buffers()) tensors.push_back(b);
  // Pack by dtype into one flat tensor each: few collectives however many parameters.
  std::map<c10::ScalarType, std::vector<size_t>> by_type;
  for (size_t i = 0; i < tensors.size(); ++i) by_type[tensors[i].scalar_type()].push_back(i);
  std::vector<torch::Tensor> flat;
  std::vector<std::vector<size_t>> members;
  for (const auto& [type, idx] : by_type) {
    std::vector<torch::Tensor> parts;
    for (size_t i : idx) parts.push_back(tensors[i].detach().reshape(-1));
    flat.push_back(torch::cat(parts));
    members.push_back(idx);
  }
  comm.broadcast(flat, /*root=*/0, "the broadcast of rank 0's parameters and buffers");
  for (size_t f = 0; f < flat.size(); ++f) {
    int64_t offset = 0;
    for (size_t i : members[f]) {
      torch::Tensor t = tensors[i];
      const int64_t n = t.numel();
      t.detach().copy_(flat[f].narrow(0, offset, n).view_as(t));
      offset += n;
    }
  }
}

int64_t count_replica_mismatches(torch::nn::Module& module, Communicator& comm) {
  if (!comm.distributed()) return 0;
  torch::NoGradGuard no_grad;
  std::map<c10::ScalarType, std::vector<torch::Tensor>> by_type;
  for (const torch::Tensor& p : module.parameters()) by_type[p.scalar_type()].push_back(p.detach().reshape(-1));
  for (const torch::Tensor& b : module.buffers()) by_type[b.scalar_type()].push_back(b.detach().reshape(-1));
  std::vector<torch::Tensor> mine, theirs;
  for (auto& [type, parts] : by_type) {
    mine.push_back(torch::cat(parts));
    theirs.push_back(mine.back().clone());
  }
  comm.broadcast(theirs, /*root=*/0, "the comparison of the ranks' parameters with rank 0's");
  bool same = true;
  for (size_t i = 0; i < mine.size(); ++i) same = same && torch::equal(mine[i], theirs[i]);
  std::vector<torch::Tensor> count = {torch::tensor({same ? 0.0 : 1.0}, torch::kFloat64)};
  comm.allreduce_sum(count, "the comparison of the ranks' parameters with rank 0's");
  return static_cast<int64_t>(std::llround(count[0].item<double>()));
}

std::vector<torch::Tensor> gather_generator_states(Communicator& comm) {
  const torch::Tensor mine = at::detail::getDefaultCPUGenerator().get_state();
  if (!comm.distributed()) return {mine};
  const int64_t n = mine.numel();
  // An all-gather as a sum: every rank fills its own row of zeros (bytes are exact in float64).
  torch::Tensor all = torch::zeros({comm.world_size(), n}, torch::kFloat64);
  all[comm.rank()].copy_(mine.to(torch::kFloat64));
  std::vector<torch::Tensor> v = {all};
  comm.allreduce_sum(v, "the gathering of the ranks' generator states for a checkpoint");
  std::vector<torch::Tensor> out;
  for (int r = 0; r < comm.world_size(); ++r) out.push_back(v[0][r].to(torch::kUInt8).contiguous());
  return out;
}

}  // namespace itraj::train
