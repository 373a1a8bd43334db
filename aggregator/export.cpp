#include "aggregator/export.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "aggregator/statistics.hpp"
#include "catalog/catalog.hpp"

namespace jamfarm {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// The index of a named column of a stored series ({"columns": [...], "rows":
// [...]}, protocols/time_series.hpp), so that no reader depends on the order.
std::size_t series_column(const nlohmann::json& series, const std::string& name) {
  if (!series.is_object() || !series.contains("columns") || !series.contains("rows"))
    throw std::runtime_error("a stored time series has no \"columns\" and \"rows\" (not written by jamfarm's protocols: "
                             "a synthetic or damaged catalog?); `jamfarm export --no-plots` writes the tables alone");
  const auto& columns = series["columns"];
  for (std::size_t k = 0; k < columns.size(); ++k)
    if (columns[k] == name) return k;
  throw std::runtime_error("a stored time series has no column \"" + name + "\"");
}

std::string num(double v) {
  std::ostringstream os;
  os.precision(8);
  os << v;
  return os.str();
}
std::string opt(const std::optional<Estimate>& e, bool error) {
  return e ? num(error ? e->error : e->value) : "";
}
// A mean over one run has no spread: drawn without an error bar (its stored
// error, |value|, only weights it in the fits).
double drawn_error(const Estimate& e) { return e.n > 1 ? e.error : 0.0; }
constexpr const char* kOneRunNote = "no bar: one run";
// "'file' <how>" for a gnuplot plot command (built in a stream: GCC 12 warns
// falsely, -Wrestrict, on chains of std::string + const char*).
std::string plot_item(const fs::path& file, const std::string& how) {
  std::ostringstream os;
  os << '\'' << file.string() << "' " << how;
  return os.str();
}

// A ring around each line that is an extrapolation (no phi run beyond it
// bounds it: lines.hpp), written to `file`.
std::string extrapolation_item(const fs::path& file, const std::string& rows) {
  std::ofstream(file) << rows;
  return plot_item(file, "using 1:2 with points pt 6 ps 3 lw 2 lc rgb 'grey40' title 'extrapolated: no phi run beyond it stops'");
}

// A line's second estimate beside its fit's: phi_J2 where half the
// packings flow (flowing_fraction.hpp), phi_J3 at the cusp of the jammed
// packings' pressure (pressure_cusp.hpp). Rows of x y low high, bars along
// `bars` (xerrorbars or yerrorbars).
enum class SecondEstimate { half_flowing, pressure_cusp };
constexpr SecondEstimate kSecondEstimates[] = {SecondEstimate::half_flowing, SecondEstimate::pressure_cusp};

// One line's second estimate at one (sigma, mu), when located: phi and its
// 68% interval.
struct Interval {
  double phi, lo, hi;
};
std::optional<Interval> second_estimate(const PhaseLines& l, SecondEstimate e) {
  if (e == SecondEstimate::half_flowing) {
    const FlowingFraction& h = l.j2_flowing;
    return h.ok ? std::optional(Interval{h.phi_half, h.phi_lo, h.phi_hi}) : std::nullopt;
  }
  const PressureCusp& c = l.j3_cusp;
  return c.ok ? std::optional(Interval{c.phi_c, c.phi_c - c.phi_c_err, c.phi_c + c.phi_c_err}) : std::nullopt;
}

// The plot item of the rows (x y low high) of an estimate, written to
// name + "_half_flowing.dat" or "_pressure_cusp.dat"; bars along `bars`
// (xerrorbars or yerrorbars).
std::string second_estimate_item(const fs::path& dir, const std::string& name, const std::string& rows, const char* bars,
                                 SecondEstimate e) {
  const bool half = e == SecondEstimate::half_flowing;
  const fs::path file = dir / (name + (half ? "_half_flowing.dat" : "_pressure_cusp.dat"));
  std::ofstream(file) << rows;
  const char* how = half ? " pt 12 ps 1.6 lw 1.5 lc rgb '#555555' title 'phi_J2: half the packings flow'"
                         : " pt 10 ps 1.6 lw 1.5 lc rgb '#3355aa' title 'phi_J3: the cusp of P (jammed)'";
  return plot_item(file, std::string("using 1:2:3:4 with ") + bars + how);
}

std::string tag(double sigma, double mu) { return "sigma" + num(sigma) + "_mu" + num(mu); }
// A value for a title: d digits after the point (not the 8 significant of num).
std::string fixed(double v, int d) {
  std::ostringstream os;
  os.setf(std::ios::fixed);
  os.precision(d);
  os << v;
  return os.str();
}

json shape_json(const JamTimeShape& s) {
  if (!s.ok) return {{"ok", false}, {"reason", s.reason}};
  return {{"ok", true}, {"shape", s.shape}, {"shape_68", {s.shape_lo, s.shape_hi}}, {"p_exponential", s.p_exponential},
          {"jams", s.jams}, {"flows", s.flows}, {"points", s.points}};
}

json divergence_json(const JamRateDivergence& d) {
  if (!d.ok) return {{"ok", false}, {"reason", d.reason}, {"points", d.points}, {"jams", d.jams}};
  return {{"ok", true}, {"power_law_deviance", d.power_law_deviance}, {"power_law_found_none", d.power_law_found_none},
          {"power_law_from_profile", d.from_profile},
          {"exponential_efold", d.efold}, {"exponential_phi_ref", d.phi_ref}, {"exponential_t_jam_ref", d.t_jam_ref},
          {"exponential_deviance", d.exponential_deviance}, {"deviance_lost", d.deviance_lost},
          {"p_no_divergence", d.p_no_divergence}, {"points", d.points}, {"jams", d.jams}};
}

json flowing_json(const FlowingFraction& f) {
  if (!f.ok) return {{"ok", false}, {"reason", f.reason}, {"points", f.points}, {"runs", f.runs}, {"flowed", f.flowed}};
  return {{"ok", true}, {"law", "P_flow = Phi((phi_half - phi) / width)"}, {"phi_half", f.phi_half},
          {"phi_68", {f.phi_lo, f.phi_hi}}, {"width", f.width}, {"points", f.points}, {"runs", f.runs},
          {"flowed", f.flowed}};
}

json cusp_json(const PressureCusp& c) {
  json j{{"ok", c.ok}, {"points", c.points}, {"points_above", c.points_above}, {"runs", c.runs}};
  if (!c.ok) {
    j["reason"] = c.reason;
    return j;
  }
  j.update({{"law", "P = P_c + s_below (phi - phi_c) below phi_c, P_c + s_above (phi - phi_c) above"},
            {"phi", c.phi_c}, {"phi_err", c.phi_c_err}, {"P_c", c.P_c}, {"slope_below", c.slope_below},
            {"slope_above", c.slope_above}, {"F", c.F}, {"bootstrap_ok", c.bootstrap_ok}});
  return j;
}

json alpha_held_json(const ProfiledLaw& h) {
  if (!h.ok) return {{"ok", false}};
  return {{"ok", true}, {"alpha", -h.law.exponent}, {"phi", h.law.phi_c}, {"amplitude", h.law.amplitude},
          {"deviance_above_free", h.excess}, {"p", p_chi2_one_dof(h.excess)}};
}

json line_fit_json(const LineFit& f) {
  if (!f.ok) return {{"ok", false}, {"reason", f.reason}, {"points", f.points}, {"runs", f.runs}};
  json j{{"ok", true}, {"method", to_string(f.method)}, {"phi", f.phi_c}, {"phi_err", f.phi_c_err}, {"exponent", f.exponent},
         {"exponent_err", f.exponent_err}, {"amplitude", f.amplitude}, {"amplitude_err", f.amplitude_err},
         {"chi2_dof", f.chi2_dof}, {"points", f.points}, {"runs", f.runs}, {"bootstrap_ok", f.bootstrap_ok},
         {"phi_used", f.phi_used}, {"bound", f.bound ? json(*f.bound) : json(nullptr)},
         {"beyond_data", beyond_data(f)}};
  const auto [below, above] = error_bar(f);
  j["phi_err_below"] = below;
  j["phi_err_above"] = above;
  if (f.profile_95) j["profile_95"] = {f.profile_95->first, f.profile_95->second};
  return j;
}

json line_json(const LineFit& f) {
  json j = line_fit_json(f);
  if (f.jam_time_shape) j["jam_time_shape"] = shape_json(*f.jam_time_shape);
  if (f.divergence) j["divergence"] = divergence_json(*f.divergence);
  if (f.alpha_held) j["alpha_held"] = alpha_held_json(*f.alpha_held);
  return j;
}

}  // namespace

std::string missing_line_advice(const LineFit& f, double sigma, double mu) {
  std::ostringstream os;
  os << line_name(f.line) << " at sigma " << sigma << ", mu " << mu << ": " << f.reason << ". ";
  if (f.unstable && f.line == Line::J1)
    os << "Its points are there but too few jams carry them (a replica that loses a point's jam has too few points): "
          "add seeds at the Flow & Jam points, with longer runs where few flows jam, and at the highest phi whose "
          "flows have not jammed";
  else if (f.unstable)
    os << "Its points are there but scatter too much between seeds for the fit to hold in every replica: add seeds "
          "at them";
  else if (f.line == Line::J1 && f.data.phi.size() >= static_cast<std::size_t>(kPowerLawMinPoints))
    os << "Its " << f.data.phi.size() << " phi where flows jammed are there, but they show no divergence to locate"
       << (f.divergence && f.divergence->ok ? " (its t_jam: " + to_text(*f.divergence) + ")" : "")
       << ": longer watches below the lowest jam (" << fixed_text(*std::min_element(f.data.phi.begin(), f.data.phi.end()), 4)
       << ") tell a divergence (no flow jams below phi_J1) from a t_jam that only grows as phi falls (flows jam "
          "there too, later): run creep with watch_for_jam and a longer T_max there";
  else if (f.line == Line::J1)
    os << "It needs at least 4 phi in the Flow & Jam region (some runs flow, some jam) where flows jammed (t_jam is "
          "the time a flow lasts; runs that slip and jam without flowing do not give one): add seeds there, and run "
          "creep with watch_for_jam and a longer T_max so that the flows have time to jam";
  else if (f.line == Line::J2)
    os << "It needs steady flows (v_s resolved) at 4 or more phi below the jamming point: add phi below it, or seeds";
  else if (f.reason.rfind("Delta L has vanished", 0) == 0)
    os << "Cycles below that phi bracket it only where the unloaded packing stays jammed; where it unjams (or keeps "
          "moving), a stress cycle has no Delta L to measure";
  else
    os << "It needs stress cycles at 4 or more phi with Delta L > 0 and one where Delta L vanishes (or 5 for the "
          "inflection point): add the cycle protocol, or phi";
  return os.str();
}

namespace {

class Gnuplot {
 public:
  Gnuplot(const fs::path& dir, const std::string& name, ExportReport& r, std::string size = "900,650")
      : dir_(dir), name_(name), report_(r), size_(std::move(size)) {}
  std::ostringstream& script() { return s_; }
  void render() {
    for (const char* term : {"png", "svg"}) {
      const fs::path file = dir_ / (name_ + "." + term);
      std::ofstream g(dir_ / (name_ + ".gp"));
      // noenhanced: names such as phi_J1 and "Flow & Jam" are printed as written.
      if (std::string(term) == "png") g << "set terminal pngcairo noenhanced size " << size_ << " font 'Sans,11'\n";
      else g << "set terminal svg noenhanced size " << size_ << " font 'Sans,11'\n";
      g << "set output '" << file.string() << "'\n" << s_.str();
      g.close();
      const std::string cmd = "gnuplot '" + (dir_ / (name_ + ".gp")).string() + "' 2> '" +
                              (dir_ / (name_ + ".gnuplot.log")).string() + "'";
      if (std::system(cmd.c_str()) != 0)
        throw std::runtime_error("gnuplot failed on " + (dir_ / (name_ + ".gp")).string() + " (see " +
                                 (dir_ / (name_ + ".gnuplot.log")).string() + "; is gnuplot installed?)");
      report_.files.push_back(file.string());
    }
    fs::remove(dir_ / (name_ + ".gnuplot.log"));
  }

 private:
  fs::path dir_;
  std::string name_;
  ExportReport& report_;
  std::string size_;
  std::ostringstream s_;
};

// A tick step that gives 3 to 6 labels over [lo, hi]: 1, 2 or 5 x 10^k.
double nice_step(double lo, double hi) {
  const double range = hi - lo;
  if (!(range > 0) || !std::isfinite(range)) return 1;
  const double raw = range / 4, decade = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0})
    if (m * decade >= raw) return m * decade;
  return 10 * decade;
}

void write_points_csv(const fs::path& file, const std::vector<PointSummary>& pts) {
  std::ofstream f(file);
  f << "sigma,mu,phi,region,creep_runs,flow,flow_then_jam,slip_then_jam,jam,runaway,ordered_left_out,jam_fraction,"
       "t_jam,t_jam_err,t_jam_lower_bound,naive_t_jam,flowing_runs,v_s,v_s_err,eta,eta_err,cycle_runs,cycles_not_at_rest,slip,slip_err,"
       "Z_flowing,Z_flowing_err,P_flowing,P_flowing_err,Z_jammed,Z_jammed_err,P_jammed,P_jammed_err,G,G_err,G_xi_max,"
       "cycles_unjammed,unjammed_on_unload\n";
  for (const auto& p : pts) {
    f << num(p.sigma) << ',' << num(p.mu) << ',' << num(p.phi) << ",\"" << to_string(p.region) << "\"," << p.creep_runs << ','
      << p.flow << ',' << p.flow_then_jam << ',' << p.slip_then_jam << ',' << p.jam << ',' << p.runaway << ','
      << p.ordered_left_out << ',' << num(p.jam_fraction) << ',' << opt(p.t_jam, false) << ',' << opt(p.t_jam, true)
      << ',' << num(p.t_jam_lower_bound) << ',' << (p.t_jam ? num(p.naive_t_jam) : "") << ',' << p.flowing_runs << ','
      << opt(p.v_s, false) << ',' << opt(p.v_s, true) << ',' << opt(p.eta, false) << ',' << opt(p.eta, true) << ','
      << p.cycle_runs << ',' << p.cycles_not_at_rest << ',' << opt(p.slip, false) << ',' << opt(p.slip, true);
    for (const auto* e : {&p.Z_flowing, &p.P_flowing, &p.Z_jammed, &p.P_jammed, &p.G})
      f << ',' << opt(*e, false) << ',' << opt(*e, true);
    f << ',' << (p.G_anisotropy ? num(*p.G_anisotropy) : "") << ',' << p.cycles_unjammed << ',' << p.unjammed_on_unload << '\n';
  }
}

void write_lines(const fs::path& dir, const std::vector<PhaseLines>& lines, std::optional<double> watch_time,
                 ExportReport& r) {
  std::ofstream csv(dir / "phase_diagram.csv");
  csv << "sigma,mu,phi_J1,phi_J1_err,alpha,alpha_err,phi_J2,phi_J2_err,gamma,gamma_err,phi_J3,phi_J3_err,beta,"
         "beta_err,phi_J3_method,points_J1,points_J2,points_J3,creep_runs,cycle_runs,phi_J1_err_below,phi_J1_err_above,"
         "phi_J2_half,phi_J2_half_err_below,phi_J2_half_err_above,flowing_width,phi_J3_cusp,phi_J3_cusp_err\n";
  json js = json::array();
  for (const auto& l : lines) {
    csv << num(l.sigma) << ',' << num(l.mu);
    for (const LineFit* f : {&l.j1, &l.j2, &l.j3}) {
      if (f->ok && f->method != FitMethod::inflection)
        csv << ',' << num(f->phi_c) << ',' << num(f->phi_c_err) << ',' << num(f->exponent) << ',' << num(f->exponent_err);
      else if (f->ok)
        csv << ',' << num(f->phi_c) << ',' << num(f->phi_c_err) << ",,";
      else
        csv << ",,,,";
    }
    // (quoted: "power law, held at the bracket" has a comma)
    csv << ",\"" << (l.j3.ok ? to_string(l.j3.method) : "") << "\"," << l.j1.points << ',' << l.j2.points << ',' << l.j3.points << ','
        << l.j1.runs << ',' << l.j3.runs;
    // phi_J1's error is asymmetric (its counts' profile: loose below the
    // lowest jams, tight above); phi_J1_err is the larger side.
    const auto [j1_below, j1_above] = error_bar(l.j1);
    if (l.j1.ok) csv << ',' << num(j1_below) << ',' << num(j1_above);
    else csv << ",,";
    // phi_J2 where half the packings flow (flowing_fraction.hpp).
    const FlowingFraction& h = l.j2_flowing;
    if (h.ok) csv << ',' << num(h.phi_half) << ',' << num(h.phi_half - h.phi_lo) << ',' << num(h.phi_hi - h.phi_half) << ','
                  << num(h.width);
    else csv << ",,,,";
    // phi_J3 at the cusp of the jammed packings' pressure (pressure_cusp.hpp).
    if (l.j3_cusp.ok) csv << ',' << num(l.j3_cusp.phi_c) << ',' << num(l.j3_cusp.phi_c_err) << '\n';
    else csv << ",,\n";
    json row{{"sigma", l.sigma}, {"mu", l.mu}};
    if (watch_time) row["watch_time"] = *watch_time;
    for (Line line : kLines) {
      row[line_name(line)] = line_json(l.fit(line));
      row["laws"][line_name(line)] = info(line).law;
    }
    row["phi_J2_flowing_fraction"] = flowing_json(l.j2_flowing);
    row["phi_J3_pressure_cusp"] = cusp_json(l.j3_cusp);
    js.push_back(row);
  }
  std::ofstream(dir / "phase_diagram.json") << js.dump(2) << '\n';
  r.files.push_back((dir / "phase_diagram.csv").string());
  r.files.push_back((dir / "phase_diagram.json").string());
}

struct RegionStyle {
  Region region;
  const char* style;  // gnuplot point type, size and colour
};
const RegionStyle kRegionStyle[] = {{Region::flow, "pt 6 ps 1.6 lc rgb '#1f77b4'"},
                                    {Region::flow_and_jam, "pt 8 ps 1.6 lc rgb '#2ca02c'"},
                                    {Region::slip_and_jam, "pt 4 ps 1.6 lc rgb '#ff7f0e'"},
                                    {Region::jam, "pt 7 ps 1.4 lc rgb '#d62728'"}};

void plot_phase_diagram(const fs::path& dir, const std::vector<PointSummary>& pts, const std::vector<PhaseLines>& lines,
                        double mu, ExportReport& r) {
  const std::string name = "phase_diagram_mu" + num(mu);
  std::set<double> sigmas;
  for (const auto& p : pts)
    if (p.mu == mu && p.region != Region::none) sigmas.insert(p.sigma);
  // Each point's region shaded over its share of its sigma row: from the
  // midpoints to its neighbours in 1/phi, and in sigma from the geometric
  // midpoints to the rows beside it (so unevenly spaced rows do not overlap).
  const double band = sigmas.size() > 1 ? std::pow(*sigmas.rbegin() / *sigmas.begin(), 0.5 / (sigmas.size() - 1)) : 1.3;
  std::map<double, std::pair<double, double>> row_band;  // sigma -> (bottom, top)
  for (auto it = sigmas.begin(); it != sigmas.end(); ++it) {
    const auto next = std::next(it);
    const double below = it != sigmas.begin() ? std::sqrt(*it / *std::prev(it)) : 0;
    const double above = next != sigmas.end() ? std::sqrt(*next / *it) : 0;
    const double lo = below > 0 ? below : above > 0 ? above : band, hi = above > 0 ? above : lo;
    row_band[*it] = {*it / lo, *it * hi};
  }
  std::vector<std::string> shades, items;  // one plot item per non-empty series, each in its own file
  for (int k = 0; k < 4; ++k) {
    std::ostringstream rows, boxes;
    for (double sg : sigmas) {
      std::vector<const PointSummary*> row;
      for (const auto& p : pts)
        if (p.mu == mu && p.sigma == sg && p.region != Region::none) row.push_back(&p);
      for (std::size_t i = 0; i < row.size(); ++i) {
        if (row[i]->region != kRegionStyle[k].region) continue;
        const double x = 1.0 / row[i]->phi;
        const double left = i + 1 < row.size() ? 0.5 * (x + 1.0 / row[i + 1]->phi) : x - 0.5 * (1.0 / row[i - (i > 0)]->phi - x);
        const double right = i > 0 ? 0.5 * (x + 1.0 / row[i - 1]->phi) : x + 0.5 * (x - 1.0 / row[std::min(i + 1, row.size() - 1)]->phi);
        rows << x << ' ' << sg << '\n';
        boxes << x << ' ' << sg << ' ' << std::min(left, right) << ' ' << std::max(left, right) << ' '
              << row_band[sg].first << ' ' << row_band[sg].second << '\n';
      }
    }
    if (rows.str().empty()) continue;
    const fs::path f = dir / (name + "_region" + std::to_string(k) + ".dat");
    const fs::path b = dir / (name + "_shade" + std::to_string(k) + ".dat");
    std::ofstream(f) << rows.str();
    std::ofstream(b) << boxes.str();
    const std::string style = kRegionStyle[k].style, colour = style.substr(style.find("lc"));
    shades.push_back(plot_item(b, "using 1:2:3:4:5:6 with boxxyerror fs transparent solid 0.25 noborder " + colour +
                                      " notitle"));
    items.push_back(plot_item(f, "using 1:2 with points " + style + " title '" + to_string(kRegionStyle[k].region) +
                                     "'"));
  }
  const char* lstyle[] = {"pt 5 ps 1.5 lc rgb 'red'", "pt 7 ps 1.5 lc rgb 'black'", "pt 13 ps 1.8 lc rgb 'blue'"};
  std::ostringstream beyond;  // the lines that are extrapolations, ringed
  for (int k = 0; k < 3; ++k) {
    std::ostringstream rows;
    for (const auto& l : lines) {
      if (l.mu != mu) continue;
      const LineFit& f = l.fit(kLines[k]);
      // x, y, x_low, x_high: 1/phi's bar from phi's, asymmetric for phi_J1.
      const auto [below, above] = error_bar(f);
      if (f.ok) rows << 1.0 / f.phi_c << ' ' << l.sigma << ' ' << 1.0 / (f.phi_c + above) << ' ' << 1.0 / (f.phi_c - below) << '\n';
      if (extrapolated(f)) beyond << 1.0 / f.phi_c << ' ' << l.sigma << '\n';
    }
    if (rows.str().empty()) continue;
    const fs::path f = dir / (name + "_line" + std::to_string(k + 1) + ".dat");
    std::ofstream(f) << rows.str();
    items.push_back(plot_item(f, std::string("using 1:2:3:4 with xerrorlines ") + lstyle[k] + " lw 2 title '" + info(kLines[k]).legend + "'"));
  }
  for (SecondEstimate e : kSecondEstimates) {  // x = 1/phi: the interval's ends swap
    std::ostringstream rows;
    for (const auto& l : lines)
      if (const auto i = second_estimate(l, e); l.mu == mu && i)
        rows << 1.0 / i->phi << ' ' << l.sigma << ' ' << 1.0 / i->hi << ' ' << 1.0 / i->lo << '\n';
    if (!rows.str().empty()) items.push_back(second_estimate_item(dir, name, rows.str(), "xerrorbars", e));
  }
  if (!beyond.str().empty()) items.push_back(extrapolation_item(dir / (name + "_extrapolated.dat"), beyond.str()));
  Gnuplot g(dir, name, r);
  auto& s = g.script();
  s << "set title 'Jamming phase diagram, mu = " << mu << " (shading: the region of each point)'\n"
    << "set xlabel '1/phi'\nset ylabel 'sigma (k_n/D)'\nset key top right box opaque\nset grid front\nset format y '%g'\n";
  if (sigmas.size() > 1) {
    s << "set logscale y\nset yrange [" << *sigmas.begin() / (band * band) << ":" << *sigmas.rbegin() * band * band
      << "]\n";
  } else if (!sigmas.empty()) {
    const double sg = *sigmas.begin();
    s << "set yrange [" << sg / (band * band) << ":" << sg * band * band << "]\n";
  }
  s << "set offsets graph 0.02, graph 0.02, 0, 0\nplot ";
  shades.insert(shades.end(), items.begin(), items.end());
  for (std::size_t k = 0; k < shades.size(); ++k) s << shades[k] << (k + 1 < shades.size() ? ", " : "\n");
  g.render();
}

void plot_fit(const fs::path& dir, const LineFit& f, double sigma, double mu, ExportReport& r) {
  if (!f.ok || f.method == FitMethod::inflection) return;
  const LineInfo& line = info(f.line);
  const std::string name = std::string("fit_") + line.quantity + "_" + tag(sigma, mu);
  std::ofstream d(dir / (name + ".dat"));
  for (std::size_t i = 0; i < f.data.phi.size(); ++i)
    d << std::abs(f.data.phi[i] - f.phi_c) << ' ' << f.data.y[i] << ' ' << f.data.err[i] << '\n';
  d.close();
  Gnuplot g(dir, name, r);
  auto& s = g.script();
  const std::string ylabel = line.label, xlabel = line.distance;
  const double p = line.vanishes ? f.exponent : -f.exponent;
  s << "set title '" << ylabel << ", sigma = " << sigma << ", mu = " << mu << ": " << line_name(f.line) << " = "
    << phi_text(f) << ", exponent " << fixed(f.exponent, 2) << " +- "
    << fixed(f.exponent_err, 2) << ", chi2/dof " << fixed(f.chi2_dof, 2) << "' font ',10'\n"
    << "set logscale xy\nset xlabel '" << xlabel << "'\nset ylabel '" << ylabel << "'\nset grid\nset key top right\n"
    << "f(x) = " << f.amplitude << " * x**(" << p << ")\n"
    << "plot '" << (dir / (name + ".dat")).string() << "' using 1:2:3 with yerrorbars pt 7 title 'points (mean, error)', "
    << "f(x) lw 2 title 'fit'\n";
  g.render();
}

// Fig. 1b, 1c and S3 (right) against phi itself, drawn from the points
// whether or not a fit stands (with the fit and phi_c overlaid when one does):
// mean t_jam (open triangles: the lower bound where no flow jammed), eta, and
// Delta L where the packing does not flow.
void plot_against_phi(const fs::path& dir, const std::vector<PointSummary>& pts, const PhaseLines& l,
                      double slip_tolerance, ExportReport& r) {
  for (Line line : kLines) {
    const LineInfo& q = info(line);
    const LineFit* fit = &l.fit(line);
    std::ostringstream rows, bounds;
    double t_lo = std::numeric_limits<double>::infinity(), t_hi = 0;  // phi_J1: the t_jam drawn
    for (const auto& p : pts) {
      if (p.sigma != l.sigma || p.mu != l.mu) continue;
      if (line == Line::J1 && p.t_jam) {
        rows << p.phi << ' ' << p.t_jam->value << ' ' << p.t_jam->error << '\n';
        t_lo = std::min(t_lo, p.t_jam->value);
        t_hi = std::max(t_hi, p.t_jam->value + p.t_jam->error);
      }
      if (line == Line::J1 && !p.t_jam && p.creep_runs > 0 && p.t_jam_lower_bound > 0) {
        bounds << p.phi << ' ' << p.t_jam_lower_bound << '\n';
        t_lo = std::min(t_lo, p.t_jam_lower_bound);
        t_hi = std::max(t_hi, p.t_jam_lower_bound);
      }
      if (line == Line::J2 && p.eta) rows << p.phi << ' ' << p.eta->value << ' ' << drawn_error(*p.eta) << '\n';
      if (line == Line::J3 && slip_point(p))
        rows << p.phi << ' ' << std::max(p.slip->value, 0.1 * slip_tolerance) << ' ' << drawn_error(*p.slip) << '\n';
    }
    if (rows.str().empty() && bounds.str().empty()) continue;
    const std::string name = std::string(q.quantity) + "_vs_phi_" + tag(l.sigma, l.mu);
    const fs::path data = dir / (name + ".dat"), lower = dir / (name + "_bound.dat");
    std::ofstream(data) << rows.str();
    std::ofstream(lower) << bounds.str();
    Gnuplot g(dir, name, r);
    auto& s = g.script();
    s << "set title '" << q.label << " against phi, sigma = " << l.sigma << ", mu = " << l.mu;
    if (fit->ok) s << ": " << line_name(line) << " = " << phi_text(*fit);
    s << "'\nset logscale y\nset xlabel 'phi'\nset ylabel '" << q.label << "'\nset grid\nset key top left box opaque\n";
    if (fit->ok) s << "set arrow from " << fit->phi_c << ", graph 0 to " << fit->phi_c << ", graph 1 nohead dt 2\n";
    // t_jam up to 100 x the longest measured: a divergence drawn to the top
    // of the plot says so, without squeezing the data into its foot.
    if (line == Line::J1 && t_hi > 0) s << "set yrange [" << 0.1 * t_lo << ":" << 100 * t_hi << "]\n";
    std::vector<std::string> items;
    if (line == Line::J3) {  // the criterion for "vanished", and whether phi_J3 is located
      items.push_back(num(slip_tolerance) + " with lines dt 3 lc rgb 'gray40' title 'Delta L = " + num(slip_tolerance) +
                      " D: vanished below'");
      s << "set yrange [" << 0.05 * slip_tolerance << ":*]\nset offsets graph 0.02, graph 0.02, 0, 0\n";
      if (!fit->ok)
        s << "set label 1 '" << line_name(line) << " not located (phase_diagram.json says why)' at graph 0.03, graph 0.06\n";
    }
    const std::string key = line == Line::J1 ? "points (mean, error)" : std::string("points (mean, error; ") + kOneRunNote + ")";
    if (!rows.str().empty()) items.push_back(plot_item(data, "using 1:2:3 with yerrorbars pt 7 title '" + key + "'"));
    if (!bounds.str().empty())
      items.push_back(plot_item(lower, "using 1:2 with points pt 8 ps 1.5 title 'no flow jammed yet: lower bound'"));
    if (fit->ok && fit->method != FitMethod::inflection) {
      const double p = q.vanishes ? fit->exponent : -fit->exponent;
      s << "f(x) = " << fit->amplitude << " * abs(x - " << fit->phi_c << ")**(" << p << ")\n";
      const bool above = q.above;
      s << "set samples 400\n";
      items.push_back(std::string("[") + (above ? num(fit->phi_c + 1e-4) : "") + ":" +
                      (above ? "" : num(fit->phi_c - 1e-4)) + "] f(x) lw 2 title 'fit'");
    }
    // And the t_jam that never diverges it was tested against, drawn over the
    // phi watched up to 100 x the largest t_jam or bound measured (it grows
    // without end below them).
    if (line == Line::J1 && fit->divergence && fit->divergence->ok && !fit->data.counts.empty()) {
      const JamRateDivergence& e = *fit->divergence;
      double lowest = fit->data.counts.front().phi, highest = lowest, largest = 0;
      for (const Count& c : fit->data.counts) {
        lowest = std::min(lowest, c.phi);
        highest = std::max(highest, c.phi);
        largest = std::max(largest, c.events > 0 ? c.exposure / c.events : c.exposure);
      }
      const double from = std::max(lowest, e.phi_ref - e.efold * std::log(100 * largest / e.t_jam_ref));
      s << "e(x) = " << e.t_jam_ref << " * exp(-(x - " << e.phi_ref << ") / " << e.efold << ")\n";
      items.push_back("[" + num(from) + ":" + num(highest) + "] e(x) lw 2 dt 2 lc rgb 'gray30' title 'exponential, no divergence (p = " +
                      fixed(e.p_no_divergence, 2) + ")'");
    }
    // And another work's alpha held (export --alpha-held), from its phi_J1 up.
    if (line == Line::J1 && fit->alpha_held && fit->alpha_held->ok && !fit->data.counts.empty()) {
      const PowerLaw& h = fit->alpha_held->law;
      s << "h(x) = " << h.amplitude << " * (x - " << h.phi_c << ")**(" << h.exponent << ")\n";
      char p[32];
      std::snprintf(p, sizeof p, "%.2g", p_chi2_one_dof(fit->alpha_held->excess));
      items.push_back("[" + num(h.phi_c + 1e-4) + ":] h(x) lw 2 dt 4 lc rgb 'dark-orange' title 'alpha held at " +
                      fixed(-h.exponent, 2) + ": phi_J1 " + fixed(h.phi_c, 4) + " (p = " + p + ")'");
    }
    s << "plot ";
    for (std::size_t k = 0; k < items.size(); ++k) s << items[k] << (k + 1 < items.size() ? ", " : "\n");
    g.render();
  }
}

// SI Fig. S3 (left): the top plate's displacement against the applied stress
// through each stress cycle (one seed per phi), the residual being Delta L;
// at the phi where the packing does not flow (a cycle through a flow travels
// without bound), or at every phi when there is none such.
void plot_cycles(const fs::path& dir, Catalog& catalog, const std::vector<PointSummary>& pts, double sigma, double mu,
                 ExportReport& r) {
  std::set<double> stuck;
  for (const auto& p : pts)
    if (p.sigma == sigma && p.mu == mu && slip_point(p)) stuck.insert(p.phi);
  std::vector<std::pair<double, json>> curves;
  for (const RunSeries& run : catalog.series_of("cycle", sigma, mu))
    if ((stuck.empty() || stuck.count(run.phi)) && (curves.empty() || curves.back().first != run.phi)) {
      json data = json::parse(run.data);
      if (data.contains("cycle_curve")) curves.push_back({run.phi, std::move(data["cycle_curve"])});
    }
  if (curves.empty()) return;
  if (curves.size() > 10) {
    std::vector<std::pair<double, json>> spread;
    for (std::size_t k = 0; k < 10; ++k) spread.push_back(curves[k * (curves.size() - 1) / 9]);
    curves = std::move(spread);
  }
  const std::string name = "cycles_" + tag(sigma, mu);
  std::ofstream d(dir / (name + ".dat"));
  for (const auto& [phi, c] : curves) {
    d << "# phi " << phi << "\n";
    for (const auto& p : c) d << p[0] << ' ' << p[1] << '\n';
    d << "\n\n";
  }
  d.close();
  Gnuplot g(dir, name, r);
  auto& s = g.script();
  s << "set title 'Stress cycles, sigma = " << sigma << ", mu = " << mu
    << " (SI Fig. S3): the residual displacement is Delta L'\nset xlabel 'applied stress (k_n/D)'\n"
    << "set ylabel 'plate displacement (D)'\nset grid\nset key top left box opaque\nplot ";
  for (std::size_t k = 0; k < curves.size(); ++k)
    s << "'" << (dir / (name + ".dat")).string() << "' index " << k << " using 1:2 with lines lw 1.5 title 'phi "
      << fixed(curves[k].first, 4) << "'" << (k + 1 < curves.size() ? ", " : "\n");
  g.render();
}

void plot_structure(const fs::path& dir, const std::vector<PointSummary>& pts, const PhaseLines& l, ExportReport& r) {
  const std::string name = "structure_" + tag(l.sigma, l.mu);
  // One file per state; columns phi Z Zerr P Perr G Gerr (G = 0 when
  // flowing, drawn only when some modulus was measured).
  bool any_g = false;
  for (const auto& p : pts) any_g = any_g || (p.sigma == l.sigma && p.mu == l.mu && p.G);
  std::string files[2];
  for (int jammed = 0; jammed < 2; ++jammed) {
    std::ostringstream rows;
    for (const auto& p : pts) {
      if (p.sigma != l.sigma || p.mu != l.mu) continue;
      const auto& z = jammed ? p.Z_jammed : p.Z_flowing;
      const auto& pr = jammed ? p.P_jammed : p.P_flowing;
      if (!z || !pr) continue;
      const double g = jammed ? (p.G ? p.G->value : NAN) : (any_g ? 0.0 : NAN),
                   ge = jammed && p.G ? drawn_error(*p.G) : 0.0;
      rows << p.phi << ' ' << z->value << ' ' << drawn_error(*z) << ' ' << pr->value << ' ' << drawn_error(*pr) << ' ' << g << ' '
           << ge << '\n';
    }
    if (rows.str().empty()) continue;
    const fs::path f = dir / (name + (jammed ? "_jammed.dat" : "_flowing.dat"));
    std::ofstream(f) << rows.str();
    files[jammed] = f.string();
  }
  if (files[0].empty() && files[1].empty()) return;
  Gnuplot g(dir, name, r);
  auto& s = g.script();
  s << "set multiplot layout " << (any_g ? 3 : 2) << ",1 title \"Mechanical properties, sigma = " << l.sigma
    << ", mu = " << l.mu << (any_g ? "" : " (G not measured: no modulus runs)")
    << "\\ncircles flowing, diamonds jammed (" << kOneRunNote
    << "); lines: phi_J1 dashed, phi_J2 dotted, phi_J3 solid"
    << (l.j3_cusp.ok ? "\\nphi_J3 from the cusp of P: dash-dot (blue), with the broken line it is read from" : "")
    << "\" font ',10'\n"
    << "set grid\nunset key\nset xlabel 'phi'\n"
    << "set lmargin at screen 0.1\nset rmargin at screen 0.97\n";  // equal panel widths: the marks align
  // The points' phi with a margin (no point on the frame), and the located
  // lines as vertical marks, as in the paper's Fig. 2.
  double lo = 1, hi = 0;
  for (const auto& p : pts)
    if (p.sigma == l.sigma && p.mu == l.mu) lo = std::min(lo, p.phi), hi = std::max(hi, p.phi);
  if (hi > lo) s << "set xrange [" << lo - 0.01 << ":" << hi + 0.01 << "]\n";
  s << "set offsets 0, 0, graph 0.1, graph 0.05\n";  // nor on the top or bottom frame
  int mark = 1;
  for (const auto& [f, dash] : std::vector<std::pair<const LineFit*, int>>{{&l.j1, 2}, {&l.j2, 3}, {&l.j3, 1}})
    if (f->ok)
      s << "set arrow " << mark++ << " from " << f->phi_c << ", graph 0 to " << f->phi_c << ", graph 1 nohead dt "
        << dash << " lw 1.5 lc rgb 'gray20'\n";
  // phi_J3 from the cusp of the jammed packings' pressure, and on P's
  // panel the broken line it was read from.
  const PressureCusp& c = l.j3_cusp;
  if (c.ok) {
    s << "set arrow " << mark++ << " from " << c.phi_c << ", graph 0 to " << c.phi_c << ", graph 1 nohead dt 4 lw 1.5 lc rgb '#3355aa'\n"
      << "cusp(x) = " << num(c.P_c) << " + (x < " << num(c.phi_c) << " ? " << num(c.slope_below) << " : " << num(c.slope_above)
      << ") * (x - " << num(c.phi_c) << ")\n";
  }
  for (const auto& [col, label] : std::vector<std::pair<int, std::string>>{{2, "Z"}, {4, "P (k_n/D)"}, {6, "G (k_n/D)"}}) {
    if (col == 6 && !any_g) break;
    s << "set ylabel '" << label << "'\nplot ";
    bool first = true;
    for (int k = 0; k < 2; ++k) {
      if (files[k].empty()) continue;
      s << (first ? "" : ", ") << "'" << files[k] << "' using 1:" << col << ":" << col + 1 << " with yerrorbars "
        << (k ? "pt 12 ps 1.5" : "pt 6 ps 1.3");
      first = false;
    }
    if (col == 4 && c.ok && !c.data.phi.empty())
      s << ", [" << num(c.data.phi.front()) << ":" << num(c.data.phi.back()) << "] cusp(x) lw 1.5 lc rgb '#3355aa'";
    s << "\n";
  }
  s << "unset multiplot\n";
  g.render();
}

void plot_lines_vs_mu(const fs::path& dir, const std::vector<PhaseLines>& lines, double sigma, ExportReport& r) {
  const std::string name = "lines_vs_mu_sigma" + num(sigma);
  const char* style[] = {"pt 5 lc rgb 'red' title 'phi_J1'", "pt 7 lc rgb 'black' title 'phi_J2'",
                         "pt 13 lc rgb 'blue' title 'phi_J3'"};
  std::vector<std::string> items;
  std::ostringstream beyond;  // the lines that are extrapolations, ringed
  for (int k = 0; k < 3; ++k) {
    std::ostringstream rows;
    for (const auto& l : lines) {
      if (l.sigma != sigma) continue;
      const LineFit& f = l.fit(kLines[k]);
      const auto [below, above] = error_bar(f);  // x, y, y_low, y_high
      if (f.ok) rows << l.mu << ' ' << f.phi_c << ' ' << f.phi_c - below << ' ' << f.phi_c + above << '\n';
      if (extrapolated(f)) beyond << l.mu << ' ' << f.phi_c << '\n';
    }
    if (rows.str().empty()) continue;
    const fs::path f = dir / (name + "_J" + std::to_string(k + 1) + ".dat");
    std::ofstream(f) << rows.str();
    items.push_back(plot_item(f, std::string("using 1:2:3:4 with yerrorlines ") + style[k]));
  }
  for (SecondEstimate e : kSecondEstimates) {
    std::ostringstream rows;
    for (const auto& l : lines)
      if (const auto i = second_estimate(l, e); l.sigma == sigma && i)
        rows << l.mu << ' ' << i->phi << ' ' << i->lo << ' ' << i->hi << '\n';
    if (!rows.str().empty()) items.push_back(second_estimate_item(dir, name, rows.str(), "yerrorbars", e));
  }
  if (!beyond.str().empty()) items.push_back(extrapolation_item(dir / (name + "_extrapolated.dat"), beyond.str()));
  Gnuplot g(dir, name, r);
  auto& s = g.script();
  s << "set title 'phi_J1, phi_J2, phi_J3 against mu, sigma = " << sigma << "'\nset xlabel 'mu'\nset ylabel 'phi'\n"
    << "set grid\nset key bottom left\nplot ";
  for (std::size_t k = 0; k < items.size(); ++k) s << items[k] << (k + 1 < items.size() ? ", " : "\n");
  g.render();
}

// Fig. S2 / S11: the time course of one run per regime at (sigma, mu).
// SI Fig. S11 from the runs chosen above (regime -> (phi, series)).
void plot_run_figure(const fs::path& dir, const std::map<std::string, std::pair<double, json>>& chosen, double sigma,
                     double mu, ExportReport& r) {
  // SI Fig. S11: one run that flowed and then jammed (or, lacking one, the
  // first that jammed): velocity, the four energies, Z, P, sliding fraction.
  const char* order[] = {"flow_then_jam", "slip_then_jam", "jam", "flow"};
  for (const char* regime : order) {
    auto it = chosen.find(regime);
    if (it == chosen.end()) continue;
    const std::string s11 = "run_" + tag(sigma, mu);
    const fs::path f = dir / (s11 + ".dat");
    std::ofstream rows(f);
    for (const auto& row : it->second.second["rows"]) {
      for (std::size_t c = 0; c < row.size(); ++c) rows << (c ? " " : "") << row[c];
      rows << '\n';
    }
    rows.close();
    // The ranges of the linear panels, for ticks that do not crowd, and the
    // moment the stress was taken off (the unloading test of a jammed run).
    const json& stored = it->second.second;
    const json& data = stored["rows"];
    // gnuplot's column of a named series column (1-based), and its index.
    auto at = [&](const char* column) { return series_column(stored, column); };
    auto col = [&](const char* column) { return std::to_string(at(column) + 1); };
    auto range = [&](std::size_t c) {
      double lo = 1e300, hi = -1e300;
      for (const auto& row : data)
        if (c < row.size() && row[c].is_number()) lo = std::min(lo, row[c].get<double>()), hi = std::max(hi, row[c].get<double>());
      return std::pair{lo, hi};
    };
    std::optional<double> unloaded;
    double peak = 0;
    for (const auto& row : data)
      if (row.size() > at("sigma")) {
        const double t = row[at("t")].get<double>(), applied = row[at("sigma")].get<double>();
        if (applied > peak) peak = applied;
        else if (peak > 0 && applied < 0.5 * peak && !unloaded) unloaded = t;
      }
    Gnuplot g(dir, s11, r, "900,1000");
    auto& s = g.script();
    const std::string q = "'" + f.string() + "'";
    auto ticks = [&](std::size_t c) { const auto [lo, hi] = range(c); return "set ytics " + std::to_string(nice_step(lo, hi)) + "\n"; };
    s << "set multiplot layout 4,1 title 'A " << regime << " run, phi = " << num(it->second.first) << ", sigma = "
      << sigma << ", mu = " << mu << " (SI Fig. S11, S12)'\n"
      << "set grid\nset key inside top right opaque box\nset xlabel 't (tau)'\n"
      << "set lmargin at screen 0.12\nset rmargin at screen 0.88\nset format y '%g'\n";  // equal panel widths
    if (unloaded)
      s << "set arrow 1 from " << *unloaded << ", graph 0 to " << *unloaded
        << ", graph 1 nohead dt 2 lw 1.5 lc rgb 'gray30'\nset label 1 'stress off (unloading test)' at " << *unloaded
        << ", graph 0.9 right offset -0.5,0 textcolor rgb 'gray30'\n";
    s << ticks(at("v")) << "set ylabel 'plate v (D/tau)'\nplot " << q << " using 1:" << col("v")
      << " with lines lw 1.5 title 'v'\n"
      << "set logscale y\nset ytics autofreq\nset format y '1e%T'\nset ylabel 'energy (M D^2/tau^2)'\nplot " << q
      << " using 1:" << col("K_t") << " with lines title 'K_t', '' using 1:" << col("K_r")
      << " with lines title 'K_r', '' using 1:" << col("U_n") << " with lines title 'U_n', '' using 1:" << col("U_t")
      << " with lines title 'U_t'\n"
      << "unset logscale y\nset format y '%g'\n" << ticks(at("Z")) << "set ylabel 'Z'\nset y2tics 0.25\nset y2range [0:1]\n"
      << "set y2label 'sliding fraction'\nplot " << q << " using 1:" << col("Z") << " with lines title 'Z', '' using 1:"
      << col("sliding") << " axes x1y2 with lines title 'sliding fraction (right)'\n"
      << "unset y2tics\nunset y2label\n" << ticks(at("P")) << "set ylabel 'P (k_n/D)'\nplot " << q << " using 1:"
      << col("P") << " with lines title 'P'\nunset multiplot\n";
    g.render();
    break;
  }
}

void plot_time_courses(const fs::path& dir, Catalog& catalog, double sigma, double mu, ExportReport& r) {
  // SI Fig. S2: one run per phi (its first seed), ordered runs included and
  // labelled so; at most 12 phi, evenly spread. For S11 below: the first
  // run of each regime that did not order.
  struct Course {
    double phi;
    std::string label;
    json series;
  };
  std::vector<Course> courses;
  std::map<std::string, std::pair<double, json>> chosen;  // regime -> (phi, series)
  for (const RunSeries& run : catalog.series_of("creep", sigma, mu)) {
    if (courses.empty() || courses.back().phi != run.phi)
      courses.push_back({run.phi, "phi " + num(run.phi) + ": " + run.regime + (run.ordered ? " (ordered)" : ""),
                         json::parse(run.data)});
    if (!run.ordered && !chosen.count(run.regime)) chosen[run.regime] = {run.phi, json::parse(run.data)};
  }
  if (courses.empty()) return;
  if (courses.size() > 12) {
    std::vector<Course> spread;
    for (std::size_t k = 0; k < 12; ++k) spread.push_back(courses[k * (courses.size() - 1) / 11]);
    courses = std::move(spread);
  }
  const std::string name = "time_courses_" + tag(sigma, mu);
  std::ofstream d(dir / (name + ".dat"));
  std::vector<std::string> titles;
  for (const Course& c : courses) {
    d << "# " << c.label << "\n";
    std::vector<std::size_t> cols;
    for (const char* column : {"t", "x", "v", "K_t", "K_r", "U_n", "U_t"}) cols.push_back(series_column(c.series, column));
    for (const auto& row : c.series["rows"]) {
      for (std::size_t k = 0; k < cols.size(); ++k) d << (k ? " " : "") << row[cols[k]];
      d << '\n';
    }
    d << "\n\n";
    titles.push_back(c.label);
  }
  d.close();
  {
    Gnuplot g(dir, name, r);
    auto& s = g.script();
    const std::string file = (dir / (name + ".dat")).string();
    // One key, beside the first panel, for all three; equal panel widths.
    s << "set multiplot layout 3,1 title 'Time courses, sigma = " << sigma << ", mu = " << mu
      << " (SI Fig. S2)'\nset grid\nset xlabel 't (tau)'\nset lmargin at screen 0.1\nset rmargin at screen 0.72\n"
      << "set key at screen 0.99, screen 0.93 right top font ',9' spacing 0.9 maxrows 14\n";
    bool first_panel = true;
    for (const auto& [col, label, logy] :
         std::vector<std::tuple<int, std::string, bool>>{{2, "plate x (D)", false}, {3, "plate v (D/tau)", false},
                                                        {4, "K_t (M D^2/tau^2)", true}}) {
      if (!first_panel) s << "unset key\n";
      first_panel = false;
      s << "set ylabel '" << label << "'\n"
        << (logy ? "set logscale y\nset format y '1e%T'\n" : "unset logscale y\nset format y '%g'\n") << "plot ";
      for (std::size_t k = 0; k < titles.size(); ++k)
        s << "'" << file << "' index " << k << " using 1:" << col << " with lines lw 1.5 title '" << titles[k] << "'"
          << (k + 1 < titles.size() ? ", " : "\n");
    }
    s << "unset multiplot\n";
    g.render();
  }
  plot_run_figure(dir, chosen, sigma, mu, r);
}


}  // namespace

ExportReport export_phase_diagram(Catalog& catalog, const std::string& out_dir, const ExportOptions& o) {
  ExportReport r;
  std::vector<RunRecord> runs = read_runs(catalog);
  if (o.watch_time) {
    WatchedRuns w = watched_for(runs, *o.watch_time);
    runs = std::move(w.runs);
    r.watched = w.counts;
  }
  if (runs.empty())
    throw std::runtime_error(catalog.path() + ": no finished runs yet: run the campaign (jamfarm run SPEC --db " +
                             catalog.path() + ") before exporting");
  fs::create_directories(out_dir);
  const fs::path dir(out_dir);
  r.points = summarize_points(runs, o.lines.aggregate);
  std::map<std::pair<double, double>, std::vector<RunRecord>> by;
  for (const auto& run : runs) by[{run.sigma, run.mu}].push_back(run);
  for (const auto& [k, v] : by) r.lines.push_back(fit_lines(v, o.lines));
  write_lines(dir, r.lines, o.watch_time, r);
  write_points_csv(dir / "points.csv", r.points);
  r.files.push_back((dir / "points.csv").string());
  for (const auto& l : r.lines)
    for (const LineFit* f : {&l.j1, &l.j2, &l.j3})
      if (!f->ok) r.missing.push_back(missing_line_advice(*f, l.sigma, l.mu));
  std::set<double> mus, sigmas;
  for (const auto& l : r.lines) {
    mus.insert(l.mu);
    sigmas.insert(l.sigma);
  }
  if (o.plots) {
    for (double mu : mus) plot_phase_diagram(dir, r.points, r.lines, mu, r);
    for (const auto& l : r.lines) {
      for (const LineFit* f : {&l.j1, &l.j2, &l.j3}) plot_fit(dir, *f, l.sigma, l.mu, r);
      plot_against_phi(dir, r.points, l, o.lines.slip_tolerance, r);
      plot_cycles(dir, catalog, r.points, l.sigma, l.mu, r);
      plot_structure(dir, r.points, l, r);
      plot_time_courses(dir, catalog, l.sigma, l.mu, r);
    }
    for (double sg : sigmas) {
      int with_lines = 0;
      for (const auto& l : r.lines)
        if (l.sigma == sg && (l.j1.ok || l.j2.ok || l.j3.ok)) ++with_lines;
      if (with_lines >= 2) plot_lines_vs_mu(dir, r.lines, sg, r);
      else
        r.missing.push_back("phi_J against mu at sigma " + num(sg) + ": lines located at " +
                            std::to_string(with_lines) + " mu (the plot needs 2 or more): add values to the mu axis");
    }
  }
  std::ofstream m(dir / "missing.txt");
  for (const auto& s : r.missing) m << s << "\n";
  r.files.push_back((dir / "missing.txt").string());
  return r;
}

}  // namespace jamfarm
