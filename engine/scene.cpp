#include "engine/scene.hpp"

#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace jamfarm {

double Plate::total_mass() const {
  double m = 0;
  for (double mi : mass) m += mi;
  return m;
}

double Scene::grain_volume() const {
  double v = 0;
  for (double d : grains.diameter) v += std::numbers::pi / 6.0 * d * d * d;
  return v;
}

namespace {
[[noreturn]] void fail(const std::string& what) { throw std::invalid_argument("scene: " + what); }

bool finite(const Vec3& a) { return std::isfinite(a.x()) && std::isfinite(a.y()) && std::isfinite(a.z()); }

void check_plate(const Plate& p, const char* name) {
  if (p.diameter.size() != p.size() || p.mass.size() != p.size())
    fail(std::string(name) + ": arrays of different lengths");
  for (std::size_t k = 0; k < p.size(); ++k) {
    if (!finite(p.x[k])) fail(std::string(name) + ": grain " + std::to_string(k) + " has a non-finite position");
    if (!(p.diameter[k] > 0)) fail(std::string(name) + ": grain " + std::to_string(k) + " has diameter <= 0");
    if (!(p.mass[k] > 0)) fail(std::string(name) + ": grain " + std::to_string(k) + " has mass <= 0");
  }
}
}  // namespace

void validate(const Scene& s) {
  const auto& b = s.box;
  if (!(b.lx > 0 && b.ly > 0 && b.lz > 0)) fail("box lengths must be > 0");
  const auto& m = s.model;
  if (!(m.kn > 0)) fail("model.kn must be > 0");
  if (!(m.kt >= 0)) fail("model.kt must be >= 0");
  if (m.mu > 0 && !(m.kt > 0)) fail("model.kt must be > 0 when mu > 0");
  if (!(m.gamma_n >= 0) || !(m.gamma_t >= 0)) fail("model.gamma_n and gamma_t must be >= 0");
  if (!(m.mu >= 0)) fail("model.mu must be >= 0");
  if (!(m.dt > 0)) fail("model.dt must be > 0");
  const auto& g = s.grains;
  const std::size_t n = g.size();
  if (g.v.size() != n || g.omega.size() != n || g.diameter.size() != n || g.mass.size() != n)
    fail("grain arrays have different lengths");
  if (n == 0) fail("no grains");
  for (std::size_t i = 0; i < n; ++i) {
    if (!finite(g.x[i]) || !finite(g.v[i]) || !finite(g.omega[i]))
      fail("grain " + std::to_string(i) + " has a non-finite position or velocity");
    if (!(g.diameter[i] > 0)) fail("grain " + std::to_string(i) + " has diameter <= 0");
    if (!(g.mass[i] > 0)) fail("grain " + std::to_string(i) + " has mass <= 0");
  }
  check_plate(s.bottom, "bottom plate");
  check_plate(s.top, "top plate");
  if ((s.bottom.size() == 0) != (s.top.size() == 0)) fail("a scene has both plates or neither");
  if (s.has_plates() && b.periodic_z) fail("a scene with plates cannot be periodic in z");
  if (!s.has_plates() && !b.periodic_z) fail("a scene without plates must be periodic in z");
  const std::size_t np = s.particle_count();
  for (const auto& h : s.history) {
    if (!(h.i < h.j) || h.j >= np) {
      std::ostringstream os;
      os << "contact history (" << h.i << ", " << h.j << ") is not a pair i < j < " << np;
      fail(os.str());
    }
    if (h.i >= n) fail("contact history between two plate grains");
  }
}

}  // namespace jamfarm
