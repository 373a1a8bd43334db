#pragma once
// The run protocols and their parameters, each with its unit and default
// (docs/campaign-spec.md lists them as campaign fields). A new protocol: its
// name here (Protocol, kProtocols) with its spec and a member of
// ProtocolSpecs; its run in a file of its own; its name, dispatch and
// duration in protocol.cpp; its campaign fields in scheduler/campaign_spec.cpp.
#include <array>

namespace jamfarm {

enum class Protocol { creep, cycle, modulus };
inline constexpr std::array<Protocol, 3> kProtocols{Protocol::creep, Protocol::cycle, Protocol::modulus};

// When a creep run may stop before T_max, and what counts as jammed.
struct StopRules {
  double t_max = 100.0;         // tau: the run stops here at the latest (censored if not jammed)
  // Jammed (at rest): over a window of jam_dwell, the plate's mean velocity
  // stayed below jam_velocity and K_t per grain below jam_kinetic at every
  // sample; t_jam is the start of the first such window. (The mean, not the
  // instantaneous velocity: a jammed packing keeps ringing elastically, its
  // tangential springs being undamped, gamma_t = 0.)
  double jam_velocity = 1e-3;   // D/tau
  double jam_kinetic = 1e-3;    // M D^2/tau^2 per grain (v_rms ~ 0.045 D/tau; flows have 1e-1 to 1e3)
  double jam_dwell = 1.0;       // tau
  // A flowing run stops once v_s is known to v_rel_error (relative standard
  // error) and the flow is stationary (the two halves of the steady window
  // agree within 3 errors), after at least min_flow_time of flow, unless
  // watch_for_jam.
  double v_rel_error = 0.02;
  double min_flow_time = 5.0;   // tau after the ramp
  bool watch_for_jam = false;   // keep running to t_max: the Flow & Jam region needs it
  // For checking the rules above (bench/stopping_rules.cpp, run-one
  // --no-early-stop): stop at t_max only. A jam is dated when first seen and
  // counts if the plate is still within slip_tolerance of where it stopped at
  // t_max. Not a campaign field: campaigns always use the rules.
  bool run_to_t_max = false;
};

struct CreepSpec {
  double sigma = 2e-3;            // applied shear stress along x, kn/D
  double ramp_time = 0.5;         // tau: linear ramp 0 -> sigma (0: a step load)
  double sample_interval = 0.01;  // tau between samples of the observables
  // The steady part of a flow: everything after the ramp except its first
  // transient_fraction (the transient), up to t_jam or the end.
  double transient_fraction = 0.25;
  // A run that jammed had a steady flow first (flow_then_jam) when, over the
  // steady part before t_jam, the plate's mean velocity was resolved above
  // zero (3 standard errors) and it travelled at least this strain (travel / h).
  double flow_min_strain = 1.0;
  // A run that jammed without steady flow is unloaded (sigma ramped to 0 over
  // unload_time, then left to rest); a residual displacement above
  // slip_tolerance makes it slip_then_jam, else the response was elastic: jam.
  bool unload_test = true;
  double slip_tolerance = 0.01;   // D
  double unload_time = 1.0;       // tau
  // The run is flagged ordered when, at any check, the global Q6 exceeds
  // order_threshold or the solid-like fraction (bond_order.hpp) of any layer
  // of 1 D across the gap exceeds solid_threshold (> 1: the layers are not
  // looked at, as in catalogs written before the local measure existed).
  double order_threshold = 0.25;
  double solid_threshold = 0.5;
  double order_check_interval = 1.0;  // tau
  int series_points = 2000;       // length of the decimated time series
  int profile_slabs = 16;
  StopRules stop;
};

struct CycleSpec {
  double sigma = 2e-3;           // the cycle's peak stress, kn/D
  double rate = 1e-4;            // |d sigma / dt|, kn/D per tau, up and down
  double sample_interval = 0.01; // tau
  double relax_max = 20.0;       // tau at sigma = 0 to come to rest at the end
  int curve_points = 400;        // length of the decimated (sigma, x) curve
  StopRules stop;                // jam_velocity, jam_kinetic, jam_dwell define "at rest"
};

struct ModulusSpec {
  CreepSpec creep;                 // brings the packing to a jammed state under sigma
  double d_sigma_fraction = 5e-4;  // perturbation d_sigma = fraction * sigma (the paper: < 1e-3)
  int n_theta = 16;                // directions over 0..2 pi
  double settle_time = 2.0;        // tau after each change of direction before measuring
  double average_time = 1.0;       // tau over which the plate position is averaged
};

// Every protocol's spec: a campaign's, or run-one's.
struct ProtocolSpecs {
  CreepSpec creep;
  CycleSpec cycle;
  ModulusSpec modulus;
};

}  // namespace jamfarm
