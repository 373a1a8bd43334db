#include "engine/model.hpp"

#include "engine/model_fields.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace jamfarm {

ModelParams paper_model(double mu) {
  ModelParams m;
  m.mu = mu;
  return m;
}

const JsonFields<ModelParams>& model_fields() {
  constexpr double kBig = 1e300;
  static const JsonFields<ModelParams> fields{
      {"kn", &ModelParams::kn, 0, kBig, true},
      {"kt", &ModelParams::kt, 0, kBig, true, [](const ModelParams& m) { return 2.0 / 7.0 * m.kn; }},
      {"gamma_n", &ModelParams::gamma_n, 0, kBig},
      {"gamma_t", &ModelParams::gamma_t, 0, kBig},
      {"dt", &ModelParams::dt, 0, 1e-2, true},
  };
  return fields;
}

const char* to_string(ModelParams::TopPlateMass m) {
  return m == ModelParams::TopPlateMass::plate ? "plate" : "grain";
}

ModelParams::TopPlateMass top_plate_mass_from_string(const std::string& s) {
  if (s == "plate") return ModelParams::TopPlateMass::plate;
  if (s == "grain") return ModelParams::TopPlateMass::grain;
  throw std::invalid_argument("top_plate_mass: expected \"plate\" or \"grain\", got \"" + s + "\"");
}

static double damped_frequency(const ModelParams& m, double m_eff) {
  const double w2 = m.kn / m_eff - 0.25 * m.gamma_n * m.gamma_n;
  if (w2 <= 0) throw std::invalid_argument("model: gamma_n overdamps the contact (kn/m_eff <= gamma_n^2/4)");
  return std::sqrt(w2);
}

double collision_time(const ModelParams& m, double m_eff) {
  return std::numbers::pi / damped_frequency(m, m_eff);
}

double restitution_coefficient(const ModelParams& m, double m_eff) {
  return std::exp(-0.5 * m.gamma_n * collision_time(m, m_eff));
}

double gamma_n_for_restitution(double kn, double m_eff, double e) {
  if (!(e > 0 && e <= 1)) throw std::invalid_argument("restitution must be in (0, 1]");
  // ln e = -gamma pi / (2 omega), omega^2 = kn/m - gamma^2/4  =>  solve for gamma.
  const double l = -std::log(e);
  const double pi = std::numbers::pi;
  return 2.0 * l * std::sqrt(kn / m_eff) / std::sqrt(pi * pi + l * l);
}

}  // namespace jamfarm
