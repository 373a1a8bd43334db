#include "engine/contact_batch.hpp"

namespace jamfarm {

namespace {
template <bool Friction>
[[gnu::always_inline]] inline void evaluate_batch(ContactBatch& b, const ModelParams& model) {
  const ModelParams p = model;  // a local copy: the array stores cannot alias it
  const int n = b.size;
#pragma GCC ivdep
  for (int c = 0; c < n; ++c) {
    const ContactOutputs o = touching_contact<Friction>(
        p, {b.dx[c], b.dy[c], b.dz[c], b.vx[c], b.vy[c], b.vz[c], b.wx[c], b.wy[c], b.wz[c], b.ri[c] + b.rj[c], b.m_eff[c]},
        b.ux[c], b.uy[c], b.uz[c]);
    b.fx[c] = o.fx;
    b.fy[c] = o.fy;
    b.fz[c] = o.fz;
    b.cx[c] = o.cx;
    b.cy[c] = o.cy;
    b.cz[c] = o.cz;
    b.overlap[c] = o.overlap;
    b.sliding[c] = o.sliding;
  }
}
}  // namespace

// AVX-512 does eight pairs per instruction where the CPU has it, AVX2 four, SSE2 two.
__attribute__((target_clones("avx512f", "avx2", "default"))) void evaluate_with_friction(ContactBatch& b,
                                                                               const ModelParams& model) {
  evaluate_batch<true>(b, model);
}

__attribute__((target_clones("avx512f", "avx2", "default"))) void evaluate_frictionless(ContactBatch& b,
                                                                              const ModelParams& model) {
  evaluate_batch<false>(b, model);
}

}  // namespace jamfarm
