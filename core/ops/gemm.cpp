#include "core/ops/gemm.h"

#include <omp.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <memory>

#if defined(__AVX512F__) || (defined(__AVX2__) && defined(__FMA__))
#include <immintrin.h>
#endif

#include "core/threading.h"

// Layout of the computation (the Goto/BLIS scheme, written for row-major C):
//   for each column block of C (NC wide) and depth block (KC deep):
//     pack B[pc:pc+KC, jc:jc+NC] into NR-wide panels, k-major   (stays in L2/L3, reused by every row block)
//     for each row block (MC rows):
//       pack A[ic:ic+MC, pc:pc+KC] into MR-tall panels, k-major (stays in L2)
//       for each NR panel of B (stays in L1) and MR panel of A: the micro-kernel adds an MR x NR tile of C.
// Panels are zero-padded to whole MR / NR, so the micro-kernel never branches on edges inside its k loop; edge
// tiles are written with masked stores (AVX-512, AVX2) or a bounds-checked copy.
// With AVX-512 or AVX2 every C element is the same sum: one fused multiply-add per k in k order within a KC block,
// then alpha * sum + beta * C (beta 1 after the first block); only the tile shape (MR x NR) differs, so both
// give the same bits (gemm.h; tests/core/gemm_test.cpp checks it against std::fma in that order).
// Threads: C is cut into T rectangles (a tm x tn grid chosen to keep the blocks square), each thread runs the
// scheme above on its own rectangle with its own packing buffers. The operand shared along the cut is packed by
// each thread that needs it; that costs O(K (M + N)) against O(M N K / T) of arithmetic, and buys a GEMM with
// no barrier inside, which matters on a shared machine where a stalled thread would stall the others.

namespace rynn {

namespace {

#if defined(__AVX512F__) || !(defined(__AVX2__) && defined(__FMA__))
constexpr int MR = 8;    // rows of the C tile held in registers
constexpr int NR = 32;   // columns of the C tile: two 16-float vectors
constexpr int64_t MC = 64;    // rows of one packed A block (192 KiB: L2)
#else
// AVX2 (16 vector registers): a 6 x 16 tile is 12 accumulators, 2 B vectors and 1 broadcast A value.
constexpr int MR = 6;
constexpr int NR = 16;   // two 8-float vectors
constexpr int64_t MC = 72;    // a multiple of MR (216 KiB: L2)
#endif
// Block sizes, tuned on the 2-core AMD EPYC (Zen 5: 48 KiB L1d, 1 MiB L2) this project runs on, single thread,
// timed by thread CPU time beside OpenBLAS 0.3.21: KC 256/384/512/768 x MC 32..256 x NC 256..3072 were tried; a deep
// KC (fewer passes over C) with a short MC won (0.92-1.0x OpenBLAS at n = 256..2048, versus 0.73x for 256/128/512).
constexpr int64_t KC = kGemmDepthBlock;  // depth of one packed block (the same on every build: it sets the rounding)
constexpr int64_t NC = 1024;  // columns of one packed B block (3 MiB)

// Aligned scratch owned by one thread, grown on demand and kept for the next call.
struct Scratch {
  float* p = nullptr;
  size_t n = 0;
  ~Scratch() { std::free(p); }
  float* get(size_t want) {
    if (want > n) {
      std::free(p);
      size_t bytes = ((want * sizeof(float) + 63) / 64) * 64;
      p = static_cast<float*>(std::aligned_alloc(64, bytes));
      n = want;
    }
    return p;
  }
};
thread_local Scratch tl_a, tl_b;

// A rows [i0, i0+mc), depth [p0, p0+kc) -> panels of MR rows; panel r holds, for each k, its MR values.
void pack_a(bool ta, const float* A, int64_t lda, int64_t i0, int64_t mc, int64_t p0, int64_t kc, float* dst) {
  for (int64_t ir = 0; ir < mc; ir += MR) {
    int m = (int)std::min<int64_t>(MR, mc - ir);
    float* d = dst + ir * kc;
    if (!ta) {
      for (int i = 0; i < m; ++i) {
        const float* s = A + (i0 + ir + i) * lda + p0;
        for (int64_t k = 0; k < kc; ++k) d[k * MR + i] = s[k];
      }
      for (int i = m; i < MR; ++i)
        for (int64_t k = 0; k < kc; ++k) d[k * MR + i] = 0.0f;
    } else {
      for (int64_t k = 0; k < kc; ++k) {
        const float* s = A + (p0 + k) * lda + i0 + ir;
        float* dk = d + k * MR;
        int i = 0;
        for (; i < m; ++i) dk[i] = s[i];
        for (; i < MR; ++i) dk[i] = 0.0f;
      }
    }
  }
}

// B depth [p0, p0+kc), columns [j0, j0+nc) -> panels of NR columns; panel r holds, for each k, its NR values.
void pack_b(bool tb, const float* B, int64_t ldb, int64_t p0, int64_t kc, int64_t j0, int64_t nc, float* dst) {
  for (int64_t jr = 0; jr < nc; jr += NR) {
    int n = (int)std::min<int64_t>(NR, nc - jr);
    float* d = dst + jr * kc;
    if (!tb) {
      for (int64_t k = 0; k < kc; ++k) {
        const float* s = B + (p0 + k) * ldb + j0 + jr;
        float* dk = d + k * NR;
        if (n == NR) {
          std::memcpy(dk, s, NR * sizeof(float));
        } else {
          int j = 0;
          for (; j < n; ++j) dk[j] = s[j];
          for (; j < NR; ++j) dk[j] = 0.0f;
        }
      }
    } else {
      for (int j = 0; j < n; ++j) {
        const float* s = B + (j0 + jr + j) * ldb + p0;
        for (int64_t k = 0; k < kc; ++k) d[k * NR + j] = s[k];
      }
      for (int j = n; j < NR; ++j)
        for (int64_t k = 0; k < kc; ++k) d[k * NR + j] = 0.0f;
    }
  }
}

#if defined(__AVX512F__)
// C[0:m, 0:n] (ldc) = alpha * (a-panel . b-panel) + beta * C; a: kc x MR, b: kc x NR (packed, k-major).
void micro_kernel(int64_t kc, const float* a, const float* b, float* C, int64_t ldc, float alpha, float beta, int m,
                  int n) {
  __m512 c0[MR], c1[MR];
  for (int i = 0; i < MR; ++i) {
    c0[i] = c1[i] = _mm512_setzero_ps();
    _mm_prefetch(reinterpret_cast<const char*>(C + i * ldc), _MM_HINT_T0);  // the tile's rows arrive during the k loop
    _mm_prefetch(reinterpret_cast<const char*>(C + i * ldc + 16), _MM_HINT_T0);
  }
  for (int64_t k = 0; k < kc; ++k) {
    __m512 b0 = _mm512_load_ps(b), b1 = _mm512_load_ps(b + 16);
    _mm_prefetch(reinterpret_cast<const char*>(b + 8 * NR), _MM_HINT_T0);
#pragma GCC unroll 8
    for (int i = 0; i < MR; ++i) {
      __m512 ai = _mm512_set1_ps(a[i]);
      c0[i] = _mm512_fmadd_ps(ai, b0, c0[i]);
      c1[i] = _mm512_fmadd_ps(ai, b1, c1[i]);
    }
    a += MR;
    b += NR;
  }
  __mmask16 k0 = n >= 16 ? (__mmask16)0xFFFF : (__mmask16)((1u << n) - 1);
  __mmask16 k1 = n >= 32 ? (__mmask16)0xFFFF : n > 16 ? (__mmask16)((1u << (n - 16)) - 1) : (__mmask16)0;
  __m512 va = _mm512_set1_ps(alpha), vb = _mm512_set1_ps(beta);
  for (int i = 0; i < m; ++i) {
    float* ci = C + i * ldc;
    __m512 r0 = _mm512_mul_ps(va, c0[i]), r1 = _mm512_mul_ps(va, c1[i]);
    if (beta != 0.0f) {
      r0 = _mm512_fmadd_ps(vb, _mm512_maskz_loadu_ps(k0, ci), r0);
      r1 = _mm512_fmadd_ps(vb, _mm512_maskz_loadu_ps(k1, ci + 16), r1);
    }
    _mm512_mask_storeu_ps(ci, k0, r0);
    _mm512_mask_storeu_ps(ci + 16, k1, r1);
  }
}
#elif defined(__AVX2__) && defined(__FMA__)
// As above with 8-float vectors; edge tiles load and store through lane masks.
void micro_kernel(int64_t kc, const float* a, const float* b, float* C, int64_t ldc, float alpha, float beta, int m,
                  int n) {
  __m256 c0[MR], c1[MR];
  for (int i = 0; i < MR; ++i) {
    c0[i] = c1[i] = _mm256_setzero_ps();
    _mm_prefetch(reinterpret_cast<const char*>(C + i * ldc), _MM_HINT_T0);
  }
  for (int64_t k = 0; k < kc; ++k) {
    __m256 b0 = _mm256_load_ps(b), b1 = _mm256_load_ps(b + 8);
    _mm_prefetch(reinterpret_cast<const char*>(b + 8 * NR), _MM_HINT_T0);
#pragma GCC unroll 6
    for (int i = 0; i < MR; ++i) {
      __m256 ai = _mm256_broadcast_ss(a + i);
      c0[i] = _mm256_fmadd_ps(ai, b0, c0[i]);
      c1[i] = _mm256_fmadd_ps(ai, b1, c1[i]);
    }
    a += MR;
    b += NR;
  }
  const __m256 va = _mm256_set1_ps(alpha), vb = _mm256_set1_ps(beta);
  // The store loops run over every row with a test, fully unrolled, so c0 / c1 are indexed by constants and stay
  // in registers (indexed by a runtime bound the compiler kept them on the stack inside the k loop: 0.35x).
  // Full tiles store plainly, edge tiles through lane masks.
  if (n == NR) {
#pragma GCC unroll 6
    for (int i = 0; i < MR; ++i) {
      if (i >= m) break;
      float* ci = C + i * ldc;
      __m256 r0 = _mm256_mul_ps(va, c0[i]), r1 = _mm256_mul_ps(va, c1[i]);
      if (beta != 0.0f) {
        r0 = _mm256_fmadd_ps(vb, _mm256_loadu_ps(ci), r0);
        r1 = _mm256_fmadd_ps(vb, _mm256_loadu_ps(ci + 8), r1);
      }
      _mm256_storeu_ps(ci, r0);
      _mm256_storeu_ps(ci + 8, r1);
    }
    return;
  }
  const __m256i lane = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
  const __m256i k0 = _mm256_cmpgt_epi32(_mm256_set1_epi32(n), lane);      // lanes j < n
  const __m256i k1 = _mm256_cmpgt_epi32(_mm256_set1_epi32(n - 8), lane);  // lanes 8 + j < n
#pragma GCC unroll 6
  for (int i = 0; i < MR; ++i) {
    if (i >= m) break;
    float* ci = C + i * ldc;
    __m256 r0 = _mm256_mul_ps(va, c0[i]), r1 = _mm256_mul_ps(va, c1[i]);
    if (beta != 0.0f) {
      r0 = _mm256_fmadd_ps(vb, _mm256_maskload_ps(ci, k0), r0);
      r1 = _mm256_fmadd_ps(vb, _mm256_maskload_ps(ci + 8, k1), r1);
    }
    _mm256_maskstore_ps(ci, k0, r0);
    _mm256_maskstore_ps(ci + 8, k1, r1);
  }
}
#else
void micro_kernel(int64_t kc, const float* a, const float* b, float* C, int64_t ldc, float alpha, float beta, int m,
                  int n) {
  float acc[MR][NR] = {};
  for (int64_t k = 0; k < kc; ++k) {
    for (int i = 0; i < MR; ++i) {
      float ai = a[i];
      for (int j = 0; j < NR; ++j) acc[i][j] += ai * b[j];
    }
    a += MR;
    b += NR;
  }
  for (int i = 0; i < m; ++i) {
    float* ci = C + i * ldc;
    for (int j = 0; j < n; ++j) ci[j] = alpha * acc[i][j] + (beta != 0.0f ? beta * ci[j] : 0.0f);
  }
}
#endif

// One thread's rectangle C[m0:m1, n0:n1].
void gemm_block(bool ta, bool tb, int64_t m0, int64_t m1, int64_t n0, int64_t n1, int64_t K, float alpha,
                const float* A, int64_t lda, const float* B, int64_t ldb, float beta, float* C, int64_t ldc) {
  const int64_t ncmax = std::min<int64_t>(NC, ((n1 - n0 + NR - 1) / NR) * NR);
  const int64_t mcmax = std::min<int64_t>(MC, ((m1 - m0 + MR - 1) / MR) * MR);
  const int64_t kcmax = std::min<int64_t>(KC, K);
  float* bbuf = tl_b.get((size_t)(kcmax * ncmax));
  float* abuf = tl_a.get((size_t)(kcmax * mcmax));
  for (int64_t jc = n0; jc < n1; jc += NC) {
    int64_t nc = std::min<int64_t>(NC, n1 - jc);
    for (int64_t pc = 0; pc < K; pc += KC) {
      int64_t kc = std::min<int64_t>(KC, K - pc);
      float bet = pc == 0 ? beta : 1.0f;
      pack_b(tb, B, ldb, pc, kc, jc, nc, bbuf);
      for (int64_t ic = m0; ic < m1; ic += MC) {
        int64_t mc = std::min<int64_t>(MC, m1 - ic);
        pack_a(ta, A, lda, ic, mc, pc, kc, abuf);
        for (int64_t jr = 0; jr < nc; jr += NR) {
          int n = (int)std::min<int64_t>(NR, nc - jr);
          for (int64_t ir = 0; ir < mc; ir += MR) {
            int m = (int)std::min<int64_t>(MR, mc - ir);
            micro_kernel(kc, abuf + ir * kc, bbuf + jr * kc, C + (ic + ir) * ldc + jc + jr, ldc, alpha, bet, m, n);
          }
        }
      }
    }
  }
}

// Split [0, len) into `parts` pieces whose boundaries are multiples of `unit`.
int64_t split_at(int64_t len, int parts, int idx, int64_t unit) {
  int64_t units = (len + unit - 1) / unit;
  int64_t b = (units * idx) / parts * unit;
  return std::min(b, len);
}

}  // namespace

void gemm(bool ta, bool tb, int64_t M, int64_t N, int64_t K, float alpha, const float* A, int64_t lda, const float* B,
          int64_t ldb, float beta, float* C, int64_t ldc) {
  if (M <= 0 || N <= 0) return;
  if (K <= 0 || alpha == 0.0f) {
    for (int64_t i = 0; i < M; ++i) {
      float* ci = C + i * ldc;
      if (beta == 0.0f)
        std::fill(ci, ci + N, 0.0f);
      else
        for (int64_t j = 0; j < N; ++j) ci[j] *= beta;
    }
    return;
  }
  int T = omp_in_parallel() ? 1 : num_threads();
  // Below ~1 MFLOP a thread costs more than it gives.
  if ((double)M * N * K < 5e5) T = 1;
  T = (int)std::min<int64_t>(T, ((M + MR - 1) / MR) * ((N + NR - 1) / NR));
  if (T <= 1) {
    gemm_block(ta, tb, 0, M, 0, N, K, alpha, A, lda, B, ldb, beta, C, ldc);
    return;
  }
  // tm x tn = T grid minimising the packing each thread does (M/tm + N/tn).
  int tm = 1;
  double best = 1e300;
  for (int d = 1; d <= T; ++d) {
    if (T % d) continue;
    double cost = (double)M / d + (double)N / (T / d);
    if ((M + MR - 1) / MR < d || (N + NR - 1) / NR < T / d) continue;
    if (cost < best) best = cost, tm = d;
  }
  int tn = T / tm;
#pragma omp parallel num_threads(T)
  {
    int t = omp_get_thread_num();
    int r = t / tn, c = t % tn;
    int64_t m0 = split_at(M, tm, r, MR), m1 = split_at(M, tm, r + 1, MR);
    int64_t n0 = split_at(N, tn, c, NR), n1 = split_at(N, tn, c + 1, NR);
    if (m1 > m0 && n1 > n0) gemm_block(ta, tb, m0, m1, n0, n1, K, alpha, A, lda, B, ldb, beta, C, ldc);
  }
}

void gemm_reference(bool ta, bool tb, int64_t M, int64_t N, int64_t K, float alpha, const float* A, int64_t lda,
                    const float* B, int64_t ldb, float beta, float* C, int64_t ldc) {
  for (int64_t i = 0; i < M; ++i)
    for (int64_t j = 0; j < N; ++j) {
      double s = 0;
      for (int64_t k = 0; k < K; ++k) {
        float a = ta ? A[k * lda + i] : A[i * lda + k];
        float b = tb ? B[j * ldb + k] : B[k * ldb + j];
        s += (double)a * b;
      }
      float& c = C[i * ldc + j];
      c = (float)(alpha * s + (beta != 0.0f ? (double)beta * c : 0.0));
    }
}

}  // namespace rynn
