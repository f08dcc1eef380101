#include "source_adapters.h"

#include "interacttraj/core/error.h"

namespace itraj::dataprep {

// TEMPORARY until the SUMO and nuPlan readers land (same session).
std::vector<scene::Scene> read_sumo_for_preprocess(const PreprocessOptions&) {
  ITRAJ_FAIL("preprocess: the SUMO reader is not built in");
}
std::vector<scene::Scene> read_nuplan_for_preprocess(const PreprocessOptions&) {
  ITRAJ_FAIL("preprocess: the nuPlan reader is not built in");
}

}  // namespace itraj::dataprep
