// Waymo Open Motion Dataset (WOMD) reader: TFRecord files of serialized `Scenario` protobufs
// (…/uncompressed/scenario/<split>/*.tfrecord-NNNNN-of-NNNNN) to scene::Scene.
//
// What a converted Scene holds (FrameKind::kSource: WOMD's own arbitrary scene origin, metres):
//   * num_steps = number of timestamps (91 in the standard splits, 199 in training_20s: nothing
//     assumes 91); timestamps_s = Scenario.timestamps_seconds; dt_s = (t[T-1] - t[0]) / (T - 1)
//     rounded to the millisecond (WOMD stamps jitter by ~1e-5 s around 0.1 s), 0.1 when T < 2.
//   * agents: EVERY track in file order (vehicles, pedestrians, cyclists, others), id = Track.id,
//     type = Track.object_type, states[t] from ObjectState (box centre x/y, heading, velocity);
//     invalid states are all-zero with valid = false. A heading outside [-pi, pi) is wrapped.
//     length/width/height come from the state at current_time_index when it is valid, else from
//     the first valid state (0 when the track has none).
//   * ego_index = sdc_track_index; current_time_index; tracks_to_predict = the track indices of
//     Scenario.tracks_to_predict (difficulty dropped); objects_of_interest = track ids.
//   * map: lanes (speed limit mph -> m/s, type, interpolating, centreline x/y, entry/exit lane
//     ids, left/right neighbour feature ids), road lines, road edges, crosswalks / speed bumps /
//     driveways as scene::Area (polygon as stored, first point not repeated), stop signs. z is
//     dropped. A MapFeature whose kind this reader does not know (no oneof case set) is skipped.
//   * signals: num_steps lists; list t holds DynamicMapState t's lane states (often empty). A
//     file with fewer dynamic_map_states than steps gets empty lists for the missing steps.
//   * provenance: source "womd", file, scenario_id, record_offset (byte offset of the record's
//     TFRecord header), window_start 0.
// The result passes scene::validate().
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "interacttraj/scene/scene.h"

namespace itraj::sources {

class TfRecordReader;

inline constexpr double kMetersPerSecondPerMph = 0.44704;

/// Converts one serialized Scenario (a TFRecord payload). `file` and `record_offset` go into the
/// provenance and into error messages. Throws itraj::Error, naming file, offset and the problem,
/// when the payload is not a Scenario protobuf or is inconsistent (a track whose state count
/// differs from the timestamps, sdc_track_index / current_time_index / a tracks_to_predict index
/// out of range, more dynamic_map_states than steps, a non-finite value in a valid state or a
/// map point, no tracks at all).
[[nodiscard]] scene::Scene convert_womd_scenario(std::string_view payload, const std::string& file,
                                                 int64_t record_offset);

/// One record of a WOMD file: its scene, or why it was skipped.
struct WomdRecord {
  int64_t offset = 0;                 ///< byte offset of the record's TFRecord header
  std::optional<scene::Scene> scene;  ///< set when the record was read and converted
  std::string skip_reason;            ///< when !scene: full message (file, offset, reason)
  [[nodiscard]] bool ok() const { return scene.has_value(); }
};

/// Streams the records of one WOMD TFRecord file, converting each. A corrupt record (bad CRC,
/// unparsable payload, inconsistent scenario) comes back as a WomdRecord with a skip_reason, and
/// reading goes on wherever the framing allows (tfrecord.h says when it cannot).
class WomdFileReader {
 public:
  /// Throws itraj::Error when the file cannot be opened.
  explicit WomdFileReader(const std::string& path);
  ~WomdFileReader();
  WomdFileReader(const WomdFileReader&) = delete;
  WomdFileReader& operator=(const WomdFileReader&) = delete;

  /// The next record (converted or skipped); nullopt once the file is exhausted.
  [[nodiscard]] std::optional<WomdRecord> next();
  [[nodiscard]] const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::unique_ptr<TfRecordReader> reader_;
};

struct WomdFileSummary {
  int64_t records = 0;  ///< records seen (converted + skipped)
  int64_t scenes = 0;   ///< records converted
  int64_t skipped = 0;  ///< records skipped (the callback saw each skip_reason)
};

/// Calls on_record for every record of `path` in file order (converted or skipped) and returns
/// the counts. Throws itraj::Error only when the file cannot be opened (or when on_record throws).
WomdFileSummary read_womd_file(const std::string& path, const std::function<void(WomdRecord& record)>& on_record);

}  // namespace itraj::sources
