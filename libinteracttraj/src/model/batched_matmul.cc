// Item-parallel batched products with their own backward (model/batched_matmul.h).
#include "interacttraj/model/batched_matmul.h"

#include <ATen/Parallel.h>
#include <ATen/record_function.h>
#include <dlfcn.h>

#include <algorithm>
#include <climits>
#include <cstdint>

#include "interacttraj/core/error.h"

namespace itraj::model {

namespace {

using torch::Tensor;
using torch::autograd::AutogradContext;
using torch::autograd::variable_list;

// The Fortran BLAS gemm: C = alpha op(A) op(B) + beta C, column-major, 32-bit integers (the LP64
// OpenBLAS that Debian's LibTorch links).
template <typename T>
using GemmFn = void (*)(const char* transa, const char* transb, const int* m, const int* n, const int* k,
                        const T* alpha, const T* a, const int* lda, const T* b, const int* ldb, const T* beta, T* c,
                        const int* ldc);

struct Blas {
  GemmFn<float> s = nullptr;
  GemmFn<double> d = nullptr;
};

// The gemm that LibTorch's own products call: the first definition in the process's global scope
// (libtorch_cpu needs the BLAS, so it is loaded before any tensor exists).
const Blas& blas() {
  static const Blas b = [] {
    Blas r;
    r.s = reinterpret_cast<GemmFn<float>>(dlsym(RTLD_DEFAULT, "sgemm_"));
    r.d = reinterpret_cast<GemmFn<double>>(dlsym(RTLD_DEFAULT, "dgemm_"));
    return r;
  }();
  return b;
}

template <typename T>
GemmFn<T> gemm_fn();
template <>
GemmFn<float> gemm_fn<float>() {
  return blas().s;
}
template <>
GemmFn<double> gemm_fn<double>() {
  return blas().d;
}

bool fits_int(int64_t v) { return v >= 0 && v <= INT_MAX; }

// One operand as BLAS reads it: item i's row-major matrix X [R, C] (strides rs, cs) at
// p + i * item_stride, described as its transpose X^T, a column-major C x R matrix: 'N' with
// leading dimension ld (X's rows are contiguous) or 'T' of a column-major R x C (its columns are).
template <typename T>
struct Operand {
  const T* p = nullptr;
  int64_t item_stride = 0;
  char trans = 'N';
  int ld = 1;
};

// The description of x's item matrices ([R, C], the last two dimensions), or false when neither
// dimension has a unit stride (or a leading dimension does not fit BLAS's integers).
template <typename T>
bool describe(const Tensor& x, Operand<T>& op) {
  const int64_t R = x.size(-2), C = x.size(-1), rs = x.stride(-2), cs = x.stride(-1);
  op.p = x.data_ptr<T>();
  op.item_stride = x.dim() == 3 ? x.stride(0) : 0;
  if (C == 1 || cs == 1) {
    const int64_t ld = R == 1 ? std::max<int64_t>(C, 1) : rs;
    if (ld >= std::max<int64_t>(C, 1) && fits_int(ld)) {
      op.trans = 'N';
      op.ld = static_cast<int>(ld);
      return true;
    }
  }
  if (R == 1 || rs == 1) {
    const int64_t ld = C == 1 ? std::max<int64_t>(R, 1) : cs;
    if (ld >= std::max<int64_t>(R, 1) && fits_int(ld)) {
      op.trans = 'T';
      op.ld = static_cast<int>(ld);
      return true;
    }
  }
  return false;
}

// x, or a contiguous copy of it when BLAS cannot read its item matrices as they are.
template <typename T>
Operand<T> operand(const Tensor& x, Tensor& keep) {
  Operand<T> op;
  if (describe<T>(x, op)) return op;
  keep = x.contiguous();
  const bool ok = describe<T>(keep, op);  // a contiguous matrix always is
  ITRAJ_ASSERT(ok);
  return op;
}

// Whether the items go over the threads (each item's product on one thread) or one after the
// other (each product threaded by the BLAS): over the threads when every thread gets the same
// number of items, or at least two each.
bool items_over_threads(int64_t items) {
  const int64_t threads = at::get_num_threads();
  if (threads <= 1 || at::in_parallel_region()) return false;
  return items >= 2 * threads || (items >= threads && items % threads == 0);
}

// out[i] (+)= a[i] b[i] for the row-major out [B, M, N] (contiguous, beta 0 or 1): in BLAS's
// column-major terms out[i]^T = b[i]^T a[i]^T.
template <typename T>
void gemm_items(const Operand<T>& a, const Operand<T>& b, T* out, int64_t items, int M, int N, int K, T beta,
                bool over_threads) {
  const GemmFn<T> gemm = gemm_fn<T>();
  const T one = 1;
  const int64_t out_stride = static_cast<int64_t>(M) * N;
  auto run = [&](int64_t i0, int64_t i1) {
    for (int64_t i = i0; i < i1; ++i) {
      gemm(&b.trans, &a.trans, &N, &M, &K, &one, b.p + i * b.item_stride, &b.ld, a.p + i * a.item_stride, &a.ld, &beta,
           out + i * out_stride, &N);
    }
  };
  if (over_threads) {
    at::parallel_for(0, items, 1, run);
  } else {
    run(0, items);
  }
}

// bias + a[i] b[i] into a new contiguous [B, M, N]; a is [B, M, K] or [M, K], b [B, K, N].
template <typename T>
Tensor products_t(const Tensor& a, const Tensor& b, const Tensor& bias) {
  RECORD_FUNCTION("itraj::batched_matmul", std::vector<c10::IValue>({a, b}));  // named for profilers
  const int64_t B = b.size(0), M = a.size(-2), K = a.size(-1), N = b.size(2);
  Tensor out = bias.defined() ? bias.expand({B, M, N}).contiguous() : torch::empty({B, M, N}, b.options());
  if (B == 0 || M == 0 || N == 0) return out;
  if (K == 0) return bias.defined() ? out : out.zero_();
  Tensor keep_a, keep_b;
  const Operand<T> oa = operand<T>(a, keep_a), ob = operand<T>(b, keep_b);
  gemm_items<T>(oa, ob, out.data_ptr<T>(), B, static_cast<int>(M), static_cast<int>(N), static_cast<int>(K),
                bias.defined() ? T(1) : T(0), items_over_threads(B));
  return out;
}

// The sum over items of g[i] c[i], [M, N], for g [B, M, K] and c [B, K, N]: with the items over
// the threads, one partial sum per thread (a fixed split for a given thread count), added in
// order; otherwise one running sum.
template <typename T>
Tensor summed_products_t(const Tensor& g, const Tensor& c) {
  RECORD_FUNCTION("itraj::batched_matmul_sum", std::vector<c10::IValue>({g, c}));
  const int64_t B = g.size(0), M = g.size(1), K = g.size(2), N = c.size(2);
  if (B == 0 || K == 0) return torch::zeros({M, N}, g.options());
  Tensor keep_g, keep_c;
  const Operand<T> og = operand<T>(g, keep_g), oc = operand<T>(c, keep_c);
  const GemmFn<T> gemm = gemm_fn<T>();
  const int Mi = static_cast<int>(M), Ni = static_cast<int>(N), Ki = static_cast<int>(K);
  const T one = 1, zero = 0;
  const int64_t chunks = items_over_threads(B) ? at::get_num_threads() : 1;
  Tensor partial = torch::empty({chunks, M, N}, g.options());
  T* base = partial.data_ptr<T>();
  auto run = [&](int64_t c0, int64_t c1) {
    for (int64_t k = c0; k < c1; ++k) {
      T* out = base + k * M * N;
      const int64_t i0 = k * B / chunks, i1 = (k + 1) * B / chunks;
      for (int64_t i = i0; i < i1; ++i) {
        gemm(&oc.trans, &og.trans, &Ni, &Mi, &Ki, &one, oc.p + i * oc.item_stride, &oc.ld, og.p + i * og.item_stride,
             &og.ld, i == i0 ? &zero : &one, out, &Ni);
      }
    }
  };
  if (chunks > 1) {
    at::parallel_for(0, chunks, 1, run);
    return partial.sum(0);
  }
  run(0, 1);
  return partial.select(0, 0);
}

Tensor products(const Tensor& a, const Tensor& b, const Tensor& bias) {
  return b.scalar_type() == torch::kFloat32 ? products_t<float>(a, b, bias) : products_t<double>(a, b, bias);
}

Tensor summed_products(const Tensor& g, const Tensor& c) {
  return g.scalar_type() == torch::kFloat32 ? summed_products_t<float>(g, c) : summed_products_t<double>(g, c);
}

// The gradients of a and b (when needed) of a[i] b[i] for the upstream gradient g: g[i] b[i]^T
// (summed over i for a shared a) and a[i]^T g[i].
variable_list product_gradients(AutogradContext* ctx, const Tensor& g) {
  const variable_list saved = ctx->get_saved_variables();
  const Tensor a = saved[0].detach(), b = saved[1].detach();
  Tensor ga, gb;
  if (ctx->needs_input_grad(0)) {
    ga = a.dim() == 2 ? summed_products(g, b.transpose(1, 2)) : products(g, b.transpose(1, 2), {});
  }
  if (ctx->needs_input_grad(1)) gb = products(a.dim() == 2 ? a.t() : a.transpose(1, 2), g, {});
  return {ga, gb};
}

// Two Functions, since a custom Function's inputs must all be defined tensors.
struct BatchedMatmulFunction : torch::autograd::Function<BatchedMatmulFunction> {
  static Tensor forward(AutogradContext* ctx, const Tensor& a, const Tensor& b) {
    ctx->save_for_backward({a, b});
    return products(a.detach(), b.detach(), {});
  }
  static variable_list backward(AutogradContext* ctx, variable_list grads) {
    return product_gradients(ctx, grads[0].detach());
  }
};

struct BatchedMatmulBiasFunction : torch::autograd::Function<BatchedMatmulBiasFunction> {
  static Tensor forward(AutogradContext* ctx, const Tensor& a, const Tensor& b, const Tensor& bias) {
    ctx->save_for_backward({a, b});
    ctx->saved_data["bias_sizes"] = bias.sizes().vec();
    return products(a.detach(), b.detach(), bias.detach());
  }
  static variable_list backward(AutogradContext* ctx, variable_list grads) {
    const Tensor g = grads[0].detach();
    variable_list out = product_gradients(ctx, g);
    out.push_back(ctx->needs_input_grad(2) ? g.sum_to_size(ctx->saved_data["bias_sizes"].toIntVector()) : Tensor());
    return out;
  }
};

// Whether this call can take the item-parallel path.
bool blas_path(const Tensor& a, const Tensor& b, const Tensor& bias) {
  const auto dtype = b.scalar_type();
  if (dtype != torch::kFloat32 && dtype != torch::kFloat64) return false;
  if (a.scalar_type() != dtype || (bias.defined() && bias.scalar_type() != dtype)) return false;
  if (!a.device().is_cpu() || !b.device().is_cpu() || (bias.defined() && !bias.device().is_cpu())) return false;
  if (dtype == torch::kFloat32 ? blas().s == nullptr : blas().d == nullptr) return false;
  // Every size and leading dimension BLAS sees is at most the largest extent or stride here.
  for (const Tensor* t : {&a, &b}) {
    for (int64_t d = 0; d < t->dim(); ++d) {
      if (!fits_int(t->size(d)) || !fits_int(t->stride(d))) return false;
    }
  }
  return fits_int(a.size(-2) * b.size(2));
}

}  // namespace

bool batched_matmul_uses_blas() { return blas().s != nullptr && blas().d != nullptr; }

Tensor batched_matmul(const Tensor& a, const Tensor& b, const Tensor& bias) {
  ITRAJ_CHECK(b.dim() == 3 && (a.dim() == 2 || a.dim() == 3),
              "batched_matmul: expected a [B, M, K] or [M, K] and b [B, K, N], found %lld and %lld dimensions",
              static_cast<long long>(a.dim()), static_cast<long long>(b.dim()));
  ITRAJ_CHECK(a.size(-1) == b.size(1) && (a.dim() == 2 || a.size(0) == b.size(0)),
              "batched_matmul: a [%s] and b [%s] do not multiply", c10::str(a.sizes()).c_str(),
              c10::str(b.sizes()).c_str());
  if (!blas_path(a, b, bias)) {  // the stock batched products and their autograd
    const Tensor a3 = a.dim() == 2 ? a.unsqueeze(0).expand({b.size(0), a.size(0), a.size(1)}) : a;
    return bias.defined() ? torch::baddbmm(bias, a3, b) : torch::bmm(a3, b);
  }
  return bias.defined() ? BatchedMatmulBiasFunction::apply(a, b, bias) : BatchedMatmulFunction::apply(a, b);
}

}  // namespace itraj::model
