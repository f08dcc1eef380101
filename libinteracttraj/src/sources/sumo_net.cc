#include "interacttraj/sources/sumo_net.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <set>

#include "interacttraj/core/error.h"
#include "interacttraj/geometry/polyline.h"
#include "sources/sumo_xml.h"

namespace itraj::sources {

using scene::Vec2;
using sumo_detail::Attrs;
using sumo_detail::XmlFile;

bool to_turn_direction(char dir, scene::TurnDirection* out) {
  switch (dir) {
    case 's':
      *out = scene::TurnDirection::kStraight;
      return true;
    case 'l':
      *out = scene::TurnDirection::kLeft;
      return true;
    case 'r':
      *out = scene::TurnDirection::kRight;
      return true;
    case 't':
      *out = scene::TurnDirection::kTurnaround;
      return true;
    case 'L':
      *out = scene::TurnDirection::kPartlyLeft;
      return true;
    case 'R':
      *out = scene::TurnDirection::kPartlyRight;
      return true;
    default:
      return false;
  }
}

scene::SignalState signal_state_of(char c) {
  switch (c) {
    case 'G':
    case 'g':
      return scene::SignalState::kGo;
    case 'y':
    case 'Y':
    case 'u':
      return scene::SignalState::kCaution;
    case 'r':
      return scene::SignalState::kStop;
    case 's':
      return scene::SignalState::kFlashingStop;
    case 'o':
      return scene::SignalState::kFlashingCaution;
    default:
      return scene::SignalState::kUnknown;
  }
}

double SumoTlsProgram::cycle_s() const {
  double c = 0.0;
  for (double d : durations_s) c += d;
  return c;
}

const std::string& SumoTlsProgram::state_at(double t_s) const {
  ITRAJ_ASSERT(!states.empty());
  const double cycle = cycle_s();
  if (!(cycle > 0)) return states.front();
  double p = std::fmod(t_s - offset_s, cycle);
  if (p < 0) p += cycle;
  // Times are multiples of the step length; nudge so that p == start_k selects phase k.
  p += 1e-9;
  double start = 0.0;
  for (size_t k = 0; k < durations_s.size(); ++k) {
    if (p < start + durations_s[k]) return states[k];
    start += durations_s[k];
  }
  return states.back();
}

int64_t SumoNet::lane_id(const std::string& sumo_lane) const {
  const auto it = lane_ids.find(sumo_lane);
  return it == lane_ids.end() ? -2 : it->second;
}

const SumoTlsProgram* SumoNet::program(const std::string& tls_id) const {
  for (const auto& p : tls_programs) {
    if (p.id == tls_id) return &p;
  }
  return nullptr;
}

namespace {

struct RawLane {
  std::string name;
  int index = 0;
  double speed = 0.0, width = 3.2;
  std::string allow;
  std::vector<Vec2> shape;
};
struct RawEdge {
  std::string id, from, to, function, type;
  std::vector<RawLane> lanes;
};
struct RawConnection {
  std::string from, to, via, dir, tl;
  int from_lane = 0, to_lane = 0, link_index = -1;
  int64_t line = 0;
};

std::vector<Vec2> parse_shape(const XmlFile& f, const std::string& element, const char* s) {
  std::vector<Vec2> pts;
  std::string_view rest(s);
  while (!rest.empty()) {
    while (!rest.empty() && rest.front() == ' ') rest.remove_prefix(1);
    if (rest.empty()) break;
    const size_t sp = rest.find(' ');
    const std::string_view tok = rest.substr(0, sp);
    rest = sp == std::string_view::npos ? std::string_view() : rest.substr(sp);
    const size_t c1 = tok.find(',');
    double x = 0, y = 0;
    bool ok = c1 != std::string_view::npos;
    if (ok) {
      const std::string_view ys = tok.substr(c1 + 1);
      const size_t c2 = ys.find(',');  // optional z
      ok = sumo_detail::parse_double(tok.substr(0, c1), &x) && sumo_detail::parse_double(ys.substr(0, c2), &y) &&
           std::isfinite(x) && std::isfinite(y);
    }
    ITRAJ_CHECK(ok, "%s: <%s shape=...>: expected 'x,y x,y ...', found the point '%.*s'", f.where().c_str(),
                element.c_str(), static_cast<int>(tok.size()), tok.data());
    pts.push_back({x, y});
  }
  return pts;
}

bool is_freeway_type(std::string t) {
  for (char& c : t) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return t.find("motorway") != std::string::npos || t.find("trunk") != std::string::npos ||
         t.find("freeway") != std::string::npos;
}

std::string junction_from_internal_name(const std::string& lane) {
  // ":J_k_i" -> "J" (junction ids may contain '_': strip the last two parts).
  std::string s = lane.substr(lane.empty() || lane[0] != ':' ? 0 : 1);
  for (int k = 0; k < 2; ++k) {
    const size_t p = s.rfind('_');
    if (p == std::string::npos) return s;
    s = s.substr(0, p);
  }
  return s;
}

/// Space-separated ids ("a b  c") as a list; empty parts skipped.
std::vector<std::string> split_ids(const std::string& s) {
  std::vector<std::string> out;
  size_t p = 0;
  while (p < s.size()) {
    const size_t q = std::min(s.find(' ', p), s.size());
    if (q > p) out.push_back(s.substr(p, q - p));
    p = q + 1;
  }
  return out;
}

void add_unique(std::vector<int64_t>* v, int64_t x) {
  if (std::find(v->begin(), v->end(), x) == v->end()) v->push_back(x);
}

}  // namespace

SumoNet read_sumo_net(const std::string& path) {
  XmlFile f(path);
  SumoNet net;
  net.path = path;
  net.proj_parameter = "!";
  std::vector<RawEdge> edges;
  std::vector<RawConnection> connections;
  std::unordered_map<std::string, std::string> internal_lane_junction;
  std::set<std::string> junction_ids;
  struct RawRoundabout {
    std::vector<std::string> nodes, edges;
    int64_t line = 0;
  };
  std::vector<RawRoundabout> roundabouts;
  std::set<std::string> tls_seen;
  bool saw_net = false, in_edge = false, in_tls = false;
  int depth = 0;

  f.parse(
      [&](std::string_view el, const Attrs& a) {
        ++depth;
        if (depth == 1) {
          ITRAJ_CHECK(el == "net", "%s: root element is <%.*s>, expected <net> (a SUMO .net.xml)", f.where().c_str(),
                      static_cast<int>(el.size()), el.data());
          saw_net = true;
          return;
        }
        if (el == "location") {
          const char* off = a.find("netOffset");
          if (off != nullptr) {
            const auto pts = parse_shape(f, "location netOffset", off);
            ITRAJ_CHECK(pts.size() == 1, "%s: <location netOffset=\"%s\">: expected 'x,y'", f.where().c_str(), off);
            net.net_offset = pts[0];
          }
          net.proj_parameter = f.str_or(a, "projParameter", "!");
        } else if (el == "edge") {
          RawEdge e;
          e.id = f.str("edge", a, "id");
          e.from = f.str_or(a, "from", "");
          e.to = f.str_or(a, "to", "");
          e.function = f.str_or(a, "function", "normal");
          e.type = f.str_or(a, "type", "");
          edges.push_back(std::move(e));
          in_edge = true;
        } else if (el == "lane" && in_edge) {
          RawLane l;
          l.name = f.str("lane", a, "id");
          l.index = static_cast<int>(f.num("lane", a, "index"));
          l.speed = f.num("lane", a, "speed");
          l.width = f.num_or("lane", a, "width", 3.2);
          l.allow = f.str_or(a, "allow", "");
          const char* shape = a.find("shape");
          ITRAJ_CHECK(shape != nullptr, "%s: <lane id=\"%s\"> has no 'shape' attribute", f.where().c_str(),
                      l.name.c_str());
          l.shape = parse_shape(f, "lane id=\"" + l.name + "\"", shape);
          ITRAJ_CHECK(l.shape.size() >= 2, "%s: <lane id=\"%s\">: shape has %zu point(s), expected >= 2",
                      f.where().c_str(), l.name.c_str(), l.shape.size());
          edges.back().lanes.push_back(std::move(l));
        } else if (el == "junction") {
          const std::string type = f.str_or(a, "type", "");
          if (type == "internal") return;
          const std::string id = f.str("junction", a, "id");
          junction_ids.insert(id);
          for (const std::string& l : split_ids(f.str_or(a, "intLanes", ""))) internal_lane_junction[l] = id;
        } else if (el == "roundabout") {
          RawRoundabout r;
          r.nodes = split_ids(f.str("roundabout", a, "nodes"));
          r.edges = split_ids(f.str("roundabout", a, "edges"));
          r.line = f.line();
          ITRAJ_CHECK(!r.nodes.empty() && !r.edges.empty(),
                      "%s: <roundabout>: 'nodes' and 'edges' must each name at least one id", f.where().c_str());
          roundabouts.push_back(std::move(r));
        } else if (el == "connection") {
          RawConnection c;
          c.from = f.str("connection", a, "from");
          c.to = f.str("connection", a, "to");
          c.from_lane = static_cast<int>(f.num("connection", a, "fromLane"));
          c.to_lane = static_cast<int>(f.num("connection", a, "toLane"));
          c.via = f.str_or(a, "via", "");
          c.dir = f.str_or(a, "dir", "");
          c.tl = f.str_or(a, "tl", "");
          c.link_index = static_cast<int>(f.num_or("connection", a, "linkIndex", -1));
          c.line = f.line();
          connections.push_back(std::move(c));
        } else if (el == "tlLogic") {
          const std::string id = f.str("tlLogic", a, "id");
          in_tls = tls_seen.insert(id).second;  // keep the first program of each id
          if (in_tls) {
            SumoTlsProgram p;
            p.id = id;
            p.type = f.str_or(a, "type", "static");
            p.program_id = f.str_or(a, "programID", "");
            p.offset_s = f.num_or("tlLogic", a, "offset", 0.0);
            net.tls_programs.push_back(std::move(p));
          }
        } else if (el == "phase" && in_tls) {
          SumoTlsProgram& p = net.tls_programs.back();
          p.durations_s.push_back(f.num("phase", a, "duration"));
          p.states.push_back(f.str("phase", a, "state"));
        }
      },
      [&](std::string_view el) {
        --depth;
        if (el == "edge") in_edge = false;
        if (el == "tlLogic") in_tls = false;
      });
  ITRAJ_CHECK(saw_net, "%s: no <net> element (expected a SUMO .net.xml)", path.c_str());

  // ---- lanes ----
  std::unordered_map<std::string, size_t> edge_index;
  std::unordered_map<std::string, std::vector<int64_t>> edge_lanes;    // by lane index, -1 skipped
  std::map<std::pair<std::string, std::string>, std::string> from_to;  // -> smallest edge id
  for (size_t ei = 0; ei < edges.size(); ++ei) {
    RawEdge& e = edges[ei];
    edge_index[e.id] = ei;
    std::sort(e.lanes.begin(), e.lanes.end(), [](const RawLane& x, const RawLane& y) { return x.index < y.index; });
    if (e.function == "normal" || e.function == "connector") {
      auto ins = from_to.insert({{e.from, e.to}, e.id});
      if (!ins.second && e.id < ins.first->second) ins.first->second = e.id;
    }
    auto& ids = edge_lanes[e.id];
    for (const RawLane& l : e.lanes) {
      const bool skip = e.function == "crossing" || e.function == "walkingarea" || l.allow == "pedestrian";
      if (e.function == "crossing") {
        scene::Area area;
        area.id = static_cast<int64_t>(net.map.areas.size());
        area.type = scene::AreaType::kCrosswalk;
        area.polygon = geometry::offset_polyline(l.shape, l.width / 2);
        const auto right = geometry::offset_polyline(l.shape, -l.width / 2);
        area.polygon.insert(area.polygon.end(), right.rbegin(), right.rend());
        net.map.areas.push_back(std::move(area));
      }
      if (static_cast<int>(ids.size()) <= l.index) ids.resize(static_cast<size_t>(l.index) + 1, -1);
      if (skip) {
        net.lane_ids[l.name] = -1;
        ++net.num_skipped_lanes;
        continue;
      }
      scene::Lane lane;
      lane.id = static_cast<int64_t>(net.map.lanes.size());
      lane.speed_limit_mps = l.speed;
      lane.centerline = l.shape;
      const bool internal = e.function == "internal";
      lane.is_junction_internal = internal;
      lane.interpolating = internal;
      if (l.allow == "bicycle") {
        lane.type = scene::LaneType::kBikeLane;
      } else if (!e.type.empty()) {
        lane.type = is_freeway_type(e.type) ? scene::LaneType::kFreeway : scene::LaneType::kSurfaceStreet;
      } else {
        lane.type = l.speed >= 22.2 ? scene::LaneType::kFreeway : scene::LaneType::kSurfaceStreet;
      }
      ids[static_cast<size_t>(l.index)] = lane.id;
      net.lane_ids[l.name] = lane.id;
      net.lane_names.push_back(l.name);
      net.lane_widths_m.push_back(l.width);
      std::string junction;
      if (internal) {
        const auto it = internal_lane_junction.find(l.name);
        junction = it != internal_lane_junction.end() ? it->second : junction_from_internal_name(l.name);
      }
      net.lane_junction.push_back(junction);
      net.lane_dir.push_back(0);
      net.map.lanes.push_back(std::move(lane));
    }
  }

  // ---- neighbours, road edges, road lines ----
  for (const RawEdge& e : edges) {
    if (e.function != "normal" && e.function != "connector") continue;
    const auto& ids = edge_lanes[e.id];
    std::vector<int64_t> conv;
    for (int64_t id : ids) {
      if (id >= 0) conv.push_back(id);
    }
    if (conv.empty()) continue;
    for (size_t k = 0; k < conv.size(); ++k) {
      scene::Lane& l = net.map.lanes[static_cast<size_t>(conv[k])];
      if (k + 1 < conv.size()) l.left_neighbors.push_back(conv[k + 1]);
      if (k > 0) l.right_neighbors.push_back(conv[k - 1]);
    }
    auto lane_of = [&](int64_t id) -> const scene::Lane& { return net.map.lanes[static_cast<size_t>(id)]; };
    auto width_of = [&](int64_t id) { return net.lane_widths_m[static_cast<size_t>(id)]; };
    scene::RoadEdge right;
    right.id = static_cast<int64_t>(net.map.road_edges.size());
    right.type = scene::RoadEdgeType::kBoundary;
    right.polyline = geometry::offset_polyline(lane_of(conv.front()).centerline, -width_of(conv.front()) / 2);
    net.map.road_edges.push_back(std::move(right));
    const auto left_pts = geometry::offset_polyline(lane_of(conv.back()).centerline, width_of(conv.back()) / 2);
    const auto rev = from_to.find({e.to, e.from});
    if (rev != from_to.end() && e.from != e.to) {
      // The centre line of a two-way road: written by one edge of the pair only.
      if (e.id < rev->second) {
        scene::RoadLine line;
        line.id = static_cast<int64_t>(net.map.road_lines.size());
        line.type = scene::RoadLineType::kSolidDoubleYellow;
        line.polyline = left_pts;
        net.map.road_lines.push_back(std::move(line));
      }
    } else {
      scene::RoadEdge left;
      left.id = static_cast<int64_t>(net.map.road_edges.size());
      left.type = scene::RoadEdgeType::kBoundary;
      left.polyline = left_pts;
      net.map.road_edges.push_back(std::move(left));
    }
    for (size_t k = 0; k + 1 < conv.size(); ++k) {
      scene::RoadLine line;
      line.id = static_cast<int64_t>(net.map.road_lines.size());
      line.type = scene::RoadLineType::kBrokenSingleWhite;
      line.polyline = geometry::offset_polyline(lane_of(conv[k]).centerline, width_of(conv[k]) / 2);
      net.map.road_lines.push_back(std::move(line));
    }
  }

  // ---- connections: lane graph, directions, signal links ----
  auto lookup = [&](const RawConnection& c, const std::string& edge, int index) -> int64_t {
    const auto it = edge_lanes.find(edge);
    ITRAJ_CHECK(it != edge_lanes.end(), "%s:%lld: <connection from=\"%s\" to=\"%s\">: edge '%s' is not in the net",
                path.c_str(), static_cast<long long>(c.line), c.from.c_str(), c.to.c_str(), edge.c_str());
    ITRAJ_CHECK(index >= 0 && index < static_cast<int>(it->second.size()),
                "%s:%lld: <connection from=\"%s\" to=\"%s\">: edge '%s' has no lane %d", path.c_str(),
                static_cast<long long>(c.line), c.from.c_str(), c.to.c_str(), edge.c_str(), index);
    return it->second[static_cast<size_t>(index)];
  };
  auto link = [&](int64_t a, int64_t b) {
    if (a < 0 || b < 0) return;
    add_unique(&net.map.lanes[static_cast<size_t>(a)].exit_lanes, b);
    add_unique(&net.map.lanes[static_cast<size_t>(b)].entry_lanes, a);
  };
  struct Pending {
    int64_t via, to;
  };
  std::vector<Pending> pending;
  for (const RawConnection& c : connections) {
    const int64_t from = lookup(c, c.from, c.from_lane);
    const int64_t to = lookup(c, c.to, c.to_lane);
    int64_t via = -1;
    if (!c.via.empty()) {
      const auto it = net.lane_ids.find(c.via);
      ITRAJ_CHECK(it != net.lane_ids.end(),
                  "%s:%lld: <connection from=\"%s\" to=\"%s\" via=\"%s\">: lane '%s' is not in the net", path.c_str(),
                  static_cast<long long>(c.line), c.from.c_str(), c.to.c_str(), c.via.c_str(), c.via.c_str());
      via = it->second;
    }
    const char dir = c.dir.empty() ? 0 : c.dir[0];
    const bool from_internal = !c.from.empty() && c.from[0] == ':';
    if (via >= 0) {
      link(from, via);
      if (dir != 0) net.lane_dir[static_cast<size_t>(via)] = dir;
      if (!from_internal) pending.push_back({via, to});
    } else {
      link(from, to);
    }
    if (!from_internal && from >= 0 && to >= 0 && dir != 0) net.connection_dirs[{from, to}] = dir;
    if (!from_internal && !c.tl.empty() && c.link_index >= 0) {
      const int64_t governed = via >= 0 ? via : from;
      if (governed >= 0) {
        SumoSignalLink s;
        s.lane_id = governed;
        s.tls = c.tl;
        s.link_index = c.link_index;
        s.stop_point = net.map.lanes[static_cast<size_t>(governed)].centerline.front();
        net.signal_links.push_back(std::move(s));
      }
    }
  }
  for (const Pending& p : pending) {
    if (net.map.lanes[static_cast<size_t>(p.via)].exit_lanes.empty()) link(p.via, p.to);
  }
  // Internal lanes take the road type of the lane that feeds them.
  for (scene::Lane& l : net.map.lanes) {
    if (!l.is_junction_internal || l.entry_lanes.empty()) continue;
    const scene::Lane& up = net.map.lanes[static_cast<size_t>(l.entry_lanes.front())];
    if (!up.is_junction_internal) l.type = up.type;
  }
  for (scene::Lane& l : net.map.lanes) {  // second pass for split internal lanes
    if (!l.is_junction_internal || l.entry_lanes.empty()) continue;
    l.type = net.map.lanes[static_cast<size_t>(l.entry_lanes.front())].type;
  }

  // ---- roundabouts ----
  for (const RawRoundabout& r : roundabouts) {
    for (const std::string& n : r.nodes) {
      ITRAJ_CHECK(junction_ids.count(n) != 0, "%s:%lld: <roundabout nodes=...>: junction '%s' is not in the net",
                  path.c_str(), static_cast<long long>(r.line), n.c_str());
      net.roundabout_nodes.insert(n);
    }
    for (const std::string& e : r.edges) {
      ITRAJ_CHECK(edge_lanes.count(e) != 0, "%s:%lld: <roundabout edges=...>: edge '%s' is not in the net",
                  path.c_str(), static_cast<long long>(r.line), e.c_str());
      net.roundabout_edges.insert(e);
    }
  }
  net.lane_on_roundabout.assign(net.map.lanes.size(), 0);
  for (const std::string& e : net.roundabout_edges) {
    for (int64_t id : edge_lanes[e]) {
      if (id >= 0) net.lane_on_roundabout[static_cast<size_t>(id)] = 1;
    }
  }
  for (size_t i = 0; i < net.map.lanes.size(); ++i) {
    if (net.map.lanes[i].is_junction_internal && net.roundabout_nodes.count(net.lane_junction[i]) != 0) {
      net.lane_on_roundabout[i] = 1;
    }
  }
  return net;
}

bool signal_states_at(const SumoNet& net, double t_s, std::vector<scene::SignalLaneState>* out) {
  if (net.signal_links.empty()) return false;
  std::vector<scene::SignalLaneState> v;
  v.reserve(net.signal_links.size());
  const SumoTlsProgram* cached = nullptr;
  const std::string* state = nullptr;
  for (const SumoSignalLink& s : net.signal_links) {
    if (cached == nullptr || cached->id != s.tls) {
      cached = net.program(s.tls);
      state =
          (cached != nullptr && cached->type == "static" && !cached->states.empty()) ? &cached->state_at(t_s) : nullptr;
    }
    if (state == nullptr || s.link_index >= static_cast<int>(state->size())) continue;
    scene::SignalLaneState st;
    st.lane_id = s.lane_id;
    st.state = signal_state_of((*state)[static_cast<size_t>(s.link_index)]);
    st.stop_point = s.stop_point;
    v.push_back(st);
  }
  if (v.empty()) return false;
  *out = std::move(v);
  return true;
}

}  // namespace itraj::sources
