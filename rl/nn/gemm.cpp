// The layers' matrix products (see gemm.h).
#include "rl/nn/gemm.h"

#include <algorithm>
#include <cmath>

#if defined(__AVX512F__)
#include <immintrin.h>
#endif

namespace fragaria::rl::nn {

namespace {

using Kind = Epilogue::Kind;

// One element's epilogue in scalar form (the plain loop, and the reference for the kernel).
template <Kind E>
float finish(float sum, float old, const Epilogue& e, Index i, Index j) {
  if constexpr (E == Kind::kStore) return sum;
  if constexpr (E == Kind::kAccumulate) return old + sum;
  if constexpr (E == Kind::kBias) return sum + e.bias[j];
  if constexpr (E == Kind::kBiasRelu) return std::max(sum + e.bias[j], 0.0f);
  if constexpr (E == Kind::kMask) return e.mask[i + j * e.mask_ld] > 0.0f ? sum : 0.0f;
}

#if defined(__AVX512F__)

// Registers: a tile of C is V vectors of 16 rows by NR columns, held in V x NR accumulators
// (at most 2 x 12 = 24 of the 32 registers), with V loads of A and NR broadcasts of B per p.
constexpr int kTileColumns = 12;
constexpr Index kTileRows = 32;

inline __mmask16 lanes(Index rows) {
  return rows >= 16 ? __mmask16(0xFFFF) : static_cast<__mmask16>((1u << rows) - 1u);
}

template <int V, int NR, Kind E>
void tile(Index k, const float* a, Index lda, const Strided& b, float* c, Index ldc,
          __mmask16 last, const Epilogue& e, Index i0, Index j0) {
  __m512 acc[V][NR];
#pragma GCC unroll 32
  for (int j = 0; j < NR; ++j)
#pragma GCC unroll 2
    for (int v = 0; v < V; ++v) acc[v][j] = _mm512_setzero_ps();
  const float* bp = b.data + j0 * b.col_stride;
  for (Index p = 0; p < k; ++p, a += lda, bp += b.row_stride) {
    __m512 column[V];
#pragma GCC unroll 2
    for (int v = 0; v < V; ++v)
      column[v] = v + 1 < V ? _mm512_loadu_ps(a + 16 * v) : _mm512_maskz_loadu_ps(last, a + 16 * v);
#pragma GCC unroll 32
    for (int j = 0; j < NR; ++j) {
      const __m512 bj = _mm512_set1_ps(bp[j * b.col_stride]);
#pragma GCC unroll 2
      for (int v = 0; v < V; ++v) acc[v][j] = _mm512_fmadd_ps(column[v], bj, acc[v][j]);
    }
  }
  const __m512 zero = _mm512_setzero_ps();
#pragma GCC unroll 32
  for (int j = 0; j < NR; ++j) {
#pragma GCC unroll 2
    for (int v = 0; v < V; ++v) {
      const __mmask16 m = v + 1 < V ? __mmask16(0xFFFF) : last;
      float* out = c + 16 * v + j * ldc;
      __m512 r = acc[v][j];
      if constexpr (E == Kind::kAccumulate) r = _mm512_add_ps(_mm512_maskz_loadu_ps(m, out), r);
      if constexpr (E == Kind::kBias || E == Kind::kBiasRelu)
        r = _mm512_add_ps(r, _mm512_set1_ps(e.bias[j0 + j]));
      if constexpr (E == Kind::kBiasRelu) r = _mm512_max_ps(r, zero);
      if constexpr (E == Kind::kMask) {
        const __m512 gate =
            _mm512_maskz_loadu_ps(m, e.mask + (i0 + 16 * v) + (j0 + j) * e.mask_ld);
        r = _mm512_maskz_mov_ps(_mm512_cmp_ps_mask(gate, zero, _CMP_GT_OQ), r);
      }
      _mm512_mask_storeu_ps(out, m, r);
    }
  }
}

template <int NR, Kind E>
void column_block(Index m, Index k, const float* a, Index lda, const Strided& b, float* c,
                  Index ldc, const Epilogue& e, Index j0) {
  for (Index i0 = 0; i0 < m; i0 += kTileRows) {
    const Index rows = std::min(kTileRows, m - i0);
    float* ci = c + i0 + j0 * ldc;
    if (rows > 16)
      tile<2, NR, E>(k, a + i0, lda, b, ci, ldc, lanes(rows - 16), e, i0, j0);
    else
      tile<1, NR, E>(k, a + i0, lda, b, ci, ldc, lanes(rows), e, i0, j0);
  }
}

template <Kind E>
void gemm_kernel(Index m, Index n, Index k, const float* a, Index lda, const Strided& b, float* c,
                 Index ldc, const Epilogue& e) {
  for (Index j0 = 0; j0 < n; j0 += kTileColumns) {
    switch (std::min<Index>(kTileColumns, n - j0)) {
#define FRAGARIA_COLUMNS(NR) \
  case NR:                   \
    column_block<NR, E>(m, k, a, lda, b, c, ldc, e, j0); \
    break;
      FRAGARIA_COLUMNS(1)
      FRAGARIA_COLUMNS(2)
      FRAGARIA_COLUMNS(3)
      FRAGARIA_COLUMNS(4)
      FRAGARIA_COLUMNS(5)
      FRAGARIA_COLUMNS(6)
      FRAGARIA_COLUMNS(7)
      FRAGARIA_COLUMNS(8)
      FRAGARIA_COLUMNS(9)
      FRAGARIA_COLUMNS(10)
      FRAGARIA_COLUMNS(11)
      FRAGARIA_COLUMNS(12)
#undef FRAGARIA_COLUMNS
    }
  }
}

// One stage of a 16 x 16 transpose in registers: rows x and x + H (x without bit H) swap
// their off-diagonal H x H blocks.
template <int H>
inline void butterfly(__m512 (&r)[16], const int* low_index, const int* high_index) {
  const __m512i low = _mm512_load_si512(low_index), high = _mm512_load_si512(high_index);
#pragma GCC unroll 16
  for (int x = 0; x < 16; ++x) {
    if (x & H) continue;
    const __m512 p = r[x], q = r[x + H];
    r[x] = _mm512_permutex2var_ps(p, low, q);
    r[x + H] = _mm512_permutex2var_ps(p, high, q);
  }
}

#else  // no AVX-512: the same sums, one column of C at a time (vectorised over the rows).

template <Kind E>
void gemm_kernel(Index m, Index n, Index k, const float* a, Index lda, const Strided& b, float* c,
                 Index ldc, const Epilogue& e) {
  constexpr Index kRows = 256;
  float sum[kRows];
  for (Index j = 0; j < n; ++j)
    for (Index i0 = 0; i0 < m; i0 += kRows) {
      const Index rows = std::min(kRows, m - i0);
      std::fill(sum, sum + rows, 0.0f);
      for (Index p = 0; p < k; ++p) {
        const float bj = b.data[p * b.row_stride + j * b.col_stride];
        const float* ap = a + i0 + p * lda;
        for (Index i = 0; i < rows; ++i) sum[i] = std::fma(ap[i], bj, sum[i]);
      }
      float* out = c + i0 + j * ldc;
      for (Index i = 0; i < rows; ++i) out[i] = finish<E>(sum[i], out[i], e, i0 + i, j);
    }
}

#endif

}  // namespace

void gemm(Index m, Index n, Index k, const float* a, Index lda, Strided b, float* c, Index ldc,
          const Epilogue& e) {
  if (m <= 0 || n <= 0) return;
  switch (e.kind) {
    case Kind::kStore: return gemm_kernel<Kind::kStore>(m, n, k, a, lda, b, c, ldc, e);
    case Kind::kAccumulate: return gemm_kernel<Kind::kAccumulate>(m, n, k, a, lda, b, c, ldc, e);
    case Kind::kBias: return gemm_kernel<Kind::kBias>(m, n, k, a, lda, b, c, ldc, e);
    case Kind::kBiasRelu: return gemm_kernel<Kind::kBiasRelu>(m, n, k, a, lda, b, c, ldc, e);
    case Kind::kMask: return gemm_kernel<Kind::kMask>(m, n, k, a, lda, b, c, ldc, e);
  }
}

void transpose_with_column_sums(Index rows, Index cols, const float* in, Index ld_in, float* out,
                                Index ld_out, float* column_sums) {
#if defined(__AVX512F__)
  // Blocks of 16 x 16: 16 column segments of `in` are loaded, transposed in registers by four
  // butterfly stages (blocks of 8, 4, 2 and 1 lanes swapped), and stored as 16 column segments
  // of `out`. The sums add the transposed vectors, so each lane adds its column's values in
  // increasing row order.
  alignas(64) static constexpr int kLow[4][16] = {
      {0, 1, 2, 3, 4, 5, 6, 7, 16, 17, 18, 19, 20, 21, 22, 23},
      {0, 1, 2, 3, 16, 17, 18, 19, 8, 9, 10, 11, 24, 25, 26, 27},
      {0, 1, 16, 17, 4, 5, 20, 21, 8, 9, 24, 25, 12, 13, 28, 29},
      {0, 16, 2, 18, 4, 20, 6, 22, 8, 24, 10, 26, 12, 28, 14, 30}};
  alignas(64) static constexpr int kHigh[4][16] = {
      {8, 9, 10, 11, 12, 13, 14, 15, 24, 25, 26, 27, 28, 29, 30, 31},
      {4, 5, 6, 7, 20, 21, 22, 23, 12, 13, 14, 15, 28, 29, 30, 31},
      {2, 3, 18, 19, 6, 7, 22, 23, 10, 11, 26, 27, 14, 15, 30, 31},
      {1, 17, 3, 19, 5, 21, 7, 23, 9, 25, 11, 27, 13, 29, 15, 31}};
  for (Index j0 = 0; j0 < cols; j0 += 16) {
    const Index nc = std::min<Index>(16, cols - j0);
    const __mmask16 col_lanes = lanes(nc);
    __m512 sums = _mm512_setzero_ps();
    for (Index i0 = 0; i0 < rows; i0 += 16) {
      const Index nr = std::min<Index>(16, rows - i0);
      const __mmask16 row_lanes = lanes(nr);
      __m512 r[16];
#pragma GCC unroll 16
      for (int jj = 0; jj < 16; ++jj)
        r[jj] = jj < nc ? _mm512_maskz_loadu_ps(row_lanes, in + i0 + (j0 + jj) * ld_in)
                        : _mm512_setzero_ps();
      // r[jj] lane ii = in(i0 + ii, j0 + jj); after the stages, r[ii] lane jj is the same.
      butterfly<8>(r, kLow[0], kHigh[0]);
      butterfly<4>(r, kLow[1], kHigh[1]);
      butterfly<2>(r, kLow[2], kHigh[2]);
      butterfly<1>(r, kLow[3], kHigh[3]);
#pragma GCC unroll 16
      for (int ii = 0; ii < 16; ++ii) {
        if (ii >= nr) break;
        _mm512_mask_storeu_ps(out + j0 + (i0 + ii) * ld_out, col_lanes, r[ii]);
        sums = _mm512_add_ps(sums, r[ii]);
      }
    }
    if (column_sums != nullptr) _mm512_mask_storeu_ps(column_sums + j0, col_lanes, sums);
  }
#else
  for (Index j = 0; j < cols; ++j) {
    float sum = 0.0f;
    for (Index i = 0; i < rows; ++i) {
      out[j + i * ld_out] = in[i + j * ld_in];
      sum += in[i + j * ld_in];
    }
    if (column_sums != nullptr) column_sums[j] = sum;
  }
#endif
}

}  // namespace fragaria::rl::nn
