#pragma once
// jamfarm export: the phase diagram from a catalog, as tables and plots.
//   phase_diagram.csv, phase_diagram.json   one row per (sigma, mu): the lines
//   points.csv                              one row per (phi, sigma, mu)
//   *.png, *.svg                            gnuplot figures (Fig. 1a-d, 3, S2, S11)
//   missing.txt                             what is missing for what was not drawn
#include <optional>
#include <string>
#include <vector>

#include "aggregator/lines.hpp"
#include "aggregator/watch_window.hpp"

namespace jamfarm {

class Catalog;

struct ExportOptions {
  LineOptions lines;
  bool plots = true;
  // Every creep run as if watched for at most this long (tau): the diagram a
  // shorter T_max would have given (watch_window.hpp). Unset: the runs as run.
  std::optional<double> watch_time;
};

struct ExportReport {
  std::vector<std::string> files;    // written
  std::vector<std::string> missing;  // what could not be determined, and why
  std::vector<PhaseLines> lines;
  std::vector<PointSummary> points;
  WatchCounts watched;  // what the watch time changed
};

ExportReport export_phase_diagram(Catalog& catalog, const std::string& out_dir, const ExportOptions& o = {});

// What to do about a line that could not be located (f not ok), one line of
// missing.txt: "phi_J1 at sigma 0.002, mu 0.1: <why>. <what would locate it>".
std::string missing_line_advice(const LineFit& f, double sigma, double mu);

}  // namespace jamfarm
