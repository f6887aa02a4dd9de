// The matrix products of the layers, on column-major float storage, with the elementwise
// step that follows each product (bias, ReLU, ReLU mask) done while the result is still in
// registers.
//
// Layout: element (i, j) of a matrix is at data[i + j * ld]. The first operand A (m x k) is
// read down its columns; the second operand B (k x n) may have any strides, so that W and
// W^T of a weight matrix are both read in place:
//   y = x W^T + b    gemm(batch, out, in, x, batch, {W, out, 1}, y, batch, bias_relu(b))
//   dx = dy W        gemm(batch, in, out, dy, batch, {W, 1, out}, dx, batch, ...)
//   dW = dy^T x      gemm(out, in, batch, dyT, out, {x, 1, batch}, dW, out, store())
// The last needs dy transposed (transpose_with_row_sums, which also gives the bias
// gradient).
//
// Each element of C is one sum over p = 0..k-1 in increasing p, computed with fused
// multiply-adds; it does not depend on m, n, on where the element lies in C, or on the
// thread that computes it. With AVX-512 (this build's -march=native on the project's
// machines) the products run in a register-blocked kernel of 32 x 12 results; without it, in
// a plain loop with the same operations in the same order (the same results).
#pragma once

#include <cstddef>

namespace fragaria::rl::nn {

using Index = std::ptrdiff_t;

/// The second operand: B(p, j) = data[p * row_stride + j * col_stride].
struct Strided {
  const float* data;
  Index row_stride, col_stride;
};

/// What happens to each sum c = (A B)(i, j) before it is stored in C(i, j).
struct Epilogue {
  enum class Kind { kStore, kAccumulate, kBias, kBiasRelu, kMask };
  Kind kind = Kind::kStore;
  const float* bias = nullptr;  // per column j of C: kBias (c + b_j), kBiasRelu (max(c + b_j, 0))
  const float* mask = nullptr;  // kMask: c where mask(i, j) > 0, else 0 (a ReLU's backward)
  Index mask_ld = 0;
};
inline Epilogue store() { return {}; }
inline Epilogue accumulate() { return {Epilogue::Kind::kAccumulate}; }
inline Epilogue add_bias(const float* bias) { return {Epilogue::Kind::kBias, bias}; }
inline Epilogue add_bias_relu(const float* bias) { return {Epilogue::Kind::kBiasRelu, bias}; }
inline Epilogue relu_mask(const float* mask, Index ld) {
  return {Epilogue::Kind::kMask, nullptr, mask, ld};
}

/// C (m x n, leading dimension ldc) = epilogue(A (m x k, leading dimension lda) B). k = 0 gives
/// c = 0. C may not overlap A, B or the mask.
void gemm(Index m, Index n, Index k, const float* a, Index lda, Strided b, float* c, Index ldc,
          const Epilogue& epilogue);

/// out (cols x rows, leading dimension ld_out) = in^T for in (rows x cols, leading dimension
/// ld_in); column_sums[j] (when not null) = the sum over i of in(i, j), in increasing i.
void transpose_with_column_sums(Index rows, Index cols, const float* in, Index ld_in, float* out,
                                Index ld_out, float* column_sums);

}  // namespace fragaria::rl::nn
