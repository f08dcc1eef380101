// Internal: how preprocess.cc reaches the SUMO and nuPlan readers (one source scene per
// simulated run / per nuPlan scene).
#pragma once

#include <vector>

#include "interacttraj/scene/scene.h"
#include "interacttraj/dataprep/preprocess.h"

namespace itraj::dataprep {

std::vector<scene::Scene> read_sumo_for_preprocess(const PreprocessOptions& o);
std::vector<scene::Scene> read_nuplan_for_preprocess(const PreprocessOptions& o);

}  // namespace itraj::dataprep
