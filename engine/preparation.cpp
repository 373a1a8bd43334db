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

std::size_t grains_for_phi(const Box& box, double phi, double dV, const GrainSizes& sizes) {
  if (!(phi > 0)) throw std::invalid_argument("phi must be > 0");
  const double target = phi * (box.volume() - dV);
  auto n = static_cast<std::size_t>(std::lround(target / kGrainVolume));
  if (sizes.monodisperse()) return n;
  // The mean grain volume depends a little on N (quantiles): walk to the closest.
  n = static_cast<std::size_t>(std::lround(target / (sizes.volume(std::max<std::size_t>(n, 1)) / std::max<std::size_t>(n, 1))));
  auto miss = [&](std::size_t k) { return std::abs(sizes.volume(k) - target); };
  while (n > 0 && miss(n - 1) < miss(n)) --n;
  while (miss(n + 1) < miss(n)) ++n;
  return n;
}

double phi_of_grains(const Box& box, std::size_t n, double dV, const GrainSizes& sizes) {
  return sizes.volume(n) / (box.volume() - dV);
}

namespace {

// Hard spheres placed so far, on a hash grid of cells at least a contact
// distance wide (periodic in x and y, and in z in a bulk box; in a gap, z
// cells counted from zbase, below every plate grain).
class PlacementGrid {
 public:
  PlacementGrid(const Box& box, double cell, double zbase)
      : box_(box),
        cell_(cell),
        zbase_(zbase),
        bulk_(box.periodic_z),
        nx_(std::max(1, static_cast<int>(box.lx / cell))),
        ny_(std::max(1, static_cast<int>(box.ly / cell))),
        nzb_(bulk_ ? std::max(1, static_cast<int>(box.lz / cell)) : 0),
        cx_(box.lx / nx_),
        cy_(box.ly / ny_) {}

  void insert(const Vec3& p, double d) {
    int ix, iy, iz;
    cell_of(p, ix, iy, iz);
    spheres_[key(ix, iy, iz)].push_back({p, d});
  }

  // No placed sphere overlaps a sphere of diameter d at p.
  bool free_at(const Vec3& p, double d) const {
    int ix, iy, iz;
    cell_of(p, ix, iy, iz);
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int jz = bulk_ ? ((iz + dz) % nzb_ + nzb_) % nzb_ : iz + dz;
          auto it = spheres_.find(key(ix + dx, iy + dy, jz));
          if (it == spheres_.end()) continue;
          for (const Sphere& q : it->second) {
            const double reach = 0.5 * (d + q.d) * 1.0001;
            if (box_.nearest_image(p - q.x).squaredNorm() < reach * reach) return false;
          }
        }
    return true;
  }

 private:
  struct Sphere {
    Vec3 x;
    double d;
  };
  long key(int ix, int iy, int iz) const {
    return (static_cast<long>(iz) * ny_ + ((iy % ny_ + ny_) % ny_)) * nx_ + ((ix % nx_ + nx_) % nx_);
  }
  void cell_of(const Vec3& p, int& ix, int& iy, int& iz) const {
    ix = static_cast<int>(std::floor(p.x() / cx_));
    iy = static_cast<int>(std::floor(p.y() / cy_));
    iz = bulk_ ? static_cast<int>(std::floor(p.z() / (box_.lz / nzb_))) : static_cast<int>(std::floor((p.z() - zbase_) / cell_));
  }

  const Box& box_;
  double cell_, zbase_;
  bool bulk_;
  int nx_, ny_, nzb_;
  double cx_, cy_;
  std::unordered_map<long, std::vector<Sphere>> spheres_;
};

}  // namespace

bool grains_do_not_fit(std::string_view why) { return why.find(kGrainsDoNotFit) != std::string_view::npos; }

namespace {
// "preparation: N grains do not fit in the LX x LY x LZ": how every
// does-not-fit message begins (grains_do_not_fit reads it back).
std::ostringstream does_not_fit(std::size_t n, const Box& box) {
  std::ostringstream os;
  os << "preparation: " << n << " " << kGrainsDoNotFit << " in the " << box.lx << " x " << box.ly << " x " << box.lz;
  return os;
}
}  // namespace

Scene random_scene(const Box& box, std::size_t n, const ModelParams& model, const PlateSpec& plates,
                   const GrainSizes& sizes, double scale, std::uint64_t seed) {
  Scene s;
  s.box = box;
  s.model = model;
  const bool bulk = box.periodic_z;  // a bulk packing: no plates
  if (!bulk) {
    Random rng(mix_seed(seed, 0x706c61746573ull));  // "plates"
    add_plates(s, plates, rng);
  }
  // Which grain gets which diameter: a seeded shuffle (none when all are equal).
  std::vector<double> diameter = sizes.diameters(n);
  if (!sizes.monodisperse()) {
    Random shuffle(mix_seed(seed, 0x73697a6573ull));  // "sizes"
    for (std::size_t k = n; k > 1; --k) std::swap(diameter[k - 1], diameter[shuffle.below(k)]);
  }
  Random place(mix_seed(seed, 0x706c616365ull));   // "place"
  // Hard-core random sequential placement, checked on a hash grid of cell >= contact distance.
  double largest = 0, plate_largest = 0;
  for (double d : diameter) largest = std::max(largest, scale * d);
  for (const Plate* p : {&s.bottom, &s.top})
    for (double d : p->diameter) plate_largest = std::max(plate_largest, d);
  const double cell = std::max(largest, plate_largest);
  double zbase = 0;  // below every plate grain
  for (const Plate* p : {&s.bottom, &s.top})
    for (const Vec3& x : p->x) zbase = std::min(zbase, x.z() - cell);
  PlacementGrid grid(box, cell, zbase);
  for (const Plate* p : {&s.bottom, &s.top})
    for (std::size_t k = 0; k < p->size(); ++k) grid.insert(p->x[k], p->diameter[k]);
  std::size_t tries = 0;
  while (s.grains.size() < n) {
    if (++tries > 200 * n + 1000) {
      std::ostringstream os = does_not_fit(n, box);
      os << (bulk ? " box" : " gap") << ": could not place them at " << scale << " of their diameters (placed "
         << s.grains.size() << ")";
      throw PackingNotMade(os.str());
    }
    const double d = scale * diameter[s.grains.size()];
    const double zlo = bulk ? 0.0 : 0.5 * d + 1e-3, zhi = bulk ? box.lz : box.lz - 0.5 * d - 1e-3;
    const Vec3 p(place.uniform(0, box.lx), place.uniform(0, box.ly), place.uniform(zlo, zhi));
    if (!grid.free_at(p, d)) continue;
    grid.insert(p, d);
    const double final_d = diameter[s.grains.size()];
    s.grains.add(p, d, final_d * final_d * final_d);
  }
  return s;
}

PreparedPacking prepare_packing(const Box& box, std::size_t n, const ModelParams& model, const PreparationSpec& spec,
                                std::uint64_t seed, const EngineOptions& options, const std::atomic<bool>* stop) {
  spec.sizes.check();
  const double phi = phi_of_grains(box, n, 0.0, spec.sizes);
  if (phi > kDensestPacking) {
    std::ostringstream os = does_not_fit(n, box);
    os << (box.periodic_z ? " box" : " gap") << ": phi = " << phi << " is above the densest packing of spheres ("
       << kDensestPacking << ")";
    throw PackingNotMade(os.str());
  }
  if (!(spec.initial_diameter > 0 && spec.initial_diameter < 1))
    throw std::invalid_argument("preparation: initial_diameter must be in (0, 1) (of the final diameter)");
  ModelParams m = model;
  const double mu = model.mu;
  m.mu = spec.variant == PreparationSpec::Variant::friction ? mu : 0.0;
  const Scene start = random_scene(box, n, m, spec.plates, spec.sizes, spec.initial_diameter, seed);
  std::vector<double> final_diameter(n);
  for (std::size_t i = 0; i < n; ++i) final_diameter[i] = start.grains.diameter[i] / spec.initial_diameter;
  Engine e(start, options);
  e.set_stop_flag(stop);
  e.set_top_plate_frozen(true);
  e.set_viscous_damping(spec.damping);
  const auto grow_steps = std::max<std::int64_t>(1, std::llround(spec.inflation_time / m.dt));
  std::vector<double> diameter(n);
  for (std::int64_t s = 1; s <= grow_steps; ++s) {
    const double scale = spec.initial_diameter + (1.0 - spec.initial_diameter) * static_cast<double>(s) / grow_steps;
    for (std::size_t i = 0; i < n; ++i) diameter[i] = final_diameter[i] * scale;
    e.set_grain_diameters(diameter);
    if (stop && (s & 1023) == 0 && stop->load(std::memory_order_relaxed)) throw StopRequested();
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
      throw PackingNotMade(os.str());
    }
    e.run(check_every);
  }
  const Observables o = e.observables();
  if (o.max_overlap > spec.max_final_overlap) {
    std::ostringstream os = does_not_fit(n, box);
    os << " gap (nominal phi " << phi << "): the relaxed packing is compressed to overlaps of " << o.max_overlap
       << " D (> " << spec.max_final_overlap << ")";
    throw PackingNotMade(os.str());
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
