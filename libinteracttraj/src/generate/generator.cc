// The generator registry and the baseline's Generator adapter (generate/generator.h).
#include "interacttraj/generate/generator.h"

#include <mutex>

#include "interacttraj/core/error.h"
#include "interacttraj/generate/baseline.h"

namespace itraj::generate {

namespace {

class BaselineGenerator final : public Generator {
 public:
  explicit BaselineGenerator(const GeneratorConfig& config) : codes_(config.codes) {
    codes_.validate();
    if (!config.params.empty()) {
      ITRAJ_FAIL("generator 'baseline' takes no parameters, found '%s'", config.params.begin()->first.c_str());
    }
  }
  [[nodiscard]] std::string name() const override { return "baseline"; }

  // Only the real scene's time grid and provenance are read (never its trajectories).
  [[nodiscard]] scene::Scene generate(const codes::SceneCodes& codes, const scene::Map& map,
                                      const scene::Scene* real) override {
    BaselineOptions o;
    if (real != nullptr) {
      o.dt_s = real->dt_s;
      o.num_steps = real->num_steps;
    }
    scene::Scene s = generate_baseline(codes, map, codes_, o, &report_);
    if (real != nullptr) {
      s.provenance = real->provenance;
      s.provenance.source = "generated";
    }
    return s;
  }

  [[nodiscard]] std::map<std::string, int64_t> last_counters() const override {
    return {{"free_placements", report_.num_free()},
            {"turns_not_found", report_.num_turns_not_found()},
            {"lane_changes_without_neighbor", report_.num_missing_neighbors()},
            {"overlapping_starts", report_.num_overlapping_starts()},
            {"bins_not_preserved", report_.num_bins_not_preserved()},
            {"types_not_reproduced", report_.num_types_not_reproduced()},
            {"vehicles", static_cast<int64_t>(report_.vehicles.size())}};
  }

 private:
  codes::CodeOptions codes_;
  BaselineReport report_;
};

struct Entry {
  std::string description;
  GeneratorFactory factory;
};

struct Registry {
  std::mutex mu;
  std::map<std::string, Entry> entries;
  Registry() {
    entries["baseline"] = {"codes-only baseline: lane snapping, lane-graph routes, bin-centre speeds (no learning)",
                           [](const GeneratorConfig& c) { return std::make_unique<BaselineGenerator>(c); }};
  }
};

Registry& registry() {
  static Registry r;
  return r;
}

}  // namespace

void register_generator(const std::string& name, const std::string& description, GeneratorFactory factory) {
  ITRAJ_CHECK(!name.empty(), "register_generator: the name must not be empty");
  ITRAJ_CHECK(static_cast<bool>(factory), "register_generator: generator '%s' has no factory", name.c_str());
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mu);
  ITRAJ_CHECK(r.entries.count(name) == 0, "register_generator: a generator named '%s' is already registered",
              name.c_str());
  r.entries[name] = {description, std::move(factory)};
}

std::vector<std::string> generator_names() {
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mu);
  std::vector<std::string> out;
  for (const auto& [name, e] : r.entries) out.push_back(name);
  return out;
}

std::string describe_generators() {
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mu);
  std::string out;
  for (const auto& [name, e] : r.entries) out += name + ": " + e.description + "\n";
  return out;
}

std::unique_ptr<Generator> make_generator(const std::string& name, const GeneratorConfig& config) {
  GeneratorFactory factory;
  {
    Registry& r = registry();
    std::lock_guard<std::mutex> lock(r.mu);
    const auto it = r.entries.find(name);
    if (it == r.entries.end()) {
      std::string names;
      for (const auto& [n, e] : r.entries) names += (names.empty() ? "" : ", ") + n;
      ITRAJ_FAIL("unknown generator '%s'; registered generators: %s", name.c_str(), names.c_str());
    }
    factory = it->second.factory;
  }
  std::unique_ptr<Generator> g = factory(config);
  ITRAJ_CHECK(g != nullptr, "generator '%s': its factory returned nothing", name.c_str());
  return g;
}

}  // namespace itraj::generate
