// The layers' matrix products: every shape class of the kernel (full and partial tiles of
// rows and columns, k = 0, strided operands, leading dimensions larger than the rows) and
// every epilogue, element for element against the plain definition
//   c = fma(a(i, k-1), b(k-1, j), ... fma(a(i, 0), b(0, j), 0))
// which the header promises exactly, and against the product in double to float rounding.
#include "rl/nn/gemm.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace fragaria::rl::nn {
namespace {

std::vector<float> random_values(std::size_t n, std::mt19937_64& rng) {
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::vector<float> v(n);
  for (float& x : v) x = u(rng);
  return v;
}

struct Case {
  Index m, n, k;
};

float reference(const Case& s, const std::vector<float>& a, Index lda, const Strided& b, Index i,
                Index j, double* exact) {
  float sum = 0.0f;
  double d = 0.0;
  for (Index p = 0; p < s.k; ++p) {
    const float bv = b.data[p * b.row_stride + j * b.col_stride];
    sum = std::fma(a[i + p * lda], bv, sum);
    d += static_cast<double>(a[i + p * lda]) * bv;
  }
  *exact = d;
  return sum;
}

TEST(Gemm, EveryTileShapeAndEpilogueEqualsTheDefinition) {
  std::mt19937_64 rng(7);
  const std::vector<Index> ms{1, 5, 15, 16, 17, 31, 32, 33, 48, 64, 100};
  const std::vector<Index> ns{1, 2, 7, 11, 12, 13, 24, 25, 30};
  const std::vector<Index> ks{0, 1, 3, 17, 64};
  int checked = 0;
  for (Index m : ms)
    for (Index n : ns)
      for (Index k : ks)
        for (int transposed_b = 0; transposed_b < 2; ++transposed_b) {
          const Case s{m, n, k};
          const Index lda = m + 3, ldc = m + 2, ldb = transposed_b ? k + 1 : n + 4;
          const std::vector<float> a = random_values(static_cast<std::size_t>(lda * k + 1), rng);
          const std::vector<float> bdata = random_values(
              static_cast<std::size_t>((transposed_b ? ldb * n : ldb * k) + 1), rng);
          // B(p, j) at p * 1 + j * ldb (a column-major B) or p * ldb + j (W^T read in place).
          const Strided b = transposed_b ? Strided{bdata.data(), 1, ldb}
                                         : Strided{bdata.data(), ldb, 1};
          const std::vector<float> bias = random_values(static_cast<std::size_t>(n), rng);
          const std::vector<float> mask = random_values(static_cast<std::size_t>(ldc * n), rng);
          const std::vector<float> before = random_values(static_cast<std::size_t>(ldc * n), rng);
          const Epilogue epilogues[] = {store(), accumulate(), add_bias(bias.data()),
                                        add_bias_relu(bias.data()), relu_mask(mask.data(), ldc)};
          for (const Epilogue& e : epilogues) {
            std::vector<float> c = before;
            gemm(m, n, k, a.data(), lda, b, c.data(), ldc, e);
            for (Index j = 0; j < n; ++j)
              for (Index i = 0; i < ldc; ++i) {
                const float got = c[i + j * ldc];
                if (i >= m) {  // rows past m are left alone
                  ASSERT_EQ(got, before[i + j * ldc]);
                  continue;
                }
                double exact;
                const float sum = reference(s, a, lda, b, i, j, &exact);
                float expected = sum;
                double expected_exact = exact;
                switch (e.kind) {
                  case Epilogue::Kind::kStore: break;
                  case Epilogue::Kind::kAccumulate:
                    expected = before[i + j * ldc] + sum;
                    expected_exact += before[i + j * ldc];
                    break;
                  case Epilogue::Kind::kBias:
                    expected = sum + bias[j];
                    expected_exact += bias[j];
                    break;
                  case Epilogue::Kind::kBiasRelu:
                    expected = std::max(sum + bias[j], 0.0f);
                    expected_exact = std::max(expected_exact + bias[j], 0.0);
                    break;
                  case Epilogue::Kind::kMask:
                    expected = mask[i + j * ldc] > 0 ? sum : 0.0f;
                    expected_exact = mask[i + j * ldc] > 0 ? exact : 0.0;
                    break;
                }
                ASSERT_EQ(got, expected) << "m " << m << " n " << n << " k " << k << " i " << i
                                         << " j " << j << " kind " << static_cast<int>(e.kind);
                // The definition is the product: within float rounding of the double sum
                // (terms of size <= 1, at most k + 2 roundings).
                ASSERT_NEAR(got, expected_exact, 1e-6 * (k + 2) + 1e-7);
                ++checked;
              }
          }
        }
  EXPECT_GT(checked, 1000000);
}

TEST(Gemm, TransposeWithColumnSums) {
  std::mt19937_64 rng(8);
  for (Index rows : {1, 15, 16, 17, 40, 256})
    for (Index cols : {1, 7, 16, 25, 33}) {
      const Index ld_in = rows + 1, ld_out = cols + 5;
      const std::vector<float> in = random_values(static_cast<std::size_t>(ld_in * cols), rng);
      std::vector<float> out(static_cast<std::size_t>(ld_out * rows), 42.0f), sums(cols + 1, 7.0f);
      transpose_with_column_sums(rows, cols, in.data(), ld_in, out.data(), ld_out, sums.data());
      for (Index j = 0; j < cols; ++j) {
        float sum = 0.0f;
        for (Index i = 0; i < rows; ++i) {
          ASSERT_EQ(out[j + i * ld_out], in[i + j * ld_in]) << rows << " x " << cols;
          sum += in[i + j * ld_in];
        }
        ASSERT_EQ(sums[j], sum) << "column " << j << " of " << rows << " x " << cols;
      }
      for (Index i = 0; i < rows; ++i)
        for (Index j = cols; j < ld_out; ++j) ASSERT_EQ(out[j + i * ld_out], 42.0f);
      EXPECT_EQ(sums[cols], 7.0f);
      transpose_with_column_sums(rows, cols, in.data(), ld_in, out.data(), ld_out, nullptr);
    }
}

}  // namespace
}  // namespace fragaria::rl::nn
