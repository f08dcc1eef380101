#include "interacttraj/dataprep/preprocess.h"

#include <glob.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>

#include "interacttraj/core/error.h"
#include "interacttraj/core/progress.h"
#include "interacttraj/core/version.h"
#include "interacttraj/io/shard.h"
#include "interacttraj/io/shard_sequence.h"
#include "interacttraj/sources/womd_reader.h"
#include "source_adapters.h"

namespace fs = std::filesystem;

namespace itraj::dataprep {

void PreprocessOptions::validate() const {
  ITRAJ_CHECK(source == "womd" || source == "sumo" || source == "nuplan",
              "preprocess: --source must be one of womd, sumo, nuplan; found '%s'", source.c_str());
  ITRAJ_CHECK(!output_dir.empty(), "preprocess: --output is required");
  ITRAJ_CHECK(threads >= 1, "preprocess: --threads must be >= 1, found %d", threads);
  ITRAJ_CHECK(scenes_per_shard >= 1, "preprocess: --scenes-per-shard must be >= 1, found %d", scenes_per_shard);
  ITRAJ_CHECK(compression_level >= 0 && compression_level <= 9,
              "preprocess: compression level must be in [0, 9], found %d", compression_level);
  if (source == "womd") {
    ITRAJ_CHECK(!inputs.empty(), "preprocess --source womd: --input FILE_OR_GLOB... is required");
  } else if (source == "sumo") {
    ITRAJ_CHECK(!sumo_net.empty() && !sumo_fcd.empty(),
                "preprocess --source sumo: --net NET.xml and --fcd FCD.xml[.gz] are required");
  } else {
    ITRAJ_CHECK(!nuplan_db.empty() && !nuplan_map.empty(),
                "preprocess --source nuplan: --db LOG.db and --map MAP.gpkg are required");
  }
  window.validate();
}

std::vector<std::string> expand_inputs(const std::vector<std::string>& patterns) {
  std::vector<std::string> out;
  for (const std::string& p : patterns) {
    if (fs::exists(p)) {
      out.push_back(p);
      continue;
    }
    glob_t g{};
    const int rc = ::glob(p.c_str(), 0, nullptr, &g);
    if (rc == 0) {
      for (size_t i = 0; i < g.gl_pathc; ++i) out.emplace_back(g.gl_pathv[i]);
    }
    globfree(&g);
    ITRAJ_CHECK(rc == 0, "preprocess: input '%s' does not exist and matches no file", p.c_str());
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

namespace {

std::string stem_of(const std::string& path) {
  std::string s = fs::path(path).filename().string();
  for (char& c : s) {
    const bool ok =
        (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-' || c == '_' || c == '.';
    if (!ok) c = '_';
  }
  return s;
}

// HDF5 (as Debian builds it) is not thread-safe: every shard operation goes through this lock.
std::mutex& hdf5_mutex() {
  static std::mutex mu;
  return mu;
}

// io::ShardSequence under the process-wide HDF5 lock (input files convert in parallel).
class ShardSink {
 public:
  ShardSink(std::string dir, std::string stem, io::ShardInfo info, int per_shard, int level)
      : shards_(std::move(dir), std::move(stem), std::move(info), per_shard, level) {}
  ~ShardSink() {
    try {
      close();
    } catch (...) {
    }
  }
  void write(const scene::Scene& s) {
    std::lock_guard<std::mutex> lock(hdf5_mutex());
    shards_.write(s);
  }
  void close() {
    std::lock_guard<std::mutex> lock(hdf5_mutex());
    shards_.close();
  }
  std::vector<ShardEntry> entries() const {
    std::vector<ShardEntry> out;
    for (const auto& e : shards_.shards()) out.push_back({e.name, e.scenes});
    return out;
  }

 private:
  io::ShardSequence shards_;
};

struct FileOutcome {
  int64_t records = 0, source_scenes = 0, windows = 0;
  std::vector<ShardEntry> shards;
  std::vector<SkippedRecord> skipped;
};

void write_windows(const scene::Scene& source, const PreprocessOptions& o, ShardSink& sink, FileOutcome& out,
                   const std::string& file) {
  for (int32_t start : scene::window_starts(source, o.window)) {
    scene::Scene w;
    try {
      w = scene::cut_window(source, start, o.window);
    } catch (const Error& e) {
      out.skipped.push_back(
          {file, source.provenance.record_offset, itraj::format("window at step %d: %s", start, e.what())});
      continue;
    }
    sink.write(w);
    out.windows += 1;
  }
}

}  // namespace

PreprocessResult preprocess(const PreprocessOptions& o) {
  o.validate();
  const auto t0 = std::chrono::steady_clock::now();
  fs::create_directories(o.output_dir);
  const fs::path manifest_path = fs::path(o.output_dir) / "manifest.json";
  ITRAJ_CHECK(o.overwrite || !fs::exists(manifest_path),
              "preprocess: '%s' already exists; nothing was changed. HINT: choose another "
              "--output or pass --overwrite",
              manifest_path.string().c_str());

  io::ShardInfo info;
  info.source = o.source;
  info.window = o.window;
  info.converter_version = kVersion;
  info.created_by = o.command_line;

  PreprocessResult result;
  std::vector<std::string> inputs;
  if (o.source == "womd") {
    inputs = expand_inputs(o.inputs);
  } else if (o.source == "sumo") {
    inputs = {o.sumo_fcd};
  } else {
    inputs = {o.nuplan_db};
  }
  std::vector<std::pair<const char*, std::string>> side_inputs;
  if (o.source == "sumo") {
    side_inputs = {{"--net", o.sumo_net},
                   {"--lanechanges", o.sumo_lanechanges},
                   {"--ssm", o.sumo_ssm},
                   {"--routes", o.sumo_routes}};
  } else if (o.source == "nuplan") {
    side_inputs = {{"--map", o.nuplan_map}};
  }
  for (const auto& [flag, path] : side_inputs) {
    ITRAJ_CHECK(path.empty() || fs::exists(path), "preprocess: %s file '%s' does not exist", flag, path.c_str());
  }
  for (const auto& f : inputs) {
    ITRAJ_CHECK(fs::exists(f), "preprocess: input file '%s' does not exist", f.c_str());
    result.bytes_read += static_cast<int64_t>(fs::file_size(f));
  }

  std::vector<FileOutcome> outcomes(inputs.size());
  std::vector<std::string> errors(inputs.size());
  ProgressBar bar("preprocess", o.source == "womd" ? result.bytes_read : 0, o.source == "womd" ? "B" : "windows");

  auto convert_file = [&](size_t k) {
    const std::string& file = inputs[k];
    FileOutcome& out = outcomes[k];
    ShardSink sink(o.output_dir, stem_of(file), info, o.scenes_per_shard, o.compression_level);
    try {
      if (o.source == "womd") {
        int64_t last = 0;
        sources::WomdFileReader reader(file);
        while (auto rec = reader.next()) {
          out.records += 1;
          if (!rec->ok()) {
            out.skipped.push_back({file, rec->offset, rec->skip_reason});
          } else {
            out.source_scenes += 1;
            write_windows(*rec->scene, o, sink, out, file);
          }
          bar.add(rec->offset - last);
          last = rec->offset;
        }
        bar.add(static_cast<int64_t>(fs::file_size(file)) - last);
      } else {
        const WindowSink sink_window = [&](const scene::Scene& w) {
          sink.write(w);
          out.windows += 1;
          bar.add(1);
        };
        const int64_t n = o.source == "sumo" ? convert_sumo(o, sink_window) : convert_nuplan(o, sink_window);
        out.records += n;
        out.source_scenes += n;
      }
    } catch (const Error& e) {
      errors[k] = e.what();
    }
    sink.close();
    out.shards = sink.entries();
  };

  const int nthreads = std::min<int>(o.threads, static_cast<int>(inputs.size()));
  if (nthreads <= 1) {
    for (size_t k = 0; k < inputs.size(); ++k) convert_file(k);
  } else {
    std::atomic<size_t> next{0};
    std::vector<std::thread> pool;
    for (int t = 0; t < nthreads; ++t) {
      pool.emplace_back([&] {
        for (size_t k = next++; k < inputs.size(); k = next++) convert_file(k);
      });
    }
    for (auto& th : pool) th.join();
  }
  bar.finish();

  for (size_t k = 0; k < inputs.size(); ++k) {
    FileOutcome& out = outcomes[k];
    result.records_read += out.records;
    result.source_scenes += out.source_scenes;
    result.scenes_written += out.windows;
    result.shards.insert(result.shards.end(), out.shards.begin(), out.shards.end());
    result.skipped.insert(result.skipped.end(), out.skipped.begin(), out.skipped.end());
    if (!errors[k].empty()) result.skipped.push_back({inputs[k], -1, errors[k]});
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  nlohmann::json m;
  m["schema"] = "interacttraj-manifest";
  m["version"] = 1;
  m["interacttraj_version"] = kVersion;
  m["source"] = o.source;
  m["inputs"] = inputs;
  m["records_read"] = result.records_read;
  m["source_scenes"] = result.source_scenes;
  m["scenes_written"] = result.scenes_written;
  m["bytes_read"] = result.bytes_read;
  m["seconds"] = result.seconds;
  m["command"] = o.command_line;
  m["window"] = {{"window_s", o.window.window_s},
                 {"stride_s", o.window.stride_s},
                 {"max_vehicles", o.window.max_vehicles},
                 {"range_m", o.window.range_m},
                 {"start_s", o.window.start_s}};
  nlohmann::json shards = nlohmann::json::array();
  for (const auto& s : result.shards) shards.push_back({{"path", s.path}, {"scenes", s.scenes}});
  m["shards"] = shards;
  nlohmann::json skipped = nlohmann::json::array();
  for (const auto& s : result.skipped) {
    skipped.push_back({{"file", s.file}, {"offset", s.offset}, {"reason", s.reason}});
  }
  m["skipped"] = skipped;
  const fs::path tmp = manifest_path.string() + ".partial";
  {
    std::ofstream f(tmp);
    ITRAJ_CHECK(f.good(), "preprocess: cannot write '%s'", tmp.string().c_str());
    f << m.dump(2) << "\n";
    ITRAJ_CHECK(f.good(), "preprocess: error writing '%s'", tmp.string().c_str());
  }
  fs::rename(tmp, manifest_path);
  return result;
}

}  // namespace itraj::dataprep
