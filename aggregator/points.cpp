#include "aggregator/points.hpp"

#include "aggregator/statistics.hpp"

#include <cmath>
#include <map>
#include <tuple>

namespace jamfarm {

const char* to_string(Region r) {
  switch (r) {
    case Region::flow: return "Flow";
    case Region::flow_and_jam: return "Flow & Jam";
    case Region::slip_and_jam: return "Slip & Jam";
    case Region::jam: return "Jam";
    case Region::none: break;
  }
  return "";
}

namespace {
std::optional<Estimate> mean_error(const std::vector<double>& v) {
  if (v.empty()) return std::nullopt;
  const MeanStd m = mean_std(v);
  // One run: no spread to estimate; report it with an error as large as the value.
  const double err = v.size() > 1 ? m.std / std::sqrt(static_cast<double>(v.size())) : std::abs(m.mean);
  return Estimate{m.mean, err, static_cast<int>(v.size())};
}
}  // namespace

PointSummary summarize_point(const std::vector<RunRecord>& runs, const AggregateOptions& o) {
  PointSummary p;
  if (runs.empty()) return p;
  p.phi = runs.front().phi;
  p.sigma = runs.front().sigma;
  p.mu = runs.front().mu;
  double observed = 0, jammed_time = 0;
  std::vector<double> vs, eta, slip, zf, pf, zj, pj, g;
  for (const RunRecord& r : runs) {
    if (r.ordered && !o.include_ordered) {
      ++p.ordered_left_out;
      continue;
    }
    if (r.protocol == "cycle") {
      ++p.cycle_runs;
      if (!r.at_rest) ++p.cycles_not_at_rest;
      else if (r.Z < kRigidContactNumber) ++p.cycles_unjammed;
      else if (r.slip) slip.push_back(*r.slip);
      continue;
    }
    if (r.protocol == "modulus") {
      if (r.G) g.push_back(*r.G);
      if (r.G_anisotropy) p.G_anisotropy = std::max(p.G_anisotropy.value_or(0.0), *r.G_anisotropy);
      continue;
    }
    ++p.creep_runs;
    if (r.regime == "runaway") {
      ++p.runaway;
      continue;
    }
    if (r.regime == "flow") ++p.flow;
    if (r.regime == "flow_then_jam") ++p.flow_then_jam;
    if (r.regime == "slip_then_jam") ++p.slip_then_jam;
    if (r.regime == "jam") ++p.jam;
    if (r.unloaded_Z && *r.unloaded_Z < kRigidContactNumber) ++p.unjammed_on_unload;
    const bool jammed = r.t_jam.has_value(), flowed = r.regime == "flow" || r.regime == "flow_then_jam";
    // t_jam is the time a flow lasts before it jams (the paper: "the average
    // time the system flows before jamming", measured when the system flows,
    // hence independent of the preparation). A run that slips and jams
    // without ever flowing steadily is the packing's initial state holding,
    // not a flow jamming: it is left out of t_jam's events and exposure.
    if (flowed) {
      observed += jammed ? *r.t_jam : r.t_end;
      if (jammed) jammed_time += *r.t_jam;
    }
    if (r.v_s && r.eta && flowed) {
      vs.push_back(*r.v_s);
      eta.push_back(*r.eta);
    }
    if (r.regime == "flow") {
      zf.push_back(r.Z);
      pf.push_back(r.P);
    } else if (jammed) {
      zj.push_back(r.Z);
      pj.push_back(r.P);
      if (r.Z_flowing) zf.push_back(*r.Z_flowing);
      if (r.P_flowing) pf.push_back(*r.P_flowing);
    }
  }
  const int valid = p.creep_runs - p.runaway;
  const int d = p.jammed(), flow_jams = p.flow_then_jam;
  p.jam_fraction = valid > 0 ? static_cast<double>(d) / valid : 0.0;
  p.t_jam_lower_bound = observed;
  if (flow_jams > 0) {
    const double tau = observed / flow_jams;
    p.t_jam = Estimate{tau, tau / std::sqrt(static_cast<double>(flow_jams)), flow_jams};
    p.naive_t_jam = jammed_time / flow_jams;
  }
  p.flowing_runs = static_cast<int>(vs.size());
  p.v_s = mean_error(vs);
  p.eta = mean_error(eta);
  p.slip = mean_error(slip);
  p.Z_flowing = mean_error(zf);
  p.P_flowing = mean_error(pf);
  p.Z_jammed = mean_error(zj);
  p.P_jammed = mean_error(pj);
  p.G = mean_error(g);
  // Regions (docs/regions.md).
  if (valid > 0) {
    if (d == 0) p.region = Region::flow;
    else if (p.flow + p.flow_then_jam > 0) p.region = Region::flow_and_jam;
    else if (p.jam >= p.slip_then_jam) p.region = Region::jam;  // at least half of the jams elastic
    else p.region = Region::slip_and_jam;
  }
  return p;
}

std::vector<PointSummary> summarize_points(const std::vector<RunRecord>& runs, const AggregateOptions& o) {
  std::map<std::tuple<double, double, double>, std::vector<RunRecord>> by;
  for (const auto& r : runs) by[{r.sigma, r.mu, r.phi}].push_back(r);
  std::vector<PointSummary> out;
  for (const auto& [k, v] : by) out.push_back(summarize_point(v, o));
  return out;
}

}  // namespace jamfarm
