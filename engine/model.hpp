#pragma once
// The contact model's parameters, and the named maps between them and the
// physical inputs (restitution, collision time).
//
// Units, stated once for the whole project (shared/physics.md):
//   length  D    the grain diameter (D = 1)
//   mass    M    the grain mass (M = 1)
//   time    tau  chosen so that kn = 2e5 M / tau^2
//   stress  kn/D  ("sigma = 2e-3" means an applied shear stress 2e-3 kn/D,
//                 i.e. a force 2e-3 * kn * lx * ly / D on the top plate)
// Every other quantity is in the units these imply (velocity D/tau, force
// M D/tau^2, energy M D^2/tau^2).

#include <string>

namespace jamfarm {

struct ModelParams {
  double kn = 2e5;              // normal stiffness, M/tau^2
  double kt = 2.0 / 7.0 * 2e5;  // tangential stiffness, M/tau^2
  double gamma_n = 50.0;        // normal damping rate, 1/tau (force = gamma_n m_eff v_n)
  double gamma_t = 0.0;         // tangential damping rate, 1/tau
  double mu = 0.0;              // Coulomb friction coefficient (dimensionless)
  double dt = 1e-4;             // timestep, tau
  // How the top plate's mass enters m_eff. "plate": m_eff = M Mp/(M+Mp), the
  // physical choice. "grain": m_eff = M/2, as LAMMPS does for the reference
  // harness (fix aveforce keeps each plate atom's own mass); only for comparisons.
  enum class TopPlateMass { plate, grain } top_plate_mass = TopPlateMass::plate;
};

// "plate" or "grain", as spelled in campaign specs and scene files.
const char* to_string(ModelParams::TopPlateMass m);
ModelParams::TopPlateMass top_plate_mass_from_string(const std::string& s);  // throws std::invalid_argument

// Silbert et al. (2001), Table I: kn = 2e5, kt = 2/7 kn, gamma_n = 50, gamma_t = 0.
ModelParams paper_model(double mu);

// Binary collision of the linear spring-dashpot, force kn*delta + gamma_n m_eff v:
// the overlap is a damped oscillator of angular frequency
//   omega = sqrt(kn/m_eff - gamma_n^2/4),
// the contact lasts t_c = pi/omega and the normal velocity is reversed and scaled
// by e = exp(-gamma_n t_c / 2).
double collision_time(const ModelParams& m, double m_eff);
double restitution_coefficient(const ModelParams& m, double m_eff);
// Inverse map: the gamma_n giving restitution e at effective mass m_eff.
double gamma_n_for_restitution(double kn, double m_eff, double e);

}  // namespace jamfarm
