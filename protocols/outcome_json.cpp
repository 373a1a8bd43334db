#include "protocols/outcome_json.hpp"

namespace jamfarm {

namespace {
template <class T>
nlohmann::json opt(const std::optional<T>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}
nlohmann::json averages_json(const Averages& a) {
  return {{"t_begin", a.t_begin}, {"t_end", a.t_end}, {"Z", a.Z}, {"P", a.P}, {"K_t", a.K_t}, {"K_r", a.K_r},
          {"U_n", a.U_n}, {"U_t", a.U_t}, {"sliding", a.sliding}, {"samples", a.samples}};
}
}  // namespace

nlohmann::json outcome_to_json(const RunOutcome& o, bool with_series) {
  nlohmann::json j;
  j["protocol"] = o.protocol;
  j["regime"] = to_string(o.regime);
  j["stop_reason"] = o.stop_reason;
  j["sigma"] = o.sigma;
  j["h"] = o.h;
  j["v_s"] = opt(o.v_s);
  j["v_s_err"] = opt(o.v_s_err);
  j["eta"] = opt(o.eta);
  j["eta_err"] = opt(o.eta_err);
  j["steady_from"] = opt(o.steady_from);
  j["steady_to"] = opt(o.steady_to);
  j["t_jam"] = opt(o.t_jam);
  j["censored"] = o.censored;
  j["t_end"] = o.t_end;
  j["displacement"] = opt(o.displacement);
  j["strain"] = o.displacement && o.h > 0 ? nlohmann::json(*o.displacement / o.h) : nlohmann::json(nullptr);
  j["residual"] = opt(o.residual);
  j["unloaded_Z"] = opt(o.unloaded_Z);
  j["runaway_time"] = opt(o.runaway_time);
  j["slip"] = opt(o.slip);
  j["G"] = opt(o.G);
  j["G_err"] = opt(o.G_err);
  if (!o.theta.empty()) {
    j["theta"] = o.theta;
    j["xi"] = o.xi;
    j["G_theta"] = o.G_theta;
    nlohmann::json r = nlohmann::json::array();
    for (const auto& [dx, dy] : o.response) r.push_back({dx, dy});
    j["response"] = r;
  }
  // The averages also at the top level (the results view's columns), the
  // sliding fraction under its older name.
  const nlohmann::json averages = averages_json(o.averages);
  for (const char* k : {"Z", "P", "K_t", "K_r", "U_n", "U_t"}) j[k] = averages[k];
  j["sliding_fraction"] = averages["sliding"];
  j["averages"] = averages;
  j["flowing"] = o.flowing ? averages_json(*o.flowing) : nlohmann::json(nullptr);
  j["q6"] = o.q6;
  j["q6_max"] = o.q6_max;
  j["solid_fraction"] = o.solid_fraction;
  j["solid_fraction_max"] = o.solid_fraction_max;
  j["layer_solid_max"] = o.layer_solid_max;
  j["layer_solid"] = o.layer_solid;
  j["ordered"] = o.ordered;
  j["ordered_at"] = opt(o.ordered_at);
  j["profile"] = {{"z", o.profile.z},
                  {"packing", o.profile.packing},
                  {"velocity_x", o.profile.velocity_x},
                  {"top_velocity_x", o.profile.top_velocity_x},
                  {"wall_slip", o.profile.wall_slip()}};
  j["steps"] = o.steps;
  j["sim_time"] = o.sim_time;
  j["wall_seconds"] = o.wall_seconds;
  if (!o.cycle_curve.empty()) {
    nlohmann::json c = nlohmann::json::array();
    for (const auto& [s, x] : o.cycle_curve) c.push_back({s, x});
    j["cycle_curve"] = c;
  }
  if (with_series) {
    const nlohmann::json s = series_to_json(o.series);
    j["series_columns"] = s["columns"];
    j["series"] = s["rows"];
  }
  return j;
}

nlohmann::json series_to_json(const std::vector<Sample>& samples) {
  nlohmann::json columns = nlohmann::json::array(), rows = nlohmann::json::array();
  for (const SampleColumn& c : kSampleColumns) columns.push_back(c.name);
  for (const Sample& x : samples) {
    nlohmann::json row = nlohmann::json::array();
    for (const SampleColumn& c : kSampleColumns) row.push_back(x.*c.member);
    rows.push_back(std::move(row));
  }
  return {{"columns", columns}, {"rows", rows}};
}

void write_series_csv(const std::vector<Sample>& samples, std::ostream& out) {
  for (const SampleColumn& c : kSampleColumns) out << (&c == kSampleColumns ? "" : ",") << c.name;
  out << '\n';
  out.precision(10);
  for (const Sample& x : samples) {
    for (const SampleColumn& c : kSampleColumns) out << (&c == kSampleColumns ? "" : ",") << x.*c.member;
    out << '\n';
  }
}

void write_series_csv(const RunOutcome& o, std::ostream& out) { write_series_csv(o.series, out); }

}  // namespace jamfarm
