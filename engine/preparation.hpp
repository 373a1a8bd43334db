#pragma once
// The preparation protocol (SI "Preparation protocol", shared/physics.md):
// place N grains at random with small radii, inflate them to D quickly with
// friction off and a small viscous damping, relax until the kinetic energy
// vanishes, then switch friction on. Variant "friction": friction on during
// inflation, at the same inflation rate. A box periodic in z (no plates)
// gives a bulk packing (the source of the random plates).
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>

#include "engine/engine.hpp"
#include "engine/grain_sizes.hpp"
#include "engine/plates.hpp"
#include "engine/scene.hpp"

namespace jamfarm {

struct PreparationSpec {
  enum class Variant { no_friction, friction };
  Variant variant = Variant::no_friction;
  double initial_diameter = 0.5;  // of the random placement, in units of each grain's final diameter
  double inflation_time = 2.0;    // tau, linear growth to D (the reference harness: 20000 steps)
  double damping = 1.0;           // viscous drag rate during inflation and relaxation, 1/tau
  double kinetic_threshold = 1e-10;  // relaxed when K_t per grain falls below this, M D^2/tau^2
  double max_relax_time = 60.0;      // tau; a packing still moving then is an error
  // A relaxed packing whose largest overlap exceeds this is not "N grains in the
  // box" but a compressed solid: the requested phi cannot be reached.
  double max_final_overlap = 0.05;  // D
  PlateSpec plates;
  GrainSizes sizes;  // monodisperse by default, as the paper
};

const char* to_string(PreparationSpec::Variant v);
PreparationSpec::Variant preparation_variant_from_string(const std::string& s);  // throws on unknown

// Number of grains giving volume fraction phi = (their volume) / V, V = lx ly
// lz - dV (dV: the plates' protrusion from the phi calibration), and back.
std::size_t grains_for_phi(const Box& box, double phi, double dV = 0.0, const GrainSizes& sizes = {});
double phi_of_grains(const Box& box, std::size_t n, double dV = 0.0, const GrainSizes& sizes = {});

// N grains of the given sizes (mass following the volume), shrunk by the
// factor `scale`, placed uniformly at random between the plates (or anywhere
// in a box periodic in z, without plates) with no two particles touching.
// Throws PackingNotMade when they do not fit.
Scene random_scene(const Box& box, std::size_t n, const ModelParams& model, const PlateSpec& plates,
                   const GrainSizes& sizes, double scale, std::uint64_t seed);

// N grains that this protocol cannot make into a packing at rest in the box:
// they do not fit (above the densest packing, no room to place them, or
// pressed to overlaps above max_final_overlap), or they still move after
// max_relax_time. The calibration reads it as "jammed"; any other error (a
// box the engine refuses) is not a property of N and is passed on.
struct PackingNotMade : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

// Every PackingNotMade that says the grains do not fit (a phi this geometry
// cannot hold, for any seed) has this phrase; one that still moves (a packing
// near its jamming point relaxes slowly: that seed's packing only) has not.
// The reason travels as text (catalog, MPI messages), so it is read as text.
inline constexpr std::string_view kGrainsDoNotFit = "grains do not fit";
bool grains_do_not_fit(std::string_view why);

struct PreparedPacking {
  Scene scene;              // at rest, friction set to model.mu, plates at zero displacement
  std::int64_t steps = 0;   // engine steps the preparation took
  double relax_time = 0;    // tau spent relaxing after inflation
  double pressure = 0;      // on the top plate (a bulk box: the virial pressure) after relaxation, kn/D (0 when unjammed)
  double max_overlap = 0;   // D
  double contact_number = 0;
};

// Throws PackingNotMade (phi cannot be reached), std::invalid_argument (a bad
// spec or box) or EngineError.
// `stop`, when set, abandons the preparation (StopRequested).
PreparedPacking prepare_packing(const Box& box, std::size_t n, const ModelParams& model, const PreparationSpec& spec,
                                std::uint64_t seed, const EngineOptions& options = {},
                                const std::atomic<bool>* stop = nullptr);

}  // namespace jamfarm
