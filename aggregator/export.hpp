#pragma once
// jamfarm export: the phase diagram from a catalog, as tables and plots.
//   phase_diagram.csv, phase_diagram.json   one row per (sigma, mu): the lines
//   points.csv                              one row per (phi, sigma, mu)
//   *.png, *.svg                            gnuplot figures (Fig. 1a-d, 3, S2, S11)
//   missing.txt                             what is missing for what was not drawn
#include <string>
#include <vector>

#include "aggregator/lines.hpp"

namespace jamfarm {

class Catalog;

struct ExportOptions {
  LineOptions lines;
  bool plots = true;
};

struct ExportReport {
  std::vector<std::string> files;    // written
  std::vector<std::string> missing;  // what could not be determined, and why
  std::vector<PhaseLines> lines;
  std::vector<PointSummary> points;
};

ExportReport export_phase_diagram(Catalog& catalog, const std::string& out_dir, const ExportOptions& o = {});

}  // namespace jamfarm
