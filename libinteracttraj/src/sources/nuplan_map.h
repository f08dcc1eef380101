// Internal to the nuPlan reader: helpers shared by nuplan_map.cc and nuplan_reader.cc.
#pragma once

#include "interacttraj/scene/scene.h"

namespace itraj::sources::nuplan_detail {

/// Drops every entry/exit link to a lane id that is not in `map`, and sorts and de-duplicates
/// the remaining links.
void prune_lane_links(scene::Map* map);

}  // namespace itraj::sources::nuplan_detail
