#include "scheduler/adaptive.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <sstream>
#include <tuple>

#include "aggregator/lines.hpp"
#include "aggregator/points.hpp"
#include "scheduler/tasks.hpp"

namespace jamfarm {

using nlohmann::json;

const char* to_string(RoundPlan::Stop s) {
  switch (s) {
    case RoundPlan::Stop::none: return "none";
    case RoundPlan::Stop::converged: return "converged";
    case RoundPlan::Stop::budget: return "budget";
    case RoundPlan::Stop::task_cap: return "task cap";
    case RoundPlan::Stop::round_cap: return "round cap";
    case RoundPlan::Stop::stalled: return "stalled";
  }
  return "?";
}

std::string LineStatus::estimate() const { return estimate_text(phi_c, error_below, error_above, 4); }

json RoundPlan::summary() const {
  json l = json::array();
  for (const auto& s : lines)
    l.push_back({{"sigma", s.sigma}, {"mu", s.mu}, {"line", line_name(s.line)}, {"ok", s.ok}, {"note", s.note},
                 {"phi_c", s.phi_c}, {"error", s.error}, {"error_below", s.error_below},
                 {"error_above", s.error_above}, {"precision", s.precision}, {"confirmed", s.confirmed},
                 {"met", s.met()}, {"out_of_reach", s.out_of_reach},
                 {"exponent", s.exponent}, {"exponent_err", s.exponent_err}, {"chi2_dof", s.chi2_dof}});
  return {{"round", round}, {"lines", l}, {"proposals", proposals.size()}, {"stop", to_string(stop)},
          {"stop_text", stop_text}};
}

std::vector<PlacedTask> placed_tasks(const std::vector<TaskRecord>& tasks) {
  std::vector<PlacedTask> out;
  for (const auto& t : tasks)
    out.push_back({t.phi, t.sigma, t.mu, t.protocol, t.seed, failed_unpackable(t), t.status == "done"});
  return out;
}

namespace {

std::string fmt(double x, int digits = 4) {
  std::ostringstream os;
  os.precision(digits);
  os << x;
  return os.str();
}

// Region order along phi: the lines lie between consecutive regions.
// The regions in order of phi; -1 for a point without creep runs.
int region_rank(Region r) { return r == Region::none ? -1 : static_cast<int>(r) - 1; }
bool jammed_region(Region r) { return r == Region::slip_and_jam || r == Region::jam; }

// One from each list in turn, until every list is used up.
std::vector<Proposal> round_robin(const std::vector<std::vector<Proposal>>& lists) {
  std::vector<Proposal> all;
  for (std::size_t k = 0;; ++k) {
    bool any = false;
    for (const auto& l : lists)
      if (k < l.size()) {
        all.push_back(l[k]);
        any = true;
      }
    if (!any) return all;
  }
}

// A rule's runs at several phi taken one phi at a time (in the order the
// phi first appear; at one phi, in their own order), so that a round cut
// short by its cap gives every phi the rule asked for some of its runs.
std::vector<Proposal> interleaved_by_phi(const std::vector<Proposal>& in) {
  std::vector<std::vector<Proposal>> by_phi;
  std::map<double, std::size_t> index;
  for (const auto& p : in) {
    auto [it, fresh] = index.try_emplace(p.phi, by_phi.size());
    if (fresh) by_phi.emplace_back();
    by_phi[it->second].push_back(p);
  }
  return round_robin(by_phi);
}

// Two lists merged so that, as far as each lasts, any first n hold
// round(share n) of `a` (the rest from `b`), each in its own order.
std::vector<Proposal> in_shares(const std::vector<Proposal>& a, const std::vector<Proposal>& b, double share) {
  std::vector<Proposal> all;
  std::size_t i = 0, j = 0;
  while (i < a.size() || j < b.size()) {
    const double due = std::floor(share * static_cast<double>(all.size() + 1) + 0.5);
    const bool from_a = j == b.size() || (i < a.size() && static_cast<double>(i) < due);
    all.push_back(from_a ? a[i++] : b[j++]);
  }
  return all;
}

bool has_protocol(const CampaignSpec& spec, Protocol p) {
  return std::find(spec.protocols.begin(), spec.protocols.end(), p) != spec.protocols.end();
}

// The proposals of one target (sigma, mu), gathered rule by rule in priority
// order; seeds are allocated after the ones already placed at each point.
class TargetPlanner {
 public:
  TargetPlanner(const CampaignSpec& spec, const AdaptiveTarget& target, const std::vector<RunRecord>& runs,
                const std::vector<PlacedTask>& placed, int bootstrap)
      : spec_(spec), a_(*spec.adaptive), t_(target), runs_(runs), phi_top_(a_.phi_max) {
    // A packing is shared by every sigma (and, unless friction is on while
    // it is prepared, every mu) of its phi and seed.
    const bool by_mu = spec.preparation.variant == PreparationSpec::Variant::friction;
    auto shares_packings = [&](const PlacedTask& p) { return !by_mu || p.mu == t_.mu; };
    // A packing that could not be prepared below a phi where others were is
    // its seed's, not the top of what packs (seen: lines-vs-sigma-8x8x8, one
    // seed at 0.6622, overlaps 0.0531 D > 0.05, among ~130 prepared at
    // 0.6622 - 0.6775: read as the top, it held every stress below 0.6622).
    double highest_prepared = 0;
    for (const auto& p : placed)
      if (p.done && shares_packings(p)) highest_prepared = std::max(highest_prepared, p.phi);
    for (const auto& p : placed) {
      if (p.unpackable && shares_packings(p) && p.phi >= highest_prepared)
        unpackable_ = std::min(unpackable_.value_or(p.phi), p.phi);
      if (p.sigma == t_.sigma && p.mu == t_.mu) {
        auto& seeds = seeds_[{p.phi, p.protocol}];
        seeds.insert(p.seed);
        phis_.insert(p.phi);
      }
    }
    if (unpackable_) phi_top_ = std::min(phi_top_, on_phi_grid(*unpackable_ - AdaptiveSpec::kPhiGrid));
    points_ = summarize_points(runs_);
    LineOptions lo;
    lo.bootstrap = bootstrap;
    lo.slip_tolerance = spec.protocol_specs.creep.slip_tolerance;
    lines_ = fit_lines(runs_, lo);
  }

  std::vector<LineStatus> status() const {
    std::vector<LineStatus> out;
    for (Line l : kLines) {
      if (!t_.wants(l)) continue;
      const LineFit& f = lines_.fit(l);
      LineStatus s;
      s.sigma = t_.sigma;
      s.mu = t_.mu;
      s.line = l;
      s.ok = f.ok;
      s.note = f.ok ? "" : f.reason;
      s.phi_c = f.phi_c;
      s.error = f.phi_c_err;
      std::tie(s.error_below, s.error_above) = error_bar(f);
      s.precision = t_.precision_of(l);
      s.exponent = f.exponent;
      s.exponent_err = f.exponent_err;
      s.chi2_dof = f.chi2_dof;
      if (l == Line::J2) s.flowing_fraction = to_text(lines_.j2_flowing);
      if (l == Line::J3) s.pressure_cusp = to_text(lines_.j3_cusp);
      if (l == Line::J1 && f.divergence && f.divergence->ok) s.divergence = to_text(*f.divergence);
      if (l == Line::J1 && wants_unmet(l)) s.out_of_reach = j1_watch_out_of_reach();
      if (const auto end = unconfirmed_bracket_end(l)) {
        s.confirmed = false;
        const BracketEndRuns e = bracket_end_runs(l);
        s.note = "held at the bracket's end " + fmt(*end) + ", where " + std::to_string(runs_at_bracket_end(l, *end)) +
                 " " + e.called + " (fewer than seeds.min " + std::to_string(a_.seeds_min) + ") " + e.saw;
        // add() places nothing at or above the top of what packs: this end
        // stays as it is (seen: lines-vs-mu-8x8x8-intermediate at mu
        // 0.05, whose end 0.658 is where one seed's grains did not fit).
        if (unpackable_ && *end > phi_top_)
          s.note += "; no more can be placed there: a packing at " + fmt(*unpackable_) + " could not be prepared";
      }
      out.push_back(s);
    }
    return out;
  }

  // The lowest phi whose packing could not be prepared, with none prepared above it, if any.
  std::optional<double> unpackable() const { return unpackable_; }

  // Every rule group (region boundaries, then each unmet line), their
  // proposals interleaved one by one, so that a round cut short by its cap
  // still serves every line; before them all, the runs that confirm a
  // phi_J2 or phi_J3 held at its bracket (a line that may stand on too few runs).
  std::vector<Proposal> plan() {
    // A rule's proposals (each rule appends to out_).
    auto proposals_of = [&](auto rule) {
      out_.clear();
      rule();
      return std::move(out_);
    };
    std::vector<Proposal> first = proposals_of([&] {
      for (Line l : {Line::J2, Line::J3})
        if (wants_unmet(l)) confirm_bracket_end(l);
    });
    std::vector<std::vector<Proposal>> groups;
    auto group = [&](auto rule) { groups.push_back(proposals_of(rule)); };
    group([&] { complete_points(); });
    group([&] { bracket_regions(); });
    if (wants_unmet(Line::J2)) group([&] { plan_j2(); });
    // phi_J1's points each need their jams: interleaved, so that the first
    // ones do not take every round (seen in the paper campaign, rounds 10-13).
    if (wants_unmet(Line::J1)) group([&] {
      const auto watch_end = out_.begin() + static_cast<std::ptrdiff_t>(plan_j1());
      const std::vector<Proposal> watch(out_.begin(), watch_end), rest(watch_end, out_.end());
      out_ = in_shares(watch, interleaved_by_phi(rest), j1_watch_share());
    });
    // (a phi_J3 met but for its bracket's end has its runs from confirm_bracket_end)
    if (wants_unmet(Line::J3) && !met_but_for_its_bracket_end(Line::J3)) group([&] {
      plan_j3();
      plan_j3_cusp();
    });
    group([&] { plan_modulus(); });
    const std::vector<Proposal> rest = round_robin(groups);
    first.insert(first.end(), rest.begin(), rest.end());
    return first;
  }

 private:
  bool wants_unmet(Line l) const {
    if (!t_.wants(l)) return false;
    const LineFit& f = lines_.fit(l);
    return !(f.ok && f.phi_c_err <= t_.precision_of(l)) || unconfirmed_bracket_end(l);
  }
  // The finished runs' summary at phi, if any ran there.
  const PointSummary* point_at(double phi) const {
    for (const auto& p : points_)
      if (p.phi == phi) return &p;
    return nullptr;
  }
  int creep_runs_at(double phi) const {
    const PointSummary* p = point_at(phi);
    return p ? p->creep_runs : 0;
  }
  // The runs that hold phi_J2 (phi_J3) at its bracket's end: their
  // protocol, what they are called, what they saw there.
  struct BracketEndRuns {
    const char *protocol, *called, *saw;
  };
  static BracketEndRuns bracket_end_runs(Line l) {
    return l == Line::J2 ? BracketEndRuns{"creep", "creep runs", "saw no steady flow"}
                         : BracketEndRuns{"cycle", "stress cycles", "saw Delta L vanish"};
  }
  // How many of them there are: phi_J2's creep runs
  // (none flowed steadily), phi_J3's stress cycles that measured Delta L
  // (came to rest jammed: it vanished; a cycle still moving, or at rest
  // unjammed, measured nothing).
  int runs_at_bracket_end(Line l, double phi) const {
    const PointSummary* p = point_at(phi);
    if (!p) return 0;
    return l == Line::J2 ? p->creep_runs : p->slip ? p->slip->n : 0;
  }
  // phi_J2 or phi_J3 held at its bracket: the bracket's upper end, when
  // fewer than seeds.min runs there saw the line's definition hold (in a
  // finite box the fraction of packings that flow falls gradually: two runs
  // without a flow are weak evidence; seen: lines-vs-mu-8x8x8 at mu 0.1,
  // whose flows at 0.6425 and 0.6443 appeared in 1 of 4 and 1 of 2 runs, and
  // whose bracket ended at 0.646 on 2 runs. Delta L scatters as much between
  // seeds: lines-vs-sigma-8x8x8 at 2e-3 held phi_J3 at 0.6775 on one cycle
  // of 0.0082 D, where the friction campaign's two at 0.6774 gave 0.026 D).
  std::optional<double> unconfirmed_bracket_end(Line l) const {
    const LineFit& f = lines_.fit(l);
    if (l == Line::J1 || !f.ok || f.method != FitMethod::power_law_at_bracket || !f.bound) return std::nullopt;
    if (runs_at_bracket_end(l, *f.bound) >= a_.seeds_min) return std::nullopt;
    return f.bound;
  }
  // The line's error is within its target and only its bracket's end waits
  // for its runs.
  bool met_but_for_its_bracket_end(Line l) const {
    return unconfirmed_bracket_end(l) && lines_.fit(l).phi_c_err <= t_.precision_of(l);
  }
  bool has_protocol(Protocol p) const { return jamfarm::has_protocol(spec_, p); }
  double creep_t_max() const { return spec_.protocol_specs.creep.stop.t_max; }

  // Seeds placed (or proposed) at a point for a protocol.
  int count(double phi, const std::string& protocol) const {
    auto it = seeds_.find({phi, protocol});
    return it == seeds_.end() ? 0 : static_cast<int>(it->second.size());
  }

  // Adds up to n runs at phi (snapped to the grid, within the range); none
  // at or above a phi whose packing could not be prepared.
  void add(double phi, const std::string& protocol, int n, const std::string& reason,
           std::optional<double> t_max = std::nullopt) {
    phi = std::clamp(on_phi_grid(phi), a_.phi_min, a_.phi_max);
    if (phi > phi_top_) return;
    auto& seeds = seeds_[{phi, protocol}];
    n = std::min(n, a_.seeds_max - static_cast<int>(seeds.size()));
    if (t_max && *t_max <= creep_t_max()) t_max.reset();
    for (int k = 0; k < n; ++k) {
      long seed = 1;
      while (seeds.count(seed)) ++seed;
      seeds.insert(seed);
      out_.push_back({phi, t_.sigma, t_.mu, protocol, seed, t_max, reason});
    }
    phis_.insert(phi);
  }
  // A new phi between a and b (their midpoint) when they are further apart
  // than `resolution` and the midpoint is not already placed.
  bool new_phi_between(double a, double b, double resolution, double& mid) const {
    if (!(b - a > resolution + 1e-9) || b - a < 2 * AdaptiveSpec::kPhiGrid) return false;
    mid = on_phi_grid(0.5 * (a + b));
    return !phis_.count(mid);
  }
  // The creep (and cycle, where slip is measured) runs of a new phi.
  // A new point: creep runs (its region) and, when asked, stress cycles. For
  // phi_J3 the cycles come first: they measure Delta L, and a round's cap
  // keeps its first proposals.
  void add_point(double phi, const std::string& reason, bool with_cycle, std::optional<double> t_max = std::nullopt) {
    const bool cycles = with_cycle && has_protocol(Protocol::cycle);
    const bool for_j3 = reason.rfind("J3", 0) == 0;
    if (cycles && for_j3) add(phi, "cycle", a_.seeds_min, reason);
    if (has_protocol(Protocol::creep)) add(phi, "creep", a_.seeds_min, reason, t_max);
    if (cycles && !for_j3) add(phi, "cycle", a_.seeds_min, reason);
  }
  // The finest phi step worth placing for a line of this precision.
  static double finest_step(double precision) { return std::max(2 * AdaptiveSpec::kPhiGrid, 0.25 * precision); }
  // Fills [lo, hi] towards `needed` distinct phi: midpoints of the widest
  // gaps between the phi placed there (and the ends). A fit needs its points
  // more than it needs them a precision apart: gaps down to a quarter of the
  // precision are split.
  void fill(double lo, double hi, int needed, double precision, const std::string& reason, bool with_cycle,
            std::optional<double> t_max = std::nullopt) {
    const double resolution = finest_step(precision);
    for (int k = 0; k < needed; ++k) {
      std::vector<double> at{lo, hi};
      for (double p : phis_)
        if (p > lo && p < hi) at.push_back(p);
      std::sort(at.begin(), at.end());
      double best = 0, mid = 0;
      for (std::size_t i = 1; i < at.size(); ++i) {
        double m = 0;
        if (at[i] - at[i - 1] > best && new_phi_between(at[i - 1], at[i], resolution, m)) {
          best = at[i] - at[i - 1];
          mid = m;
        }
      }
      if (best == 0) return;
      add_point(mid, reason, with_cycle, t_max);
    }
  }
  // The longest creep run at a point so far (its censoring time), tau.
  double run_length(double phi) const {
    double t = creep_t_max();
    for (const auto& r : runs_)
      if (r.protocol == "creep" && r.phi == phi && r.censored) t = std::max(t, r.t_end);
    return t;
  }
  double longer(double phi) const { return std::min(2 * run_length(phi), a_.t_max_limit); }

  // Every rule gives a new point seeds.min runs of a protocol, but a round
  // cut by its cap can keep fewer (seen: in lines-vs-mu-8x8x8, 32 (phi,
  // protocol) with 1 - 3 runs once rounds 0 - 7 were placed, phi_J2's
  // bracket ends among them): the next rounds bring them to seeds.min,
  // lowest phi first, creep runs as long as the point's longest (a rule may
  // have asked for longer ones).
  void complete_points() {
    std::vector<std::pair<double, std::string>> short_points;
    for (const auto& [key, seeds] : seeds_)
      if (static_cast<int>(seeds.size()) < a_.seeds_min) short_points.push_back(key);
    for (const auto& [phi, protocol] : short_points)
      add(phi, protocol, a_.seeds_min - count(phi, protocol),
          "seeds.min runs at a point a round's cap left with " + std::to_string(count(phi, protocol)),
          protocol == "creep" ? std::optional<double>(run_length(phi)) : std::nullopt);
  }

  // Region boundaries: bisect consecutive points of different regions while
  // they are further apart than the precision of a wanted line between them.
  void bracket_regions() {
    std::vector<const PointSummary*> with_region;
    for (const auto& p : points_)
      if (region_rank(p.region) >= 0) with_region.push_back(&p);
    for (std::size_t k = 1; k < with_region.size(); ++k) {
      const PointSummary& a = *with_region[k - 1];
      const PointSummary& b = *with_region[k];
      const int ra = region_rank(a.region), rb = region_rank(b.region);
      if (ra == rb) continue;
      // The lines between regions ra and rb: J(min+1) .. J(max).
      double resolution = 1;
      bool slip_line = false;
      for (int r = std::min(ra, rb) + 1; r <= std::max(ra, rb); ++r) {
        const Line l = static_cast<Line>(r - 1);
        if (!wants_unmet(l)) continue;
        resolution = std::min(resolution, t_.precision_of(l));
        slip_line = slip_line || l == Line::J3;
      }
      double mid = 0;
      if (resolution < 1 && new_phi_between(a.phi, b.phi, resolution, mid))
        add_point(mid, std::string("bracket ") + to_string(a.region) + " | " + to_string(b.region) + " (phi " + fmt(a.phi) + " - " + fmt(b.phi) + ")",
                  slip_line && std::max(ra, rb) >= 2);
    }
  }

  // phi_J2 (phi_J3) held at a bracket whose end has fewer than seeds.min
  // creep runs (stress cycles): that many finished there (a failed one is
  // replaced). Ahead of every other rule (plan): complete_points, lowest phi
  // first, would otherwise add them behind the thin points deep in the Flow
  // region, and a round's cap cut them (seen: lines-vs-sigma-8x8x8, round 6,
  // all three bracket ends of 2 runs left out).
  void confirm_bracket_end(Line l) {
    const auto end = unconfirmed_bracket_end(l);
    if (!end) return;
    const int held_on = runs_at_bracket_end(l, *end);
    add(*end, bracket_end_runs(l).protocol, a_.seeds_min - held_on,
        std::string(to_string(l)) + ": seeds.min runs at the bracket's end (held there on " + std::to_string(held_on) +
            ")");
  }

  // phi_J2: eta = B (phi_J2 - phi)^-gamma needs flows, the closer to the
  // divergence the more they pin it.
  void plan_j2() {
    std::vector<double> flowing;
    double lowest_stuck = phi_top_;  // the lowest phi above every flow where nothing flowed steadily
    for (const auto& p : points_)
      if (p.eta) flowing.push_back(p.phi);
    const double top_flow = flowing.empty() ? a_.phi_min : flowing.back();
    for (const auto& p : points_)
      if (p.creep_runs > 0 && !p.eta && p.phi > top_flow) lowest_stuck = std::min(lowest_stuck, p.phi);
    const LineFit& f = lines_.j2;
    const double prec = t_.precision_of(Line::J2);
    // (the bracket's end has its runs from confirm_bracket_end)
    if (met_but_for_its_bracket_end(Line::J2)) return;
    if (flowing.size() < kPowerLawMinPoints) {
      fill(a_.phi_min, lowest_stuck, kPowerLawMinPoints - static_cast<int>(flowing.size()), prec,
           "J2: eta needs " + std::to_string(kPowerLawMinPoints) + " flowing phi, has " + std::to_string(flowing.size()),
           false);
      return;
    }
    // The top of the range (or of what packs) flows: phi_J2 lies above it,
    // where no run can go; more seeds there would only refine an
    // extrapolation. Nothing is proposed: the line stays unmet, for the user
    // to raise adaptive.phi.to (when it is the range that ends there).
    if (top_flow >= phi_top_ - 0.5 * AdaptiveSpec::kPhiGrid) return;
    double mid = 0;
    const double edge = f.ok ? std::min(f.phi_c, lowest_stuck) : lowest_stuck;
    if (new_phi_between(top_flow, edge, prec, mid))
      add_point(mid, f.ok ? "J2: flows closer to the divergence (phi_J2 " + fmt(f.phi_c) + " +- " + fmt(f.phi_c_err) + ")"
                          : "J2: the fit " + f.reason + ": flows closer to where they stop",
                false);
    // More seeds at the two highest flowing phi: the steepest part of eta.
    for (std::size_t k = flowing.size() >= 2 ? flowing.size() - 2 : 0; k < flowing.size(); ++k)
      add(flowing[k], "creep", a_.seeds_min,
          "J2: more seeds where eta is steepest" +
              (f.ok ? " (error " + fmt(f.phi_c_err) + " > " + fmt(prec) + ")" : std::string(" (") + f.reason + ")"));
  }

  // phi_J1's points: Flow & Jam, with a mean jamming time.
  static bool is_j1_point(const PointSummary& p) { return p.region == Region::flow_and_jam && p.t_jam.has_value(); }
  // The highest phi below phi_J1's points whose flows have not jammed (a
  // Flow point, or one where only packings that never flowed jammed).
  double highest_unjammed_flow() const {
    double lowest_fj = a_.phi_max, top_flow = a_.phi_min;
    for (const auto& p : points_)
      if (is_j1_point(p)) lowest_fj = std::min(lowest_fj, p.phi);
    for (const auto& p : points_)
      if (p.flow > 0 && !p.t_jam && p.phi < lowest_fj) top_flow = std::max(top_flow, p.phi);
    return top_flow;
  }

  // phi_J1: t_jam = A (phi - phi_J1)^-alpha over the Flow & Jam points; the
  // mean jamming time of a point is known to 1 / sqrt(jams). Returns how
  // many of its proposals lead (the rest are taken one phi at a time).
  std::size_t plan_j1() {
    std::vector<const PointSummary*> fj;
    for (const auto& p : points_)
      if (is_j1_point(p)) fj.push_back(&p);
    const double lowest_fj = fj.empty() ? a_.phi_max : fj.front()->phi;
    const double top_flow = highest_unjammed_flow();
    double above = phi_top_;
    for (const auto& p : points_)
      if (jammed_region(p.region) && p.phi > top_flow) above = std::min(above, p.phi);
    const double prec = t_.precision_of(Line::J1);
    const LineFit& f = lines_.j1;
    if (fj.size() < kPowerLawMinPoints) {
      const std::string why = "J1: t_jam needs " + std::to_string(kPowerLawMinPoints) + " Flow & Jam phi, has " +
                              std::to_string(fj.size());
      fill(top_flow, above, kPowerLawMinPoints - static_cast<int>(fj.size()), prec, why, false, longer(top_flow));
      // Jams at the highest flow may take longer than its runs: watch it longer.
      if (phis_.count(top_flow))
        add(top_flow, "creep", a_.seeds_min, why + ": longer runs at the highest flow", longer(top_flow));
      // And the points there need jams enough for a fit (4 each, a 50% error).
      for (const PointSummary* p : fj)
        if (p->flow_then_jam < 4)
          add(p->phi, "creep", a_.seeds_min, why + ": jams at phi " + fmt(p->phi), longer(p->phi));
      return 0;
    }
    // Closer to the divergence from above: between the highest flow and the
    // lowest Flow & Jam phi, with longer runs (t_jam grows there). When the
    // fit sees no divergence among the points, it lies below them: look
    // there more finely, and watch the highest unjammed flows longer.
    // An error still above the target after the points' jams has the same
    // cause where it comes from the profile of the counts (a steeper law
    // further below fits about as well: aggregator/lines.cpp): only runs
    // nearer the divergence, and long, tell the two apart.
    double mid = 0;
    const bool below_unresolved = !f.ok || f.phi_c_err > prec;
    const double step = below_unresolved ? finest_step(prec) : prec;
    const std::size_t lead = below_unresolved ? watch_the_highest_flow() : 0;
    if (new_phi_between(top_flow, lowest_fj, step, mid))
      add_point(mid, "J1: Flow & Jam closer to the divergence", false, longer(lowest_fj));
    if (below_unresolved && lead == 0 && phis_.count(top_flow))
      add(top_flow, "creep", a_.seeds_min,
          "J1: " + (f.ok ? "error " + fmt(f.phi_c_err) + " above the target" : f.reason) +
              ": longer runs at the highest unjammed flow",
          longer(top_flow));
    // Enough jams at each point for the target: the error falls as 1/sqrt(jams)
    // (and a fit that fails needs at least a 50% error, 4 jams, everywhere).
    const double factor = f.ok ? std::pow(f.phi_c_err / prec, 2) : 2.0;
    for (const PointSummary* p : fj) {
      const int jams = p->flow_then_jam;  // t_jam's events: flows that jammed
      int wanted = static_cast<int>(std::ceil(jams * std::max(factor, 1.25)));
      if (!f.ok) wanted = std::max(wanted, 4);
      // flow jams per new run (a run that slips and jams adds none)
      const int valid = p->creep_runs - p->runaway;
      const double rate = std::max(valid > 0 ? static_cast<double>(jams) / valid : 0.0, 0.1);
      const int runs = static_cast<int>(std::ceil((wanted - jams) / rate));
      const bool censored_mostly = p->flow_jam_fraction() < 1.0 / 3.0;
      add(p->phi, "creep", std::min(runs, 2 * a_.seeds_min),
          "J1: t_jam at phi " + fmt(p->phi) + " from " + std::to_string(jams) + " jams toward " +
              std::to_string(wanted) + (censored_mostly ? ", longer runs" : ""),
          censored_mostly ? std::optional<double>(longer(p->phi)) : std::nullopt);
    }
    return lead;
  }

  // phi_J1's error below it, above the target, is the steeper laws further
  // below that fit the counts almost as well (its profile,
  // aggregator/lines.cpp), and more jams at the Flow & Jam points do not
  // tell them from the fit: a long flow without a jam at the highest
  // unjammed phi does. (Seen: the paper box at round 24, fit 0.6360 with
  // alpha 3.15, the law held at 0.6303 (alpha 8.85) 0.83 above the least;
  // 16000 tau more at 0.6368 without a jam put it 2.10 above, the same at
  // 0.6375 or 0.6381 with jams at their rates so far 0.40 and 0.80.) The
  // watch that would rule out the law at phi_J1 - 2 x target (the profile's
  // best law there) at 95% if no flow jams: its deviance 4 above the least,
  // each tau of flow adding 2 / t_jam (less as the law's exponent is
  // refitted: the rule is re-read every round). None when the rule does not
  // apply, or the watch is done.
  // Where phi_J1 is not located (not merely unstable: its fit found no
  // law) and its counts show no divergence (an exponential t_jam fits them
  // as well: jam_rate_divergence.hpp), the same watch is the one that tells
  // the two apart: the exponential's t_jam at the highest unjammed flow,
  // and flow enough there without a jam to put it 4 above the power law's
  // least (seen: the stress campaign at 2e-3, 20 jams at 11 phi whose fit
  // did not settle, the exponential's t_jam 7700 tau at its highest
  // unjammed flow, 0.632).
  struct Watch {
    double phi = 0;    // the highest unjammed flow
    double tau = 0;    // of flow without a jam wanted there
    double each = 0;   // tau: the length of each run
    double t_jam = 0;  // the ruled-out law's at phi
    std::string ruled_out;  // "phi_J1 0.6129 (alpha 3.66)", "an exponential t_jam (no divergence; e-fold per 0.0021 in phi)"
    int runs() const { return static_cast<int>(std::min(std::ceil(tau / each), 1e9)); }
  };
  std::optional<Watch> j1_watch() const {
    const LineFit& f = lines_.j1;
    const double prec = t_.precision_of(Line::J1), top_flow = highest_unjammed_flow();
    if (!phis_.count(top_flow)) return std::nullopt;
    // (An unstable phi_J1 has its law; what it lacks is jams at its points.)
    if (!f.ok) return f.unstable ? std::nullopt : j1_watch_against_exponential(top_flow);
    if (!f.error_below_above || !(f.error_below_above->first > prec)) return std::nullopt;
    const ProfiledLaw steep = j1_profiled_law(f, points_, f.phi_c - 2 * prec);
    if (!steep.ok || steep.excess >= 4 || !(top_flow > steep.law.phi_c)) return std::nullopt;
    const double t_jam = evaluate(steep.law, top_flow);
    if (!std::isfinite(t_jam)) return std::nullopt;
    return Watch{top_flow, 0.5 * (4 - steep.excess) * t_jam, longer(top_flow), t_jam,
                 "phi_J1 " + fmt(steep.law.phi_c) + " (alpha " + fmt(-steep.law.exponent, 3) + ")"};
  }
  std::optional<Watch> j1_watch_against_exponential(double top_flow) const {
    const auto& d = lines_.j1.divergence;
    if (!d || !d->ok) return std::nullopt;
    const double excess = std::max(0.0, d->deviance_lost);  // the exponential's above the power law's least
    if (excess >= 4) return std::nullopt;  // rejected already: the fit's own rules decide
    const double t_jam = d->exponential_t_jam(top_flow);
    if (!std::isfinite(t_jam)) return std::nullopt;
    return Watch{top_flow, 0.5 * (4 - excess) * t_jam, longer(top_flow), t_jam,
                 "an exponential t_jam (no divergence; e-fold per " + fmt(d->efold, 2) + " in phi)"};
  }
  // The watch's runs, within seeds.min - seeds.max at its phi; they take
  // j1_watch_share of phi_J1's runs in a round. Returns how many were
  // proposed (0: no watch).
  std::size_t watch_the_highest_flow() {
    const auto w = j1_watch();
    if (!w) return 0;
    const int runs = std::clamp(w->runs(), a_.seeds_min, a_.seeds_max);
    const std::size_t before = out_.size();
    const LineFit& f = lines_.j1;
    add(w->phi, "creep", runs,
        "J1: " + (f.ok ? "error " + fmt(f.error_below_above->first) + " below it" : "not located, no divergence seen") +
            ": at the highest unjammed flow, " + fmt(w->tau, 2) + " tau of flow without a jam rule out " +
            w->ruled_out + " at 95% (its t_jam there " + fmt(w->t_jam, 2) + ")",
        w->each);
    return out_.size() - before;
  }
  // The watch, when seeds.max leaves too few runs at its phi for it (a
  // target the spec's limits do not reach; the rule still places what they
  // allow, each run narrowing the lower side): what it needs, for the user.
  std::string j1_watch_out_of_reach() const {
    const auto w = j1_watch();
    if (!w) return "";
    const int placed = count(w->phi, "creep"), room = a_.seeds_max - placed, finished = creep_runs_at(w->phi);
    const int wanted = w->runs() - std::max(0, placed - finished);  // beyond those placed, unfinished
    if (wanted <= room) return "";
    return "its watch at " + fmt(w->phi) + " needs " + fmt(w->tau, 2) + " tau of flow without a jam (" +
           std::to_string(w->runs()) + " runs of " + fmt(w->each) + " tau) to rule out " + w->ruled_out +
           " at 95%, and seeds.max " + std::to_string(a_.seeds_max) + " leaves " + std::to_string(std::max(room, 0)) +
           " runs there";
  }
  // The watch's share of phi_J1's runs in a round: each side's excess over
  // the target, the lower side's part of both (all of them when the side
  // above is met: more jams at the points, there for the line's upper side,
  // would barely narrow the lower).
  double j1_watch_share() const {
    const LineFit& f = lines_.j1;
    if (!f.error_below_above) return 1.0;
    const double prec = t_.precision_of(Line::J1);
    const double below = std::max(0.0, f.error_below_above->first - prec);
    const double above = std::max(0.0, f.error_below_above->second - prec);
    return below + above > 0 ? below / (below + above) : 1.0;
  }

  // phi_J3: Delta L of the stress cycles where the packing does not flow,
  // bracketed where it vanishes, or its inflection when it never does.
  void plan_j3() {
    const double tol = spec_.protocol_specs.creep.slip_tolerance, prec = t_.precision_of(Line::J3);
    std::vector<double> slipping, vanished, stuck_without_cycle;
    double top_cycle = 0;
    const DeltaLVanishing has_vanished(points_, tol);
    for (const auto& p : points_) {
      if (slip_point(p)) {
        (has_vanished(p) ? vanished : slipping).push_back(p.phi);
        top_cycle = std::max(top_cycle, p.phi);
      } else if (p.cycle_runs == 0 && jammed_region(p.region)) {
        // (cycle_runs, not slip: a point whose cycles never came to rest has
        // no Delta L, and cycling it again would not give one)
        stuck_without_cycle.push_back(p.phi);
      }
    }
    for (std::size_t k = 0; k < stuck_without_cycle.size() && k < 4; ++k)
      add(stuck_without_cycle[k], "cycle", a_.seeds_min, "J3: cycles where the packing does not flow");
    const LineFit& f = lines_.j3;
    double mid = 0;
    if (vanished.empty()) {
      // Delta L has not vanished: look higher (the inflection needs the crossover too).
      if (top_cycle > 0 && new_phi_between(top_cycle, phi_top_, prec, mid))
        add_point(mid, "J3: Delta L has not vanished up to phi " + fmt(top_cycle), true);
      else if (top_cycle > 0 && top_cycle < phi_top_ && !phis_.count(phi_top_))
        add_point(phi_top_, unpackable_ ? "J3: Delta L at the highest phi that packs" : "J3: Delta L at the top of the range", true);
    } else {
      // Bracket: the highest slipping phi below the lowest vanished one
      // above a slipping phi (one cycle at rest with no slip below every
      // slipping phi is the seeds' scatter, not the line: seen in the demo).
      double v = 0, s = 0;
      for (double x : vanished)
        if (!slipping.empty() && x > slipping.front() && (v == 0 || x < v)) v = x;
      for (double x : slipping)
        if (x < v) s = std::max(s, x);
      if (s > 0 && new_phi_between(s, v, prec, mid)) add_point(mid, "J3: bracket where Delta L vanishes", true);
    }
    // Where Delta L has not vanished, phi_J3 is the inflection, which needs more points.
    const std::size_t needed = vanished.empty() ? kInflectionMinPoints : kPowerLawMinPoints;
    if (slipping.size() < needed && !slipping.empty() && !(f.ok && f.method == FitMethod::inflection)) {
      // Below the slipping phi, down to the lowest phi that does not flow.
      double from = slipping.front();
      for (const auto& p : points_)
        if (jammed_region(p.region) && p.phi < from) from = p.phi;
      fill(from, slipping.back(), static_cast<int>(needed - slipping.size()), prec,
           "J3: Delta L needs " + std::to_string(needed) + " slipping phi, has " + std::to_string(slipping.size()), true);
    }
    // A fit with too large an error, or one unstable over the seeds (the
    // bootstrap's replicas do not converge), wants the same.
    if ((f.ok && f.phi_c_err > prec) || f.unstable) {
      const std::string why = f.ok ? "J3: error " + fmt(f.phi_c_err) + " > " + fmt(prec) : "J3: " + f.reason;
      if (f.ok && f.method == FitMethod::power_law_at_bracket && f.bound && !slipping.empty() &&
          *f.bound - slipping.back() <= prec + 1e-9) {
        more_cycles_at_the_bracket(slipping.back(), *f.bound, vanished, why);
        return;
      }
      // The error is the scatter of Delta L between seeds and the spacing
      // of the points: more cycles at every slipping phi, the highest first,
      // and phi between them where they are more than a quarter precision apart.
      for (auto it = slipping.rbegin(); it != slipping.rend(); ++it) add(*it, "cycle", a_.seeds_min, why + ": more cycles");
      if (slipping.size() >= 2)
        fill(slipping.front(), slipping.back(), 2, prec, why + ": phi between the slipping ones", true);
    }
  }

  // phi_J3 held at its bracket (the highest slipping phi, the lowest
  // vanished one above it) with an error above its target, the bracket
  // bisected to the precision (a wider one is bisected first: its half is
  // the error then): the error is how often the replicas' draws
  // move the bracket, i.e. turn a point at either end, or the next one
  // above, from slipping to vanished or back. Cycles there decide them;
  // cycles further below do not (seen: the demo box at sigma 1e-3, whose
  // rounds 7 - 12 put ~200 cycles at 0.635 - 0.665 while the error came from
  // 0.68; 8 x 8 x 8 at mu 1, whose replicas' bracket ends lie anywhere in
  // 0.6528 - 0.67). The points above the bracket whose mean is above the
  // tolerance (vanished only within their error) come with them.
  void more_cycles_at_the_bracket(double edge, double bound, const std::vector<double>& vanished,
                                  const std::string& why) {
    const double tol = spec_.protocol_specs.creep.slip_tolerance;
    std::set<double> at{edge, bound};
    const auto next = std::upper_bound(vanished.begin(), vanished.end(), bound);  // (in order of phi)
    if (next != vanished.end()) at.insert(*next);
    for (const auto& p : points_)
      if (p.phi > bound && slip_point(p) && p.slip->value > tol) at.insert(p.phi);
    for (double x : at) add(x, "cycle", a_.seeds_min, why + ": more cycles at the bracket " + fmt(edge) + " - " + fmt(bound));
  }

  // phi_J3 from the cusp of the jammed packings' pressure
  // (aggregator/pressure_cusp.hpp), where the data show its break: a new
  // phi across the break while the gap there is wider than the finest step
  // (creep runs where only cycles ran) and three phi above it for the rise;
  // no seeds for its error, which the target is not judged by (seen: the
  // demo box's cusp, 0.635 +- 0.023, its bootstrap spread by a few noisy
  // phi above the break, took rounds 5 and 6 for seeds that did not narrow
  // it). Seeds only where the break is unstable (fewer than half the
  // bootstrap's replicas see it): at the last phi before it and the first
  // three on its rise, whose few seeds scatter (seen: 8 x 8 x 8 at 1e-3,
  // the break at 0.6552 seen by 42 of 200 replicas, the 3 runs at 0.6587
  // giving P 0.0051 +- 0.0009 kn/D, and nothing placed for it in five
  // rounds). A new phi gets its cycles too (Delta L there), after its
  // creep runs: the cusp is read from those. (Seen: the paper box, whose
  // Delta L falls exponentially and never vanishes, with P turning up at
  // 0.6665 and jammed creep runs at only 0.67 and 0.68 above it.) Either
  // side of the break as pressure_cusp counts it (on_the_rise).
  void plan_j3_cusp() {
    const PressureCusp& c = lines_.j3_cusp;
    if (!(c.ok || c.few_above || c.unstable) || !has_protocol(Protocol::creep)) return;
    const double prec = t_.precision_of(Line::J3);
    const std::string why =
        "J3: the pressure's cusp at " + fmt(c.phi_c) +
        (c.ok ? " +- " + fmt(c.phi_c_err)
              : c.unstable ? " (unstable over the seeds)" : " (" + std::to_string(c.points_above) + " phi above it)");
    double below = 0;  // the data's highest phi before the break
    std::vector<double> rise;  // and its phi on the rise, in order
    for (double x : c.data.phi) {
      if (on_the_rise(x, c.phi_c)) rise.push_back(x);
      else below = std::max(below, x);
    }
    if (rise.empty()) return;
    std::sort(rise.begin(), rise.end());
    const double above = rise.front();
    if (c.unstable) {
      add(below, "creep", a_.seeds_min, why + ": more seeds either side of the break");
      for (std::size_t k = 0; k < std::min<std::size_t>(rise.size(), kPressureCuspPointsAbove); ++k)
        add(rise[k], "creep", a_.seeds_min, why + ": more seeds either side of the break");
    }
    const std::size_t first_new = out_.size();
    const double mid = on_phi_grid(0.5 * (below + above));
    if (above - below > finest_step(prec) + 1e-9 && mid > below && mid < above && count(mid, "creep") == 0)
      add(mid, "creep", a_.seeds_min, why + ": across the break");
    if (c.points_above < kPressureCuspPointsAbove)
      fill(above, phi_top_, kPressureCuspPointsAbove - c.points_above, prec, why + ": phi above the break", false);
    if (has_protocol(Protocol::cycle)) {
      std::vector<Proposal> creep(out_.begin() + static_cast<std::ptrdiff_t>(first_new), out_.end());
      for (const Proposal& p : creep)
        if (count(p.phi, "cycle") == 0) add(p.phi, "cycle", a_.seeds_min, p.reason);
    }
  }

  // Fig. 2's G (and its Z and P): with the modulus protocol in the spec,
  // seeds.min shear-modulus runs at every point whose creep runs jam (Slip &
  // Jam, Jam), where a static modulus exists; never at flowing points, where
  // a modulus run would only creep to its T_max.
  void plan_modulus() {
    if (!has_protocol(Protocol::modulus)) return;
    for (const auto& p : points_) {
      const int have = count(p.phi, "modulus");
      if (jammed_region(p.region) && have < a_.seeds_min)
        add(p.phi, "modulus", a_.seeds_min - have, std::string("G where the packing jams (") + to_string(p.region) + ")");
    }
  }

  const CampaignSpec& spec_;
  const AdaptiveSpec& a_;
  const AdaptiveTarget& t_;
  std::vector<RunRecord> runs_;
  std::vector<PointSummary> points_;
  PhaseLines lines_;
  std::map<std::pair<double, std::string>, std::set<long>> seeds_;
  std::set<double> phis_;
  std::vector<Proposal> out_;
  std::optional<double> unpackable_;  // the lowest phi whose packing could not be prepared, none above it prepared
  double phi_top_;                    // the highest phi runs may be proposed at
};

}  // namespace

RoundPlan propose_round(const CampaignSpec& spec, int next_round, const std::vector<RunRecord>& runs,
                        const std::vector<PlacedTask>& placed, const Spent& spent, int bootstrap) {
  if (!spec.adaptive) throw std::invalid_argument("propose_round: the campaign is not adaptive");
  const AdaptiveSpec& a = *spec.adaptive;
  RoundPlan plan;
  plan.round = next_round;
  std::vector<std::vector<Proposal>> per_target;
  std::string unpackable;  // where the range is cut short, for the user
  for (const AdaptiveTarget& t : a.targets) {
    std::vector<RunRecord> mine;
    for (const auto& r : runs)
      if (r.sigma == t.sigma && r.mu == t.mu) mine.push_back(r);
    TargetPlanner planner(spec, t, mine, placed, bootstrap);
    const auto status = planner.status();
    plan.lines.insert(plan.lines.end(), status.begin(), status.end());
    per_target.push_back(planner.plan());
    if (auto u = planner.unpackable())
      unpackable += "; at sigma " + fmt(t.sigma) + ", mu " + fmt(t.mu) + " nothing is proposed at phi >= " + fmt(*u) +
                    " (a packing there could not be prepared)";
  }
  const bool lines_met = std::all_of(plan.lines.begin(), plan.lines.end(), [](const LineStatus& s) { return s.met(); });
  const bool moduli_wanted = std::any_of(per_target.begin(), per_target.end(), [](const auto& v) {
    return std::any_of(v.begin(), v.end(), [](const Proposal& p) { return p.protocol == "modulus"; });
  });
  const bool converged = lines_met && !moduli_wanted;
  auto stop = [&](RoundPlan::Stop why, const std::string& text) {
    plan.stop = why;
    plan.stop_text = text;
    plan.proposals.clear();
    return plan;
  };
  if (converged)
    return stop(RoundPlan::Stop::converged, has_protocol(spec, Protocol::modulus) ? "every targeted line is located to its precision and "
                                                                "every jammed point has its modulus runs"
                                                              : "every targeted line is located to its precision");
  const auto& b = a.budget;
  if (b.particle_steps > 0 && spent.particle_steps >= b.particle_steps)
    return stop(RoundPlan::Stop::budget, "the budget of " + fmt(b.particle_steps, 3) + " particle-steps is spent (" +
                                             fmt(spent.particle_steps, 3) + ")");
  if (b.core_hours > 0 && spent.core_hours >= b.core_hours)
    return stop(RoundPlan::Stop::budget, "the budget of " + fmt(b.core_hours, 3) + " core-hours is spent (" +
                                             fmt(spent.core_hours, 3) + ")");
  if (b.tasks > 0 && spent.tasks >= b.tasks)
    return stop(RoundPlan::Stop::task_cap, "the cap of " + std::to_string(b.tasks) + " tasks is reached");
  if (next_round > a.max_rounds)
    return stop(RoundPlan::Stop::round_cap, "the last of " + std::to_string(a.max_rounds) + " rounds is done");
  // Each target's share of the round, in its rules' priority order.
  const int unmet_targets = static_cast<int>(std::count_if(per_target.begin(), per_target.end(),
                                                           [](const auto& v) { return !v.empty(); }));
  long room = a.round_tasks;
  if (b.tasks > 0) room = std::min<long>(room, b.tasks - spent.tasks);
  const long share = unmet_targets > 0 ? std::max<long>(1, room / unmet_targets) : 0;
  for (auto& v : per_target)
    for (std::size_t k = 0; k < v.size() && static_cast<long>(k) < share; ++k) plan.proposals.push_back(v[k]);
  if (plan.proposals.empty()) {
    std::string why = "no run left to propose (seeds at their maximum, phi at the grid's resolution); unmet:";
    for (const auto& s : plan.lines)
      if (!s.met()) why += std::string(" ") + line_name(s.line) + (s.ok ? " error " + fmt(s.error) : " (" + s.note + ")");
    return stop(RoundPlan::Stop::stalled, why + unpackable);
  }
  return plan;
}

}  // namespace jamfarm
