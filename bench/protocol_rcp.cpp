// The jamming point of the preparation protocol itself, in a bulk box, next
// to the N_max the phi calibration finds in the gap between the plates.
//
// The calibration (SI Eq. S1) sets phi(N_max) = phi_rcp = 0.645, the value
// the paper quotes for its protocol; every calibrated phi is then 0.645 N /
// N_max. How fast the grains are inflated sets where a frictionless packing
// jams, so the 0.645 holds for our protocol only if our protocol, in a box
// without walls, jams at 0.645 too. This measures it: for each inflation
// time, each seed's largest unjammed N (the calibration's bisection, its
// pressure threshold; in a box periodic in z the pressure is the contacts'
// virial) in a bulk box of the gap's volume and in the gap itself.
//   build/bench/jamfarm_protocol_rcp LX LY LZ T_INFLATE [T_INFLATE ...]
// (BOXES=bulk or BOXES=gap runs only one of the two.)
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "engine/preparation.hpp"
#include "protocols/phi_calibration.hpp"

using namespace jamfarm;

namespace {

// Each seed's largest unjammed N and their median, by the calibration itself.
Calibration largest_unjammed(const Box& box, const PreparationSpec& prep, const std::vector<std::uint64_t>& seeds) {
  CalibrationSpec spec;
  spec.seeds = seeds;
  spec.phi_low = 0.56;
  return calibrate_phi(box, paper_model(0.0), prep, spec, {}, [](const CalibrationProbe& p) {
    std::fprintf(stderr, "  seed %llu N %zu: %s (P %.3g)\n", static_cast<unsigned long long>(p.seed), p.n,
                 p.jammed ? "jammed" : "unjammed", p.max_pressure);
  });
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 5) {
    std::fprintf(stderr, "usage: %s LX LY LZ T_INFLATE [T_INFLATE ...]\n", argv[0]);
    return 2;
  }
  const double lx = std::atof(argv[1]), ly = std::atof(argv[2]), lz = std::atof(argv[3]);
  const std::vector<std::uint64_t> seeds{1, 2, 3, 4, 5};
  const char* boxes = std::getenv("BOXES");
  const std::string only = boxes ? boxes : "";
  std::printf("| inflation time (tau) | box | each seed's N_max | median N_max | its phi (N v0 / V0) |\n");
  std::printf("| --- | --- | --- | --- | --- |\n");
  for (int a = 4; a < argc; ++a) {
    PreparationSpec prep;  // the default protocol: random plates, frictionless inflation
    prep.inflation_time = std::atof(argv[a]);
    for (bool bulk : {true, false}) {
      if ((only == "bulk" && !bulk) || (only == "gap" && bulk)) continue;
      const Box box{lx, ly, lz, bulk};
      std::fprintf(stderr, "inflation %g tau, %s\n", prep.inflation_time, bulk ? "bulk" : "gap");
      const Calibration c = largest_unjammed(box, prep, seeds);
      std::printf("| %g | %g x %g x %g %s |", prep.inflation_time, lx, ly, lz, bulk ? "periodic (bulk)" : "gap, random plates");
      for (std::size_t k = 0; k < c.seed_n_max.size(); ++k) std::printf("%s%zu", k ? ", " : " ", c.seed_n_max[k]);
      std::printf(" | %zu | %.4f |\n", c.n_max, c.phi_nominal_max);
      std::fflush(stdout);
    }
  }
  return 0;
}
