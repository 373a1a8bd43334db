#pragma once
// Steinhardt's global bond-orientational order parameter Q6 (Steinhardt,
// Nelson & Ronchetti, PRB 28, 784 (1983)) over the bonds between grains
// closer than `bond_length`: ~1/sqrt(bonds) for a disordered packing, 0.575
// for FCC, 0.485 for HCP; monodisperse spheres that order under shear (layers
// sliding over each other) climb towards the crystal values.
#include "engine/scene.hpp"

namespace jamfarm {

struct BondOrder {
  double q6 = 0;
  std::size_t bonds = 0;
};

BondOrder bond_order_q6(const Scene& scene, double bond_length = 1.2);

}  // namespace jamfarm
