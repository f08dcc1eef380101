// The training configuration: one YAML file (configs/*.yaml) with five sections, data, codes,
// model, loss and train, read into plain structs. Torch-free; yaml-cpp stays private to this
// module. docs/config.md lists every key, its type, its default and its range.
//
// Errors (itraj::Error) name the file, the line (1-based, as yaml-cpp reports it), the key path
// ("train.lr") and what was expected and found: an unknown key (with the known keys of that
// section), a value of the wrong type, a value out of range, a missing required key, a YAML
// syntax error, a data path that matches nothing.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "interacttraj/codes/code_book.h"

namespace itraj::config {

/// data: where the windows come from and how a window becomes tensors.
struct DataConfig {
  /// Each split: directories (every *.h5 directly inside), shard files or globs ("data/*/train").
  /// Relative paths are relative to the current directory. Empty = split not used.
  std::vector<std::string> train, val, test;
  int max_segments = 384;         ///< cap on lane segments per window (nearest first); > 0
  double segment_length_m = 5.0;  ///< lane centrelines are cut into pieces of this length; > 0
  double range_m = 50.0;          ///< segments with both ends inside |x|,|y| < range are kept; > 0
  int workers = 2;                ///< loader threads that build samples; >= 1
  int prefetch_batches = 4;       ///< batches built ahead; >= 1
  int val_windows = 256;          ///< fixed validation windows used for mADE/mFDE; >= 0
};

/// model: the decoder (docs/model.md).
struct ModelConfig {
  std::string variant = "full";  ///< "full" | "no_interaction" | "lctgen_like"
  int d_model = 256;             ///< D_V = D_I; > 0, divisible by num_heads and fusion_heads
  int map_dim = 128;             ///< MCG lane feature width; memory width = 2 * map_dim = d_model
  int mcg_layers = 5;            ///< >= 1
  int num_layers = 2;            ///< transformer decoder layers per branch; >= 1
  int num_heads = 4;             ///< >= 1
  int fusion_heads = 8;          ///< step-2 cross-attention heads; >= 1
  int ffn_dim = 1024;            ///< > 0
  double dropout = 0.1;          ///< [0, 1)
  int pe_dim = 32;               ///< sinusoidal features per code field; even, > 0
  int head_hidden = 512;         ///< hidden width of the output MLPs; > 0
  int gmm_components = 5;        ///< mixture components of position, box and heading; >= 1
  int lctgen_modes = 6;          ///< modes of the lctgen_like trajectory head; >= 1
  bool slot_query = true;        ///< a learned embedding per code row added to the vehicle query
};

/// loss: the weight of every term (>= 0 each; docs/model.md defines the terms).
struct LossConfig {
  double start_segment = 1.0;        ///< cross-entropy of the start segment
  double position = 1.0;             ///< NLL of the position in the segment (2-D mixture)
  double heading = 1.0;              ///< NLL of the heading relative to the segment (1-D mixture)
  double box = 1.0;                  ///< NLL of (length, width) (2-D mixture)
  double speed = 1.0;                ///< MSE of the speed
  double velocity_heading = 1.0;     ///< L1 of the velocity direction relative to the heading
  double trajectory = 1.0;           ///< MSE of the agent-local positions
  double trajectory_heading = 1.0;   ///< L1 of the agent-local headings
  double trajectory_velocity = 0.1;  ///< MSE of the agent-local velocities
  double relative_distance = 1.0;    ///< MSE of final positions relative to the ego's (paper Eq. 9)
  double mode_classification = 0.1;  ///< lctgen_like only: CE of the winning mode
};

/// train: the optimisation.
struct TrainingConfig {
  int batch_size = 16;                     ///< windows per step; >= 1
  std::string batch_size_is = "per_rank";  ///< "per_rank" | "global" (distributed training)
  double lr = 3e-4;                        ///< peak learning rate; > 0
  double weight_decay = 1e-4;              ///< AdamW; >= 0
  double beta1 = 0.9, beta2 = 0.999;       ///< AdamW; in [0, 1)
  double eps = 1e-8;                       ///< AdamW; > 0
  int warmup_steps = 500;                  ///< linear warm-up from 0; >= 0
  int max_steps = 20000;                   ///< >= 1; cosine decay to min_lr_ratio * lr at max_steps
  double min_lr_ratio = 0.01;              ///< [0, 1]
  double grad_clip = 1.0;                  ///< max global gradient norm; 0 = off; >= 0
  uint64_t seed = 0;
  int threads = 2;                     ///< intra-op threads (at::set_num_threads); >= 1
  int log_every = 10;                  ///< CSV row every N steps; >= 1
  int val_every = 1000;                ///< validation every N steps; >= 1
  int checkpoint_every = 1000;         ///< >= 1
  int keep_checkpoints = 3;            ///< last K kept (the best is kept besides); >= 1
  std::string device = "cpu";          ///< "cpu" | "cuda"
  std::string on_bad_shard = "error";  ///< "error" | "skip"
  double dist_timeout_s = 60.0;        ///< distributed: give up on a missing rank after this; > 0
  double dist_bucket_mb = 25.0;        ///< distributed: gradient all-reduce bucket size (MiB, as DDP); > 0
};

struct TrainConfig {
  std::string source_path;  ///< the file it was read from ("" when built in code)
  DataConfig data;
  codes::CodeOptions codes;  ///< the code book (codes section: any CodeOptions field)
  ModelConfig model;
  LossConfig loss;
  TrainingConfig train;
};

/// The config file named on the command line: a path that exists is used as is; a bare name
/// without '/' ("womd", "womd.yaml") is looked up as configs/<name>[.yaml] under the current
/// directory and then under the source tree's configs/ (compiled in). Throws naming every place
/// tried.
[[nodiscard]] std::string resolve_config_path(const std::string& name_or_path);

/// Reads and validates a config file. `overrides` are "section.key=value" strings applied after
/// the file (as from `--set train.lr=1e-4`; a value is parsed as YAML, so lists work:
/// "data.train=[a, b]"); a bad override names itself. Data paths are not checked here.
[[nodiscard]] TrainConfig load_train_config(const std::string& path, const std::vector<std::string>& overrides = {});

/// Parses YAML text (for tests and checkpoints); `where` names it in errors.
[[nodiscard]] TrainConfig parse_train_config(const std::string& yaml_text, const std::string& where,
                                             const std::vector<std::string>& overrides = {});

/// Every field of the config as YAML (all five sections, every key, defaults included), so that
/// parse_train_config(to_yaml(c)) == c field for field.
[[nodiscard]] std::string to_yaml(const TrainConfig& config);

/// Throws naming the key on any value out of range (parse/load call it).
void validate(const TrainConfig& config, const std::string& where);

/// Expands one split's entries into shard files (sorted, deduplicated). An entry that matches
/// no shard is an error naming the config file, the key (`data.<split>`) and the entry.
[[nodiscard]] std::vector<std::string> expand_shards(const std::vector<std::string>& entries, const std::string& split,
                                                     const std::string& where);

/// Field-for-field equality of the five sections (doubles with ==); source_path is not compared
/// (it says where a config came from, not what it is).
bool operator==(const TrainConfig& a, const TrainConfig& b);
inline bool operator!=(const TrainConfig& a, const TrainConfig& b) { return !(a == b); }

/// The sections, in file order: data, codes, model, loss, train.
[[nodiscard]] std::vector<std::string> config_sections();
/// The keys of one section, in file order (codes: codes::code_option_names()). Throws on an
/// unknown section, listing the sections.
[[nodiscard]] std::vector<std::string> config_keys(const std::string& section);

}  // namespace itraj::config
