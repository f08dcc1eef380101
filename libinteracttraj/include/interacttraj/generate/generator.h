// The generator interface: codes + a map in, a window Scene out. The codes-only baseline
// (baseline.h) is one; the learned decoder plugs into the same interface and the same registry, so
// `evaluate --generator NAME` runs either.
//
// Contract of generate() (what the evaluator relies on):
//   * the result is a window (FrameKind::kEgoAtWindowStart) in the frame of `map`, with one agent
//     per code row in row order: agent i belongs to codes.vehicles[i], agent 0 is the ego;
//   * when real_for_context is given, the result uses its time grid (dt_s, num_steps). Nothing else
//     of the real scene may be used by a generator that is being evaluated (the baseline reads only
//     the grid and the provenance);
//   * errors in the codes are itraj::Error.
// Threads: an instance is used by one thread at a time; the evaluator makes one per thread with the
// factory. The registry itself is thread-safe.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "interacttraj/codes/code_book.h"
#include "interacttraj/codes/codes.h"
#include "interacttraj/scene/scene.h"

namespace itraj::generate {

class Generator {
 public:
  virtual ~Generator() = default;
  [[nodiscard]] virtual std::string name() const = 0;
  [[nodiscard]] virtual scene::Scene generate(const codes::SceneCodes& codes, const scene::Map& map,
                                              const scene::Scene* real_for_context) = 0;
  /// Counters of the last generate() call (e.g. the baseline's "free_placements"); summed over
  /// scenes by the evaluator and reported. Default: none.
  [[nodiscard]] virtual std::map<std::string, int64_t> last_counters() const { return {}; }
};

/// What a factory gets: the code options (the same ones the evaluator's Psi uses) and free-form
/// generator parameters ("key" -> "value", e.g. a checkpoint path). A generator rejects
/// parameters it does not know with an itraj::Error listing the ones it knows.
struct GeneratorConfig {
  codes::CodeOptions codes;
  std::map<std::string, std::string> params;
};

using GeneratorFactory = std::function<std::unique_ptr<Generator>(const GeneratorConfig&)>;

/// Adds a generator under `name`. Throws itraj::Error when the name is taken or empty.
/// "baseline" is always registered.
void register_generator(const std::string& name, const std::string& description, GeneratorFactory factory);
/// Registered names, sorted.
[[nodiscard]] std::vector<std::string> generator_names();
/// One line per generator: "name: description".
[[nodiscard]] std::string describe_generators();
/// A new instance. Unknown name: itraj::Error listing the registered names.
[[nodiscard]] std::unique_ptr<Generator> make_generator(const std::string& name, const GeneratorConfig& config = {});

}  // namespace itraj::generate
