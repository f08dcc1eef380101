// The SUMO reader (sources/sumo_reader.h): the streaming pass over the FCD file that builds the
// scene and its labels. The side inputs it joins (vehicle types, lane changes, SSM conflicts,
// signal states) are read by sumo_side_inputs.cc.
#include "interacttraj/sources/sumo_reader.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <filesystem>
#include <limits>
#include <set>
#include <tuple>
#include <unordered_map>

#include "interacttraj/core/error.h"
#include "interacttraj/geometry/vec2.h"
#include "sources/sumo_side_inputs.h"
#include "sources/sumo_xml.h"

namespace itraj::sources {

using scene::AgentType;
using sumo_detail::Attrs;
using sumo_detail::XmlFile;

void SumoReadOptions::validate() const {
  ITRAJ_CHECK(dt_s > 0 && std::isfinite(dt_s), "sumo options: dt_s must be > 0, found %g", dt_s);
  ITRAJ_CHECK(segment_s >= 0 && std::isfinite(segment_s),
              "sumo options: segment_s must be >= 0 (0 = whole run), found %g", segment_s);
  ITRAJ_CHECK(overlap_s >= 0 && std::isfinite(overlap_s), "sumo options: overlap_s must be >= 0, found %g", overlap_s);
  ITRAJ_CHECK(segment_s == 0 || segment_s >= dt_s, "sumo options: segment_s %g is shorter than one step of %g s",
              segment_s, dt_s);
  ITRAJ_CHECK(follow_min_steps >= 1, "sumo options: follow_min_steps must be >= 1, found %d", follow_min_steps);
  ITRAJ_CHECK(follow_max_gap_steps >= 0, "sumo options: follow_max_gap_steps must be >= 0, found %d",
              follow_max_gap_steps);
}

void sumo_vclass_size(const std::string& c, double* length_m, double* width_m) {
  struct Size {
    const char* vclass;
    double length, width;
  };
  // SUMO 1.15 vClass defaults ("Vehicle Type Parameter Defaults" of the SUMO documentation).
  static const Size kSizes[] = {
      {"passenger", 5.0, 1.8},       {"private", 5.0, 1.8},     {"taxi", 5.0, 1.8},
      {"evehicle", 5.0, 1.8},        {"custom1", 5.0, 1.8},     {"custom2", 5.0, 1.8},
      {"truck", 7.1, 2.4},           {"trailer", 16.5, 2.55},   {"bus", 12.0, 2.5},
      {"coach", 14.0, 2.6},          {"delivery", 6.5, 2.16},   {"emergency", 6.5, 2.16},
      {"authority", 5.0, 1.8},       {"army", 5.0, 1.8},        {"motorcycle", 2.2, 0.9},
      {"moped", 2.1, 0.8},           {"bicycle", 1.6, 0.65},    {"pedestrian", 0.215, 0.478},
      {"tram", 22.0, 2.4},           {"rail_urban", 36.5, 3.0}, {"rail", 67.5, 2.84},
      {"rail_electric", 25.0, 2.95}, {"ship", 17.0, 4.0},
  };
  for (const Size& s : kSizes) {
    if (c == s.vclass) {
      *length_m = s.length;
      *width_m = s.width;
      return;
    }
  }
  *length_m = 5.0;
  *width_m = 1.8;
}

namespace {

// Limits on the FCD's <timestep> grid (begin_timestep).
constexpr int64_t kMaxRunStep = std::numeric_limits<int32_t>::max() - 1;
constexpr int64_t kMaxTimestepGap = 600;  // steps between consecutive <timestep>s (60 s at 0.1 s)

using sumo_detail::agent_type_of;
using sumo_detail::RawConflict;
using sumo_detail::RawLaneChange;
using sumo_detail::read_lanechanges;
using sumo_detail::read_ssm;
using sumo_detail::read_tls_states;
using sumo_detail::read_vtypes;
using sumo_detail::TlsTimeline;
using sumo_detail::VType;

// ---------------------------------------------------------------------------------------------
// The streaming FCD pass.

struct Rec {
  int32_t agent = 0;
  int32_t lane = -1;    ///< scene lane id (-1: none / not converted)
  int32_t leader = -1;  ///< agent index
  double x = 0, y = 0, angle_deg = 0, speed = 0;
};
struct StepBuf {
  int64_t step = 0;
  std::vector<Rec> recs;
};
struct AgentInfo {
  std::string name;
  AgentType type = AgentType::kVehicle;
  double length = 5.0, width = 1.8;
};
struct Passage {
  int32_t agent = 0;
  int32_t junction = -1;
  int64_t enter = 0, last = 0;
  char dir = 0;
  bool roundabout = false;  ///< the junction is a roundabout node
};
struct Follow {
  int32_t follower = 0, leader = -1;
  int64_t start = 0, last = 0;
};

class FcdPass {
 public:
  FcdPass(const SumoNet& net, const SumoInputs& in, const SumoReadOptions& o,
          const std::function<void(SumoSegment&&)>& emit, SumoReadStats* stats)
      : net_(net), in_(in), o_(o), emit_(emit), stats_(*stats) {
    seg_len_ = o.segment_s > 0 ? std::llround(o.segment_s / o.dt_s) : std::numeric_limits<int64_t>::max() / 4;
    overlap_ = std::llround(o.overlap_s / o.dt_s);
    junction_of_lane_.resize(net.map.lanes.size(), -1);
    std::unordered_map<std::string, int32_t> j;
    for (size_t i = 0; i < net.map.lanes.size(); ++i) {
      if (!net.map.lanes[i].is_junction_internal) continue;
      auto it = j.emplace(net.lane_junction[i], static_cast<int32_t>(j.size())).first;
      junction_of_lane_[i] = it->second;
    }
    if (!in.vtypes.empty()) vtypes_ = read_vtypes(in.vtypes);
    if (!in.lanechanges.empty()) raw_lc_ = read_lanechanges(in.lanechanges);
    if (!in.ssm.empty()) raw_conflicts_ = read_ssm(in.ssm, &stats_.conflicts_duplicate);
    if (!in.tls_states.empty()) tls_ = read_tls_states(in.tls_states);
    std::stable_sort(raw_lc_.begin(), raw_lc_.end(),
                     [](const RawLaneChange& a, const RawLaneChange& b) { return a.time < b.time; });
    std::stable_sort(raw_conflicts_.begin(), raw_conflicts_.end(),
                     [](const RawConflict& a, const RawConflict& b) { return a.step_time < b.step_time; });
    stats_.lane_changes = static_cast<int64_t>(raw_lc_.size());
    stats_.conflicts = static_cast<int64_t>(raw_conflicts_.size());
  }

  void run() {
    XmlFile f(in_.fcd);
    fcd_ = &f;
    bool saw_root = false;
    int depth = 0;
    f.parse(
        [&](std::string_view el, const Attrs& a) {
          ++depth;
          if (depth == 1) {
            ITRAJ_CHECK(el == "fcd-export", "%s: root element is <%.*s>, expected <fcd-export> (SUMO --fcd-output)",
                        f.where().c_str(), static_cast<int>(el.size()), el.data());
            saw_root = true;
          } else if (el == "timestep") {
            begin_timestep(f.num("timestep", a, "time"));
          } else if (el == "vehicle" || el == "person") {
            ITRAJ_CHECK(in_step_, "%s: <%.*s> outside a <timestep>", f.where().c_str(), static_cast<int>(el.size()),
                        el.data());
            add_record(el == "person", a);
          }
        },
        [&](std::string_view el) {
          --depth;
          if (el == "timestep") end_timestep();
        });
    ITRAJ_CHECK(saw_root, "%s: no <fcd-export> element", in_.fcd.c_str());
    finish();
  }

 private:
  // ---- parsing ----
  void begin_timestep(double t) {
    XmlFile& f = *fcd_;
    if (!have_t0_) {
      t0_ = t;
      have_t0_ = true;
    }
    const double k = (t - t0_) / o_.dt_s;
    const int64_t step = std::llround(k);
    ITRAJ_CHECK(std::fabs(k - static_cast<double>(step)) < 1e-3,
                "%s: <timestep time=\"%g\"> is not on the %g s grid starting at %g (simulate with "
                "--step-length %g)",
                f.where().c_str(), t, o_.dt_s, t0_, o_.dt_s);
    ITRAJ_CHECK(step > last_step_, "%s: <timestep time=\"%g\"> is not after the previous timestep", f.where().c_str(),
                t);
    // A Scene counts steps in 32 bits (num_steps, window_start, label steps), and SUMO writes a
    // <timestep> for every recorded step: a far jump means a damaged file, and would make one
    // short file claim a run of millions of (dense, allocated) steps.
    ITRAJ_CHECK(step <= kMaxRunStep,
                "%s: <timestep time=\"%g\"> is step %lld of the run (grid starting at %g s), expected "
                "at most %lld steps (a scene counts steps in 32 bits)",
                f.where().c_str(), t, static_cast<long long>(step), t0_, static_cast<long long>(kMaxRunStep));
    ITRAJ_CHECK(last_step_ < 0 || step - last_step_ <= kMaxTimestepGap,
                "%s: <timestep time=\"%g\"> comes %lld steps after the previous one (time %g), expected at "
                "most %lld (SUMO writes a timestep for every recorded step; a damaged or cut file?)",
                f.where().c_str(), t, static_cast<long long>(step - last_step_),
                t0_ + static_cast<double>(last_step_) * o_.dt_s, static_cast<long long>(kMaxTimestepGap));
    // Segments that end before this step are complete.
    while (seg_start_ + seg_len_ + overlap_ <= step) emit_segment(false);
    last_step_ = step;
    cur_.step = step;
    cur_.recs.clear();
    cur_leaders_.clear();
    in_step_ = true;
    ++stats_.timesteps;
  }

  int32_t intern_agent(const std::string& name, bool person, const char* type) {
    auto it = agent_index_.find(name);
    if (it != agent_index_.end()) return it->second;
    const int32_t idx = static_cast<int32_t>(agents_.size());
    agent_index_.emplace(name, idx);
    AgentInfo info;
    info.name = name;
    const std::string t = type != nullptr ? type : "";
    const auto vt = vtypes_.find(t);
    if (vt != vtypes_.end()) {
      info.length = vt->second.length;
      info.width = vt->second.width;
      info.type = agent_type_of(vt->second.vclass);
    } else {
      std::string vclass = person ? "pedestrian" : "passenger";
      if (t == "DEFAULT_PEDTYPE")
        vclass = "pedestrian";
      else if (t == "DEFAULT_BIKETYPE")
        vclass = "bicycle";
      else if (t == "DEFAULT_TAXITYPE")
        vclass = "taxi";
      else if (t != "DEFAULT_VEHTYPE")
        ++stats_.unknown_types;
      sumo_vclass_size(vclass, &info.length, &info.width);
      info.type = agent_type_of(vclass);
    }
    if (person) info.type = AgentType::kPedestrian;
    agents_.push_back(std::move(info));
    passage_.push_back(Passage{});
    passage_.back().agent = idx;
    follow_.push_back(Follow{});
    follow_.back().follower = idx;
    return idx;
  }

  void add_record(bool person, const Attrs& a) {
    XmlFile& f = *fcd_;
    const char* el = person ? "person" : "vehicle";
    const std::string id = f.str(el, a, "id");
    Rec r;
    r.agent = intern_agent(id, person, a.find("type"));
    r.x = f.num(el, a, "x");
    r.y = f.num(el, a, "y");
    r.angle_deg = f.num(el, a, "angle");
    r.speed = f.num_or(el, a, "speed", 0.0);
    ITRAJ_CHECK(std::isfinite(r.x) && std::isfinite(r.y) && std::isfinite(r.angle_deg) && std::isfinite(r.speed),
                "%s: <%s id=\"%s\">: non-finite x/y/angle/speed", f.where().c_str(), el, id.c_str());
    if (const char* lane = a.find("lane")) {
      const auto it = net_.lane_ids.find(lane);
      ITRAJ_CHECK(it != net_.lane_ids.end(),
                  "%s: <vehicle id=\"%s\" lane=\"%s\">: lane '%s' is not in the net %s (FCD and net "
                  "from different runs?)",
                  f.where().c_str(), id.c_str(), lane, lane, net_.path.c_str());
      r.lane = static_cast<int32_t>(it->second);
    }
    const char* leader = a.find("leaderID");
    cur_leaders_.emplace_back(leader != nullptr ? leader : "");
    cur_.recs.push_back(r);
    ++(person ? stats_.person_states : stats_.vehicle_states);
  }

  void end_timestep() {
    in_step_ = false;
    for (size_t i = 0; i < cur_.recs.size(); ++i) {
      Rec& r = cur_.recs[i];
      if (!cur_leaders_[i].empty()) {
        const auto it = agent_index_.find(cur_leaders_[i]);
        if (it != agent_index_.end()) r.leader = it->second;
      }
      track(r, cur_.step);
    }
    buf_.push_back(std::move(cur_));
    cur_ = StepBuf{};
  }

  void track(const Rec& r, int64_t step) {
    Passage& p = passage_[static_cast<size_t>(r.agent)];
    const int32_t junction = r.lane >= 0 ? junction_of_lane_[static_cast<size_t>(r.lane)] : -1;
    if (junction >= 0) {
      const char dir = net_.lane_dir[static_cast<size_t>(r.lane)];
      if (p.junction == junction && step - p.last <= 1) {
        p.last = step;
        if (p.dir == 0) p.dir = dir;
      } else {
        close_passage(&p);
        p.junction = junction;
        p.enter = p.last = step;
        p.dir = dir;
        p.roundabout = net_.lane_on_roundabout[static_cast<size_t>(r.lane)] != 0;
      }
    } else {
      close_passage(&p);
    }
    Follow& fl = follow_[static_cast<size_t>(r.agent)];
    if (r.leader >= 0 && r.leader != r.agent) {
      if (fl.leader == r.leader && step - fl.last <= o_.follow_max_gap_steps + 1) {
        fl.last = step;
      } else {
        close_follow(&fl);
        fl.leader = r.leader;
        fl.start = fl.last = step;
      }
    }
  }

  void close_passage(Passage* p) {
    if (p->junction < 0) return;
    scene::TurnDirection d;
    if (to_turn_direction(p->dir, &d)) {
      passages_.push_back(*p);
      ++stats_.junction_passages;
    }
    p->junction = -1;
  }
  void close_follow(Follow* fl) {
    if (fl->leader < 0) return;
    if (fl->last - fl->start + 1 >= o_.follow_min_steps) {
      follows_.push_back(*fl);
      ++stats_.follows;
    }
    fl->leader = -1;
  }

  int32_t resolve(const std::string& name, const std::string& file, int64_t line, const char* element,
                  const char* attr) const {
    const auto it = agent_index_.find(name);
    ITRAJ_CHECK(it != agent_index_.end(), "%s:%lld: <%s %s=\"%s\">: vehicle '%s' is not in the FCD file %s%s",
                file.c_str(), static_cast<long long>(line), element, attr, name.c_str(), name.c_str(), in_.fcd.c_str(),
                last_step_ >= 0
                    ? format(" (read up to time %g)", t0_ + static_cast<double>(last_step_) * o_.dt_s).c_str()
                    : "");
    return it->second;
  }
  int64_t step_of(double t) const { return std::llround((t - t0_) / o_.dt_s); }

  // ---- segments ----
  // Emits the segment starting at seg_start_. final_flush: the file has ended, so the segment
  // ends with the last timestep read.
  void emit_segment(bool final_flush) {
    const int64_t start = seg_start_;
    int64_t end = seg_start_ + seg_len_ + overlap_;
    if (final_flush) end = std::min(end, last_step_ + 1);
    bool any = false, beyond = false;
    for (const StepBuf& s : buf_) {
      if (s.step >= start && s.step < end && !s.recs.empty()) any = true;
      if (s.step >= start + seg_len_ && !s.recs.empty()) beyond = true;
    }
    // The last segment owns all of its steps; the others own [start, start + segment).
    const bool owns_all = final_flush && !beyond;
    if (any) build_and_emit(start, end, owns_all);
    // Advance: drop what the next segment does not need.
    seg_start_ += seg_len_;
    while (!buf_.empty() && buf_.front().step < seg_start_) buf_.pop_front();
    const int64_t keep_from = seg_start_;
    passages_.erase(
        std::remove_if(passages_.begin(), passages_.end(), [&](const Passage& p) { return p.last < keep_from; }),
        passages_.end());
    follows_.erase(
        std::remove_if(follows_.begin(), follows_.end(), [&](const Follow& x) { return x.last < keep_from; }),
        follows_.end());
  }

  void build_and_emit(int64_t start, int64_t end, bool owns_all) {
    const int32_t T = static_cast<int32_t>(end - start);
    // Agents present, in run order.
    std::vector<int32_t> present;
    for (const StepBuf& s : buf_) {
      if (s.step < start || s.step >= end) continue;
      for (const Rec& r : s.recs) present.push_back(r.agent);
    }
    std::sort(present.begin(), present.end());
    present.erase(std::unique(present.begin(), present.end()), present.end());
    std::unordered_map<int32_t, int32_t> local;
    local.reserve(present.size() * 2);
    SumoSegment seg;
    scene::Scene& sc = seg.scene;
    sc.dt_s = o_.dt_s;
    sc.num_steps = T;
    sc.timestamps_s.resize(static_cast<size_t>(T));
    for (int32_t i = 0; i < T; ++i)
      sc.timestamps_s[static_cast<size_t>(i)] = t0_ + static_cast<double>(start + i) * o_.dt_s;
    sc.agents.reserve(present.size());
    for (int32_t g : present) {
      local.emplace(g, static_cast<int32_t>(sc.agents.size()));
      const AgentInfo& info = agents_[static_cast<size_t>(g)];
      scene::Agent a;
      a.id = g;
      a.name = info.name;
      a.type = info.type;
      a.length_m = info.length;
      a.width_m = info.width;
      a.states.assign(static_cast<size_t>(T), scene::AgentState{});
      sc.agents.push_back(std::move(a));
    }
    for (const StepBuf& s : buf_) {
      if (s.step < start || s.step >= end) continue;
      const size_t t = static_cast<size_t>(s.step - start);
      for (const Rec& r : s.recs) {
        scene::Agent& a = sc.agents[static_cast<size_t>(local.at(r.agent))];
        const double h = (90.0 - r.angle_deg) * geometry::kPi / 180.0;
        const double c = std::cos(h), sn = std::sin(h);
        scene::AgentState& st = a.states[t];
        st.x_m = r.x - 0.5 * a.length_m * c;
        st.y_m = r.y - 0.5 * a.length_m * sn;
        st.heading_rad = geometry::wrap_angle(h);
        st.vx_mps = r.speed * c;
        st.vy_mps = r.speed * sn;
        st.valid = true;
      }
    }
    sc.ego_index = 0;
    sc.map = net_.map;
    if (o_.signals) fill_signals(&sc, start);
    fill_labels(&sc, local, start, end);
    sc.frame = scene::FrameKind::kSource;
    sc.provenance.source = "sumo";
    sc.provenance.file = in_.fcd;
    sc.provenance.scenario_id = o_.run_id.empty() ? std::filesystem::path(in_.fcd).filename().string() : o_.run_id;
    sc.provenance.window_start = static_cast<int32_t>(start);
    // Windows of this segment start before the next segment does (unless it is the last).
    seg.owned_steps = owns_all ? T : static_cast<int32_t>(std::min<int64_t>(seg_len_, T));
    ++stats_.segments;
    emit_(std::move(seg));
  }

  void fill_signals(scene::Scene* sc, int64_t start) const {
    if (net_.signal_links.empty()) return;
    sc->signals.assign(static_cast<size_t>(sc->num_steps), {});
    bool any = false;
    for (int32_t i = 0; i < sc->num_steps; ++i) {
      const double t = t0_ + static_cast<double>(start + i) * o_.dt_s;
      auto& out = sc->signals[static_cast<size_t>(i)];
      if (tls_.empty()) {
        any = signal_states_at(net_, t, &out) || any;
        continue;
      }
      out.reserve(net_.signal_links.size());
      for (const SumoSignalLink& l : net_.signal_links) {
        const std::string* state = nullptr;
        const auto it = tls_.find(l.tls);
        if (it != tls_.end()) {
          state = it->second.at(t);
        } else if (const SumoTlsProgram* p = net_.program(l.tls); p != nullptr && p->type == "static") {
          state = &p->state_at(t);
        }
        if (state == nullptr || l.link_index >= static_cast<int>(state->size())) continue;
        scene::SignalLaneState st;
        st.lane_id = l.lane_id;
        st.state = signal_state_of((*state)[static_cast<size_t>(l.link_index)]);
        st.stop_point = l.stop_point;
        out.push_back(st);
        any = true;
      }
    }
    if (!any) sc->signals.clear();
  }

  void fill_labels(scene::Scene* sc, const std::unordered_map<int32_t, int32_t>& local, int64_t start, int64_t end) {
    auto loc = [&](int32_t g) {
      const auto it = local.find(g);
      return it == local.end() ? -1 : it->second;
    };
    auto& L = sc->labels;
    for (const RawLaneChange& c : raw_lc_) {
      const int64_t k = step_of(c.time);
      if (k < start) continue;
      if (k >= end) break;
      const int32_t a = loc(resolve(c.vehicle, in_.lanechanges, c.line, "change", "id"));
      if (a < 0) {
        ++stats_.labels_dropped;
        continue;
      }
      scene::LaneChangeLabel l;
      l.agent = a;
      l.step = static_cast<int32_t>(k - start);
      l.direction = c.dir > 0 ? scene::LaneChangeDirection::kLeft : scene::LaneChangeDirection::kRight;
      l.reason = c.reason;
      L.lane_changes.push_back(std::move(l));
    }
    for (const RawConflict& c : raw_conflicts_) {
      const int64_t k = step_of(c.step_time);
      if (k < start) continue;
      if (k >= end) break;
      const int32_t ga = resolve(c.ego, in_.ssm, c.line, "conflict", "ego");
      const int32_t gb = resolve(c.foe, in_.ssm, c.line, "conflict", "foe");
      const int32_t a = loc(ga), b = loc(gb);
      if (a < 0 || b < 0) {
        ++stats_.labels_dropped;
        continue;
      }
      scene::ConflictLabel l;
      l.agent_a = a;
      l.agent_b = b;
      l.type = c.type;
      l.step = static_cast<int32_t>(k - start);
      l.first_agent = c.first == 0 ? a : c.first == 1 ? b : -1;
      l.min_ttc_s = c.ttc;
      l.pet_s = c.pet;
      L.conflicts.push_back(l);
    }
    auto add_passage = [&](const Passage& p) {
      if (p.junction < 0 || p.last < start || p.enter >= end) return;
      scene::TurnDirection d;
      if (!to_turn_direction(p.dir, &d)) return;
      const int32_t a = loc(p.agent);
      if (a < 0) return;
      scene::JunctionPassageLabel l;
      l.agent = a;
      l.enter_step = static_cast<int32_t>(p.enter - start);
      l.exit_step = static_cast<int32_t>(std::min(p.last, end - 1) - start);
      l.direction = d;
      l.roundabout = p.roundabout;
      L.junction_passages.push_back(l);
    };
    for (const Passage& p : passages_) add_passage(p);
    for (const Passage& p : passage_) add_passage(p);  // still on the junction
    auto add_follow = [&](const Follow& x) {
      if (x.leader < 0 || x.last < start || x.start >= end) return;
      if (x.last - x.start + 1 < o_.follow_min_steps) return;
      const int32_t f = loc(x.follower), l = loc(x.leader);
      if (f < 0 || l < 0) return;
      scene::FollowLabel m;
      m.follower = f;
      m.leader = l;
      m.start_step = static_cast<int32_t>(std::max(x.start, start) - start);
      m.end_step = static_cast<int32_t>(std::min(x.last, end - 1) - start);
      L.follows.push_back(m);
    };
    for (const Follow& x : follows_) add_follow(x);
    for (const Follow& x : follow_) add_follow(x);
    auto by_agent_step = [](const auto& key) {
      return [key](const auto& a, const auto& b) { return key(a) < key(b); };
    };
    std::sort(
        L.junction_passages.begin(), L.junction_passages.end(),
        by_agent_step([](const scene::JunctionPassageLabel& x) { return std::make_pair(x.enter_step, x.agent); }));
    std::sort(L.follows.begin(), L.follows.end(), by_agent_step([](const scene::FollowLabel& x) {
                return std::make_tuple(x.start_step, x.follower, x.leader);
              }));
  }

  void finish() {
    if (have_t0_) {
      // Close the trackers' view of the run: flush everything into the last segments.
      while (!buf_.empty()) emit_segment(true);
    }
    // Every label's vehicle must be one the FCD listed (also those outside every segment).
    for (const RawLaneChange& c : raw_lc_) (void)resolve(c.vehicle, in_.lanechanges, c.line, "change", "id");
    for (const RawConflict& c : raw_conflicts_) {
      (void)resolve(c.ego, in_.ssm, c.line, "conflict", "ego");
      (void)resolve(c.foe, in_.ssm, c.line, "conflict", "foe");
    }
    stats_.agents = static_cast<int64_t>(agents_.size());
    // Count the passages / follows still open at the end of the run.
    for (Passage& p : passage_) close_passage(&p);
    for (Follow& x : follow_) close_follow(&x);
  }

  const SumoNet& net_;
  const SumoInputs& in_;
  const SumoReadOptions& o_;
  const std::function<void(SumoSegment&&)>& emit_;
  SumoReadStats& stats_;
  XmlFile* fcd_ = nullptr;

  std::unordered_map<std::string, VType> vtypes_;
  std::vector<RawLaneChange> raw_lc_;
  std::vector<RawConflict> raw_conflicts_;
  std::unordered_map<std::string, TlsTimeline> tls_;
  std::vector<int32_t> junction_of_lane_;

  bool have_t0_ = false, in_step_ = false;
  double t0_ = 0.0;
  int64_t last_step_ = -1;
  int64_t seg_len_ = 0, overlap_ = 0, seg_start_ = 0;
  StepBuf cur_;
  std::vector<std::string> cur_leaders_;
  std::deque<StepBuf> buf_;
  std::vector<AgentInfo> agents_;
  std::unordered_map<std::string, int32_t> agent_index_;
  std::vector<Passage> passage_;   ///< [agents] the open passage of each agent
  std::vector<Follow> follow_;     ///< [agents] the open follow run of each agent
  std::vector<Passage> passages_;  ///< closed, not yet behind every remaining segment
  std::vector<Follow> follows_;
};

}  // namespace

void read_sumo_segments(const SumoNet& net, const SumoInputs& inputs, const SumoReadOptions& options,
                        const std::function<void(SumoSegment&&)>& on_segment, SumoReadStats* stats) {
  options.validate();
  ITRAJ_CHECK(!inputs.fcd.empty(), "sumo: no FCD file given (--fcd FCD.xml[.gz])");
  SumoReadStats local;
  FcdPass pass(net, inputs, options, on_segment, stats != nullptr ? stats : &local);
  pass.run();
}

scene::Scene read_sumo(const SumoInputs& inputs, const SumoReadOptions& options, SumoReadStats* stats) {
  ITRAJ_CHECK(!inputs.net.empty(), "sumo: no network given (--net NET.net.xml)");
  const SumoNet net = read_sumo_net(inputs.net);
  SumoReadOptions o = options;
  o.segment_s = 0.0;
  o.overlap_s = 0.0;
  scene::Scene out;
  bool got = false;
  read_sumo_segments(
      net, inputs, o,
      [&](SumoSegment&& s) {
        out = std::move(s.scene);
        got = true;
      },
      stats);
  ITRAJ_CHECK(got, "%s: the FCD lists no vehicle or person at any timestep", inputs.fcd.c_str());
  return out;
}

}  // namespace itraj::sources
