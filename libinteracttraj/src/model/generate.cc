// Decoder outputs -> agents (model/generate.h).
#include "interacttraj/model/generate.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "interacttraj/model/loss.h"
#include "interacttraj/model/mixture.h"

namespace itraj::model {

using torch::Tensor;

Tensor code_consistent_segments(const tensor::DecoderInput& in, const codes::CodeOptions& co) {
  const int64_t B = in.segments.size(0), S = in.segments.size(1), N = in.vehicle_code.size(1);
  const Tensor segs = (in.segments.to(torch::kCPU, torch::kFloat64) * in.range_m).contiguous();
  const Tensor smask = in.segment_mask.to(torch::kCPU).contiguous();
  const Tensor vc = in.vehicle_code.to(torch::kCPU, torch::kFloat32).contiguous();
  const Tensor vmask = in.vehicle_mask.to(torch::kCPU).contiguous();
  Tensor allowed = torch::zeros({B, N, S}, torch::kBool);
  const auto seg_a = segs.accessor<double, 3>();
  const auto smask_a = smask.accessor<bool, 2>();
  const auto vc_a = vc.accessor<float, 3>();
  const auto vmask_a = vmask.accessor<bool, 2>();
  auto al = allowed.accessor<bool, 3>();
  std::vector<int> region(static_cast<size_t>(S)), bin(static_cast<size_t>(S)), dir(static_cast<size_t>(S));
  std::vector<double> dist(static_cast<size_t>(S));
  for (int64_t b = 0; b < B; ++b) {
    for (int64_t k = 0; k < S; ++k) {
      const geometry::Vec2 p1{seg_a[b][k][0], seg_a[b][k][1]}, p2{seg_a[b][k][2], seg_a[b][k][3]};
      const geometry::Vec2 mid{0.5 * (p1.x + p2.x), 0.5 * (p1.y + p2.y)};
      dist[k] = std::hypot(mid.x, mid.y);
      region[k] = codes::region_of_offset(mid, 0.0, co.num_regions);
      bin[k] = codes::distance_bin(dist[k], co.vehicle_distance_gap_m, co.distance_range_m);
      dir[k] = static_cast<int>(codes::direction_of(std::atan2(p2.y - p1.y, p2.x - p1.x)));
    }
    for (int64_t i = 0; i < N; ++i) {
      if (!vmask_a[b][i]) {
        for (int64_t k = 0; k < S; ++k) al[b][i][k] = smask_a[b][k];
        continue;
      }
      const int want_region = static_cast<int>(std::lround(vc_a[b][i][0]));
      const int want_bin = static_cast<int>(std::lround(vc_a[b][i][1]));
      const int want_dir = static_cast<int>(std::lround(vc_a[b][i][2]));
      const bool ego = i == 0 || want_region < 0;
      // Tiers, strictest first; the first with a real segment wins.
      for (int tier = 0; tier < 4; ++tier) {
        int64_t n = 0;
        for (int64_t k = 0; k < S; ++k) {
          bool ok = smask_a[b][k];
          if (ego) {
            if (tier == 0)
              ok = ok && dist[k] <= co.lane_match_max_distance_m && dir[k] == 0;
            else if (tier == 1)
              ok = ok && dir[k] == 0 && dist[k] <= co.vehicle_distance_gap_m;
            else if (tier == 2)
              ok = ok && dist[k] <= co.vehicle_distance_gap_m;
          } else {
            if (tier <= 2) ok = ok && region[k] == want_region;
            if (tier <= 1) ok = ok && bin[k] == want_bin;
            if (tier == 0) ok = ok && dir[k] == want_dir;
          }
          al[b][i][k] = ok;
          n += ok ? 1 : 0;
        }
        if (n > 0) break;
      }
    }
  }
  return allowed;
}

Tensor exclusive_start_segments(const Tensor& masked_logits, const tensor::DecoderInput& in, bool sample,
                                torch::Generator gen) {
  const int64_t B = masked_logits.size(0), N = masked_logits.size(1), S = masked_logits.size(2);
  const Tensor lg = masked_logits.to(torch::kCPU, torch::kFloat32).contiguous();
  const Tensor segs = (in.segments.to(torch::kCPU, torch::kFloat64) * in.range_m).contiguous();
  const Tensor vmask = in.vehicle_mask.to(torch::kCPU).contiguous();
  const auto lg_a = lg.accessor<float, 3>();
  const auto seg_a = segs.accessor<double, 3>();
  const auto vm_a = vmask.accessor<bool, 2>();
  Tensor chosen = torch::zeros({B, N}, torch::kInt64);
  auto ch_a = chosen.accessor<int64_t, 2>();
  constexpr float kNegInf = -std::numeric_limits<float>::infinity();
  std::vector<float> row(static_cast<size_t>(S));
  std::vector<char> held(static_cast<size_t>(S));
  for (int64_t b = 0; b < B; ++b) {
    std::fill(held.begin(), held.end(), 0);
    for (int64_t i = 0; i < N; ++i) {
      bool any_free = false, any = false;
      for (int64_t k = 0; k < S; ++k) {
        any = any || lg_a[b][i][k] > kNegInf;
        any_free = any_free || (lg_a[b][i][k] > kNegInf && !held[k]);
      }
      for (int64_t k = 0; k < S; ++k) row[k] = (any_free && held[k]) ? kNegInf : lg_a[b][i][k];
      int64_t c = 0;
      if (!any) {
        c = 0;
      } else if (sample) {
        const Tensor p = torch::softmax(torch::from_blob(row.data(), {S}, torch::kFloat32).clone(), 0);
        c = torch::multinomial(p, 1, true, gen).item<int64_t>();
      } else {
        c = static_cast<int64_t>(std::max_element(row.begin(), row.end()) - row.begin());
      }
      ch_a[b][i] = c;
      if (!vm_a[b][i]) continue;
      const double cx = 0.5 * (seg_a[b][c][0] + seg_a[b][c][2]), cy = 0.5 * (seg_a[b][c][1] + seg_a[b][c][3]);
      const double ch = std::atan2(seg_a[b][c][3] - seg_a[b][c][1], seg_a[b][c][2] - seg_a[b][c][0]);
      const double ux = std::cos(ch), uy = std::sin(ch);
      for (int64_t k = 0; k < S; ++k) {
        const double kx = 0.5 * (seg_a[b][k][0] + seg_a[b][k][2]) - cx,
                     ky = 0.5 * (seg_a[b][k][1] + seg_a[b][k][3]) - cy;
        const double kh = std::atan2(seg_a[b][k][3] - seg_a[b][k][1], seg_a[b][k][2] - seg_a[b][k][0]);
        const double along = kx * ux + ky * uy, across = -kx * uy + ky * ux;
        const double dh = std::fabs(std::remainder(kh - ch, 2.0 * geometry::kPi));
        if (k == c || (std::fabs(along) < 5.0 && std::fabs(across) < 1.5 && dh < geometry::kPi / 6.0)) held[k] = 1;
      }
    }
  }
  return chosen.to(masked_logits.device());
}

DecodedAgents decode_agents(const DecoderOutput& out, const tensor::DecoderInput& in, const DecodeOptions& o,
                            c10::optional<torch::Generator> generator) {
  torch::NoGradGuard no_grad;
  DecodedAgents a;
  const int64_t B = out.segment_logits.size(0), N = out.segment_logits.size(1);
  torch::Generator gen = generator.has_value() ? *generator : at::detail::getDefaultCPUGenerator();
  Tensor logits = out.segment_logits;
  if (o.constrain_start != nullptr) {
    const Tensor allowed = code_consistent_segments(in, *o.constrain_start).to(logits.device());
    logits = logits.masked_fill(allowed.logical_not(), -std::numeric_limits<float>::infinity());
    a.segment = exclusive_start_segments(logits, in, o.sample, gen);
  } else if (o.sample) {
    const Tensor p = torch::softmax(logits, -1).reshape({B * N, -1});
    a.segment = torch::multinomial(p, 1, true, gen).view({B, N});
  } else {
    a.segment = logits.argmax(-1);
  }
  const Tensor pos = o.sample ? gmm2d_sample(out.position, gen) : gmm2d_mode(out.position);
  const Tensor rel_heading = o.sample ? gmm1d_sample(out.heading, gen) : gmm1d_mode(out.heading);
  a.box = (o.sample ? gmm2d_sample(out.box, gen) : gmm2d_mode(out.box)).clamp_min(o.min_box_m);
  const Tensor seg = in.segments.gather(1, a.segment.unsqueeze(-1).expand({B, N, 4})) * in.range_m;  // [B, N, 4]
  const Tensor p1 = seg.narrow(-1, 0, 2), p2 = seg.narrow(-1, 2, 2);
  const Tensor mid = (p1 + p2) * 0.5;
  const Tensor dir = p2 - p1;
  const Tensor phi = torch::atan2(dir.select(-1, 1), dir.select(-1, 0));
  const Tensor c = torch::cos(phi), s = torch::sin(phi);
  const Tensor x0 = mid.select(-1, 0) + c * pos.select(-1, 0) - s * pos.select(-1, 1);
  const Tensor y0 = mid.select(-1, 1) + s * pos.select(-1, 0) + c * pos.select(-1, 1);
  const Tensor h0 = wrap(phi + rel_heading);
  const Tensor pose0 = torch::stack({x0, y0, h0}, -1);  // [B, N, 3]
  const Tensor speed = out.speed.clamp_min(0.0);
  const Tensor vdir = h0 + out.velocity_heading;
  const Tensor v0 = torch::stack({speed * torch::cos(vdir), speed * torch::sin(vdir)}, -1);

  const Tensor fut = out.future;                    // [B, N, F, 5]
  const Tensor fut_pos = to_ego_frame(fut, pose0);  // [B, N, F, 2]
  a.position = torch::cat({pose0.narrow(-1, 0, 2).unsqueeze(2), fut_pos}, 2);
  a.heading = torch::cat({h0.unsqueeze(2), wrap(h0.unsqueeze(2) + fut.select(-1, 2))}, 2);
  const Tensor ch = torch::cos(h0).unsqueeze(2), sh = torch::sin(h0).unsqueeze(2);
  const Tensor lvx = fut.select(-1, 3), lvy = fut.select(-1, 4);
  const Tensor vel = torch::stack({ch * lvx - sh * lvy, sh * lvx + ch * lvy}, -1);
  a.velocity = torch::cat({v0.unsqueeze(2), vel}, 2);
  return a;
}

ReconstructionErrors reconstruction_errors(const DecodedAgents& a, const tensor::DecoderInput& in,
                                           const tensor::Targets& t) {
  torch::NoGradGuard no_grad;
  const Tensor truth = torch::cat({t.pose0.narrow(-1, 0, 2).unsqueeze(2), to_ego_frame(t.future, t.pose0)}, 2);
  const Tensor mask =
      torch::cat({in.vehicle_mask.unsqueeze(-1), t.future_mask.logical_and(in.vehicle_mask.unsqueeze(-1))}, 2);
  const Tensor dist = (a.position - truth).pow(2).sum(-1).sqrt();  // [B, N, T]
  const Tensor m = mask.to(dist.dtype());
  ReconstructionErrors e;
  e.valid = in.vehicle_mask;
  e.ade = (dist * m).sum(-1) / m.sum(-1).clamp_min(1.0);
  const int64_t T = dist.size(2);
  const Tensor steps = torch::arange(T, mask.options().dtype(torch::kInt64));
  const Tensor last = (mask.to(torch::kInt64) * steps).argmax(-1);  // [B, N]
  e.fde = dist.gather(2, last.unsqueeze(-1)).squeeze(-1);
  return e;
}

}  // namespace itraj::model
