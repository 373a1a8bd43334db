#include "engine/gap_profile.hpp"

#include <cmath>
#include <numbers>

namespace jamfarm {

GapProfile gap_profile(const Engine& e, int slabs) {
  GapProfile p;
  const Box& box = e.box();
  const double h = box.lz / slabs;
  p.z.resize(slabs);
  p.packing.assign(slabs, 0.0);
  p.velocity_x.assign(slabs, 0.0);
  std::vector<int> count(slabs, 0);
  for (int s = 0; s < slabs; ++s) p.z[s] = (s + 0.5) * h;
  for (std::size_t i = 0; i < e.grain_count(); ++i) {
    const int s = static_cast<int>(std::floor(e.position(i).z() / h));  // z is never wrapped between plates
    if (s < 0 || s >= slabs) continue;
    const double d = e.diameter(i);
    p.packing[s] += std::numbers::pi / 6.0 * d * d * d;
    p.velocity_x[s] += e.velocity(i).x();
    ++count[s];
  }
  for (int s = 0; s < slabs; ++s) {
    p.packing[s] /= box.area() * h;
    if (count[s]) p.velocity_x[s] /= count[s];
  }
  p.top_velocity_x = e.plate_velocity().x();
  return p;
}

double GapProfile::wall_slip() const {
  const double dv = top_velocity_x - bottom_velocity_x;
  if (velocity_x.empty() || dv == 0) return 0.0;
  const double h = z.size() > 1 ? z[1] - z[0] : 2 * z[0];
  const double lz = h * static_cast<double>(z.size());
  // Least-squares line through the interior slabs (all of them in a thin gap).
  double n = 0, sz = 0, sv = 0, szz = 0, szv = 0;
  for (int pass = 0; pass < 2 && n < 2; ++pass) {
    n = sz = sv = szz = szv = 0;
    for (std::size_t k = 0; k < z.size(); ++k) {
      if (pass == 0 && (z[k] < 1.0 || z[k] > lz - 1.0)) continue;
      n += 1;
      sz += z[k];
      sv += velocity_x[k];
      szz += z[k] * z[k];
      szv += z[k] * velocity_x[k];
    }
  }
  const double det = n * szz - sz * sz;
  if (!(det > 0)) return 1.0 - (velocity_x.back() - velocity_x.front()) / dv;
  const double slope = (n * szv - sz * sv) / det;
  return 1.0 - slope * lz / dv;  // u(lz) - u(0) = slope * lz
}

void ProfileAverage::add(double t, const GapProfile& p) {
  const auto b = static_cast<std::int64_t>(std::floor(t / block_ + 1e-9));
  if (count_ > 0 && b != block_index_) close_block();
  if (count_ == 0) {
    block_index_ = b;
    sum_packing_.assign(slabs_, 0.0);
    sum_velocity_.assign(slabs_, 0.0);
    sum_top_ = 0;
  }
  for (int s = 0; s < slabs_; ++s) {
    sum_packing_[s] += p.packing[s];
    sum_velocity_[s] += p.velocity_x[s];
  }
  sum_top_ += p.top_velocity_x;
  ++count_;
}

void ProfileAverage::close_block() {
  for (int s = 0; s < slabs_; ++s) {
    packing_.push_back(sum_packing_[s] / count_);
    velocity_.push_back(sum_velocity_[s] / count_);
  }
  top_.push_back(sum_top_ / count_);
  index_.push_back(block_index_);
  count_ = 0;
}

GapProfile ProfileAverage::mean(double t0, double t1) const {
  GapProfile p;
  p.z.resize(slabs_);
  p.packing.assign(slabs_, 0.0);
  p.velocity_x.assign(slabs_, 0.0);
  int blocks = 0;
  for (std::size_t b = 0; b < index_.size(); ++b) {
    const double from = static_cast<double>(index_[b]) * block_, to = from + block_;
    if (from < t0 - 1e-9 || to > t1 + 1e-9) continue;
    for (int s = 0; s < slabs_; ++s) {
      p.packing[s] += packing_[b * slabs_ + s];
      p.velocity_x[s] += velocity_[b * slabs_ + s];
    }
    p.top_velocity_x += top_[b];
    ++blocks;
  }
  if (blocks == 0) return {};
  for (int s = 0; s < slabs_; ++s) {
    p.z[s] = (s + 0.5) * lz_ / slabs_;
    p.packing[s] /= blocks;
    p.velocity_x[s] /= blocks;
  }
  p.top_velocity_x /= blocks;
  return p;
}

void ProfileAverage::save(BinaryWriter& w) const {
  w.vec(sum_packing_);
  w.vec(sum_velocity_);
  w.pod(sum_top_);
  w.pod(count_);
  w.pod(block_index_);
  w.vec(packing_);
  w.vec(velocity_);
  w.vec(top_);
  w.vec(index_);
}

void ProfileAverage::load(BinaryReader& r) {
  r.vec(sum_packing_);
  r.vec(sum_velocity_);
  r.pod(sum_top_);
  r.pod(count_);
  r.pod(block_index_);
  r.vec(packing_);
  r.vec(velocity_);
  r.vec(top_);
  r.vec(index_);
}

}  // namespace jamfarm
