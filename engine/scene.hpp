#pragma once
// A Scene is plain data: everything that defines one system at one instant.
// The Engine takes a Scene, advances it, and hands one back; the files of
// scene_io.hpp read and write it.
#include <cstdint>
#include <string>
#include <vector>

#include "engine/box.hpp"
#include "engine/model.hpp"
#include "engine/vec.hpp"

namespace jamfarm {

// The mobile grains, as a struct of arrays; index = grain handle.
struct Grains {
  std::vector<Vec3> x;      // centre, D
  std::vector<Vec3> v;      // velocity, D/tau
  std::vector<Vec3> omega;  // angular velocity, 1/tau
  std::vector<double> diameter;  // D
  std::vector<double> mass;      // M
  std::size_t size() const { return x.size(); }
  void add(const Vec3& pos, double d = 1.0, double m = 1.0) {
    x.push_back(pos);
    v.push_back(Vec3::Zero());
    omega.push_back(Vec3::Zero());
    diameter.push_back(d);
    mass.push_back(m);
  }
};

// A rigid plate: a layer of grains that moves as one body, in x and y only.
// Grain centres are stored at the plate's reference position; the plate's
// current position is reference + displacement.
struct Plate {
  std::vector<Vec3> x;           // grain centres at zero displacement, D
  std::vector<double> diameter;  // D
  std::vector<double> mass;      // M (the plate's mass is their sum)
  Vec2 displacement = Vec2::Zero();  // D, unwrapped (the plate's travel)
  Vec2 velocity = Vec2::Zero();      // D/tau
  std::size_t size() const { return x.size(); }
  double total_mass() const;
  void add(const Vec3& pos, double d = 1.0, double m = 1.0) {
    x.push_back(pos);
    diameter.push_back(d);
    mass.push_back(m);
  }
};

// Elastic tangential displacement of one contact, keyed by the pair.
// Grain indices are 0..N-1; plate grains are numbered after them
// (bottom plate N..N+Nb-1, then top plate), as in Scene::particle_count().
struct ContactHistory {
  std::uint32_t i, j;  // i < j
  Vec3 u_t;
};

struct Scene {
  Box box;
  ModelParams model;
  Grains grains;
  Plate bottom;  // fixed
  Plate top;     // rigid, driven
  std::vector<ContactHistory> history;
  double time = 0;      // tau
  std::int64_t step = 0;

  std::size_t particle_count() const { return grains.size() + bottom.size() + top.size(); }
  bool has_plates() const { return bottom.size() > 0 && top.size() > 0; }
  double grain_volume() const;  // sum of pi d^3 / 6 over the grains, D^3
  // Nominal volume fraction (grain volume) / (lx ly lz) (the calibrated phi of
  // SI Eq. S1 also subtracts the plates' protrusion dV; see protocols).
  double nominal_phi() const { return grain_volume() / box.volume(); }
};

// Throws std::invalid_argument naming the first inconsistency found.
void validate(const Scene& s);

}  // namespace jamfarm
