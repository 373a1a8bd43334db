#pragma once
// Measures of crystalline order in a packing of spheres.
//
// Steinhardt's global bond-orientational order parameter Q6 (Steinhardt,
// Nelson & Ronchetti, PRB 28, 784 (1983)) over the bonds between grains
// closer than `bond_length` (times the pair's mean diameter): ~1/sqrt(bonds)
// for a disordered packing, 0.575 for FCC, 0.485 for HCP; monodisperse spheres
// that order under shear (layers sliding over each other) climb towards the
// crystal values.
//
// The global Q6 averages over the whole packing and can miss a crystal that
// grows from one wall. The local measure of ten Wolde, Ruiz-Montero & Frenkel
// (J. Chem. Phys. 104, 9932 (1996)) flags each grain: q6m(i) is the mean of
// Y6m over i's bonds, normalised; a bond ij is solid-like when q6(i).q6(j)* >
// 0.7, and a grain is solid-like with at least 7 solid-like bonds (the
// conventional thresholds: a random close packing has a few percent, an FCC
// or HCP crystal all of its interior). Counted over the whole packing and per
// layer across the gap.
#include <vector>

#include "engine/scene.hpp"

namespace jamfarm {

struct BondOrder {
  double q6 = 0;
  std::size_t bonds = 0;
};

BondOrder bond_order_q6(const Scene& scene, double bond_length = 1.2);

struct LocalOrder {
  double solid_fraction = 0;         // solid-like grains / grains
  std::vector<double> layer_solid;   // the same in each of `layers` slabs of the gap, bottom first
  double max_layer_solid = 0;        // the largest of them
};

LocalOrder local_order(const Scene& scene, int layers, double bond_length = 1.2);

}  // namespace jamfarm
