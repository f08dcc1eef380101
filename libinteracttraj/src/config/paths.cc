// Finding a config file by name and turning a split's entries into shard files.
#include <glob.h>

#include <algorithm>
#include <filesystem>

#include "interacttraj/config/train_config.h"
#include "interacttraj/core/error.h"

#ifndef ITRAJ_SOURCE_DIR
#define ITRAJ_SOURCE_DIR ""
#endif

namespace itraj::config {

namespace {

namespace fs = std::filesystem;

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

bool is_file(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec);
}

bool is_dir(const fs::path& p) {
  std::error_code ec;
  return fs::is_directory(p, ec);
}

// A finished shard: "*.h5" (a writer's "*.h5.partial" is not one).
bool is_shard_name(const fs::path& p) { return p.extension() == ".h5"; }

// Every shard directly inside `dir`.
std::vector<std::string> shards_in(const fs::path& dir) {
  std::vector<std::string> out;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    if (is_shard_name(it->path()) && is_file(it->path())) out.push_back(it->path().string());
  }
  return out;
}

bool has_glob_chars(const std::string& s) { return s.find_first_of("*?[") != std::string::npos; }

}  // namespace

std::string resolve_config_path(const std::string& name_or_path) {
  ITRAJ_CHECK(!name_or_path.empty(),
              "config: no config file given (a path, or a name such as 'womd' for "
              "configs/womd.yaml)");
  std::error_code ec;
  if (fs::exists(name_or_path, ec)) {
    ITRAJ_CHECK(!is_dir(name_or_path), "config '%s' is a directory; expected a YAML file", name_or_path.c_str());
    return name_or_path;
  }
  ITRAJ_CHECK(name_or_path.find('/') == std::string::npos,
              "config file '%s' does not exist (a name without '/' is looked up in configs/)", name_or_path.c_str());
  std::vector<std::string> names = {name_or_path};
  if (!ends_with(name_or_path, ".yaml") && !ends_with(name_or_path, ".yml")) names.push_back(name_or_path + ".yaml");
  std::vector<std::string> bases = {"configs"};
  const std::string source_dir = ITRAJ_SOURCE_DIR;
  if (!source_dir.empty()) bases.push_back((fs::path(source_dir) / "configs").string());
  std::vector<std::string> tried;
  for (const std::string& base : bases) {
    for (const std::string& n : names) {
      const std::string candidate = (fs::path(base) / n).string();
      if (is_file(candidate)) return candidate;
      tried.push_back(candidate);
    }
  }
  std::string list;
  for (const std::string& t : tried) list += (list.empty() ? "" : ", ") + t;
  ITRAJ_FAIL(
      "config '%s' not found; tried: %s (a bare name is looked up as configs/<name>[.yaml] under the "
      "current directory, then under the source tree's configs/)",
      name_or_path.c_str(), list.c_str());
}

std::vector<std::string> expand_shards(const std::vector<std::string>& entries, const std::string& split,
                                       const std::string& where) {
  std::vector<std::string> out;
  for (const std::string& entry : entries) {
    std::vector<std::string> found;
    std::string why;
    if (is_dir(entry)) {
      found = shards_in(entry);
      why = "it is a directory with no *.h5 file directly inside";
    } else if (is_file(entry)) {
      found.push_back(entry);
    } else if (has_glob_chars(entry)) {
      glob_t g{};
      const int rc = ::glob(entry.c_str(), 0, nullptr, &g);
      size_t matches = 0;
      if (rc == 0) {
        matches = g.gl_pathc;
        for (size_t i = 0; i < g.gl_pathc; ++i) {
          const fs::path p = g.gl_pathv[i];
          if (is_dir(p)) {
            const auto inside = shards_in(p);
            found.insert(found.end(), inside.begin(), inside.end());
          } else if (is_shard_name(p) && is_file(p)) {
            found.push_back(p.string());
          }
        }
      }
      ::globfree(&g);
      ITRAJ_CHECK(rc == 0 || rc == GLOB_NOMATCH, "%s: data.%s: the glob '%s' could not be expanded (%s)", where.c_str(),
                  split.c_str(), entry.c_str(), rc == GLOB_NOSPACE ? "out of memory" : "a directory could not be read");
      why = matches == 0 ? "the glob matches nothing"
                         : format(
                               "the glob matches %zu path(s) but no *.h5 shard (directly inside a matched directory "
                               "or matched itself)",
                               matches);
    } else {
      why = "no such file or directory";
    }
    ITRAJ_CHECK(!found.empty(), "%s: data.%s: '%s' matches no shard: %s", where.c_str(), split.c_str(), entry.c_str(),
                why.c_str());
    out.insert(out.end(), found.begin(), found.end());
  }
  for (std::string& p : out) p = fs::path(p).lexically_normal().string();
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

}  // namespace itraj::config
