#include "engine/engine.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "engine/contact_batch.hpp"
#include "engine/integration.hpp"
#include "engine/pair_scan.hpp"

namespace jamfarm {

Engine::Engine(const Scene& s, const EngineOptions& options) : box_(s.box), model_(s.model), options_(options) {
  validate(s);
  if (!(options.skin > 0)) throw std::invalid_argument("engine: skin must be > 0");
  p_.n = s.grains.size();
  p_.nb = s.bottom.size();
  p_.nt = s.top.size();
  p_.first_top = p_.n + p_.nb;
  const std::size_t np = p_.n + p_.nb + p_.nt;
  p_.x.resize(np);
  p_.v.assign(np, Vec3::Zero());
  p_.omega.assign(np, Vec3::Zero());
  p_.f.assign(np, Vec3::Zero());
  p_.torque.assign(np, Vec3::Zero());
  p_.radius.resize(np);
  p_.inv_contact_mass.assign(np, 0.0);
  p_.mass = s.grains.mass;
  p_.inv_mass.resize(p_.n);
  p_.inv_inertia.resize(p_.n);
  for (std::size_t i = 0; i < p_.n; ++i) {
    p_.x[i] = s.grains.x[i];
    p_.v[i] = s.grains.v[i];
    p_.omega[i] = s.grains.omega[i];
    p_.radius[i] = 0.5 * s.grains.diameter[i];
    p_.inv_mass[i] = 1.0 / p_.mass[i];
    p_.inv_contact_mass[i] = p_.inv_mass[i];
    p_.inv_inertia[i] = 1.0 / (0.1 * p_.mass[i] * s.grains.diameter[i] * s.grains.diameter[i]);
  }
  plates_.bottom_ref = s.bottom.x;
  for (std::size_t k = 0; k < p_.nb; ++k) {
    p_.x[p_.n + k] = s.bottom.x[k];
    p_.radius[p_.n + k] = 0.5 * s.bottom.diameter[k];
  }
  plates_.top_ref = s.top.x;
  plates_.top_grain_mass = s.top.mass;
  plates_.mass = s.top.total_mass();
  plates_.x = s.top.displacement;
  plates_.v = s.top.velocity;
  for (std::size_t k = 0; k < p_.nt; ++k) {
    p_.x[p_.first_top + k] = s.top.x[k] + Vec3(plates_.x.x(), plates_.x.y(), 0);
    p_.v[p_.first_top + k] = Vec3(plates_.v.x(), plates_.v.y(), 0);
    p_.radius[p_.first_top + k] = 0.5 * s.top.diameter[k];
  }
  update_plate_masses();
  if (s.has_plates()) {
    double zlo = s.bottom.x[0].z(), zhi = s.top.x[0].z(), rmax = 0;
    for (const auto& p : s.bottom.x) zlo = std::min(zlo, p.z());
    for (const auto& p : s.top.x) zhi = std::max(zhi, p.z());
    for (std::size_t i = 0; i < p_.n; ++i) rmax = std::max(rmax, p_.radius[i]);
    // Touching the plane needs the centre to pass the plate grains' centres.
    backstop_low_ = zlo - std::max(rmax, 0.5);
    backstop_high_ = zhi + std::max(rmax, 0.5);
  }
  update_contact_range();
  time_ = s.time;
  step_ = s.step;
  plates_.bottom_mass = s.bottom.mass;
  p_.identity.resize(p_.n);
  for (std::size_t i = 0; i < p_.n; ++i) p_.identity[i] = static_cast<std::uint32_t>(i);
  p_.id = p_.slot = p_.identity;
  std::vector<PairRecord> contacts;
  for (const auto& h : s.history) contacts.push_back({h.i, h.j, h.u_t, NeighborList::kTouching});
  sort_pairs(contacts);
  rebuild_neighbors(&contacts);
  compute_forces(/*advance_history=*/false);
}

void Engine::update_plate_masses() {
  for (std::size_t k = 0; k < p_.nb; ++k) p_.inv_contact_mass[p_.n + k] = 0.0;  // fixed: m_eff = M
  for (std::size_t k = 0; k < p_.nt; ++k) {
    double inv = 0.0;
    if (!plates_.top_frozen)
      inv = model_.top_plate_mass == ModelParams::TopPlateMass::plate ? 1.0 / plates_.mass : 1.0 / plates_.top_grain_mass[k];
    p_.inv_contact_mass[p_.first_top + k] = inv;
  }
  prune_requested_ = true;  // the pruned list stores effective masses
}

void Engine::set_applied_stress(const Vec2& sigma) { plates_.sigma = sigma; }

void Engine::set_mu(double mu) {
  if (!(mu >= 0)) throw std::invalid_argument("engine: mu must be >= 0");
  if (mu > 0 && !(model_.kt > 0)) throw std::invalid_argument("engine: mu > 0 needs kt > 0");
  if ((mu > 0) != (model_.mu > 0)) {
    // Friction switched on or off: tangential springs start from zero, and the
    // torques of the last (frictionless or frictional) evaluation no longer apply.
    std::fill(neighbors_.tangential().begin(), neighbors_.tangential().end(), Vec3::Zero());
    std::fill(p_.torque.begin(), p_.torque.end(), Vec3::Zero());
  }
  model_.mu = mu;
}

void Engine::set_top_plate_frozen(bool frozen) {
  plates_.top_frozen = frozen;
  if (frozen) plates_.v.setZero();
  update_plate_masses();
}

void Engine::set_grain_diameters(const std::vector<double>& diameter_by_id) {
  if (diameter_by_id.size() != p_.n) throw std::invalid_argument("engine: one diameter per grain expected");
  for (std::size_t i = 0; i < p_.n; ++i) {
    const double d = diameter_by_id[p_.id[i]];
    if (!(d > 0)) throw std::invalid_argument("engine: grain diameter must be > 0");
    p_.radius[i] = 0.5 * d;
    p_.inv_inertia[i] = 1.0 / (0.1 * p_.mass[i] * d * d);
  }
  update_contact_range();
  prune_requested_ = true;  // the pruned list stores radii
}

void Engine::update_contact_range() {
  // Largest R_i + R_j of a pair that can touch: a grain with any particle.
  const double grain_max = *std::max_element(p_.radius.begin(), p_.radius.begin() + static_cast<std::ptrdiff_t>(p_.n));
  const double any_max = *std::max_element(p_.radius.begin(), p_.radius.end());
  contact_range_ = grain_max + any_max;
}

void Engine::fail(EngineError::Kind k, const std::string& what) const {
  std::ostringstream os;
  os << what << " at step " << step_ << " (t = " << time_ << " tau)";
  throw EngineError(k, step_, time_, os.str());
}

void Engine::update_owners() {
  const auto& start = neighbors_.raw_start();
  owner_.resize(start[p_.n]);
  for (std::uint32_t i = 0; i < p_.n; ++i)
    for (std::uint32_t k = start[i]; k < start[i + 1]; ++k) owner_[k] = i;
}

void Engine::rebuild_neighbors(const std::vector<PairRecord>* initial_contacts) {
  ScopedTimer timer(timers_.neighbor);
  for (std::size_t i = 0; i < p_.n; ++i) p_.x[i] = box_.wrap(p_.x[i]);
  for (std::size_t k = p_.first_top; k < p_.x.size(); ++k) p_.x[k] = box_.wrap(p_.x[k]);
  std::vector<PairRecord> contacts = initial_contacts ? *initial_contacts : neighbors_.touching(p_.identity);
  const double cutoff = contact_range_ + options_.skin;
  if (options_.sort_every > 0 && timers_.rebuilds % options_.sort_every == 0) {
    const std::vector<std::uint32_t> order = spatial_order(sort_cells_, box_, p_.x, p_.n, cutoff);
    std::vector<std::uint32_t> new_slot(p_.n);
    for (std::size_t k = 0; k < p_.n; ++k) new_slot[order[k]] = static_cast<std::uint32_t>(k);
    for (auto& c : contacts) {
      c.i = new_slot[c.i];
      if (c.j < p_.n) c.j = new_slot[c.j];
    }
    sort_pairs(contacts);
    reorder_grains(order);
  }
  neighbors_.build(box_, p_.x, p_.n, cutoff, contacts);
  update_owners();
  built_.reset(p_.x, p_.n, p_.first_top, plates_.x, contact_range_);
  rebuild_requested_ = false;
  ++timers_.rebuilds;
  if (pruning()) {
    prune_skin_.other_prune_at(step_);
    prune_neighbors();
  }
}

void Engine::prune_neighbors() {
  std::array<Vec3, 27> shift;
  for (int c = 0; c < 27; ++c) shift[c] = image_shift(box_, c);
  PairScan all{p_.x.data(),    p_.radius.data(),           p_.inv_contact_mass.data(),
               owner_.data(), neighbors_.raw_partner().data(), shift.data(),
               neighbors_.state().data(), model_.mu > 0 ? neighbors_.tangential().data() : nullptr};
  all.size = p_.x.size();  // the owners' positions, radii and masses as windows
  const double cutoff = contact_range_ + prune_skin_.now(options_.prune_skin);
  prune_pairs(all, static_cast<std::uint32_t>(neighbors_.pairs()), cutoff, pruned_);
  pruned_at_.reset(p_.x, p_.n, p_.first_top, plates_.x, contact_range_);
  prune_requested_ = false;
  ++timers_.prunes;
}

void Engine::reorder_grains(const std::vector<std::uint32_t>& order) {
  auto permute = [&](auto& a) {
    auto copy = a;
    for (std::size_t k = 0; k < p_.n; ++k) a[k] = copy[order[k]];
  };
  permute(p_.x);
  permute(p_.v);
  permute(p_.omega);
  permute(p_.f);
  permute(p_.torque);
  permute(p_.radius);
  permute(p_.inv_contact_mass);
  permute(p_.mass);
  permute(p_.inv_mass);
  permute(p_.inv_inertia);
  permute(p_.id);
  for (std::size_t k = 0; k < p_.n; ++k) p_.slot[p_.id[k]] = static_cast<std::uint32_t>(k);
}

template <bool Friction>
void Engine::pair_forces(const ModelParams& model) {
  std::array<Vec3, 27> shift;
  for (int c = 0; c < 27; ++c) shift[c] = image_shift(box_, c);
  // Local pointers: the byte-sized state writes may alias anything, and would
  // otherwise force every array's address to be reloaded after each of them.
  const Vec3* const x = p_.x.data();
  const Vec3* const v = p_.v.data();
  const Vec3* const omega = p_.omega.data();
  const double* const radius = p_.radius.data();
  const double* const inv_m = p_.inv_contact_mass.data();
  Vec3* const f = p_.f.data();
  Vec3* const torque = p_.torque.data();
  Vec3* const u_t = neighbors_.tangential().data();
  std::uint8_t* const state = neighbors_.state().data();
  const std::uint32_t* const start = neighbors_.raw_start().data();
  const std::uint32_t* const partner = neighbors_.raw_partner().data();
  ContactBatch& b = *batch_;
  const std::size_t particles = p_.x.size();  // v and omega have one entry per particle too
  double max_overlap = 0;
  std::uint32_t worst = 0;

  // Evaluate the batch: gather the kinematics, run the law, scatter forces,
  // torques and springs back (in batch order: the sums are deterministic).
  auto flush = [&] {
    // Everything the loops use as locals, not through the closure: the byte
    // and double stores below may alias what a captured reference points to,
    // which would reload each pointer (and max_overlap) at every pair.
    ContactBatch& bt = b;
    const Vec3* const vel = v;
    const Vec3* const spin = omega;
    const double* const inv = pruning() ? nullptr : inv_m;  // the pruned scan gives m_eff
    Vec3* const force = f;
    Vec3* const tq = torque;
    Vec3* const spring = u_t;
    std::uint8_t* const st = state;
    double most = max_overlap;
    std::uint32_t most_k = worst;
    const int n = bt.size;
    gather_kinematics(bt, vel, spin, inv, Friction ? spring : nullptr, particles);
    bt.evaluate<Friction>(model);
    for (int c = 0; c < n; ++c) {
      const std::uint32_t i = bt.i[c], j = bt.j[c], k = bt.k[c];
      const Vec3 fc(bt.fx[c], bt.fy[c], bt.fz[c]);
      force[i] += fc;
      force[j] -= fc;
      if constexpr (Friction) {
        const Vec3 nxf(bt.cx[c], bt.cy[c], bt.cz[c]);
        tq[i] -= bt.ri[c] * nxf;
        tq[j] -= bt.rj[c] * nxf;
        spring[k] = Vec3(bt.ux[c], bt.uy[c], bt.uz[c]);
      }
      st[k] = static_cast<std::uint8_t>(NeighborList::kTouching | (bt.sliding[c] != 0 ? NeighborList::kSliding : 0));
      if (bt.overlap[c] > most) {
        most = bt.overlap[c];
        most_k = k;
      }
    }
    max_overlap = most;
    worst = most_k;
    bt.size = 0;
  };

  PairScan scan{x, radius, inv_m, owner_.data(), partner, shift.data(), state, Friction ? u_t : nullptr};
  if (pruning()) scan.pruned = &pruned_;
  scan.size = p_.x.size();
  const auto listed = static_cast<std::uint32_t>(pruning() ? pruned_.size() : start[p_.n]);
  b.size = 0;
  for (std::uint32_t k = 0; k < listed;) {
    k = scan_pairs(scan, k, listed, b);
    flush();
  }
  max_overlap_ = max_overlap;
  worst_pair_ = worst;
}

void Engine::wall_forces() {
  if (p_.nt == 0) return;
  const double kn = model_.kn, gn = model_.gamma_n;
  for (std::size_t i = 0; i < p_.n; ++i) {
    const double z = p_.x[i].z(), r = p_.radius[i];
    if (z - r < backstop_low_) {
      if (z < backstop_low_) fail(EngineError::Kind::escaped, "grain " + std::to_string(p_.id[i]) + " passed through the bottom plate");
      p_.f[i].z() += kn * (backstop_low_ - (z - r)) - gn * p_.mass[i] * p_.v[i].z();
    } else if (z + r > backstop_high_) {
      if (z > backstop_high_) fail(EngineError::Kind::escaped, "grain " + std::to_string(p_.id[i]) + " passed through the top plate");
      p_.f[i].z() += -kn * (z + r - backstop_high_) - gn * p_.mass[i] * p_.v[i].z();
    }
  }
}

void Engine::compute_forces(bool advance_history) {
  ScopedTimer timer(timers_.forces);
  std::fill(p_.f.begin(), p_.f.end(), Vec3::Zero());
  if (model_.mu > 0) {
    std::fill(p_.torque.begin(), p_.torque.end(), Vec3::Zero());
    if (advance_history) {
      pair_forces<true>(model_);
    } else {
      // A set-up evaluation (new engine) computes the forces of the stored
      // springs without touching them.
      const std::vector<Vec3> stored = neighbors_.tangential();
      ModelParams frozen = model_;
      frozen.dt = 0;
      pair_forces<true>(frozen);
      // Back to the stored springs, but not for the pairs found apart, which
      // lose their history as on every other path.
      auto& u_t = neighbors_.tangential();
      const auto& state = neighbors_.state();
      for (std::size_t k = 0; k < u_t.size(); ++k) u_t[k] = state[k] ? stored[k] : Vec3::Zero();
    }
  } else {
    pair_forces<false>(model_);
  }
  if (damping_ > 0)
    for (std::size_t i = 0; i < p_.n; ++i) p_.f[i] -= damping_ * p_.mass[i] * p_.v[i];
  wall_forces();
  plates_.force.setZero();
  for (std::size_t k = p_.first_top; k < p_.x.size(); ++k) plates_.force += p_.f[k];
  if (max_overlap_ > options_.max_overlap) {
    std::ostringstream os;
    std::size_t owner = 0;
    while (neighbors_.end(owner) <= worst_pair_) ++owner;
    const std::uint32_t other = neighbors_.partner(worst_pair_);
    os << "overlap " << max_overlap_ << " D between grain " << p_.id[owner] << " and "
       << (other < p_.n ? "grain " + std::to_string(p_.id[other]) : "plate grain " + std::to_string(other - p_.n))
       << " exceeds " << options_.max_overlap
       << " D (the stiffness cannot hold this stress: lower sigma, or raise kn)";
    fail(EngineError::Kind::overlap, os.str());
  }
}

// Half a step's kick of the top plate: the grains' force on it and the drive
// sigma kn lx ly (a frozen plate stays put).
void Engine::kick_plate(double half) {
  const Vec2 drive = plates_.sigma * (model_.kn * box_.area());
  plates_.v += (half / plates_.mass) * (plates_.force.head<2>() + drive);
}

void Engine::step() {
  const double dt = model_.dt, half = 0.5 * dt;
  const bool friction = model_.mu > 0;
  const bool moving_plate = p_.nt > 0 && !plates_.top_frozen, prune = pruning();
  double max_disp2 = 0, max_disp2_pruned = 0;  // since the last build, and the last prune
  {
    ScopedTimer timer(timers_.integrate);
    // First half: kick to t + dt/2, drift to t + dt.
    const DriftMaxima moved = kick_and_drift(p_.x.data(), p_.v.data(), p_.f.data(), p_.inv_mass.data(), half, dt,
                                             p_.n, built_.grains().data(),
                                             prune ? pruned_at_.grains().data() : nullptr);
    max_disp2 = moved.since_build;
    max_disp2_pruned = moved.since_prune;
    if (friction) half_kick(p_.omega.data(), p_.torque.data(), p_.inv_inertia.data(), half, p_.n);
    if (moving_plate) {
      kick_plate(half);
      plates_.x += dt * plates_.v;
      const Vec3 dx(dt * plates_.v.x(), dt * plates_.v.y(), 0), vp(plates_.v.x(), plates_.v.y(), 0);
      for (std::size_t k = p_.first_top; k < p_.x.size(); ++k) {
        p_.x[k] += dx;
        p_.v[k] = vp;
      }
    }
  }
  if (rebuild_requested_ || built_.exceeded(p_.x, max_disp2, plates_.x, contact_range_, options_.skin, box_.periodic_z,
                                            options_.shear_aware_rebuild))
    rebuild_neighbors();
  else if (prune && (prune_requested_ || pruned_at_.exceeded(p_.x, max_disp2_pruned, plates_.x, contact_range_,
                                                                 prune_skin_.now(options_.prune_skin), box_.periodic_z,
                                                                 options_.shear_aware_rebuild))) {
    if (prune_requested_)
      prune_skin_.other_prune_at(step_);
    else
      prune_skin_.rule_prunes_at(step_, options_.adapt_prune_skin);
    prune_neighbors();
  }
  compute_forces(/*advance_history=*/true);
  double max_v2 = 0;
  {
    ScopedTimer timer(timers_.integrate);
    // Second half: kick to t + dt with the new forces.
    max_v2 = half_kick(p_.v.data(), p_.f.data(), p_.inv_mass.data(), half, p_.n, /*speed=*/true);
    if (friction) half_kick(p_.omega.data(), p_.torque.data(), p_.inv_inertia.data(), half, p_.n);
    if (moving_plate) {
      kick_plate(half);
      const Vec3 vp(plates_.v.x(), plates_.v.y(), 0);
      for (std::size_t k = p_.first_top; k < p_.x.size(); ++k) p_.v[k] = vp;
    }
  }
  ++step_;
  time_ += dt;
  ++timers_.steps;
  check_blowup(max_v2);
}

void Engine::check_blowup(double max_v2) const {
  const double dt = model_.dt, vmax = options_.max_step_displacement / dt;
  if (!(max_v2 <= vmax * vmax)) {  // also catches NaN
    std::size_t worst = 0;
    for (std::size_t i = 0; i < p_.n; ++i)
      if (!(p_.v[i].squaredNorm() <= vmax * vmax)) { worst = i; break; }
    std::ostringstream os;
    const Vec3& w = p_.v[worst];
    if (!std::isfinite(w.squaredNorm())) {
      os << "grain " << p_.id[worst] << " has a non-finite velocity (" << w.transpose() << ")";
      fail(EngineError::Kind::not_finite, os.str());
    }
    os << "grain " << p_.id[worst] << " moves at " << w.norm() << " D/tau, " << w.norm() * dt
       << " D per step (limit " << options_.max_step_displacement << "): dt no longer resolves its collisions";
    fail(EngineError::Kind::too_fast, os.str());
  }
  if (!std::isfinite(plates_.v.squaredNorm()) || !std::isfinite(plates_.force.squaredNorm()))
    fail(EngineError::Kind::not_finite, "the top plate has a non-finite velocity or force");
  if (plates_.v.norm() > vmax) {
    std::ostringstream os;
    os << "the top plate moves at " << plates_.v.norm() << " D/tau (" << plates_.v.norm() * dt
       << " D per step, limit " << options_.max_step_displacement
       << "): it has decoupled from the packing and runs away";
    fail(EngineError::Kind::plate_runaway, os.str());
  }
}

void Engine::run(std::int64_t steps) {
  for (std::int64_t s = 0; s < steps; ++s) {
    if (stop_ && (s & 1023) == 0 && stop_->load(std::memory_order_relaxed)) throw StopRequested();
    step();
  }
}

double Engine::kinetic_energy() const {
  double k = 0;
  for (std::size_t i = 0; i < p_.n; ++i) k += 0.5 * p_.mass[i] * p_.v[i].squaredNorm();
  return k;
}

Observables Engine::observables() const {
  Observables o;
  o.time = time_;
  o.step = step_;
  o.plate_displacement = plates_.x;
  o.plate_velocity = plates_.v;
  for (std::size_t i = 0; i < p_.n; ++i) {
    o.kinetic_translational += 0.5 * p_.mass[i] * p_.v[i].squaredNorm();
    o.kinetic_rotational += 0.5 / p_.inv_inertia[i] * p_.omega[i].squaredNorm();
  }
  std::array<Vec3, 27> shift;
  for (int c = 0; c < 27; ++c) shift[c] = image_shift(box_, c);
  const auto& state = neighbors_.state();
  const auto& u_t = neighbors_.tangential();
  std::size_t grain_grain = 0, grain_plate = 0, sliding = 0;
  double normal_virial = 0;  // sum over contacts of delta |r_ij| (the normal force's virial / kn)
  for (std::size_t i = 0; i < p_.n; ++i)
    for (std::uint32_t k = neighbors_.begin(i); k < neighbors_.end(i); ++k) {
      if (!(state[k] & NeighborList::kTouching)) continue;
      const std::uint32_t j = neighbors_.partner(k);
      const double distance = (p_.x[i] - p_.x[j] + shift[neighbors_.image(k)]).norm();
      const double delta = p_.radius[i] + p_.radius[j] - distance;
      normal_virial += delta * distance;
      o.elastic_normal += 0.5 * model_.kn * delta * delta;
      o.elastic_tangential += 0.5 * model_.kt * u_t[k].squaredNorm();
      (j < p_.n ? grain_grain : grain_plate) += 1;
      if (state[k] & NeighborList::kSliding) ++sliding;
    }
  o.contacts = grain_grain + grain_plate;
  o.contact_number = p_.n ? static_cast<double>(2 * grain_grain + grain_plate) / static_cast<double>(p_.n) : 0.0;
  o.sliding_fraction = o.contacts ? static_cast<double>(sliding) / static_cast<double>(o.contacts) : 0.0;
  if (p_.nt)
    o.pressure = plates_.force.z() / (box_.area() * model_.kn);
  else if (box_.periodic_z)
    o.pressure = normal_virial / (3.0 * box_.volume());  // (1/3V) sum f_n |r| in kn/D; no tangential part
  else
    o.pressure = 0.0;
  o.max_overlap = max_overlap_;
  return o;
}

Scene Engine::scene() const {
  Scene s;
  s.box = box_;
  s.model = model_;
  for (std::size_t id = 0; id < p_.n; ++id) {
    const std::size_t i = p_.slot[id];
    s.grains.add(box_.wrap(p_.x[i]), 2.0 * p_.radius[i], p_.mass[i]);
    s.grains.v.back() = p_.v[i];
    s.grains.omega.back() = p_.omega[i];
  }
  for (std::size_t k = 0; k < p_.nb; ++k) s.bottom.add(plates_.bottom_ref[k], 2.0 * p_.radius[p_.n + k], plates_.bottom_mass[k]);
  for (std::size_t k = 0; k < p_.nt; ++k) s.top.add(plates_.top_ref[k], 2.0 * p_.radius[p_.first_top + k], plates_.top_grain_mass[k]);
  s.top.displacement = plates_.x;
  s.top.velocity = plates_.v;
  for (const PairRecord& p : neighbors_.touching(p_.id))
    if (p.u_t.squaredNorm() > 0) s.history.push_back({p.i, p.j, p.u_t});
  s.time = time_;
  s.step = step_;
  return s;
}

}  // namespace jamfarm
