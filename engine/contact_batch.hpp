#pragma once
// A batch of touching pairs laid out as arrays, so that the contact law runs
// over them in one loop the compiler vectorises (two or four pairs per
// instruction): gather the pairs' kinematics, evaluate, scatter the forces.
#include <cstdint>

#include "engine/contact_law.hpp"

namespace jamfarm {

struct ContactBatch {
  // 256 pairs (~50 KB of arrays, about the first-level cache): the best of
  // 64, 128, 256 and 512 on the reference scene (bench/README.md).
  static constexpr int kCapacity = 256;
  int size = 0;
  // Which pair: owner i, partner j, slot k in the neighbour list.
  std::uint32_t i[kCapacity], j[kCapacity], k[kCapacity];
  // Inputs.
  alignas(64) double dx[kCapacity], dy[kCapacity], dz[kCapacity];  // r_i - r_j
  alignas(64) double vx[kCapacity], vy[kCapacity], vz[kCapacity];  // v_i - v_j
  alignas(64) double wx[kCapacity], wy[kCapacity], wz[kCapacity];  // R_i omega_i + R_j omega_j
  alignas(64) double ri[kCapacity], rj[kCapacity], m_eff[kCapacity];  // R_i, R_j (the law adds them)
  // In and out: the tangential springs.
  alignas(64) double ux[kCapacity], uy[kCapacity], uz[kCapacity];
  // Outputs.
  alignas(64) double fx[kCapacity], fy[kCapacity], fz[kCapacity];
  alignas(64) double cx[kCapacity], cy[kCapacity], cz[kCapacity];  // n x F_t
  alignas(64) double overlap[kCapacity], sliding[kCapacity];

  // The law over the whole batch (contact_batch.cpp: compiled for several
  // instruction sets, the best one chosen at run time; all give the same
  // numbers, as there is no fused multiply-add and no reassociation).
  template <bool Friction>
  void evaluate(const ModelParams& model);
};

void evaluate_with_friction(ContactBatch& b, const ModelParams& model);
void evaluate_frictionless(ContactBatch& b, const ModelParams& model);

template <>
inline void ContactBatch::evaluate<true>(const ModelParams& model) {
  evaluate_with_friction(*this, model);
}
template <>
inline void ContactBatch::evaluate<false>(const ModelParams& model) {
  evaluate_frictionless(*this, model);
}

}  // namespace jamfarm
