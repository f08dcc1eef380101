// libFuzzer target for the checkpoint loader (train/checkpoint.h): the fuzz input is a
// checkpoint's state.json (the JSON meta: step, loader position, metrics, the decoder's options),
// beside the shipped model's config.yaml and real weights (model.pt, linked from
// $ITRAJ_FUZZ_MODEL_DIR, default data/models/default) in a temporary checkpoint directory (on
// /dev/shm when it exists; one per process). The first input byte picks how far it goes:
//   byte % 2 == 0: read_checkpoint_meta only (state.json and config.yaml);
//   byte % 2 == 1: load_decoder as well: the decoder is built from the options state.json gives
//                  and the real weights are loaded into it, so options that do not fit the
//                  weights must be refused with itraj::Error. Options whose model would exceed
//                  about 16 M parameters are not built (a checkpoint may describe a big model:
//                  the memory it asks for is not a bug), see kMaxWidth below.
// The weights themselves are not fuzzed: their reader is LibTorch's zip/pickle code, whose bugs
// this project cannot fix (docs/fuzzing.md).
// itraj::Error is the documented answer to bad input and is swallowed; anything else (a crash,
// an ASan report, another exception such as nlohmann::json's or c10::Error, a broken invariant)
// is a finding. The invariants: the meta that read_checkpoint_meta returns carries options that
// pass DecoderOptions::validate; a loaded decoder has the options of that meta.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>

#include "interacttraj/core/error.h"
#include "interacttraj/train/checkpoint.h"

namespace {

namespace fs = std::filesystem;

[[noreturn]] void finding(const char* what, const std::string& detail) {
  std::fprintf(stderr, "checkpoint_fuzz: %s: %s\n", what, detail.c_str());
  std::abort();
}

const fs::path& checkpoint_dir() {
  static const fs::path dir = [] {
    const char* model = std::getenv("ITRAJ_FUZZ_MODEL_DIR");
    const fs::path src = model != nullptr ? fs::path(model) : fs::path(ITRAJ_FUZZ_MODEL_DIR);
    const char* tmp = std::getenv("TMPDIR");
    const fs::path base = access("/dev/shm", W_OK) == 0 ? "/dev/shm" : (tmp != nullptr ? tmp : "/tmp");
    const fs::path d = base / ("checkpoint_fuzz-" + std::to_string(getpid()));
    fs::create_directories(d);
    std::error_code ec;
    fs::remove(d / "model.pt", ec);
    fs::create_symlink(fs::absolute(src / "model.pt"), d / "model.pt");
    fs::copy_file(src / "config.yaml", d / "config.yaml", fs::copy_options::overwrite_existing);
    if (!fs::exists(d / "model.pt")) finding("no model.pt in", src.string());
    return d;
  }();
  return dir;
}

// Widths and counts above which the target does not build the decoder (see the header).
constexpr int64_t kMaxWidth = 1024;
bool small_enough(const itraj::model::DecoderOptions& o) {
  for (int64_t v : {o.d_model, o.map_dim, o.ffn_dim, o.head_hidden, o.pe_dim, o.max_vehicles, o.future_steps}) {
    if (v > kMaxWidth) return false;
  }
  return o.mcg_layers <= 8 && o.num_layers <= 8 && o.gmm_components <= 32 && o.lctgen_modes <= 32;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const fs::path& dir = checkpoint_dir();
  {
    std::ofstream f(dir / "state.json", std::ios::binary | std::ios::trunc);
    f.write(reinterpret_cast<const char*>(data + 1), static_cast<std::streamsize>(size - 1));
    if (!f) finding("cannot write", (dir / "state.json").string());
  }
  itraj::train::CheckpointMeta meta;
  try {
    itraj::config::TrainConfig cfg;
    meta = itraj::train::read_checkpoint_meta(dir.string(), &cfg);
  } catch (const itraj::Error&) {
    return 0;
  }
  try {
    meta.model.validate();
  } catch (const itraj::Error& e) {
    finding("read_checkpoint_meta returned options that validate rejects", e.what());
  }
  if (data[0] % 2 == 0 || !small_enough(meta.model)) return 0;
  try {
    itraj::train::CheckpointMeta loaded;
    const itraj::model::Decoder d = itraj::train::load_decoder(dir.string(), nullptr, &loaded);
    if (loaded.model.d_model != meta.model.d_model || loaded.model.future_steps != meta.model.future_steps) {
      finding("load_decoder's meta differs from read_checkpoint_meta's", std::to_string(loaded.model.d_model));
    }
  } catch (const itraj::Error&) {
  }
  return 0;
}
