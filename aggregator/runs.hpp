#pragma once
// The aggregator's input: one record per finished run, read from the catalog
// (or made up by a test).
#include <optional>
#include <string>
#include <vector>

namespace jamfarm {

class Catalog;

struct RunRecord {
  std::int64_t task = 0;
  std::string protocol;  // creep, cycle, modulus
  double phi = 0, sigma = 0, mu = 0;
  long seed = 0;
  std::string regime;    // flow, flow_then_jam, slip_then_jam, jam, runaway, none
  std::optional<double> v_s, eta, t_jam, slip, G;
  std::optional<double> G_anisotropy;  // modulus runs: max over directions of |xi(theta)|
  bool censored = false;
  double t_end = 0;      // tau: the censoring time of a run that did not jam
  double Z = 0, P = 0;   // over the final state (steady flow or jammed)
  std::optional<double> Z_flowing, P_flowing;  // before jamming, for flow_then_jam
  bool ordered = false;
  // Stress cycles: the packing came to rest at sigma = 0 after the cycle
  // (stop reason "cycle done"); one still moving at relax_max has no residual.
  bool at_rest = true;
  // Creep runs that jammed: the contact number at rest after unloading
  // (absent in catalogs written before 2026-12-18, and for flows).
  std::optional<double> unloaded_Z;
};

std::vector<RunRecord> read_runs(Catalog& catalog);

}  // namespace jamfarm
