// The training config: YAML text <-> TrainConfig through one table of keys per section, so that
// reading, writing, comparing and the list of known keys can never disagree. The codes section
// is CodeOptions' own table (codes/options_io.h).
#include "interacttraj/config/train_config.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <variant>

#include "interacttraj/codes/options_io.h"
#include "interacttraj/core/error.h"

namespace itraj::config {

namespace {

// ---- The key tables ---------------------------------------------------------------------------

using Slot = std::variant<double*, int*, uint64_t*, bool*, std::string*, std::vector<std::string>*>;

struct Key {
  const char* name;
  Slot (*slot)(TrainConfig&);
};

#define ITRAJ_KEY(section, field)                                    \
  Key {                                                              \
#field, [](TrainConfig & c) -> Slot { return &c.section.field; } \
  }

const std::vector<Key> kDataKeys = {
    ITRAJ_KEY(data, train),
    ITRAJ_KEY(data, val),
    ITRAJ_KEY(data, test),
    ITRAJ_KEY(data, max_segments),
    ITRAJ_KEY(data, segment_length_m),
    ITRAJ_KEY(data, range_m),
    ITRAJ_KEY(data, workers),
    ITRAJ_KEY(data, prefetch_batches),
    ITRAJ_KEY(data, val_windows),
};
const std::vector<Key> kModelKeys = {
    ITRAJ_KEY(model, variant),      ITRAJ_KEY(model, d_model),     ITRAJ_KEY(model, map_dim),
    ITRAJ_KEY(model, mcg_layers),   ITRAJ_KEY(model, num_layers),  ITRAJ_KEY(model, num_heads),
    ITRAJ_KEY(model, fusion_heads), ITRAJ_KEY(model, ffn_dim),     ITRAJ_KEY(model, dropout),
    ITRAJ_KEY(model, pe_dim),       ITRAJ_KEY(model, head_hidden), ITRAJ_KEY(model, gmm_components),
    ITRAJ_KEY(model, lctgen_modes), ITRAJ_KEY(model, slot_query),
};
const std::vector<Key> kLossKeys = {
    ITRAJ_KEY(loss, start_segment),
    ITRAJ_KEY(loss, position),
    ITRAJ_KEY(loss, heading),
    ITRAJ_KEY(loss, box),
    ITRAJ_KEY(loss, speed),
    ITRAJ_KEY(loss, velocity_heading),
    ITRAJ_KEY(loss, trajectory),
    ITRAJ_KEY(loss, trajectory_heading),
    ITRAJ_KEY(loss, trajectory_velocity),
    ITRAJ_KEY(loss, relative_distance),
    ITRAJ_KEY(loss, mode_classification),
};
const std::vector<Key> kTrainKeys = {
    ITRAJ_KEY(train, batch_size),
    ITRAJ_KEY(train, batch_size_is),
    ITRAJ_KEY(train, lr),
    ITRAJ_KEY(train, weight_decay),
    ITRAJ_KEY(train, beta1),
    ITRAJ_KEY(train, beta2),
    ITRAJ_KEY(train, eps),
    ITRAJ_KEY(train, warmup_steps),
    ITRAJ_KEY(train, max_steps),
    ITRAJ_KEY(train, min_lr_ratio),
    ITRAJ_KEY(train, grad_clip),
    ITRAJ_KEY(train, seed),
    ITRAJ_KEY(train, threads),
    ITRAJ_KEY(train, log_every),
    ITRAJ_KEY(train, val_every),
    ITRAJ_KEY(train, checkpoint_every),
    ITRAJ_KEY(train, keep_checkpoints),
    ITRAJ_KEY(train, device),
    ITRAJ_KEY(train, on_bad_shard),
    ITRAJ_KEY(train, dist_timeout_s),
    ITRAJ_KEY(train, dist_bucket_mb),
};

#undef ITRAJ_KEY

struct Section {
  const char* name;
  const std::vector<Key>* keys;  // nullptr: the codes section (codes::code_option_fields())
};

const Section kSections[] = {
    {"data", &kDataKeys}, {"codes", nullptr}, {"model", &kModelKeys}, {"loss", &kLossKeys}, {"train", &kTrainKeys},
};

const Section* find_section(const std::string& name) {
  for (const Section& s : kSections) {
    if (name == s.name) return &s;
  }
  return nullptr;
}

const Key* find_key(const Section& s, const std::string& name) {
  for (const Key& k : *s.keys) {
    if (name == k.name) return &k;
  }
  return nullptr;
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const std::string& x : v) {
    if (!s.empty()) s += ", ";
    s += x;
  }
  return s;
}

std::vector<std::string> section_names() {
  std::vector<std::string> v;
  for (const Section& s : kSections) v.emplace_back(s.name);
  return v;
}

std::vector<std::string> keys_of(const Section& s) {
  if (s.keys == nullptr) return codes::code_option_names();
  std::vector<std::string> v;
  for (const Key& k : *s.keys) v.emplace_back(k.name);
  return v;
}

size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diag = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

// " (did you mean 'lr'?)" when one known name is close; "" otherwise.
std::string suggestion(const std::string& name, const std::vector<std::string>& known) {
  std::string best;
  size_t best_d = std::max<size_t>(2, name.size() / 3) + 1;
  for (const std::string& k : known) {
    const size_t dist = edit_distance(name, k);
    if (dist < best_d) {
      best_d = dist;
      best = k;
    }
  }
  return best.empty() ? "" : " (did you mean '" + best + "'?)";
}

[[noreturn]] void unknown_section(const std::string& loc, const std::string& name) {
  ITRAJ_FAIL("%s: unknown section '%s'%s; the sections are: %s", loc.c_str(), name.c_str(),
             suggestion(name, section_names()).c_str(), join(section_names()).c_str());
}

[[noreturn]] void unknown_key(const std::string& loc, const Section& s, const std::string& name) {
  const auto known = keys_of(s);
  ITRAJ_FAIL("%s: %s.%s: unknown key%s; the keys of section '%s' are: %s", loc.c_str(), s.name, name.c_str(),
             suggestion(name, known).c_str(), s.name, join(known).c_str());
}

// ---- Reading ------------------------------------------------------------------------------------

// Where each key's value came from ("file:12" or "file: --set 'train.lr=1e-4'"), for the
// range checks that run after everything is read.
using Origins = std::map<std::string, std::string>;

std::string found_text(const YAML::Node& n) {
  if (!n.IsDefined() || n.IsNull()) return "nothing (null)";
  if (n.IsScalar()) return "'" + n.Scalar() + "'";
  if (n.IsSequence()) return "a list";
  if (n.IsMap()) return "a mapping";
  return "an unknown node";
}

bool parse_u64_text(const std::string& text, uint64_t* out) {
  if (text.empty() || text.front() < '0' || text.front() > '9') return false;  // no sign, no blank
  const char* s = text.c_str();
  char* end = nullptr;
  errno = 0;
  const unsigned long long v = std::strtoull(s, &end, 10);
  if (end != s + text.size() || errno == ERANGE) return false;
  *out = static_cast<uint64_t>(v);
  return true;
}

struct Reader {
  std::string where;  // the file (or text) name
  TrainConfig* config;
  Origins* origins;

  std::string line_of(const YAML::Node& n, const YAML::Node& fallback) const {
    int line = n.IsDefined() ? n.Mark().line : -1;
    if (line < 0 && fallback.IsDefined()) line = fallback.Mark().line;
    return line < 0 ? where : format("%s:%d", where.c_str(), line + 1);
  }

  [[noreturn]] void wrong(const std::string& loc, const std::string& key, const char* expected,
                          const YAML::Node& v) const {
    ITRAJ_FAIL("%s: %s: expected %s, found %s", loc.c_str(), key.c_str(), expected, found_text(v).c_str());
  }

  // One value. `loc` is where it is ("file:12" or the --set string); elements of a list read from
  // the file get their own lines.
  void set(const Section& s, const std::string& name, const YAML::Node& v, const std::string& loc,
           bool from_file) const {
    const std::string key = std::string(s.name) + "." + name;
    if (s.keys == nullptr) {
      const codes::CodeOptionField* f = codes::find_code_option(name);
      if (f == nullptr) unknown_key(loc, s, name);
      const char* expected = codes::expected_text(f->type);
      if (!v.IsScalar() || !codes::try_set_code_option(&config->codes, *f, v.Scalar())) wrong(loc, key, expected, v);
      (*origins)[key] = loc;
      return;
    }
    const Key* k = find_key(s, name);
    if (k == nullptr) unknown_key(loc, s, name);
    const Slot slot = k->slot(*config);
    const bool scalar = v.IsScalar();
    if (auto* d = std::get_if<double*>(&slot)) {
      if (!scalar || !codes::parse_double_text(v.Scalar(), *d)) wrong(loc, key, "a number", v);
    } else if (auto* i = std::get_if<int*>(&slot)) {
      if (!scalar || !codes::parse_int_text(v.Scalar(), *i)) wrong(loc, key, "an integer", v);
    } else if (auto* u = std::get_if<uint64_t*>(&slot)) {
      if (!scalar || !parse_u64_text(v.Scalar(), *u)) wrong(loc, key, "an integer >= 0", v);
    } else if (auto* b = std::get_if<bool*>(&slot)) {
      if (!scalar || !codes::parse_bool_text(v.Scalar(), *b)) wrong(loc, key, "a boolean (true/false)", v);
    } else if (auto* str = std::get_if<std::string*>(&slot)) {
      if (!scalar) wrong(loc, key, "a string", v);
      **str = v.Scalar();
    } else if (auto* list = std::get_if<std::vector<std::string>*>(&slot)) {
      const char* expected = "a path or a list of paths";
      std::vector<std::string> out;
      if (v.IsNull()) {
        // "train:" with nothing: the split is not used.
      } else if (scalar) {
        if (v.Scalar().empty()) wrong(loc, key, expected, v);
        out.push_back(v.Scalar());
      } else if (v.IsSequence()) {
        for (size_t j = 0; j < v.size(); ++j) {
          const YAML::Node e = v[j];
          const std::string eloc = from_file ? line_of(e, v) : loc;
          if (!e.IsScalar() || e.Scalar().empty()) {
            ITRAJ_FAIL("%s: %s[%zu]: expected a path (a string), found %s", eloc.c_str(), key.c_str(), j,
                       e.IsScalar() ? "an empty string" : found_text(e).c_str());
          }
          out.push_back(e.Scalar());
        }
      } else {
        wrong(loc, key, expected, v);
      }
      **list = std::move(out);
    }
    (*origins)[key] = loc;
  }

  void read_section(const Section& s, const YAML::Node& key_node, const YAML::Node& body) const {
    if (body.IsNull()) return;  // "train:" with nothing under it: defaults
    if (!body.IsMap()) {
      ITRAJ_FAIL("%s: %s: expected a mapping of keys (key: value lines indented under '%s:'), found %s",
                 line_of(body, key_node).c_str(), s.name, s.name, found_text(body).c_str());
    }
    std::map<std::string, std::string> seen;
    for (auto it = body.begin(); it != body.end(); ++it) {
      const YAML::Node k = it->first;
      const YAML::Node v = it->second;
      const std::string loc = line_of(k, v);
      if (!k.IsScalar())
        ITRAJ_FAIL("%s: %s: expected a key name, found %s", loc.c_str(), s.name, found_text(k).c_str());
      const std::string name = k.Scalar();
      const auto [prev, fresh] = seen.emplace(name, loc);
      if (!fresh) {
        ITRAJ_FAIL("%s: %s.%s: duplicate key (first given at %s)", loc.c_str(), s.name, name.c_str(),
                   prev->second.c_str());
      }
      set(s, name, v, loc, true);
    }
  }

  void read_root(const YAML::Node& root) const {
    if (!root.IsDefined() || root.IsNull()) return;  // an empty file: every default
    if (!root.IsMap()) {
      ITRAJ_FAIL("%s: expected a mapping of sections (%s), found %s", line_of(root, root).c_str(),
                 join(section_names()).c_str(), found_text(root).c_str());
    }
    std::set<std::string> seen;
    for (auto it = root.begin(); it != root.end(); ++it) {
      const YAML::Node k = it->first;
      const std::string loc = line_of(k, it->second);
      if (!k.IsScalar()) ITRAJ_FAIL("%s: expected a section name, found %s", loc.c_str(), found_text(k).c_str());
      const Section* s = find_section(k.Scalar());
      if (s == nullptr) unknown_section(loc, k.Scalar());
      ITRAJ_CHECK(seen.insert(k.Scalar()).second, "%s: section '%s' is given twice", loc.c_str(), s->name);
      read_section(*s, k, it->second);
    }
  }

  void apply_override(const std::string& ov) const {
    const std::string loc = format("%s: --set '%s'", where.c_str(), ov.c_str());
    const size_t eq = ov.find('=');
    const std::string path = eq == std::string::npos ? ov : ov.substr(0, eq);
    const size_t dot = path.find('.');
    if (eq == std::string::npos || dot == std::string::npos || dot == 0 || dot + 1 == path.size() ||
        path.find('.', dot + 1) != std::string::npos || path.find_first_of(" \t") != std::string::npos) {
      ITRAJ_FAIL("%s: expected section.key=value (e.g. train.lr=1e-4 or \"data.train=[a, b]\")", loc.c_str());
    }
    const std::string section = path.substr(0, dot), name = path.substr(dot + 1);
    const Section* s = find_section(section);
    if (s == nullptr) unknown_section(loc, section);
    YAML::Node v;
    try {
      v = YAML::Load(ov.substr(eq + 1));
    } catch (const YAML::Exception& e) {
      ITRAJ_FAIL("%s: the value is not valid YAML: %s", loc.c_str(), e.msg.c_str());
    }
    set(*s, name, v, loc, false);
  }
};

// ---- Range checks ---------------------------------------------------------------------------

struct Checker {
  const std::string& where;
  const Origins* origins;

  std::string loc(const std::string& key) const {
    if (origins != nullptr) {
      const auto it = origins->find(key);
      if (it != origins->end()) return it->second;
    }
    return where;
  }
  // The key of a two-key rule to blame: the one the file set, the second when both were set.
  std::string blame(const std::string& first, const std::string& second) const {
    if (origins != nullptr && origins->count(second) == 0 && origins->count(first) != 0) return first;
    return second;
  }
  void check(bool ok, const std::string& key, const std::string& expected, const std::string& found) const {
    ITRAJ_CHECK(ok, "%s: %s: expected %s, found %s", loc(key).c_str(), key.c_str(), expected.c_str(), found.c_str());
  }
  void positive(double v, const char* key) const {
    check(std::isfinite(v) && v > 0, key, "a number > 0", codes::double_text(v));
  }
  void non_negative(double v, const char* key) const {
    check(std::isfinite(v) && v >= 0, key, "a number >= 0", codes::double_text(v));
  }
  void in_unit(double v, const char* key, bool closed) const {
    check(std::isfinite(v) && v >= 0 && (closed ? v <= 1 : v < 1), key,
          closed ? "a number in [0, 1]" : "a number in [0, 1)", codes::double_text(v));
  }
  void at_least(int v, int lo, const char* key) const {
    check(v >= lo, key, format("an integer >= %d", lo), std::to_string(v));
  }
  void one_of(const std::string& v, const std::vector<std::string>& choices, const char* key) const {
    const bool ok = std::find(choices.begin(), choices.end(), v) != choices.end();
    std::string expected = "one of";
    for (size_t i = 0; i < choices.size(); ++i) expected += (i ? ", '" : " '") + choices[i] + "'";
    check(ok, key, expected, "'" + v + "'");
  }
};

void validate_impl(const TrainConfig& c, const std::string& where_in, const Origins* origins) {
  const std::string where = where_in.empty() ? std::string("config") : where_in;
  const Checker k{where, origins};

  const DataConfig& d = c.data;
  k.at_least(d.max_segments, 1, "data.max_segments");
  k.positive(d.segment_length_m, "data.segment_length_m");
  k.positive(d.range_m, "data.range_m");
  k.at_least(d.workers, 1, "data.workers");
  k.at_least(d.prefetch_batches, 1, "data.prefetch_batches");
  k.at_least(d.val_windows, 0, "data.val_windows");

  try {
    c.codes.validate();
  } catch (const Error& e) {
    const std::string msg = e.what();
    std::string key;
    for (const std::string& n : codes::code_option_names()) {
      if (msg.find("code options: " + n + " ") != std::string::npos) key = "codes." + n;
    }
    ITRAJ_FAIL("%s: %s", (key.empty() ? where : k.loc(key)).c_str(), msg.c_str());
  }

  const ModelConfig& m = c.model;
  k.one_of(m.variant, {"full", "no_interaction", "lctgen_like"}, "model.variant");
  k.at_least(m.d_model, 1, "model.d_model");
  k.at_least(m.map_dim, 1, "model.map_dim");
  k.at_least(m.mcg_layers, 1, "model.mcg_layers");
  k.at_least(m.num_layers, 1, "model.num_layers");
  k.at_least(m.num_heads, 1, "model.num_heads");
  k.at_least(m.fusion_heads, 1, "model.fusion_heads");
  k.at_least(m.ffn_dim, 1, "model.ffn_dim");
  k.in_unit(m.dropout, "model.dropout", false);
  k.at_least(m.pe_dim, 1, "model.pe_dim");
  k.check(m.pe_dim % 2 == 0, "model.pe_dim", "an even integer (sin and cos pairs)", std::to_string(m.pe_dim));
  k.at_least(m.head_hidden, 1, "model.head_hidden");
  k.at_least(m.gmm_components, 1, "model.gmm_components");
  k.at_least(m.lctgen_modes, 1, "model.lctgen_modes");
  {
    const std::string key = k.blame("model.d_model", "model.num_heads");
    k.check(m.d_model % m.num_heads == 0, key,
            format("model.d_model divisible by model.num_heads (d_model %d, num_heads %d)", m.d_model, m.num_heads),
            format("a remainder of %d", m.d_model % m.num_heads));
  }
  {
    const std::string key = k.blame("model.d_model", "model.fusion_heads");
    k.check(m.d_model % m.fusion_heads == 0, key,
            format("model.d_model divisible by model.fusion_heads (d_model %d, fusion_heads %d)", m.d_model,
                   m.fusion_heads),
            format("a remainder of %d", m.d_model % m.fusion_heads));
  }
  {
    const std::string key = k.blame("model.d_model", "model.map_dim");
    k.check(2 * m.map_dim == m.d_model, key,
            format("2 * model.map_dim == model.d_model (the lane memory is 2 * map_dim wide; d_model %d)", m.d_model),
            format("map_dim %d (2 * map_dim = %d)", m.map_dim, 2 * m.map_dim));
  }

  const LossConfig& l = c.loss;
  k.non_negative(l.start_segment, "loss.start_segment");
  k.non_negative(l.position, "loss.position");
  k.non_negative(l.heading, "loss.heading");
  k.non_negative(l.box, "loss.box");
  k.non_negative(l.speed, "loss.speed");
  k.non_negative(l.velocity_heading, "loss.velocity_heading");
  k.non_negative(l.trajectory, "loss.trajectory");
  k.non_negative(l.trajectory_heading, "loss.trajectory_heading");
  k.non_negative(l.trajectory_velocity, "loss.trajectory_velocity");
  k.non_negative(l.relative_distance, "loss.relative_distance");
  k.non_negative(l.mode_classification, "loss.mode_classification");

  const TrainingConfig& t = c.train;
  k.at_least(t.batch_size, 1, "train.batch_size");
  k.one_of(t.batch_size_is, {"per_rank", "global"}, "train.batch_size_is");
  k.positive(t.lr, "train.lr");
  k.non_negative(t.weight_decay, "train.weight_decay");
  k.in_unit(t.beta1, "train.beta1", false);
  k.in_unit(t.beta2, "train.beta2", false);
  k.positive(t.eps, "train.eps");
  k.at_least(t.warmup_steps, 0, "train.warmup_steps");
  k.at_least(t.max_steps, 1, "train.max_steps");
  k.in_unit(t.min_lr_ratio, "train.min_lr_ratio", true);
  k.non_negative(t.grad_clip, "train.grad_clip");
  k.at_least(t.threads, 1, "train.threads");
  k.at_least(t.log_every, 1, "train.log_every");
  k.at_least(t.val_every, 1, "train.val_every");
  k.at_least(t.checkpoint_every, 1, "train.checkpoint_every");
  k.at_least(t.keep_checkpoints, 1, "train.keep_checkpoints");
  k.one_of(t.device, {"cpu", "cuda"}, "train.device");
  k.one_of(t.on_bad_shard, {"error", "skip"}, "train.on_bad_shard");
  k.positive(t.dist_timeout_s, "train.dist_timeout_s");
  k.positive(t.dist_bucket_mb, "train.dist_bucket_mb");
}

// ---- Writing ------------------------------------------------------------------------------------

std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += ch;
    } else if (c < 0x20 || c == 0x7f) {
      out += format("\\x%02x", c);
    } else {
      out += ch;  // UTF-8 bytes pass through
    }
  }
  return out + "\"";
}

std::string slot_text(const Slot& slot) {
  if (auto* d = std::get_if<double*>(&slot)) return codes::double_text(**d);
  if (auto* i = std::get_if<int*>(&slot)) return std::to_string(**i);
  if (auto* u = std::get_if<uint64_t*>(&slot)) return std::to_string(**u);
  if (auto* b = std::get_if<bool*>(&slot)) return **b ? "true" : "false";
  if (auto* s = std::get_if<std::string*>(&slot)) return quoted(**s);
  const auto& list = **std::get_if<std::vector<std::string>*>(&slot);
  std::string out = "[";
  for (size_t j = 0; j < list.size(); ++j) out += (j ? ", " : "") + quoted(list[j]);
  return out + "]";
}

bool slot_equal(const Slot& a, const Slot& b) {
  return std::visit([&](auto* pa) { return *pa == *std::get<std::remove_reference_t<decltype(pa)>>(b); }, a);
}

}  // namespace

std::vector<std::string> config_sections() { return section_names(); }

std::vector<std::string> config_keys(const std::string& section) {
  const Section* s = find_section(section);
  if (s == nullptr) unknown_section("config_keys", section);
  return keys_of(*s);
}

void validate(const TrainConfig& config, const std::string& where) { validate_impl(config, where, nullptr); }

TrainConfig parse_train_config(const std::string& yaml_text, const std::string& where,
                               const std::vector<std::string>& overrides) {
  TrainConfig c;
  Origins origins;
  const Reader r{where, &c, &origins};
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    ITRAJ_FAIL("%s:%d: YAML syntax error (column %d): %s", where.c_str(), e.mark.line + 1, e.mark.column + 1,
               e.msg.c_str());
  }
  try {
    r.read_root(root);
  } catch (const YAML::Exception& e) {  // yaml-cpp throws only on misuse here; still name the file
    ITRAJ_FAIL("%s:%d: %s", where.c_str(), e.mark.line + 1, e.msg.c_str());
  }
  for (const std::string& ov : overrides) r.apply_override(ov);
  validate_impl(c, where, &origins);
  return c;
}

TrainConfig load_train_config(const std::string& path, const std::vector<std::string>& overrides) {
  std::ifstream in(path, std::ios::binary);
  ITRAJ_CHECK(in.good(), "config file '%s' cannot be opened: %s", path.c_str(), std::strerror(errno));
  std::ostringstream ss;
  ss << in.rdbuf();
  ITRAJ_CHECK(!in.bad(), "config file '%s' cannot be read", path.c_str());
  TrainConfig c = parse_train_config(ss.str(), path, overrides);
  c.source_path = path;
  return c;
}

std::string to_yaml(const TrainConfig& config) {
  TrainConfig c = config;  // the slots point into a mutable config
  std::string out = "# interacttraj training config: every key, defaults included (docs/config.md describes them).\n";
  if (!c.source_path.empty()) out += "# read from " + c.source_path + "\n";
  for (const Section& s : kSections) {
    out += std::string(s.name) + ":\n";
    if (s.keys == nullptr) {
      for (const codes::CodeOptionField& f : codes::code_option_fields())
        out += "  " + std::string(f.name) + ": " + codes::code_option_value(c.codes, f.name) + "\n";
      continue;
    }
    for (const Key& k : *s.keys) out += "  " + std::string(k.name) + ": " + slot_text(k.slot(c)) + "\n";
  }
  return out;
}

bool operator==(const TrainConfig& a_in, const TrainConfig& b_in) {
  TrainConfig a = a_in, b = b_in;
  if (!codes::same_code_options(a.codes, b.codes)) return false;
  for (const Section& s : kSections) {
    if (s.keys == nullptr) continue;
    for (const Key& k : *s.keys) {
      if (!slot_equal(k.slot(a), k.slot(b))) return false;
    }
  }
  return true;
}

}  // namespace itraj::config
