#pragma once
// The DEM engine: one system, advanced by velocity Verlet. It owns its particles,
// contacts, neighbour list and timers and reads no global state, so any number of
// engines run side by side (one per thread of the task farm).
#include <atomic>
#include <cstdint>
#include <iosfwd>
#include <memory>
#include <stdexcept>
#include <vector>

#include "engine/contact_batch.hpp"
#include "engine/engine_error.hpp"
#include "engine/list_validity.hpp"
#include "engine/neighbor_list.hpp"
#include "engine/particles.hpp"
#include "engine/plate_state.hpp"
#include "engine/prune_skin.hpp"
#include "engine/observables.hpp"
#include "engine/pair_scan.hpp"
#include "engine/phase_timers.hpp"
#include "engine/scene.hpp"

namespace jamfarm {

// A checkpoint of another format version (another jamfarm): the run cannot
// continue from it, but can start again (the farm does).
struct CheckpointVersionError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct EngineOptions {
  double skin = 0.4;  // neighbour-list skin, D (the list is rebuilt when anything has moved skin/2)
  // Blow-up limits (EngineError):
  double max_overlap = 0.25;           // overlap beyond this fraction of D
  double max_step_displacement = 0.05;  // grain or plate moving more than this many D per step:
                                        // a collision (~50 steps) then spans > 2.5 D of travel
  // Reorder the grains in memory along the cells every this many rebuilds (0:
  // never), so that neighbours in space are neighbours in the caches. This
  // changes the order in which forces are summed, hence the trajectory at the
  // level of round-off; the same options always give the same trajectory.
  int sort_every = 1;
  // Judge the list's validity against the shear flow (docs/engine.md): a
  // sheared packing moves as a whole along a velocity profile, and only the
  // displacements relative to that profile, plus the profile's own strain
  // across one contact distance, can bring unlisted pairs into contact. Far
  // fewer rebuilds in a fast flow; the same forces (a rigorous bound).
  bool shear_aware_rebuild = true;
  // Each step scans only the listed pairs closer than the largest contact
  // distance + prune_skin (D), found again by one pass over the whole list
  // whenever the displacements since could have brought a left-out pair into
  // contact (by the same rule as the list's, list_validity.hpp). The pruned
  // list keeps the list's order, so the forces are the same to the last bit;
  // only the cost changes. 0 (or >= skin): scan the whole list every step.
  double prune_skin = 0.1;
  // Halve the prune skin while prunes are rare, back to prune_skin when they
  // are frequent (prune_skin.hpp): the same forces, less work in slow flows.
  bool adapt_prune_skin = true;
};

class Engine {
 public:
  explicit Engine(const Scene& scene, const EngineOptions& options = {});

  // One velocity-Verlet step. On return positions, velocities, forces, contact
  // history and time are all at t + dt. Throws EngineError on a blow-up.
  void step();
  void run(std::int64_t steps);

  // --- controls -------------------------------------------------------------
  // Applied shear stress on the top plate, in units of kn/D (x: the drive,
  // y: a perturbation); the force is sigma * kn * lx * ly.
  void set_applied_stress(const Vec2& sigma);
  Vec2 applied_stress() const { return plates_.sigma; }
  // Friction coefficient; switching friction off erases the tangential history.
  void set_mu(double mu);
  // Viscous drag -gamma M v on every grain (preparation), gamma in 1/tau.
  void set_viscous_damping(double gamma) { damping_ = gamma; }
  // Set (by a signal to the farm), `run` throws StopRequested within 1024
  // steps. Not part of the state: checkpoints do not carry it.
  void set_stop_flag(const std::atomic<bool>* stop) { stop_ = stop; }
  // A frozen top plate is held in place and acts as infinitely massive.
  void set_top_plate_frozen(bool frozen);
  // Sets each grain's diameter, by its index in the scene (inflation); its
  // mass stays, its moment of inertia follows m d^2 / 10.
  void set_grain_diameters(const std::vector<double>& diameter_by_id);

  // --- state ------------------------------------------------------------------
  Observables observables() const;
  Scene scene() const;  // a snapshot: positions wrapped into the box, history included
  const ModelParams& model() const { return model_; }
  const Box& box() const { return box_; }
  double time() const { return time_; }
  std::int64_t step_count() const { return step_; }
  std::size_t grain_count() const { return p_.n; }
  Vec2 plate_displacement() const { return plates_.x; }
  Vec2 plate_velocity() const { return plates_.v; }
  double kinetic_energy() const;  // K_t of the grains, cheap
  const PhaseTimers& timers() const { return timers_; }
  const EngineOptions& options() const { return options_; }
  // Grain state by the grain's index in the scene (positions unwrapped since
  // the last neighbour rebuild).
  const Vec3& position(std::size_t id) const { return p_.x[p_.slot[id]]; }
  const Vec3& velocity(std::size_t id) const { return p_.v[p_.slot[id]]; }
  const Vec3& angular_velocity(std::size_t id) const { return p_.omega[p_.slot[id]]; }
  const Vec3& force(std::size_t id) const { return p_.f[p_.slot[id]]; }
  double diameter(std::size_t id) const { return 2.0 * p_.radius[p_.slot[id]]; }

  void force_neighbor_rebuild() { rebuild_requested_ = true; }
  std::size_t neighbor_pairs() const { return neighbors_.pairs(); }
  // The pairs each step's pass 1 scans: the pruned list, or the whole list.
  std::size_t scanned_pairs() const { return pruning() ? pruned_.size() : neighbors_.pairs(); }

  // Exact binary checkpoint of everything that determines the future trajectory.
  void save_checkpoint(std::ostream& out) const;
  static Engine load_checkpoint(std::istream& in);

 private:
  Engine() = default;
  void rebuild_neighbors(const std::vector<PairRecord>* initial_contacts = nullptr);
  void reorder_grains(const std::vector<std::uint32_t>& order);
  void compute_forces(bool advance_history);
  template <bool Friction> void pair_forces(const ModelParams& model);
  void wall_forces();
  void kick_plate(double half);
  // After a step: a grain or the plate too fast for dt, or not finite (EngineError).
  void check_blowup(double max_v2) const;
  void update_plate_masses();
  void update_contact_range();
  void update_owners();
  bool pruning() const { return options_.prune_skin > 0 && options_.prune_skin < options_.skin; }
  void prune_neighbors();
  [[noreturn]] void fail(EngineError::Kind k, const std::string& what) const;
  template <class IO, class Self>
  static void checkpoint_fields(IO& io, Self& self);  // checkpoint.cpp

  Box box_;
  ModelParams model_;
  EngineOptions options_;
  ParticleArrays p_;
  CellList sort_cells_;

  PlateState plates_;
  double damping_ = 0;
  // Frictionless safety planes behind the plates (z of the plane): a grain
  // touches one only while squeezing through a hole of its plate.
  double backstop_low_ = 0, backstop_high_ = 0;

  NeighborList neighbors_;
  std::vector<std::uint32_t> owner_;  // per listed pair: its first grain (pair_scan.hpp)
  ListValidity built_;                // the list's reference: the last build
  // The pairs scanned every step (when pruning) and their reference, the last
  // prune. Not in checkpoints: found again on loading (same forces either way).
  PrunedPairs pruned_;
  ListValidity pruned_at_;
  PruneSkin prune_skin_;
  bool prune_requested_ = true;  // radii or contact masses changed since the last prune
  double contact_range_ = 0;  // largest R_i + R_j
  bool rebuild_requested_ = true;
  double max_overlap_ = 0;
  std::uint32_t worst_pair_ = 0;
  std::unique_ptr<ContactBatch> batch_ = std::make_unique<ContactBatch>();  // scratch of pair_forces

  double time_ = 0;
  std::int64_t step_ = 0;
  PhaseTimers timers_;
  const std::atomic<bool>* stop_ = nullptr;
};

}  // namespace jamfarm
