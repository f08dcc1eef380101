// Writes a small seed corpus for womd_tfrecord_fuzz from the real WOMD fixture: the fixture's
// scenario cut down to a few steps, tracks and map features of every kind (valid scenarios of a
// few KB, so the fuzzer mutates fast and starts from inputs that reach every conversion branch),
// each as a framed TFRecord (routes 0 and 2) and as a raw payload (route 1).
//   make_womd_seeds FIXTURE.tfrecord OUT_DIR
#include <cstdio>
#include <fstream>
#include <map>
#include <string>

#include "interacttraj/sources/crc32c.h"
#include "interacttraj/sources/tfrecord.h"
#include "womd_scenario.pb.h"

namespace {

using itraj::sources::masked_crc32c;

std::string le(uint64_t v, int bytes) {
  std::string s;
  for (int i = 0; i < bytes; ++i) s.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
  return s;
}
std::string frame(const std::string& p) {
  const std::string len = le(p.size(), 8);
  return len + le(masked_crc32c(len.data(), 8), 4) + p + le(masked_crc32c(p.data(), p.size()), 4);
}

template <class Points>
void trim_points(Points* pts, int keep) {
  while (pts->size() > keep) pts->RemoveLast();
}

/// The scenario cut to `steps` steps, `tracks` tracks (the SDC last) and `per_kind` features of
/// each map kind with at most 6 points each.
itraj::womd::Scenario cut(const itraj::womd::Scenario& in, int steps, int tracks, int per_kind) {
  itraj::womd::Scenario out;
  out.set_scenario_id(in.scenario_id());
  for (int t = 0; t < steps && t < in.timestamps_seconds_size(); ++t)
    out.add_timestamps_seconds(in.timestamps_seconds(t));
  for (int i = 0; i + 1 < tracks && i < in.tracks_size(); ++i) *out.add_tracks() = in.tracks(i);
  *out.add_tracks() = in.tracks(in.sdc_track_index());
  for (auto& tr : *out.mutable_tracks()) trim_points(tr.mutable_states(), steps);
  out.set_sdc_track_index(out.tracks_size() - 1);
  out.set_current_time_index(in.current_time_index() < steps ? in.current_time_index() : steps - 1);
  out.add_tracks_to_predict()->set_track_index(0);
  out.add_objects_of_interest(out.tracks(0).id());
  for (int t = 0; t < steps && t < in.dynamic_map_states_size(); ++t) {
    auto* d = out.add_dynamic_map_states();
    *d = in.dynamic_map_states(t);
    trim_points(d->mutable_lane_states(), 2);
  }
  std::map<int, int> kept;
  for (const auto& f : in.map_features()) {
    if (kept[f.feature_data_case()]++ >= per_kind) continue;
    auto* g = out.add_map_features();
    *g = f;
    if (g->has_lane()) trim_points(g->mutable_lane()->mutable_polyline(), 6);
    if (g->has_road_line()) trim_points(g->mutable_road_line()->mutable_polyline(), 6);
    if (g->has_road_edge()) trim_points(g->mutable_road_edge()->mutable_polyline(), 6);
  }
  return out;
}

bool write(const std::string& path, const std::string& bytes) {
  std::ofstream f(path, std::ios::binary);
  f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  return static_cast<bool>(f);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s FIXTURE.tfrecord OUT_DIR\n", argv[0]);
    return 2;
  }
  itraj::sources::TfRecordReader reader(argv[1]);
  const itraj::sources::TfRecordResult r = reader.next();
  itraj::womd::Scenario full;
  if (!r.is_record() || !full.ParseFromString(r.record.data)) {
    std::fprintf(stderr, "%s: first record is not a readable Scenario\n", argv[1]);
    return 1;
  }
  const std::string dir = argv[2];
  struct Cut {
    int steps, tracks, per_kind;
  };
  const Cut cuts[] = {{11, 3, 2}, {20, 6, 3}, {91, 2, 1}, {3, 1, 0}, {12, 4, 1}};
  int n = 0;
  for (const Cut& c : cuts) {
    const std::string p = cut(full, c.steps, c.tracks, c.per_kind).SerializeAsString();
    const std::string tag = dir + "/seed_s" + std::to_string(c.steps) + "_t" + std::to_string(c.tracks);
    bool ok = write(tag + "_framed", std::string(1, '\0') + frame(p));
    ok = ok && write(tag + "_raw", std::string(1, '\1') + p);
    ok = ok && write(tag + "_two_noseek", std::string(1, '\2') + frame(p) + frame(p));
    if (!ok) {
      std::fprintf(stderr, "cannot write seeds under %s\n", dir.c_str());
      return 1;
    }
    n += 3;
  }
  std::printf("wrote %d seeds to %s\n", n, dir.c_str());
  return 0;
}
