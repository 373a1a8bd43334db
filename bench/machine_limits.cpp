// The machine side of the engine's roofline (bench/README.md, "Roofline"):
// the core's clock, its peak of double-precision multiplies and adds (the
// contact law uses no fused multiply-add), and what an irregular access costs,
// the gathers, rows and scattered updates that the pair passes are made of. Each
// figure is timed on arrays the size of the reference scene's, in the caches
// as the engine's are.
//
//   build/bench/jamfarm_machine_limits
#include <immintrin.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <random>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// Dependent integer adds retire one per cycle on every x86 core: their rate
// is the clock the core runs at now (turbo included), which the TSC does not tell.
__attribute__((noinline)) double clock_hz() {
  const std::uint64_t n = 200000000;
  std::uint64_t x = 0;
  const auto t0 = Clock::now();
  for (std::uint64_t i = 0; i < n; ++i) asm volatile("add $1, %0\n\tadd $1, %0\n\tadd $1, %0\n\tadd $1, %0" : "+r"(x));
  return 4.0 * static_cast<double>(n) / since(t0);
}

__attribute__((target("avx512f"))) double lanes_sum(const __m512d* v, int n) {
  double lanes[8], sum = 0;
  for (int k = 0; k < n; ++k) {
    _mm512_storeu_pd(lanes, v[k]);
    for (double x : lanes) sum += x;
  }
  return sum;
}

// Twelve independent chains of 512-bit multiplies and twelve of adds (more
// than latency times ports): flops per second.
__attribute__((target("avx512f"), noinline)) double peak_flops(double& sink) {
  constexpr int kChains = 12;
  __m512d p[kChains], q[kChains];
  const __m512d m = _mm512_set1_pd(0.999999), c = _mm512_set1_pd(1e-9);
  for (int k = 0; k < kChains; ++k) p[k] = q[k] = _mm512_set1_pd(1.0 + k);
  const long n = 20000000;
  const auto t0 = Clock::now();
  for (long i = 0; i < n; ++i)
    for (int k = 0; k < kChains; ++k) {
      p[k] = _mm512_mul_pd(p[k], m);
      q[k] = _mm512_add_pd(q[k], c);
    }
  const double s = since(t0);
  sink += lanes_sum(p, kChains) + lanes_sum(q, kChains);
  return 2.0 * 8 * kChains * static_cast<double>(n) / s;
}

// Gathers of x, y, z of eight random particles, as pass 1 does: seconds per element.
__attribute__((target("avx512f,avx512vl"), noinline)) double gather_element(const std::vector<double>& x,
                                                                           const std::vector<std::uint32_t>& idx,
                                                                           double& sink) {
  __m512d acc = _mm512_setzero_pd();
  const int reps = 400;
  const auto t0 = Clock::now();
  for (int r = 0; r < reps; ++r)
    for (std::size_t k = 0; k + 8 <= idx.size(); k += 8) {
      const __m256i i = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(idx.data() + k));
      const __m256i i3 = _mm256_add_epi32(i, _mm256_slli_epi32(i, 1));
      const __m512d a = _mm512_mask_i32gather_pd(_mm512_setzero_pd(), 0xff, i3, x.data(), 8);
      const __m512d b = _mm512_mask_i32gather_pd(_mm512_setzero_pd(), 0xff, i3, x.data() + 1, 8);
      const __m512d c = _mm512_mask_i32gather_pd(_mm512_setzero_pd(), 0xff, i3, x.data() + 2, 8);
      acc = _mm512_add_pd(acc, _mm512_add_pd(a, _mm512_add_pd(b, c)));
    }
  const double s = since(t0);
  sink += lanes_sum(&acc, 1);
  return s / (3.0 * reps * static_cast<double>(idx.size()));
}

// Rows of random particles, one 32-byte load each with the fourth double
// masked off, as the scan and the kinematics load a partner's triple now
// (engine/pair_scan.cpp, rows_transposed; the transpose is counted as work,
// not access): seconds per row.
__attribute__((target("avx512f,avx512vl"), noinline)) double row_load(const std::vector<double>& x,
                                                                     const std::vector<std::uint32_t>& idx,
                                                                     double& sink) {
  __m256d acc[8];
  for (auto& a : acc) a = _mm256_setzero_pd();
  const int reps = 400;
  const auto t0 = Clock::now();
  for (int r = 0; r < reps; ++r)
    for (std::size_t k = 0; k + 8 <= idx.size(); k += 8)
      for (int l = 0; l < 8; ++l)
        acc[l] = _mm256_add_pd(acc[l], _mm256_maskz_loadu_pd(0x7, x.data() + 3 * std::size_t{idx[k + l]}));
  const double s = since(t0);
  double lanes[4];
  for (const auto& a : acc) {
    _mm256_storeu_pd(lanes, a);
    for (double v : lanes) sink += v;
  }
  return s / (reps * static_cast<double>(idx.size()));
}

// Scattered read-modify-writes of a triple, as the force scatter does: seconds per element.
__attribute__((noinline)) double scatter_element(std::vector<double>& f, const std::vector<std::uint32_t>& idx) {
  const int reps = 400;
  const auto t0 = Clock::now();
  for (int r = 0; r < reps; ++r)
    for (std::size_t k = 0; k < idx.size(); ++k) {
      double* p = f.data() + 3 * idx[k];
      p[0] += 1e-9;
      p[1] -= 1e-9;
      p[2] += 2e-9;
    }
  return since(t0) / (3.0 * reps * static_cast<double>(idx.size()));
}

}  // namespace

int main() {
  __builtin_cpu_init();
  if (!__builtin_cpu_supports("avx512f") || !__builtin_cpu_supports("avx512vl")) {
    std::printf("this core has no AVX-512: the engine's vector paths and this benchmark need it\n");
    return 1;
  }
  const std::size_t particles = 2635, pairs = 8 * 2048;  // the reference scene at phi 0.60
  std::vector<double> x(3 * particles + 8), f(3 * particles);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = 1e-3 * static_cast<double>(i);
  std::mt19937 rng(1);
  std::vector<std::uint32_t> idx(pairs);
  for (auto& v : idx) v = rng() % particles;
  double sink = 0;
  const double hz = clock_hz();
  const double flops = peak_flops(sink);
  const double gather = gather_element(x, idx, sink);
  const double row = row_load(x, idx, sink);
  const double scatter = scatter_element(f, idx);
  std::printf("clock %.2f GHz (dependent adds)\n", hz / 1e9);
  std::printf("peak multiply+add %.1f flops/cycle (%.0f Gflop/s)\n", flops / hz, flops / 1e9);
  std::printf("gathered double %.2f cycles per element (vgatherdpd, 8 lanes, L1/L2)\n", gather * hz);
  std::printf("particle row %.2f cycles per row (one masked 32-byte load of a random particle's triple)\n", row * hz);
  std::printf("scattered update %.2f cycles per element (scalar read-modify-write)\n", scatter * hz);
  std::printf("(checksum %g %g)\n", sink, f[0]);
}
