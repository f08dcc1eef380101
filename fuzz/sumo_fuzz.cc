// libFuzzer target for the SUMO readers: the network reader (sumo_net.h) and the run reader
// (sumo_reader.h: FCD, lane-change, SSM, vType and TLS-states files), all through the streaming
// XML layer (sumo_xml.cc, expat over zlib, so plain and gzip input). The readers take paths: the
// input is written to a temporary file (on /dev/shm when it exists; one per process and route).
// The first input byte picks the route (so one corpus covers all):
//   byte % 7 == 0: the rest is a .net.xml, read with read_sumo_net, then signal_states_at at a
//                  few times;
//   1: an FCD file, read against tests/data/sumo/tiny.net.xml (read once) as one scene;
//   2: an FCD file as 1, read in segments of 2 s with 1 s overlap;
//   3: a lane-change file, 4: an SSM file, 5: a vType (route) file, 6: a TLS-states file, each
//      with tiny.net.xml, tiny.fcd.xml and tiny.rou.xml.
// itraj::Error is the documented answer to bad input and is swallowed; anything else (a crash,
// an ASan report, another exception, a broken invariant) is a finding. The invariants: the
// per-lane vectors of a SumoNet have one entry per lane, Lane::id is the lane's index, lane_ids
// maps into [-1, lanes), signal_states_at gives 1 to signal_links.size() states when it succeeds;
// every scene passes scene::validate, with one signal list per step when it has signals.
#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "interacttraj/core/error.h"
#include "interacttraj/scene/scene.h"
#include "interacttraj/sources/sumo_net.h"
#include "interacttraj/sources/sumo_reader.h"

namespace {

[[noreturn]] void finding(const char* what, const std::string& detail) {
  std::fprintf(stderr, "sumo_fuzz: %s: %s\n", what, detail.c_str());
  std::abort();
}

std::string data_file(const char* name) { return std::string(ITRAJ_FUZZ_SUMO_DATA) + "/" + name; }

std::string temp_path(const char* suffix) {
  const char* tmp = std::getenv("TMPDIR");
  const std::string dir = access("/dev/shm", W_OK) == 0 ? "/dev/shm" : (tmp != nullptr ? tmp : "/tmp");
  return dir + "/sumo_fuzz-" + std::to_string(getpid()) + suffix;
}

const itraj::sources::SumoNet& tiny_net() {
  static const itraj::sources::SumoNet net = itraj::sources::read_sumo_net(data_file("tiny.net.xml"));
  return net;
}

void check_net(const itraj::sources::SumoNet& net) {
  const size_t n = net.map.lanes.size();
  if (net.lane_names.size() != n || net.lane_junction.size() != n || net.lane_widths_m.size() != n ||
      net.lane_dir.size() != n || net.lane_on_roundabout.size() != n) {
    finding("a per-lane vector of SumoNet has the wrong size", std::to_string(n) + " lanes");
  }
  for (const auto& [name, id] : net.lane_ids) {
    if (id < -1 || id >= static_cast<int64_t>(n)) finding("lane_ids maps outside the lanes", name);
  }
  for (size_t k = 0; k < n; ++k) {
    if (net.map.lanes[k].id != static_cast<int64_t>(k)) finding("Lane::id is not its index", std::to_string(k));
  }
  std::vector<itraj::scene::SignalLaneState> states;
  for (double t : {0.0, 0.1, 17.3, 1e6, -5.0}) {
    if (signal_states_at(net, t, &states) && (states.empty() || states.size() > net.signal_links.size())) {
      finding("signal_states_at returned more states than links (or none)", std::to_string(states.size()));
    }
  }
}

void check_scene(const itraj::scene::Scene& s) {
  try {
    itraj::scene::validate(s, "fuzz");
  } catch (const itraj::Error& e) {
    finding("the reader returned a scene that scene::validate rejects", e.what());
  }
  if (!s.signals.empty() && s.signals.size() != static_cast<size_t>(s.num_steps)) {
    finding("signals is not one list per step", std::to_string(s.signals.size()));
  }
}

void read_run(const itraj::sources::SumoInputs& in, double segment_s) {
  itraj::sources::SumoReadOptions opt;
  opt.segment_s = segment_s;
  opt.overlap_s = segment_s > 0 ? 1.0 : 0.0;
  itraj::sources::SumoReadStats stats;
  itraj::sources::read_sumo_segments(
      tiny_net(), in, opt,
      [](itraj::sources::SumoSegment&& seg) {
        check_scene(seg.scene);
        if (seg.owned_steps < 0 || seg.owned_steps > seg.scene.num_steps) {
          finding("owned_steps outside [0, num_steps]", std::to_string(seg.owned_steps));
        }
      },
      &stats);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const int route = data[0] % 7;
  static const char* const kSuffix[7] = {".net.xml", ".fcd.xml", ".fcd.xml", ".lc.xml",
                                         ".ssm.xml", ".rou.xml", ".tls.xml"};
  const std::string path = temp_path(kSuffix[route]);
  {
    std::ofstream f(path, std::ios::binary | std::ios::trunc);
    f.write(reinterpret_cast<const char*>(data + 1), static_cast<std::streamsize>(size - 1));
    if (!f) finding("cannot write the temporary file", path);
  }
  (void)tiny_net();  // outside the try: the fixed net must read
  itraj::sources::SumoInputs in;
  in.net = data_file("tiny.net.xml");
  in.fcd = data_file("tiny.fcd.xml");
  in.vtypes = {data_file("tiny.rou.xml")};
  try {
    switch (route) {
      case 0:
        check_net(itraj::sources::read_sumo_net(path));
        break;
      case 1:
        in.fcd = path;
        read_run(in, 0.0);
        break;
      case 2:
        in.fcd = path;
        read_run(in, 2.0);
        break;
      case 3:
        in.lanechanges = path;
        read_run(in, 0.0);
        break;
      case 4:
        in.ssm = path;
        read_run(in, 0.0);
        break;
      case 5:
        in.vtypes = {path};
        read_run(in, 0.0);
        break;
      default:
        in.tls_states = path;
        read_run(in, 0.0);
        break;
    }
  } catch (const itraj::Error&) {
  }
  return 0;
}
