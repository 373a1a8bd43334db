#include "engine/preparation.hpp"

#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

#include "engine/random.hpp"

namespace jamfarm {

namespace {
constexpr double kGrainVolume = std::numbers::pi / 6.0;  // v0 of a grain of diameter D
constexpr double kDensestPacking = 0.7405;               // pi / (3 sqrt 2), FCC/HCP
}  // namespace

const char* to_string(PreparationSpec::Variant v) {
  return v == PreparationSpec::Variant::friction ? "friction" : "no-friction";
}

PreparationSpec::Variant preparation_variant_from_string(const std::string& s) {
  if (s == "no-friction") return PreparationSpec::Variant::no_friction;
  if (s == "friction") return PreparationSpec::Variant::friction;
  throw std::invalid_argument("preparation: \"" + s + "\" is not a preparation variant (expected no-friction or friction)");
}

std::size_t grains_for_phi(const Box& box, double phi, double dV) {
  if (!(phi > 0)) throw std::invalid_argument("phi must be > 0");
  return static_cast<std::size_t>(std::lround(phi * (box.volume() - dV) / kGrainVolume));
}

double phi_of_grains(const Box& box, std::size_t n, double dV) {
  return static_cast<double>(n) * kGrainVolume / (box.volume() - dV);
}

Scene random_scene(const Box& box, std::size_t n, const ModelParams& model, const PlateSpec& plates, double d0,
                   std::uint64_t seed) {
  Scene s;
  s.box = box;
  s.model = model;
  Random rng(mix_seed(seed, 0x706c61746573ull));  // "plates"
  add_plates(s, plates, rng);
  Random place(mix_seed(seed, 0x706c616365ull));   // "place"
  // Hard-core random sequential placement, checked on a hash grid of cell >= contact distance.
  const double cell = std::max(d0, plates.diameter);
  const int nx = std::max(1, static_cast<int>(box.lx / cell)), ny = std::max(1, static_cast<int>(box.ly / cell));
  const double cx = box.lx / nx, cy = box.ly / ny;
  std::unordered_map<long, std::vector<Vec3>> grid;
  std::unordered_map<long, std::vector<double>> grid_d;
  auto key = [&](int ix, int iy, int iz) { return (static_cast<long>(iz) * ny + ((iy % ny + ny) % ny)) * nx + ((ix % nx + nx) % nx); };
  auto cell_of = [&](const Vec3& p, int& ix, int& iy, int& iz) {
    ix = static_cast<int>(std::floor(p.x() / cx));
    iy = static_cast<int>(std::floor(p.y() / cy));
    iz = static_cast<int>(std::floor((p.z() + 2.0) / cell));
  };
  auto insert = [&](const Vec3& p, double d) {
    int ix, iy, iz;
    cell_of(p, ix, iy, iz);
    grid[key(ix, iy, iz)].push_back(p);
    grid_d[key(ix, iy, iz)].push_back(d);
  };
  auto free_at = [&](const Vec3& p, double d) {
    int ix, iy, iz;
    cell_of(p, ix, iy, iz);
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          auto it = grid.find(key(ix + dx, iy + dy, iz + dz));
          if (it == grid.end()) continue;
          const auto& ds = grid_d[it->first];
          for (std::size_t k = 0; k < it->second.size(); ++k) {
            const double reach = 0.5 * (d + ds[k]) * 1.0001;
            if (box.nearest_image(p - it->second[k]).squaredNorm() < reach * reach) return false;
          }
        }
    return true;
  };
  for (const auto& p : s.bottom.x) insert(p, plates.diameter);
  for (const auto& p : s.top.x) insert(p, plates.diameter);
  const double zlo = 0.5 * d0 + 1e-3, zhi = box.lz - 0.5 * d0 - 1e-3;
  std::size_t tries = 0;
  while (s.grains.size() < n) {
    if (++tries > 200 * n + 1000) {
      std::ostringstream os;
      os << "preparation: could not place " << n << " grains of initial diameter " << d0 << " D in the "
         << box.lx << " x " << box.ly << " x " << box.lz << " gap (placed " << s.grains.size() << ")";
      throw std::invalid_argument(os.str());
    }
    const Vec3 p(place.uniform(0, box.lx), place.uniform(0, box.ly), place.uniform(zlo, zhi));
    if (!free_at(p, d0)) continue;
    insert(p, d0);
    s.grains.add(p, d0, 1.0);
  }
  return s;
}

PreparedPacking prepare_packing(const Box& box, std::size_t n, const ModelParams& model, const PreparationSpec& spec,
                                std::uint64_t seed, const EngineOptions& options) {
  const double phi = phi_of_grains(box, n);
  if (phi > kDensestPacking) {
    std::ostringstream os;
    os << "preparation: phi = " << phi << " (" << n << " grains in " << box.lx << " x " << box.ly << " x " << box.lz
       << ") is above the densest packing of spheres (" << kDensestPacking << ")";
    throw std::invalid_argument(os.str());
  }
  if (!(spec.initial_diameter > 0 && spec.initial_diameter < 1))
    throw std::invalid_argument("preparation: initial_diameter must be in (0, 1) D");
  ModelParams m = model;
  const double mu = model.mu;
  m.mu = spec.variant == PreparationSpec::Variant::friction ? mu : 0.0;
  Engine e(random_scene(box, n, m, spec.plates, spec.initial_diameter, seed), options);
  e.set_top_plate_frozen(true);
  e.set_viscous_damping(spec.damping);
  const auto grow_steps = std::max<std::int64_t>(1, std::llround(spec.inflation_time / m.dt));
  for (std::int64_t s = 1; s <= grow_steps; ++s) {
    e.set_grain_diameter(spec.initial_diameter + (1.0 - spec.initial_diameter) * static_cast<double>(s) / grow_steps);
    e.step();
  }
  const double t_inflated = e.time();
  const double threshold = spec.kinetic_threshold * static_cast<double>(n);
  const auto check_every = std::max<std::int64_t>(1, std::llround(0.01 / m.dt));
  while (e.kinetic_energy() >= threshold) {
    if (e.time() - t_inflated > spec.max_relax_time) {
      std::ostringstream os;
      os << "preparation: the packing of " << n << " grains (phi " << phi << ") still moves after "
         << spec.max_relax_time << " tau of relaxation (K_t per grain " << e.kinetic_energy() / n << ")";
      throw std::invalid_argument(os.str());
    }
    e.run(check_every);
  }
  const Observables o = e.observables();
  if (o.max_overlap > spec.max_final_overlap) {
    std::ostringstream os;
    os << "preparation: " << n << " grains do not fit in the " << box.lx << " x " << box.ly << " x " << box.lz
       << " gap (nominal phi " << phi << "): the relaxed packing is compressed to overlaps of " << o.max_overlap
       << " D (> " << spec.max_final_overlap << ")";
    throw std::invalid_argument(os.str());
  }
  e.set_mu(mu);
  e.set_viscous_damping(0);
  PreparedPacking out;
  out.scene = e.scene();
  out.scene.time = 0;
  out.scene.step = 0;
  out.steps = e.step_count();
  out.relax_time = e.time() - t_inflated;
  out.pressure = o.pressure;
  out.max_overlap = o.max_overlap;
  out.contact_number = o.contact_number;
  return out;
}

}  // namespace jamfarm
