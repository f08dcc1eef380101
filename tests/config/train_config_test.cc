// The training config: the shipped configs, the YAML round trip, every error's message, --set
// overrides, data entries and their expansion into shards, and finding a config by name.
#include "interacttraj/config/train_config.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <regex>
#include <sstream>
#include <utility>

#include "interacttraj/codes/options_io.h"
#include "interacttraj/core/error.h"
#include "test_util/paths.h"

namespace itraj::config {
namespace {

namespace fs = std::filesystem;

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

std::string parse_error(const std::string& text, const std::vector<std::string>& overrides = {}) {
  return error_of([&] { (void)parse_train_config(text, "my.yaml", overrides); });
}

#define EXPECT_HAS(haystack, needle) EXPECT_NE((haystack).find(needle), std::string::npos) << (haystack)

std::vector<std::string> shipped_configs() {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(test::source_dir() + "/configs")) {
    if (e.path().extension() == ".yaml") out.push_back(e.path().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

// The number of fields of an aggregate (see tests/codes/options_io_test.cc).
struct AnyField {
  template <class T>
  operator T() const;
};
template <class T, class... A>
constexpr auto braces_ok(int) -> decltype(T{std::declval<A>()...}, true) {
  return true;
}
template <class T, class... A>
constexpr bool braces_ok(...) {
  return false;
}
template <class T, class... A>
constexpr size_t field_count() {
  if constexpr (braces_ok<T, A..., AnyField>(0)) {
    return field_count<T, A..., AnyField>();
  } else {
    return sizeof...(A);
  }
}

void touch(const std::string& path) { std::ofstream(path) << "x"; }

}  // namespace

// ---- The shipped configs ----------------------------------------------------------------------

TEST(TrainConfig, EveryShippedConfigParsesAndValidates) {
  const auto files = shipped_configs();
  ASSERT_GE(files.size(), 4u);
  for (const std::string& f : files) {
    SCOPED_TRACE(f);
    const TrainConfig c = load_train_config(f);
    EXPECT_EQ(c.source_path, f);
    EXPECT_FALSE(c.data.train.empty());
    EXPECT_FALSE(c.data.val.empty());
    EXPECT_FALSE(c.data.test.empty());
    validate(c, f);
    EXPECT_EQ(parse_train_config(to_yaml(c), "round trip"), c);
  }
}

TEST(TrainConfig, ShippedConfigsCommentEveryLine) {
  // Every value line says what it is; section headers ("data:") and blank lines are exempt.
  for (const std::string& f : shipped_configs()) {
    std::ifstream in(f);
    std::string line;
    int n = 0;
    while (std::getline(in, line)) {
      ++n;
      if (line.find_first_not_of(' ') == std::string::npos) continue;
      if (std::regex_match(line, std::regex("[a-z_]+:\\s*"))) continue;
      EXPECT_NE(line.find('#'), std::string::npos) << f << ":" << n << ": " << line;
    }
  }
}

TEST(TrainConfig, ShippedConfigsHoldTheirRecipes) {
  const TrainConfig womd = load_train_config(resolve_config_path("womd"));
  EXPECT_EQ(womd.model.d_model, 256);
  EXPECT_EQ(womd.model.num_layers, 2);
  EXPECT_EQ(womd.model.num_heads, 4);
  EXPECT_EQ(womd.model.fusion_heads, 8);
  EXPECT_EQ(womd.model.mcg_layers, 5);
  EXPECT_EQ(womd.model.head_hidden, 512);
  EXPECT_EQ(womd.model.gmm_components, 5);
  EXPECT_EQ(womd.train.lr, 3e-4);
  EXPECT_EQ(womd.train.batch_size, 16);
  EXPECT_EQ(womd.data.train, std::vector<std::string>{"data/womd/train"});
  EXPECT_EQ(womd.data.test, std::vector<std::string>{"data/womd/test"});
  EXPECT_TRUE(codes::same_code_options(womd.codes, codes::CodeOptions{}));

  const TrainConfig nuplan = load_train_config(resolve_config_path("nuplan"));
  EXPECT_EQ(nuplan.model.d_model, womd.model.d_model);
  EXPECT_EQ(nuplan.data.val, std::vector<std::string>{"data/nuplan/val"});
  TrainConfig same = nuplan;
  same.data = womd.data;
  EXPECT_EQ(same, womd) << "nuplan.yaml and womd.yaml differ in more than their data";

  const TrainConfig sumo = load_train_config(resolve_config_path("sumo"));
  EXPECT_EQ(sumo.model.d_model, 128);
  EXPECT_EQ(sumo.model.map_dim, 64);
  EXPECT_EQ(sumo.model.num_layers, 1);
  EXPECT_EQ(sumo.model.num_heads, 4);
  EXPECT_EQ(sumo.model.fusion_heads, 4);
  EXPECT_EQ(sumo.model.ffn_dim, 256);
  EXPECT_EQ(sumo.model.head_hidden, 256);
  EXPECT_EQ(sumo.model.pe_dim, 16);
  EXPECT_EQ(sumo.train.batch_size, 32);
  EXPECT_EQ(sumo.train.max_steps, 1000);
  EXPECT_EQ(sumo.train.warmup_steps, 100);
  EXPECT_EQ(sumo.train.lr, 1e-3);
  EXPECT_EQ(sumo.train.val_every, 250);
  EXPECT_EQ(sumo.train.checkpoint_every, 250);
  EXPECT_EQ(sumo.train.threads, 2);
  EXPECT_EQ(sumo.data.val_windows, 256);
  EXPECT_EQ(sumo.data.max_segments, 256);
  EXPECT_EQ(sumo.data.workers, 2);
  EXPECT_EQ(sumo.data.train, std::vector<std::string>{"data/sumo/train"});

  const TrainConfig ci = load_train_config(resolve_config_path("ci"));
  EXPECT_EQ(ci.model.d_model, 32);
  EXPECT_EQ(ci.model.map_dim, 16);
  EXPECT_EQ(ci.model.num_heads, 2);
  EXPECT_EQ(ci.model.gmm_components, 2);
  EXPECT_EQ(ci.model.mcg_layers, 2);
  EXPECT_EQ(ci.train.batch_size, 8);
  EXPECT_EQ(ci.train.max_steps, 200);
  EXPECT_EQ(ci.data.val_windows, 16);
  EXPECT_EQ(ci.train.threads, 1);
  EXPECT_EQ(ci.data.workers, 1);
  EXPECT_EQ(ci.data.train, std::vector<std::string>{"data/sumo-small/train"});
}

// ---- Round trip -----------------------------------------------------------------------------

TEST(TrainConfig, KeyTablesCoverEveryField) {
  EXPECT_EQ(config_sections(), (std::vector<std::string>{"data", "codes", "model", "loss", "train"}));
  EXPECT_EQ(config_keys("data").size(), field_count<DataConfig>());
  EXPECT_EQ(config_keys("codes").size(), field_count<codes::CodeOptions>());
  EXPECT_EQ(config_keys("model").size(), field_count<ModelConfig>());
  EXPECT_EQ(config_keys("loss").size(), field_count<LossConfig>());
  EXPECT_EQ(config_keys("train").size(), field_count<TrainingConfig>());
  EXPECT_HAS(error_of([] { (void)config_keys("trian"); }), "unknown section 'trian'");
}

TEST(TrainConfig, ToYamlWritesEveryKeyAndReadsBackEqual) {
  const TrainConfig d;
  const std::string y = to_yaml(d);
  for (const std::string& s : config_sections()) {
    EXPECT_HAS(y, "\n" + s + ":\n");
    for (const std::string& k : config_keys(s)) EXPECT_HAS(y, "\n  " + k + ": ");
  }
  EXPECT_EQ(parse_train_config(y, "defaults"), d);
  EXPECT_EQ(parse_train_config("", "empty"), d);

  TrainConfig c;
  c.source_path = "from/somewhere.yaml";
  c.data.train = {"a dir/with spaces", "quote\"and\\backslash", "data/*/train", "tab\there", "#not a comment"};
  c.data.val = {};
  c.data.test = {"x: y", "- z", "[w]"};
  c.data.segment_length_m = 0.1 + 0.2;
  c.data.val_windows = 0;
  c.codes.num_regions = 8;
  c.codes.speed_from_positions = true;
  c.codes.turn_min_heading_change_rad = 0.5235987755982989;
  c.model.variant = "lctgen_like";
  c.model.dropout = 1.0 / 3.0;
  c.model.slot_query = false;
  c.loss.relative_distance = 0.0;
  c.loss.position = 1e-300;
  c.train.lr = 3e-4;
  c.train.eps = 1e-8;
  c.train.seed = 18446744073709551615ull;
  c.train.device = "cuda";
  c.train.batch_size_is = "global";
  const TrainConfig back = parse_train_config(to_yaml(c), "round trip");
  EXPECT_EQ(back, c) << to_yaml(c) << "\n---\n" << to_yaml(back);
  EXPECT_EQ(back.data.train, c.data.train);
  EXPECT_EQ(back.train.seed, c.train.seed);
  EXPECT_EQ(back.source_path, "");  // where a config came from is not part of it
  EXPECT_HAS(to_yaml(c), "# read from from/somewhere.yaml");

  TrainConfig other = c;
  other.loss.position = 2e-300;
  EXPECT_NE(other, c);
  other = c;
  other.data.test.pop_back();
  EXPECT_NE(other, c);
  other = c;
  other.codes.lane_width_m = 3.6;
  EXPECT_NE(other, c);
}

// ---- Errors -----------------------------------------------------------------------------------

TEST(TrainConfig, UnknownKeyNamesFileLineKeyAndListsTheKnownKeys) {
  const std::string e = parse_error("train:\n  lr: 1e-3\n  learning_rate: 1\n");
  EXPECT_HAS(e, "my.yaml:3: train.learning_rate: unknown key");
  EXPECT_HAS(e, "the keys of section 'train' are: batch_size, batch_size_is, lr,");
  EXPECT_HAS(e, "dist_timeout_s");

  const std::string typo = parse_error("model:\n  d_modle: 64\n");
  EXPECT_HAS(typo, "my.yaml:2: model.d_modle: unknown key (did you mean 'd_model'?)");

  const std::string c = parse_error("codes:\n  num_regions: 8\n  region_count: 8\n");
  EXPECT_HAS(c, "my.yaml:3: codes.region_count: unknown key");
  EXPECT_HAS(c, "vehicle_distance_gap_m");
  EXPECT_HAS(c, "corridor_half_width_m");

  const std::string s = parse_error("data:\n  workers: 1\ntrian:\n  lr: 1\n");
  EXPECT_HAS(s,
             "my.yaml:3: unknown section 'trian' (did you mean 'train'?); the sections are: data, codes, model, "
             "loss, train");

  EXPECT_HAS(parse_error("train:\n  lr: 1e-3\n  lr: 1e-4\n"),
             "my.yaml:3: train.lr: duplicate key (first given at my.yaml:2)");
}

TEST(TrainConfig, WrongTypeNamesExpectedAndFound) {
  EXPECT_HAS(parse_error("train:\n  lr: fast\n"), "my.yaml:2: train.lr: expected a number, found 'fast'");
  EXPECT_HAS(parse_error("\n\ntrain:\n  batch_size: 3.5\n"),
             "my.yaml:4: train.batch_size: expected an integer, found '3.5'");
  EXPECT_HAS(parse_error("model:\n  slot_query: maybe\n"),
             "model.slot_query: expected a boolean (true/false), found 'maybe'");
  EXPECT_HAS(parse_error("model:\n  d_model: [1, 2]\n"), "my.yaml:2: model.d_model: expected an integer, found a list");
  EXPECT_HAS(parse_error("model:\n  variant: {a: 1}\n"),
             "my.yaml:2: model.variant: expected a string, found a mapping");
  EXPECT_HAS(parse_error("train:\n  lr:\n"), "train.lr: expected a number, found nothing (null)");
  EXPECT_HAS(parse_error("train:\n  seed: -1\n"), "train.seed: expected an integer >= 0, found '-1'");
  EXPECT_HAS(parse_error("codes:\n  num_regions: six\n"),
             "my.yaml:2: codes.num_regions: expected an integer, found 'six'");
  EXPECT_HAS(parse_error("train: 5\n"), "my.yaml:1: train: expected a mapping of keys");
  EXPECT_HAS(parse_error("- a\n- b\n"),
             "my.yaml:1: expected a mapping of sections (data, codes, model, loss, train), "
             "found a list");
}

TEST(TrainConfig, OutOfRangeNamesKeyRangeAndValue) {
  EXPECT_HAS(parse_error("model:\n  dropout: 1.5\n"),
             "my.yaml:2: model.dropout: expected a number in [0, 1), found 1.5");
  EXPECT_HAS(parse_error("train:\n  lr: 0\n"), "my.yaml:2: train.lr: expected a number > 0, found 0");
  EXPECT_HAS(parse_error("data:\n  workers: 0\n"), "my.yaml:2: data.workers: expected an integer >= 1, found 0");
  EXPECT_HAS(parse_error("model:\n  variant: big\n"),
             "my.yaml:2: model.variant: expected one of 'full', 'no_interaction', 'lctgen_like', found 'big'");
  EXPECT_HAS(parse_error("model:\n  pe_dim: 7\n"), "my.yaml:2: model.pe_dim: expected an even integer");

  const std::string heads = parse_error("model:\n  d_model: 96\n  map_dim: 48\n  num_heads: 5\n");
  EXPECT_HAS(heads,
             "my.yaml:4: model.num_heads: expected model.d_model divisible by model.num_heads (d_model 96, "
             "num_heads 5)");
  const std::string fusion = parse_error("model:\n  d_model: 96\n  map_dim: 48\n  fusion_heads: 5\n");
  EXPECT_HAS(fusion, "model.fusion_heads: expected model.d_model divisible by model.fusion_heads");

  const std::string map = parse_error("model:\n  map_dim: 100\n");
  EXPECT_HAS(map, "my.yaml:2: model.map_dim: expected 2 * model.map_dim == model.d_model");
  EXPECT_HAS(map, "found map_dim 100 (2 * map_dim = 200)");
  // Only d_model given: the message points at it.
  EXPECT_HAS(parse_error("\nmodel:\n  d_model: 64\n"), "my.yaml:3: model.d_model: expected 2 * model.map_dim");

  // The codes section runs CodeOptions::validate() and points at the bad field's line.
  EXPECT_HAS(parse_error("codes:\n  speed_gap_mps: 2.5\n  num_regions: 1\n"),
             "my.yaml:3: code options: num_regions must be in [2, 360], found 1");
  EXPECT_HAS(parse_error("codes:\n  lane_width_m: -1\n"), "my.yaml:2: code options: lane_width_m must be");

  // validate() on a config built in code names the key too.
  TrainConfig c;
  c.train.beta2 = 1.0;
  EXPECT_HAS(error_of([&] { validate(c, "built"); }), "built: train.beta2: expected a number in [0, 1), found 1");
}

TEST(TrainConfig, YamlSyntaxErrorNamesTheLine) {
  const std::string e = parse_error("data:\n  workers: 1\ntrain:\n  lr: [1, 2\n  batch_size: 3\n");
  EXPECT_HAS(e, "my.yaml:");
  EXPECT_HAS(e, "YAML syntax error");
  const std::string e2 = parse_error("train:\n  lr: 1\n   batch_size: 3\n");
  EXPECT_HAS(e2, "my.yaml:3: YAML syntax error");
  EXPECT_HAS(parse_error("train:\n  lr: 1\n\tbatch_size: 3\n"), "my.yaml:3: YAML syntax error (column 1): illegal tab");
  EXPECT_HAS(parse_error("train:\n  lr: 1\n  - x\n"), "my.yaml:3: YAML syntax error (column 3): end of map not found");
}

TEST(TrainConfig, MissingSectionsAndKeysTakeTheirDefaults) {
  const TrainConfig c = parse_train_config("train:\n  lr: 1e-3\nloss:\n", "x");
  TrainConfig want;
  want.train.lr = 1e-3;
  EXPECT_EQ(c, want);
}

// ---- --set overrides ----------------------------------------------------------------------------

TEST(TrainConfig, OverridesApplyAfterTheFile) {
  const TrainConfig c = parse_train_config("train:\n  lr: 1e-3\ndata:\n  train: x\n", "my.yaml",
                                           {"train.lr=1e-4", "data.train=[a, b]", "codes.num_regions=8",
                                            "model.slot_query=false", "data.val=v", "train.device=cuda", "data.test="});
  EXPECT_EQ(c.train.lr, 1e-4);
  EXPECT_EQ(c.data.train, (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(c.data.val, std::vector<std::string>{"v"});
  EXPECT_TRUE(c.data.test.empty());
  EXPECT_EQ(c.codes.num_regions, 8);
  EXPECT_FALSE(c.model.slot_query);
  EXPECT_EQ(c.train.device, "cuda");
  // Later overrides win over earlier ones.
  EXPECT_EQ(parse_train_config("", "x", {"train.lr=1", "train.lr=2"}).train.lr, 2.0);
}

TEST(TrainConfig, BadOverrideNamesItself) {
  EXPECT_HAS(parse_error("", {"train.lr=fast"}),
             "my.yaml: --set 'train.lr=fast': train.lr: expected a number, found 'fast'");
  EXPECT_HAS(parse_error("", {"trainlr=1"}), "--set 'trainlr=1': expected section.key=value");
  EXPECT_HAS(parse_error("", {"train.lr"}), "--set 'train.lr': expected section.key=value");
  EXPECT_HAS(parse_error("", {"train.lr.x=1"}), "--set 'train.lr.x=1': expected section.key=value");
  const std::string k = parse_error("", {"train.nope=1"});
  EXPECT_HAS(k, "--set 'train.nope=1': train.nope: unknown key");
  EXPECT_HAS(k, "batch_size");
  EXPECT_HAS(parse_error("", {"trian.lr=1"}), "--set 'trian.lr=1': unknown section 'trian'");
  EXPECT_HAS(parse_error("", {"data.train=[a, b"}), "--set 'data.train=[a, b': the value is not valid YAML");
  // A range error caused by an override names the override.
  EXPECT_HAS(parse_error("model:\n  dropout: 0.2\n", {"model.dropout=2"}),
             "my.yaml: --set 'model.dropout=2': model.dropout: expected a number in [0, 1), found 2");
}

// ---- data entries -------------------------------------------------------------------------------

TEST(TrainConfig, DataEntriesAreAStringOrAListOfStrings) {
  const TrainConfig c = parse_train_config("data:\n  train: a\n  val: [b, c]\n  test:\n    - d\n    - 'e f'\n", "x");
  EXPECT_EQ(c.data.train, std::vector<std::string>{"a"});
  EXPECT_EQ(c.data.val, (std::vector<std::string>{"b", "c"}));
  EXPECT_EQ(c.data.test, (std::vector<std::string>{"d", "e f"}));
  EXPECT_TRUE(parse_train_config("data:\n  train:\n", "x").data.train.empty());
  EXPECT_HAS(parse_error("data:\n  val:\n    - b\n    - [c]\n"),
             "my.yaml:4: data.val[1]: expected a path (a string), found a list");
  EXPECT_HAS(parse_error("data:\n  val: ['']\n"), "data.val[0]: expected a path (a string), found an empty string");
  EXPECT_HAS(parse_error("data:\n  train: {a: b}\n"),
             "data.train: expected a path or a list of paths, found a mapping");
}

TEST(TrainConfig, ExpandShardsTakesDirectoriesFilesAndGlobs) {
  const std::string d = test::make_temp_dir("config_shards");
  fs::create_directories(d + "/a");
  fs::create_directories(d + "/b/sub");
  fs::create_directories(d + "/empty");
  touch(d + "/a/1.h5");
  touch(d + "/a/2.h5");
  touch(d + "/a/3.h5.partial");  // a writer's unfinished shard
  touch(d + "/a/manifest.json");
  touch(d + "/b/4.h5");
  touch(d + "/b/sub/5.h5");  // not directly inside b
  touch(d + "/loose.dat");

  EXPECT_EQ(expand_shards({d + "/a"}, "train", "cfg.yaml"), (std::vector<std::string>{d + "/a/1.h5", d + "/a/2.h5"}));
  // A file is taken as it is, whatever its name; duplicates collapse; the result is sorted.
  EXPECT_EQ(expand_shards({d + "/loose.dat", d + "/a", d + "/a/2.h5", d + "/a/./1.h5"}, "train", "cfg.yaml"),
            (std::vector<std::string>{d + "/a/1.h5", d + "/a/2.h5", d + "/loose.dat"}));
  // Globs: matched shards, and the shards directly inside matched directories.
  EXPECT_EQ(expand_shards({d + "/*/*.h5"}, "val", "cfg.yaml"),
            (std::vector<std::string>{d + "/a/1.h5", d + "/a/2.h5", d + "/b/4.h5"}));
  EXPECT_EQ(expand_shards({d + "/[ab]"}, "val", "cfg.yaml"),
            (std::vector<std::string>{d + "/a/1.h5", d + "/a/2.h5", d + "/b/4.h5"}));
  EXPECT_TRUE(expand_shards({}, "test", "cfg.yaml").empty());

  const std::string missing = error_of([&] { (void)expand_shards({d + "/a", d + "/nope"}, "train", "cfg.yaml"); });
  EXPECT_HAS(missing, "cfg.yaml: data.train: '" + d + "/nope' matches no shard: no such file or directory");
  EXPECT_HAS(error_of([&] { (void)expand_shards({d + "/empty"}, "val", "cfg.yaml"); }),
             "cfg.yaml: data.val: '" + d + "/empty' matches no shard: it is a directory with no *.h5 file");
  EXPECT_HAS(error_of([&] { (void)expand_shards({d + "/zz*"}, "test", "cfg.yaml"); }),
             "cfg.yaml: data.test: '" + d + "/zz*' matches no shard: the glob matches nothing");
  EXPECT_HAS(error_of([&] { (void)expand_shards({d + "/*.dat"}, "test", "cfg.yaml"); }),
             "the glob matches 1 path(s) but no *.h5 shard");
}

// ---- Finding a config ---------------------------------------------------------------------------

TEST(TrainConfig, ResolveConfigPathFindsBareNames) {
  for (const char* name : {"ci", "ci.yaml"}) {
    const std::string p = resolve_config_path(name);
    EXPECT_TRUE(p == "configs/ci.yaml" || p == test::source_dir() + "/configs/ci.yaml") << p;
    EXPECT_TRUE(fs::is_regular_file(p)) << p;
  }
  // A path that exists is used as it is.
  const std::string full = test::source_dir() + "/configs/womd.yaml";
  EXPECT_EQ(resolve_config_path(full), full);

  const std::string e = error_of([] { (void)resolve_config_path("no_such_config"); });
  EXPECT_HAS(e, "config 'no_such_config' not found; tried: configs/no_such_config, configs/no_such_config.yaml");
  EXPECT_HAS(e, "/configs/no_such_config.yaml");
  EXPECT_HAS(error_of([] { (void)resolve_config_path("some/dir/x.yaml"); }),
             "config file 'some/dir/x.yaml' does not exist");
  EXPECT_HAS(error_of([] { (void)resolve_config_path(""); }), "no config file given");
}

TEST(TrainConfig, LoadNamesTheFileInErrors) {
  const std::string d = test::make_temp_dir("config_load");
  const std::string p = d + "/bad.yaml";
  std::ofstream(p) << "# a comment\ntrain:\n  lr: fast\n";
  EXPECT_HAS(error_of([&] { (void)load_train_config(p); }), p + ":3: train.lr: expected a number, found 'fast'");
  EXPECT_HAS(error_of([&] { (void)load_train_config(d + "/none.yaml"); }),
             "config file '" + d + "/none.yaml' cannot be opened");
  const std::string ok = d + "/ok.yaml";
  std::ofstream(ok) << "train:\n  lr: 0.5\n";
  const TrainConfig c = load_train_config(ok, {"train.max_steps=7"});
  EXPECT_EQ(c.train.lr, 0.5);
  EXPECT_EQ(c.train.max_steps, 7);
  EXPECT_EQ(c.source_path, ok);
}

// ---- docs/config.md -----------------------------------------------------------------------------

TEST(TrainConfig, DocsListEveryKey) {
  std::ifstream in(test::source_dir() + "/docs/config.md");
  ASSERT_TRUE(in) << "docs/config.md";
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string doc = ss.str();
  for (const std::string& s : config_sections()) {
    if (s == "codes") continue;  // the codes keys are docs/codes.md's; config.md points there
    for (const std::string& k : config_keys(s)) EXPECT_HAS(doc, "| `" + k + "` |");
  }
}

}  // namespace itraj::config
