// Checkpoints (train/checkpoint.h).
#include "interacttraj/train/checkpoint.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "interacttraj/codes/options_io.h"
#include "interacttraj/core/error.h"
#include "interacttraj/core/version.h"

namespace itraj::train {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string ckpt_name(int64_t step) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "ckpt-%08lld", static_cast<long long>(step));
  return buf;
}

void write_text(const fs::path& p, const std::string& text) {
  std::ofstream f(p, std::ios::binary);
  ITRAJ_CHECK(f.good(), "checkpoint: cannot write %s", p.c_str());
  f << text;
  f.close();
  ITRAJ_CHECK(f.good(), "checkpoint: writing %s failed (disk full?)", p.c_str());
}

std::string read_text(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  ITRAJ_CHECK(f.good(), "checkpoint: cannot read %s (missing file)", p.c_str());
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

json options_json(const model::DecoderOptions& o) {
  return json{{"variant", model::to_string(o.variant)},
              {"d_model", o.d_model},
              {"map_dim", o.map_dim},
              {"mcg_layers", o.mcg_layers},
              {"num_layers", o.num_layers},
              {"num_heads", o.num_heads},
              {"fusion_heads", o.fusion_heads},
              {"ffn_dim", o.ffn_dim},
              {"dropout", o.dropout},
              {"pe_dim", o.pe_dim},
              {"head_hidden", o.head_hidden},
              {"gmm_components", o.gmm_components},
              {"lctgen_modes", o.lctgen_modes},
              {"slot_query", o.slot_query},
              {"max_vehicles", o.max_vehicles},
              {"future_steps", o.future_steps}};
}

template <typename T>
T field(const json& j, const char* key, const std::string& where) {
  ITRAJ_CHECK(j.contains(key), "%s: field '%s' is missing", where.c_str(), key);
  try {
    return j.at(key).get<T>();
  } catch (const std::exception& e) {
    ITRAJ_FAIL("%s: field '%s' has the wrong type (%s)", where.c_str(), key, e.what());
  }
}

model::DecoderOptions options_from_json(const json& j, const std::string& where) {
  ITRAJ_CHECK(j.is_object(), "%s: field 'model' must be an object", where.c_str());
  model::DecoderOptions o;
  o.variant = model::parse_variant(field<std::string>(j, "variant", where));
  o.d_model = field<int64_t>(j, "d_model", where);
  o.map_dim = field<int64_t>(j, "map_dim", where);
  o.mcg_layers = field<int64_t>(j, "mcg_layers", where);
  o.num_layers = field<int64_t>(j, "num_layers", where);
  o.num_heads = field<int64_t>(j, "num_heads", where);
  o.fusion_heads = field<int64_t>(j, "fusion_heads", where);
  o.ffn_dim = field<int64_t>(j, "ffn_dim", where);
  o.dropout = field<double>(j, "dropout", where);
  o.pe_dim = field<int64_t>(j, "pe_dim", where);
  o.head_hidden = field<int64_t>(j, "head_hidden", where);
  o.gmm_components = field<int64_t>(j, "gmm_components", where);
  o.lctgen_modes = field<int64_t>(j, "lctgen_modes", where);
  o.slot_query = field<bool>(j, "slot_query", where);
  o.max_vehicles = field<int64_t>(j, "max_vehicles", where);
  o.future_steps = field<int64_t>(j, "future_steps", where);
  try {
    o.validate();
  } catch (const Error& e) {
    ITRAJ_FAIL("%s: %s", where.c_str(), e.what());
  }
  return o;
}

}  // namespace

std::string write_checkpoint(const std::string& run_dir, torch::nn::Module& decoder, torch::optim::Optimizer* optimizer,
                             const config::TrainConfig& config, const CheckpointMeta& meta,
                             const std::vector<torch::Tensor>& other_rank_rng) {
  const fs::path run(run_dir);
  fs::create_directories(run);
  const std::string name = ckpt_name(meta.step);
  const fs::path tmp = run / ("." + name + ".tmp");
  const fs::path dst = run / name;
  std::error_code ec;
  fs::remove_all(tmp, ec);
  fs::create_directories(tmp);
  {
    torch::serialize::OutputArchive a;
    decoder.save(a);
    a.save_to((tmp / "model.pt").string());
  }
  if (optimizer != nullptr) {
    torch::serialize::OutputArchive a;
    optimizer->save(a);
    a.save_to((tmp / "optim.pt").string());
  }
  {
    torch::serialize::OutputArchive a;
    a.write("cpu_generator_state", at::detail::getDefaultCPUGenerator().get_state());
    for (size_t r = 0; r < other_rank_rng.size(); ++r) {
      a.write("cpu_generator_state_rank" + std::to_string(r + 1), other_rank_rng[r]);
    }
    a.save_to((tmp / "rng.pt").string());
  }
  write_text(tmp / "config.yaml", config::to_yaml(config));
  json extra = json::parse(meta.extra_json.empty() ? "{}" : meta.extra_json, nullptr, false);
  if (extra.is_discarded()) extra = json::object();
  json metrics = json::object();
  for (const auto& [k, v] : meta.metrics) metrics[k] = v;
  const json state = {{"format", kCheckpointFormat},
                      {"step", meta.step},
                      {"loader_epoch", meta.loader.epoch},
                      {"loader_batch", meta.loader.batch},
                      {"best_made_m", std::isfinite(meta.best_made_m) ? json(meta.best_made_m) : json(nullptr)},
                      {"best_step", meta.best_step},
                      {"metrics", metrics},
                      {"model", options_json(meta.model)},
                      {"num_steps", meta.num_steps},
                      {"version", meta.version.empty() ? std::string(kVersion) : meta.version},
                      {"extra", extra}};
  write_text(tmp / "state.json", state.dump(2) + "\n");
  fs::remove_all(dst, ec);
  fs::rename(tmp, dst);
  return dst.string();
}

std::vector<std::string> list_checkpoints(const std::string& run_dir) {
  std::vector<std::string> out;
  if (!fs::is_directory(run_dir)) return out;
  for (const auto& e : fs::directory_iterator(run_dir)) {
    const std::string n = e.path().filename().string();
    if (e.is_directory() && n.rfind("ckpt-", 0) == 0 && fs::exists(e.path() / "state.json"))
      out.push_back(e.path().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::string latest_checkpoint(const std::string& run_dir) {
  const auto all = list_checkpoints(run_dir);
  return all.empty() ? std::string() : all.back();
}

CheckpointMeta read_checkpoint_meta(const std::string& ckpt_dir, config::TrainConfig* config) {
  const fs::path dir(ckpt_dir);
  const std::string where = (dir / "state.json").string();
  const json j = json::parse(read_text(dir / "state.json"), nullptr, false);
  ITRAJ_CHECK(!j.is_discarded() && j.is_object(), "%s: not a JSON object (corrupt checkpoint)", where.c_str());
  const std::string format = field<std::string>(j, "format", where);
  ITRAJ_CHECK(format == kCheckpointFormat, "%s: format '%s', expected '%s'", where.c_str(), format.c_str(),
              kCheckpointFormat);
  CheckpointMeta m;
  m.step = field<int64_t>(j, "step", where);
  m.loader.epoch = field<int64_t>(j, "loader_epoch", where);
  m.loader.batch = field<int64_t>(j, "loader_batch", where);
  if (j.contains("best_made_m") && j["best_made_m"].is_number()) m.best_made_m = j["best_made_m"].get<double>();
  m.best_step = field<int64_t>(j, "best_step", where);
  if (j.contains("metrics") && j["metrics"].is_object()) {
    for (const auto& [k, v] : j["metrics"].items()) {
      if (v.is_number()) m.metrics[k] = v.get<double>();
    }
  }
  ITRAJ_CHECK(j.contains("model"), "%s: field 'model' is missing", where.c_str());
  m.model = options_from_json(j["model"], where + " model");
  m.num_steps = field<int>(j, "num_steps", where);
  m.version = field<std::string>(j, "version", where);
  if (j.contains("extra")) m.extra_json = j["extra"].dump();
  if (config != nullptr) {
    const fs::path cfg = dir / "config.yaml";
    *config = config::parse_train_config(read_text(cfg), cfg.string());
  }
  return m;
}

void load_checkpoint_state(const std::string& ckpt_dir, torch::nn::Module& decoder, torch::optim::Optimizer* optimizer,
                           bool restore_rng, int rank) {
  const fs::path dir(ckpt_dir);
  auto load_archive = [&](const fs::path& p, torch::serialize::InputArchive* a) {
    ITRAJ_CHECK(fs::exists(p), "checkpoint %s: %s is missing", ckpt_dir.c_str(), p.filename().c_str());
    try {
      a->load_from(p.string());
    } catch (const c10::Error& e) {
      ITRAJ_FAIL("checkpoint %s: %s is not a readable torch archive (%s)", ckpt_dir.c_str(), p.filename().c_str(),
                 e.what_without_backtrace());
    }
  };
  try {
    torch::serialize::InputArchive a;
    load_archive(dir / "model.pt", &a);
    decoder.load(a);
    if (optimizer != nullptr) {
      torch::serialize::InputArchive o;
      load_archive(dir / "optim.pt", &o);
      optimizer->load(o);
    }
    if (restore_rng) {
      torch::serialize::InputArchive r;
      load_archive(dir / "rng.pt", &r);
      torch::Tensor state;
      const std::string key =
          rank == 0 ? std::string("cpu_generator_state") : "cpu_generator_state_rank" + std::to_string(rank);
      ITRAJ_CHECK(r.try_read(key, state),
                  "checkpoint %s: rng.pt holds no generator state for rank %d (key '%s'): it was written by a run "
                  "with fewer ranks; resume with the world size it was trained with",
                  ckpt_dir.c_str(), rank, key.c_str());
      at::Generator gen = at::detail::getDefaultCPUGenerator();
      gen.set_state(state);
    }
  } catch (const c10::Error& e) {
    ITRAJ_FAIL("checkpoint %s: its tensors do not fit this model (%s)", ckpt_dir.c_str(), e.what_without_backtrace());
  }
}

std::string resolve_checkpoint(const std::string& path) {
  const fs::path p(path);
  ITRAJ_CHECK(fs::exists(p), "checkpoint: %s does not exist", path.c_str());
  if (fs::exists(p / "state.json")) return p.string();
  if (fs::exists(p / "best")) {
    const fs::path best = p / read_text(p / "best").substr(0, read_text(p / "best").find('\n'));
    if (fs::exists(best / "state.json")) return best.string();
  }
  const std::string latest = latest_checkpoint(path);
  ITRAJ_CHECK(!latest.empty(), "checkpoint: %s holds no checkpoint (no state.json, no ckpt-* directory)", path.c_str());
  return latest;
}

model::Decoder load_decoder(const std::string& path, config::TrainConfig* config, CheckpointMeta* meta_out,
                            const codes::CodeOptions* expected_codes) {
  const std::string dir = resolve_checkpoint(path);
  config::TrainConfig cfg;
  CheckpointMeta meta = read_checkpoint_meta(dir, &cfg);
  if (expected_codes != nullptr) {
    for (const std::string& name : codes::code_option_names()) {
      const std::string want = codes::code_option_value(*expected_codes, name);
      const std::string have = codes::code_option_value(cfg.codes, name);
      ITRAJ_CHECK(want == have,
                  "checkpoint %s was trained with another code book: codes.%s is %s there and %s here (use the "
                  "codes options of the checkpoint, or a checkpoint trained with these)",
                  dir.c_str(), name.c_str(), have.c_str(), want.c_str());
    }
  }
  model::Decoder decoder(meta.model);
  load_checkpoint_state(dir, *decoder, nullptr, false);
  decoder->eval();
  if (config != nullptr) *config = cfg;
  if (meta_out != nullptr) *meta_out = meta;
  return decoder;
}

void prune_checkpoints(const std::string& run_dir, int keep) {
  std::string best;
  const fs::path best_file = fs::path(run_dir) / "best";
  if (fs::exists(best_file)) {
    best = read_text(best_file);
    best = best.substr(0, best.find('\n'));
  }
  auto all = list_checkpoints(run_dir);
  const int n = static_cast<int>(all.size());
  for (int i = 0; i < n - keep; ++i) {
    if (fs::path(all[i]).filename().string() == best) continue;
    std::error_code ec;
    fs::remove_all(all[i], ec);
  }
}

}  // namespace itraj::train
