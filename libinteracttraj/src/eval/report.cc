// JSON and table output of an evaluation (eval/evaluate.h; keys in docs/evaluation.md).
#include <cmath>
#include <nlohmann/json.hpp>

#include "interacttraj/core/error.h"
#include "interacttraj/eval/evaluate.h"
#include "interacttraj/metrics/mmd.h"

namespace itraj::eval {

using nlohmann::json;

namespace {

// NaN / inf -> null (nlohmann writes non-finite numbers as null too; explicit for clarity).
json number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

double value_or_nan(const std::map<std::string, double>& m, const std::string& k) {
  const auto it = m.find(k);
  return it == m.end() ? std::numeric_limits<double>::quiet_NaN() : it->second;
}

json metrics_object(const metrics::MetricResults& r) {
  json j = json::object();
  for (const char* k : {metrics::kMade, metrics::kMinAde, metrics::kMfde, metrics::kMinFde, metrics::kHd, metrics::kScr,
                        metrics::kScrReal}) {
    j[k] = number(value_or_nan(r.values, k));
  }
  json mmd = json::object();
  for (const auto f : metrics::kAllInitialFeatures) {
    mmd[metrics::to_string(f)] = number(value_or_nan(r.values, std::string("MMD_") + metrics::to_string(f)));
  }
  j["MMD"] = mmd;
  for (const char* k : {metrics::kNumMatched, metrics::kNumUnmatchedReal, metrics::kNumUnmatchedGenerated}) {
    const double v = value_or_nan(r.values, k);
    j[k] = std::isfinite(v) ? json(static_cast<int64_t>(v)) : json(nullptr);
  }
  return j;
}

json group_object(const GroupSummary& g, bool with_scene) {
  json j = {{"ADE", number(g.ade)},
            {"FDE", number(g.fde)},
            {"HD", number(g.hd)},
            {"n_agents", g.n_agents},
            {"n_scenes", g.n_scenes}};
  if (with_scene) {
    json s = json::object();
    for (const auto& [k, v] : g.scene) s[k] = number(v);
    j["scene"] = s;
  }
  return j;
}

std::string fmt(double v, const char* unit = "") {
  if (!std::isfinite(v)) return "-";
  return itraj::format("%.3f%s", v, unit);
}

}  // namespace

std::string to_json(const EvaluationResult& r) {
  json j = metrics_object(r.metrics);
  j["generator"] = r.generator;
  j["variant"] = r.variant;
  j["matching"] = "code_row";
  j["n_scenes"] = r.n_scenes;
  j["n_failed"] = r.n_failed;
  j["failures"] = r.failures;
  json pt = json::object(), pl = json::object(), pi = json::object();
  for (const auto& [k, g] : r.per_type) pt[k] = group_object(g, false);
  for (const auto& [k, g] : r.per_type_label) pl[k] = group_object(g, false);
  for (const auto& [k, g] : r.per_interaction) pi[k] = group_object(g, true);
  j["per_type"] = pt;
  j["per_type_label"] = pl;
  j["per_interaction"] = pi;
  json c = json::object(), cc = json::object();
  for (const auto& [k, f] : r.consistency.fields) {
    c[k] = number(f.fraction());
    cc[k] = {{"agree", f.agree}, {"total", f.total}};
  }
  const FieldAgreement all = r.consistency.overall();
  c["overall"] = number(all.fraction());
  cc["overall"] = {{"agree", all.agree}, {"total", all.total}};
  j["consistency"] = c;
  j["consistency_counts"] = cc;
  if (r.hungarian) {
    json h = metrics_object(*r.hungarian);
    h["matching"] = "hungarian_initial_position";
    j["hungarian"] = h;
  }
  json gc = json::object();
  for (const auto& [k, v] : r.generator_counters) gc[k] = v;
  j["generator_counters"] = gc;
  j["data"] = {{"path", r.data.path},
               {"split", r.data.split},
               {"shards", r.data.shards},
               {"sources", r.data.sources},
               {"converter_version", r.data.converter_version},
               {"scenes_available", r.data.scenes_available}};
  json skipped = json::array();
  for (const auto& k : r.data.skipped) skipped.push_back({{"file", k.file}, {"reason", k.reason}});
  j["skipped"] = skipped;
  j["seconds"] = number(r.seconds);
  return j.dump(2) + "\n";
}

std::string format_table(const EvaluationResult& r) {
  std::string out;
  std::string sources;
  for (const auto& s : r.data.sources) sources += (sources.empty() ? "" : ",") + s;
  out += itraj::format(
      "generator %s, metrics variant %s, %lld scenes evaluated (%lld failed) of %lld in %zu shard(s)%s%s%s\n",
      r.generator.c_str(), r.variant.c_str(), static_cast<long long>(r.n_scenes), static_cast<long long>(r.n_failed),
      static_cast<long long>(r.data.scenes_available), r.data.shards.size(), sources.empty() ? "" : " [",
      sources.c_str(), sources.empty() ? "" : "]");
  for (const auto& k : r.data.skipped)
    out += itraj::format("  skipped shard %s: %s\n", k.file.c_str(), k.reason.c_str());
  auto v = [&](const metrics::MetricResults& m, const char* k) { return value_or_nan(m.values, k); };
  out += "\n  metric        matched by code row";
  if (r.hungarian) out += "   Hungarian (initial position)";
  out += "\n";
  for (const char* k : {metrics::kMade, metrics::kMinAde, metrics::kMfde, metrics::kMinFde, metrics::kHd}) {
    out += itraj::format("  %-12s  %12s m", k, fmt(v(r.metrics, k)).c_str());
    if (r.hungarian) out += itraj::format("   %12s m", fmt(v(*r.hungarian, k)).c_str());
    out += "\n";
  }
  for (const char* k : {metrics::kScr, metrics::kScrReal}) {
    out += itraj::format("  %-12s  %12s  ", k, fmt(v(r.metrics, k)).c_str());
    if (r.hungarian) out += itraj::format("   %12s  ", fmt(v(*r.hungarian, k)).c_str());
    out += "\n";
  }
  for (const auto f : metrics::kAllInitialFeatures) {
    const std::string k = std::string("MMD_") + metrics::to_string(f);
    out += itraj::format("  %-12s  %12s\n", k.c_str(), fmt(v(r.metrics, k.c_str())).c_str());
  }
  auto groups = [&](const char* title, const std::map<std::string, GroupSummary>& m) {
    out += itraj::format("\n  %-20s %8s %8s %10s %10s %10s\n", title, "scenes", "agents", "ADE m", "FDE m", "HD m");
    for (const auto& [k, g] : m) {
      out +=
          itraj::format("  %-20s %8lld %8lld %10s %10s %10s\n", k.c_str(), static_cast<long long>(g.n_scenes),
                        static_cast<long long>(g.n_agents), fmt(g.ade).c_str(), fmt(g.fde).c_str(), fmt(g.hd).c_str());
    }
  };
  groups("per type (Psi)", r.per_type);
  if (!r.per_type_label.empty()) groups("per type (labels)", r.per_type_label);
  groups("per interaction", r.per_interaction);
  out += itraj::format("\n  %-30s %10s %12s\n", "code consistency", "agree", "of");
  for (const auto& [k, f] : r.consistency.fields) {
    out +=
        itraj::format("  %-30s %10s %12lld\n", k.c_str(), fmt(f.fraction()).c_str(), static_cast<long long>(f.total));
  }
  const FieldAgreement all = r.consistency.overall();
  out +=
      itraj::format("  %-30s %10s %12lld\n", "overall", fmt(all.fraction()).c_str(), static_cast<long long>(all.total));
  if (!r.generator_counters.empty()) {
    out += "\n  generator counters:";
    for (const auto& [k, c] : r.generator_counters)
      out += itraj::format(" %s=%lld", k.c_str(), static_cast<long long>(c));
    out += "\n";
  }
  for (const auto& f : r.failures) out += "  failed: " + f + "\n";
  return out;
}

}  // namespace itraj::eval
