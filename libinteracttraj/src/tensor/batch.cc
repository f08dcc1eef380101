// WindowSample -> padded tensors (tensor/batch.h).
#include "interacttraj/tensor/batch.h"

#include <algorithm>
#include <cstring>

#include "interacttraj/codes/code_book.h"
#include "interacttraj/core/error.h"

namespace itraj::tensor {

namespace {

const auto kF32 = torch::TensorOptions().dtype(torch::kFloat32);
const auto kI64 = torch::TensorOptions().dtype(torch::kInt64);
const auto kBool = torch::TensorOptions().dtype(torch::kBool);

// Copies rows of `width` values of sample b into tensor t[b, :rows, ...] (contiguous layout).
template <typename T, typename U>
void put_rows(torch::Tensor& t, int64_t b, const std::vector<U>& src, int64_t rows, int64_t width) {
  if (rows == 0) return;
  T* dst = t.data_ptr<T>() + b * t.stride(0);
  const int64_t row_stride = t.dim() > 1 ? t.stride(1) : 1;
  for (int64_t r = 0; r < rows; ++r) {
    for (int64_t k = 0; k < width; ++k) dst[r * row_stride + k] = static_cast<T>(src[r * width + k]);
  }
}

}  // namespace

DecoderInput DecoderInput::to(const torch::Device& d) const {
  DecoderInput o = *this;
  for (torch::Tensor* t : {&o.segments, &o.segment_type, &o.segment_signal, &o.segment_mask, &o.vehicle_code,
                           &o.interaction_code, &o.vehicle_mask, &o.type}) {
    *t = t->to(d);
  }
  return o;
}

Targets Targets::to(const torch::Device& d) const {
  Targets o = *this;
  for (torch::Tensor* t : {&o.start_segment, &o.position, &o.heading, &o.speed, &o.velocity_heading, &o.box, &o.pose0,
                           &o.future, &o.future_mask}) {
    *t = t->to(d);
  }
  return o;
}

DecoderInput collate_input(const std::vector<const WindowSample*>& samples, double range_m) {
  ITRAJ_ASSERT(!samples.empty());
  int64_t S = 1, N = 1;
  for (const WindowSample* s : samples) {
    S = std::max<int64_t>(S, s->num_segments);
    N = std::max<int64_t>(N, s->num_vehicles);
  }
  const int64_t B = static_cast<int64_t>(samples.size());
  DecoderInput in;
  in.range_m = range_m;
  in.segments = torch::zeros({B, S, 4}, kF32);
  in.segment_type = torch::zeros({B, S}, kI64);
  in.segment_signal = torch::zeros({B, S}, kI64);
  in.segment_mask = torch::zeros({B, S}, kBool);
  in.vehicle_code = torch::full({B, N, codes::kVehicleCodeLength}, static_cast<float>(codes::kPadding), kF32);
  in.interaction_code = torch::full({B, N, codes::kInteractionCodeLength}, static_cast<float>(codes::kPadding), kF32);
  in.vehicle_mask = torch::zeros({B, N}, kBool);
  in.type = torch::ones({B, N}, kI64);
  const float inv_range = static_cast<float>(1.0 / range_m);
  for (int64_t b = 0; b < B; ++b) {
    const WindowSample& s = *samples[b];
    std::vector<float> seg(s.segments);
    for (float& v : seg) v *= inv_range;
    put_rows<float>(in.segments, b, seg, s.num_segments, 4);
    put_rows<int64_t>(in.segment_type, b, s.segment_type, s.num_segments, 1);
    put_rows<int64_t>(in.segment_signal, b, s.segment_signal, s.num_segments, 1);
    in.segment_mask[b].narrow(0, 0, s.num_segments).fill_(true);
    put_rows<float>(in.vehicle_code, b, s.vehicle_code, s.num_vehicles, codes::kVehicleCodeLength);
    put_rows<float>(in.interaction_code, b, s.interaction_code, s.num_vehicles, codes::kInteractionCodeLength);
    in.vehicle_mask[b].narrow(0, 0, s.num_vehicles).fill_(true);
    put_rows<int64_t>(in.type, b, s.type, s.num_vehicles, 1);
  }
  return in;
}

Batch collate(const std::vector<const WindowSample*>& samples, double range_m) {
  ITRAJ_ASSERT(!samples.empty());
  Batch batch;
  batch.input = collate_input(samples, range_m);
  const int64_t B = batch.input.segments.size(0);
  const int64_t N = batch.input.vehicle_code.size(1);
  const int64_t F = samples.front()->num_future;
  Targets& t = batch.target;
  t.start_segment = torch::zeros({B, N}, kI64);
  t.position = torch::zeros({B, N, 2}, kF32);
  t.heading = torch::zeros({B, N}, kF32);
  t.speed = torch::zeros({B, N}, kF32);
  t.velocity_heading = torch::zeros({B, N}, kF32);
  t.box = torch::zeros({B, N, 2}, kF32);
  t.pose0 = torch::zeros({B, N, 3}, kF32);
  t.future = torch::zeros({B, N, F, 5}, kF32);
  t.future_mask = torch::zeros({B, N, F}, kBool);
  for (int64_t b = 0; b < B; ++b) {
    const WindowSample& s = *samples[b];
    ITRAJ_CHECK(s.num_future == F, "batch: window %s has %d future steps, the batch %lld", s.scenario_id.c_str(),
                s.num_future, static_cast<long long>(F));
    const int64_t n = s.num_vehicles;
    put_rows<int64_t>(t.start_segment, b, s.start_segment, n, 1);
    put_rows<float>(t.position, b, s.position, n, 2);
    put_rows<float>(t.heading, b, s.heading, n, 1);
    put_rows<float>(t.speed, b, s.speed, n, 1);
    put_rows<float>(t.velocity_heading, b, s.velocity_heading, n, 1);
    put_rows<float>(t.box, b, s.box, n, 2);
    put_rows<float>(t.pose0, b, s.pose0, n, 3);
    if (n > 0 && F > 0) {
      std::memcpy(t.future[b].data_ptr<float>(), s.future.data(), sizeof(float) * n * F * 5);
      bool* m = t.future_mask[b].data_ptr<bool>();
      for (int64_t k = 0; k < n * F; ++k) m[k] = s.future_valid[k] != 0;
    }
    batch.scenario_ids.push_back(s.scenario_id);
  }
  return batch;
}

}  // namespace itraj::tensor
