// The map library: build (windows -> map-only shard + JSON index) and retrieval.
#include "interacttraj/mapgen/library.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "interacttraj/codes/extractor.h"
#include "interacttraj/codes/options_io.h"
#include "interacttraj/core/error.h"
#include "interacttraj/core/progress.h"
#include "interacttraj/core/version.h"
#include "interacttraj/geometry/polyline.h"
#include "interacttraj/io/shard.h"
#include "interacttraj/io/unreadable_scenes.h"
#include "interacttraj/scene/window.h"

namespace itraj::mapgen {

namespace fs = std::filesystem;
using codes::CodeOptions;
using codes::MapCode;
using nlohmann::json;

namespace {

constexpr size_t kMaxSkipReasons = 10;

void check_weights(const MapCodeWeights& w) {
  for (size_t j = 0; j < w.size(); ++j) {
    ITRAJ_CHECK(std::isfinite(w[j]) && w[j] >= 0,
                "map code weights: weight %zu must be a finite value >= 0, "
                "found %g",
                j, w[j]);
  }
}

// The map-code fields of CodeOptions (codes/options_io.h's table), by name: the index records
// them as JSON numbers (doubles) and integers.
json options_to_json(const CodeOptions& o) {
  json j = json::object();
  for (const codes::CodeOptionField& f : codes::code_option_fields()) {
    if (!f.map_code) continue;
    switch (f.type) {
      case codes::CodeOptionType::kDouble:
        j[f.name] = o.*(f.double_member);
        break;
      case codes::CodeOptionType::kInt:
        j[f.name] = o.*(f.int_member);
        break;
      case codes::CodeOptionType::kBool:
        j[f.name] = o.*(f.bool_member);
        break;
    }
  }
  return j;
}

CodeOptions options_from_json(const json& j, const std::string& where) {
  ITRAJ_CHECK(j.is_object(), "%s: \"code_options\" must be an object", where.c_str());
  CodeOptions o;
  for (const codes::CodeOptionField& f : codes::code_option_fields()) {
    if (!f.map_code) continue;
    const bool present = j.contains(f.name);
    switch (f.type) {
      case codes::CodeOptionType::kDouble:
        ITRAJ_CHECK(present && j[f.name].is_number(), "%s: code_options.%s is missing or not a number", where.c_str(),
                    f.name);
        o.*(f.double_member) = j[f.name].get<double>();
        break;
      case codes::CodeOptionType::kInt:
        ITRAJ_CHECK(present && j[f.name].is_number_integer(), "%s: code_options.%s is missing or not an integer",
                    where.c_str(), f.name);
        o.*(f.int_member) = j[f.name].get<int>();
        break;
      case codes::CodeOptionType::kBool:
        ITRAJ_CHECK(present && j[f.name].is_boolean(), "%s: code_options.%s is missing or not a boolean", where.c_str(),
                    f.name);
        o.*(f.bool_member) = j[f.name].get<bool>();
        break;
    }
  }
  try {
    o.validate();
  } catch (const Error& e) {
    ITRAJ_FAIL("%s: %s", where.c_str(), e.what());
  }
  return o;
}

std::string code_string(const MapCode& c) {
  const auto a = c.to_array();
  return format("[%d, %d, %d, %d, %d, %d]", a[0], a[1], a[2], a[3], a[4], a[5]);
}

// The map-only scene stored in the library: the map, the ego's step-0 state, one step.
scene::Scene map_only(const scene::Scene& w) {
  scene::Scene m;
  m.dt_s = w.dt_s;
  m.num_steps = 1;
  if (!w.timestamps_s.empty()) m.timestamps_s = {w.timestamps_s.front()};
  scene::Agent ego = w.ego();
  ego.states.resize(1);
  m.agents.push_back(std::move(ego));
  m.ego_index = 0;
  m.current_time_index = 0;
  m.map = w.map;
  if (!w.signals.empty()) m.signals = {w.signals.front()};
  m.frame = scene::FrameKind::kEgoAtWindowStart;
  m.provenance = w.provenance;
  return m;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  ITRAJ_CHECK(in.good(), "map library index '%s' cannot be opened", path.c_str());
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

const json& field(const json& obj, const char* name, const std::string& where) {
  ITRAJ_CHECK(obj.is_object() && obj.contains(name), "%s: missing field \"%s\"", where.c_str(), name);
  return obj[name];
}

std::string string_field(const json& obj, const char* name, const std::string& where) {
  const json& v = field(obj, name, where);
  ITRAJ_CHECK(v.is_string(), "%s: field \"%s\" must be a string", where.c_str(), name);
  return v.get<std::string>();
}

int64_t int_field(const json& obj, const char* name, const std::string& where) {
  const json& v = field(obj, name, where);
  ITRAJ_CHECK(v.is_number_integer(), "%s: field \"%s\" must be an integer", where.c_str(), name);
  return v.get<int64_t>();
}

}  // namespace

double map_code_distance(const MapCode& a, const MapCode& b, const MapCodeWeights& w, const CodeOptions& o) {
  check_weights(w);
  const auto x = a.to_array(), y = b.to_array();
  double d = 0.0;
  for (int j = 0; j < codes::kMapCodeLength; ++j) {
    if (j == 4 && (a.has_intersection() != b.has_intersection())) {
      d += w[4] * (o.max_intersection_distance_bin() + 1);
    } else {
      d += w[static_cast<size_t>(j)] * std::abs(x[static_cast<size_t>(j)] - y[static_cast<size_t>(j)]);
    }
  }
  return d;
}

double retrieval_distance(const MapCode& want, const MapCode& have, const MapCodeWeights& w, const CodeOptions& o) {
  MapCode moved = have;
  moved.ego_lane = std::max(1, std::min(want.ego_lane, have.same_direction_lanes));
  return map_code_distance(want, moved, w, o);
}

// ---- Building -----------------------------------------------------------------------------------

LibraryBuildReport build_map_library(const std::vector<std::string>& inputs, const std::string& output_dir,
                                     const LibraryBuildOptions& opt) {
  opt.codes.validate();
  ITRAJ_CHECK(!inputs.empty(), "build_map_library: no input shards given");
  ITRAJ_CHECK(!output_dir.empty(), "build_map_library: the output library directory is empty");
  std::vector<std::string> shards;
  for (const std::string& in : inputs) {
    const auto found = io::list_shards(in);
    ITRAJ_CHECK(!found.empty(), "'%s' holds no shard files (*.h5)", in.c_str());
    shards.insert(shards.end(), found.begin(), found.end());
  }
  ITRAJ_CHECK(opt.on_bad_shard == "error" || opt.on_bad_shard == "skip",
              "build_map_library: on_bad_shard must be 'error' or 'skip', found '%s'", opt.on_bad_shard.c_str());
  LibraryBuildReport rep;
  int64_t total = 0;
  scene::WindowOptions window;
  {
    bool first = true;
    std::vector<std::string> readable;
    for (const std::string& p : shards) {
      try {
        const io::ShardReader r(p);
        total += r.num_scenes();
        if (first) window = r.info().window;
        first = false;
        readable.push_back(p);
      } catch (const Error& e) {
        ITRAJ_CHECK(opt.on_bad_shard == "skip",
                    "build_map_library: cannot read shard %s: %s (--on-bad-shard skip "
                    "builds the library from the other shards)",
                    p.c_str(), e.what());
        rep.skipped_shards.emplace_back(p, e.what());
      }
    }
    shards = std::move(readable);
  }
  rep.shards = static_cast<int64_t>(shards.size());
  ITRAJ_CHECK(!shards.empty(), "build_map_library: no input shard could be read (%zu skipped)",
              rep.skipped_shards.size());
  if (opt.max_maps >= 0) total = std::min(total, opt.max_maps);

  std::error_code ec;
  fs::create_directories(output_dir, ec);
  ITRAJ_CHECK(!ec && fs::is_directory(output_dir), "cannot create the map library directory '%s': %s",
              output_dir.c_str(), ec ? ec.message().c_str() : "not a directory");
  const std::string maps_path = (fs::path(output_dir) / kLibraryMapsFile).string();
  const std::string index_path = (fs::path(output_dir) / kLibraryIndexFile).string();

  io::ShardInfo info;
  info.source = "map-library";
  info.window = window;
  info.created_by = opt.created_by;
  json entries = json::array();
  {
    io::ShardWriter writer(maps_path, info, opt.compression_level);
    ProgressBar bar("maps", opt.progress ? total : 0, "win");
    bool done = false;
    for (const std::string& p : shards) {
      if (done) break;
      const io::ShardReader r(p);
      if (opt.progress) bar.set_status(fs::path(p).filename().string());
      io::UnreadableScenes unreadable;  // scenes of this shard that could not be read (skip)
      for (int64_t i = 0; i < r.num_scenes(); ++i) {
        if (opt.max_maps >= 0 && rep.maps >= opt.max_maps) {
          done = true;
          break;
        }
        ++rep.scenes_seen;
        scene::Scene w;
        try {
          w = r.read(i);
        } catch (const Error& e) {
          // A damaged shard (a checksum mismatch, a corrupt layout): stop, or leave its
          // unreadable scenes out and list the shard.
          ITRAJ_CHECK(opt.on_bad_shard == "skip",
                      "build_map_library: cannot read %s scene %lld: %s (--on-bad-shard "
                      "skip builds the library from the rest)",
                      p.c_str(), static_cast<long long>(i), e.what());
          unreadable.add(p, i, e.what());
          if (opt.progress) bar.add();
          continue;
        }
        MapCode code;
        codes::MapAnalysis an;
        try {
          ITRAJ_CHECK(!w.agents.empty() && w.ego_index >= 0 && w.ego_index < static_cast<int32_t>(w.agents.size()) &&
                          !w.ego().states.empty() && w.ego().states[0].valid,
                      "the ego is not valid at step 0");
          w = scene::in_ego_frame(std::move(w));
          code = codes::extract_map_code(w, opt.codes, &an);
        } catch (const Error& e) {
          ++rep.skipped;
          if (rep.skip_reasons.size() < kMaxSkipReasons)
            rep.skip_reasons.push_back(format("%s scene %lld: %s", p.c_str(), static_cast<long long>(i), e.what()));
          if (opt.progress) bar.add();
          continue;
        }
        writer.write(map_only(w));
        json e = json::object();
        e["code"] = code.to_array();
        e["source"] = w.provenance.source;
        e["scenario_id"] = w.provenance.scenario_id;
        e["file"] = p;
        e["scene"] = i;
        e["window_start"] = w.provenance.window_start;
        e["ego_lane_id"] = an.ego_lane_id;
        entries.push_back(std::move(e));
        ++rep.maps;
        ++rep.histogram[code.to_array()];
        if (opt.progress) bar.add();
      }
      for (auto& s : unreadable.summaries()) rep.skipped_shards.push_back(std::move(s));
    }
    bar.finish();
    writer.close();
  }
  if (rep.maps == 0) {
    fs::remove(maps_path, ec);
    ITRAJ_FAIL("no map could be stored from %lld scene(s) of %lld shard(s) (first: '%s')%s%s",
               static_cast<long long>(rep.scenes_seen), static_cast<long long>(rep.shards), shards.front().c_str(),
               rep.skip_reasons.empty() ? "" : ": ", rep.skip_reasons.empty() ? "" : rep.skip_reasons.front().c_str());
  }
  json index = json::object();
  index["format"] = kLibraryFormat;
  index["version"] = kLibraryVersion;
  index["maps_file"] = kLibraryMapsFile;
  index["num_maps"] = rep.maps;
  index["interacttraj_version"] = kVersion;
  index["created_by"] = opt.created_by;
  index["code_options"] = options_to_json(opt.codes);
  const std::string partial = index_path + ".partial";
  {
    std::ofstream out(partial, std::ios::binary | std::ios::trunc);
    ITRAJ_CHECK(out.good(), "cannot write the map library index '%s'", partial.c_str());
    // One header field per line, then one line per map (greppable, diffable).
    const auto dump = [](const json& v) { return v.dump(-1, ' ', false, json::error_handler_t::replace); };
    out << "{\n";
    for (auto it = index.begin(); it != index.end(); ++it)
      out << " " << dump(it.key()) << ": " << dump(it.value()) << ",\n";
    out << " \"maps\": [";
    for (size_t i = 0; i < entries.size(); ++i) out << (i ? ",\n  " : "\n  ") << dump(entries[i]);
    out << "\n ]\n}\n";
    out.close();
    ITRAJ_CHECK(out.good(), "writing the map library index '%s' failed (disk full?)", partial.c_str());
  }
  fs::rename(partial, index_path, ec);
  ITRAJ_CHECK(!ec, "cannot rename '%s' to '%s': %s", partial.c_str(), index_path.c_str(), ec.message().c_str());
  return rep;
}

// ---- Retrieval ----------------------------------------------------------------------------------

struct MapLibrary::Impl {
  std::string path;
  std::string index_path;
  CodeOptions options;
  std::vector<LibraryEntry> entries;
  std::unique_ptr<io::ShardReader> reader;
};

MapLibrary::MapLibrary(const std::string& dir) : impl_(std::make_unique<Impl>()) {
  impl_->path = dir;
  ITRAJ_CHECK(fs::exists(dir), "map library '%s' does not exist", dir.c_str());
  ITRAJ_CHECK(fs::is_directory(dir),
              "map library '%s' is not a directory (a library is a directory holding "
              "%s and %s, written by build-map-library)",
              dir.c_str(), kLibraryIndexFile, kLibraryMapsFile);
  const std::string ip = (fs::path(dir) / kLibraryIndexFile).string();
  impl_->index_path = ip;
  ITRAJ_CHECK(fs::exists(ip), "map library index '%s' does not exist (is '%s' a map library?)", ip.c_str(),
              dir.c_str());
  json index;
  try {
    index = json::parse(read_text(ip));
  } catch (const json::exception& e) {
    ITRAJ_FAIL("map library index '%s' is not valid JSON: %s", ip.c_str(), e.what());
  }
  const std::string where = "map library index '" + ip + "'";
  ITRAJ_CHECK(index.is_object(), "%s: expected a JSON object", where.c_str());
  const std::string fmt = string_field(index, "format", where);
  ITRAJ_CHECK(fmt == kLibraryFormat, "%s: format is \"%s\", expected \"%s\"", where.c_str(), fmt.c_str(),
              kLibraryFormat);
  const int64_t version = int_field(index, "version", where);
  ITRAJ_CHECK(version == kLibraryVersion,
              "%s: version %lld is not supported (this build reads version %d; "
              "rebuild the library with build-map-library)",
              where.c_str(), static_cast<long long>(version), kLibraryVersion);
  impl_->options = options_from_json(field(index, "code_options", where), where);
  const json& maps = field(index, "maps", where);
  ITRAJ_CHECK(maps.is_array(), "%s: \"maps\" must be an array", where.c_str());
  const int64_t num = int_field(index, "num_maps", where);
  ITRAJ_CHECK(num == static_cast<int64_t>(maps.size()), "%s: num_maps is %lld but \"maps\" has %zu entries",
              where.c_str(), static_cast<long long>(num), maps.size());
  ITRAJ_CHECK(!maps.empty(), "%s: the library holds no maps", where.c_str());
  for (size_t i = 0; i < maps.size(); ++i) {
    const std::string ew = format("%s, maps[%zu]", where.c_str(), i);
    const json& m = maps[i];
    ITRAJ_CHECK(m.is_object(), "%s: expected an object", ew.c_str());
    const json& c = field(m, "code", ew);
    ITRAJ_CHECK(c.is_array() && c.size() == static_cast<size_t>(codes::kMapCodeLength),
                "%s: \"code\" must be an array of %d integers", ew.c_str(), codes::kMapCodeLength);
    std::array<int, codes::kMapCodeLength> a{};
    for (size_t j = 0; j < a.size(); ++j) {
      ITRAJ_CHECK(c[j].is_number_integer(), "%s: code[%zu] must be an integer", ew.c_str(), j);
      a[j] = c[j].get<int>();
    }
    LibraryEntry e;
    e.code = MapCode::from_array(a);
    ITRAJ_CHECK(e.code.same_direction_lanes >= 1 && e.code.ego_lane >= 1 && e.code.intersection_distance >= -1 &&
                    e.code.opposite_lanes >= 0 && e.code.perpendicular_up_lanes >= 0 &&
                    e.code.perpendicular_down_lanes >= 0,
                "%s: code %s is not a map code", ew.c_str(), code_string(e.code).c_str());
    e.source = string_field(m, "source", ew);
    e.scenario_id = string_field(m, "scenario_id", ew);
    e.file = string_field(m, "file", ew);
    e.scene = int_field(m, "scene", ew);
    e.window_start = static_cast<int32_t>(int_field(m, "window_start", ew));
    e.ego_lane_id = int_field(m, "ego_lane_id", ew);
    impl_->entries.push_back(std::move(e));
  }
  const std::string maps_file = string_field(index, "maps_file", where);
  const std::string mp = (fs::path(dir) / maps_file).string();
  ITRAJ_CHECK(fs::exists(mp), "map library maps file '%s' does not exist (named by '%s')", mp.c_str(), ip.c_str());
  impl_->reader = std::make_unique<io::ShardReader>(mp);
  ITRAJ_CHECK(impl_->reader->num_scenes() == num,
              "map library '%s': the index '%s' lists %lld maps but '%s' holds "
              "%lld scenes",
              dir.c_str(), ip.c_str(), static_cast<long long>(num), mp.c_str(),
              static_cast<long long>(impl_->reader->num_scenes()));
}

MapLibrary::~MapLibrary() = default;
MapLibrary::MapLibrary(MapLibrary&&) noexcept = default;
MapLibrary& MapLibrary::operator=(MapLibrary&&) noexcept = default;

int64_t MapLibrary::size() const { return static_cast<int64_t>(impl_->entries.size()); }
const std::vector<LibraryEntry>& MapLibrary::entries() const { return impl_->entries; }
const CodeOptions& MapLibrary::options() const { return impl_->options; }
const std::string& MapLibrary::path() const { return impl_->path; }

scene::Map MapLibrary::map(int64_t i) const {
  ITRAJ_CHECK(i >= 0 && i < size(), "map library '%s': map %lld is out of range [0, %lld)", impl_->path.c_str(),
              static_cast<long long>(i), static_cast<long long>(size()));
  return impl_->reader->read(i).map;
}

std::vector<std::pair<int64_t, double>> MapLibrary::ranked(const MapCode& want, int64_t k,
                                                           const MapCodeWeights& weights) const {
  check_weights(weights);
  std::vector<std::pair<int64_t, double>> all;
  all.reserve(impl_->entries.size());
  for (size_t i = 0; i < impl_->entries.size(); ++i) {
    all.emplace_back(static_cast<int64_t>(i),
                     retrieval_distance(want, impl_->entries[i].code, weights, impl_->options));
  }
  std::stable_sort(all.begin(), all.end(), [](const auto& a, const auto& b) { return a.second < b.second; });
  if (k >= 0 && static_cast<size_t>(k) < all.size()) all.resize(static_cast<size_t>(k));
  return all;
}

RetrievedMap MapLibrary::nearest(const MapCode& want, const MapCodeWeights& weights) const {
  const auto best = ranked(want, 1, weights);
  ITRAJ_ASSERT(!best.empty());  // the constructor refuses an empty library
  return retrieve(best.front().first, want, weights);
}

RetrievedMap MapLibrary::retrieve(int64_t i, const MapCode& want, const MapCodeWeights& weights) const {
  ITRAJ_CHECK(i >= 0 && i < size(), "map library '%s': map %lld is out of range [0, %lld)", impl_->path.c_str(),
              static_cast<long long>(i), static_cast<long long>(size()));
  const CodeOptions& o = impl_->options;
  scene::Scene s = scene::in_ego_frame(impl_->reader->read(i));
  codes::MapAnalysis an;
  const MapCode stored = codes::extract_map_code(s, o, &an);
  RetrievedMap out;
  out.index = i;
  out.entry = impl_->entries[static_cast<size_t>(i)];
  out.library_code = out.entry.code;
  out.ranking_distance = retrieval_distance(want, out.library_code, weights, o);
  out.code = stored;
  out.distance = map_code_distance(want, stored, weights, o);

  // The ego-lane move: the origin goes to the foot of the perpendicular from the ego onto lane
  // `target` of the ego road (as Psi's cross-section found it, right to left), heading along it.
  const int target = std::max(1, std::min(want.ego_lane, stored.same_direction_lanes));
  if (target != stored.ego_lane && static_cast<int>(an.same_direction_lanes.size()) >= target) {
    const int64_t lane_id = an.same_direction_lanes[static_cast<size_t>(target - 1)];
    const scene::Lane* lane = nullptr;
    for (const scene::Lane& l : s.map.lanes) {
      if (l.id == lane_id) lane = &l;
    }
    if (lane_id >= 0 && lane != nullptr && lane->centerline.size() >= 2) {
      const auto foot = geometry::project_onto(lane->centerline, {0.0, 0.0});
      const geometry::PolylinePose pose = geometry::interpolate_at(lane->centerline, foot->arc_length_m);
      const geometry::Transform2d tf = geometry::Transform2d::into_frame(pose.point, pose.heading_rad);
      scene::Scene moved = scene::transform_scene(s, tf);
      scene::AgentState& z = moved.agents[static_cast<size_t>(moved.ego_index)].states[0];
      z.x_m = z.y_m = z.heading_rad = 0.0;
      const MapCode code = codes::extract_map_code(moved, o);
      const double d = map_code_distance(want, code, weights, o);
      if (d <= out.distance) {
        out.map = std::move(moved.map);
        out.code = code;
        out.distance = d;
        out.shifted = true;
        out.transform = tf;
        return out;
      }
    }
  }
  out.map = std::move(s.map);
  return out;
}

}  // namespace itraj::mapgen
