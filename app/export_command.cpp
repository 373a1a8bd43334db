// jamfarm export: the phase diagram of a catalog, as tables and plots.
#include <iostream>

#include "app/commands.hpp"
#include "aggregator/export.hpp"
#include "catalog/catalog.hpp"

namespace jamfarm::app {

namespace {

void export_command(const std::string& db, const std::string& out, int bootstrap, bool include_ordered, bool plots,
                    double watch_time, double alpha_held) {
  Catalog catalog(db, Catalog::Access::read_only);
  ExportOptions o;
  o.lines.bootstrap = bootstrap;
  o.lines.aggregate.include_ordered = include_ordered;
  o.plots = plots;
  if (watch_time > 0) o.watch_time = watch_time;
  if (alpha_held > 0) o.lines.alpha_held = alpha_held;
  const ExportReport r = export_phase_diagram(catalog, out, o);
  std::cout << "phase diagram of " << db << " (" << r.points.size() << " points):\n";
  if (o.watch_time)
    std::cout << "  every creep run as if watched for " << watch_time << " tau: " << r.watched.shortened
              << " runs cut there, " << r.watched.jams_censored << " flows that jammed later now censored flows, "
              << r.watched.left_out << " left out (stopped later without a steady flow)\n";
  for (const auto& l : r.lines) {
    std::cout << "  sigma " << l.sigma << ", mu " << l.mu << ":\n";
    for (Line line : kLines) {
      const LineFit* f = &l.fit(line);
      std::cout << "    " << line_name(line) << ": ";
      // (whether its flows jam at a constant rate, as t_jam assumes)
      const std::string shape =
          f->jam_time_shape && f->jam_time_shape->ok ? "      its flows' jams: " + to_text(*f->jam_time_shape) + "\n" : "";
      // (and whether its counts ask for a divergence at all)
      const std::string divergence =
          f->divergence && f->divergence->ok ? "      its t_jam: " + to_text(*f->divergence) + "\n" : "";
      // (and what another work's alpha makes of its counts)
      const std::string held = f->alpha_held ? "      " + alpha_held_text(alpha_held, *f->alpha_held) + "\n" : "";
      if (!f->ok)
        std::cout << "not determined (" << f->reason << ")";
      else if (f->method != FitMethod::inflection)
        std::cout << phi_text(*f) << ", " << info(line).exponent << " " << estimate_text(f->exponent, f->exponent_err, 2)
                  << " (chi2/dof " << fixed_text(f->chi2_dof, 2) << ", " << f->points << " points"
                  << (f->at_bound ? "; held at the bracket's end " + fixed_text(*f->bound, 4) : std::string())
                  << (extrapolated(*f)
                          ? "; extrapolated " + fixed_text(beyond_data(*f), 4) + " beyond the last point: no phi above it was run where it stops"
                          : std::string())
                  << ")";
      else
        std::cout << phi_text(*f) << " (" << to_string(f->method) << ")";
      std::cout << "\n" << shape << divergence << held;
      // phi_J2 from the fraction of packings that flow, beside the eta fit.
      if (line == Line::J2) std::cout << "    half the packings flow at: " << to_text(l.j2_flowing) << "\n";
      // phi_J3 from the cusp of the jammed packings' pressure, beside the Delta L fit.
      if (line == Line::J3) std::cout << "    the jammed packings' pressure has its cusp at: " << to_text(l.j3_cusp) << "\n";
    }
  }
  if (!r.missing.empty()) {
    std::cout << "missing:\n";
    for (const auto& m : r.missing) std::cout << "  " << m << "\n";
  }
  std::cout << "wrote " << r.files.size() << " tables and figures to " << out
            << " (with each figure's data, .dat, and gnuplot script, .gp, beside it)\n";
}

}  // namespace

void add_export_command(CLI::App& app) {
  auto db = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto bootstrap = std::make_shared<int>(200);
  auto ordered = std::make_shared<bool>(false);
  auto no_plots = std::make_shared<bool>(false);
  auto watch_time = std::make_shared<double>(0.0);
  auto alpha_held = std::make_shared<double>(0.0);
  auto* c = app.add_subcommand("export", "The phase diagram from a catalog: tables (CSV, JSON) and plots");
  c->add_option("--db", *db, "catalog file")->required()->check(CLI::ExistingFile);
  c->add_option("--out", *out, "output directory")->required();
  c->add_option("--bootstrap", *bootstrap, "bootstrap replicas for the errors")->capture_default_str()->check(CLI::PositiveNumber);
  c->add_flag("--include-ordered", *ordered, "keep the runs flagged ordered (Q6) in the statistics");
  c->add_flag("--no-plots", *no_plots, "tables only");
  c->add_option("--watch-time", *watch_time,
                "tau: every creep run as if watched for at most this long (the jamming statistics of a shorter T_max; "
                "phi_J1 must not move with it if the flows jam at a constant rate)")
      ->check(CLI::PositiveNumber);
  c->add_option("--alpha-held", *alpha_held,
                "phi_J1 fitted again with alpha held at this value (another work's, e.g. the paper's 1.75): the phi_J1 "
                "its counts then give, and what holding it costs in deviance against alpha free, with its p")
      ->check(CLI::PositiveNumber);
  c->callback([=] { export_command(*db, *out, *bootstrap, *ordered, !*no_plots, *watch_time, *alpha_held); });
}

}  // namespace jamfarm::app
