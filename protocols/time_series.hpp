#pragma once
// A run's time series, decimated to a bounded length: samples are kept at a
// stride that doubles (every other one dropped) whenever the buffer fills, so
// a run of any length keeps between max/2 and max evenly spaced samples.
#include <cstddef>
#include <vector>

namespace jamfarm {

struct Sample {
  double t;        // tau
  double sigma;    // applied stress along x, kn/D
  double x, v;     // plate displacement (D) and velocity (D/tau) along x
  double K_t, K_r, U_n, U_t;  // M D^2/tau^2
  double Z, P;     // contact number; pressure on the top plate, kn/D
  double sliding;  // fraction of sliding contacts
};

// The columns of a series, written once: every writer of a series (the
// catalog's JSON, run-one's JSON and CSV, bench's CSV) takes its columns from
// here, and readers find a column by its name.
struct SampleColumn {
  const char* name;
  const char* unit;
  double Sample::*member;
};
inline constexpr SampleColumn kSampleColumns[] = {
    {"t", "tau", &Sample::t},           {"sigma", "kn/D", &Sample::sigma},   {"x", "D", &Sample::x},
    {"v", "D/tau", &Sample::v},         {"K_t", "M D^2/tau^2", &Sample::K_t}, {"K_r", "M D^2/tau^2", &Sample::K_r},
    {"U_n", "M D^2/tau^2", &Sample::U_n}, {"U_t", "M D^2/tau^2", &Sample::U_t}, {"Z", "", &Sample::Z},
    {"P", "kn/D", &Sample::P},          {"sliding", "", &Sample::sliding},
};

template <class T>
class Decimated {
 public:
  explicit Decimated(std::size_t max_points = 2000) : max_(max_points < 4 ? 4 : max_points) {}
  void push(const T& s) {
    if (count_++ % stride_ != 0) return;
    data_.push_back(s);
    if (data_.size() >= max_) {
      std::size_t w = 0;
      for (std::size_t r = 0; r < data_.size(); r += 2) data_[w++] = data_[r];
      data_.resize(w);
      stride_ *= 2;
    }
  }
  const std::vector<T>& samples() const { return data_; }
  std::size_t stride() const { return stride_; }  // in pushes

  // Exact state, for checkpoints (T trivially copyable).
  template <class Writer>
  void save(Writer& w) const {
    w.pod(max_);
    w.pod(stride_);
    w.pod(count_);
    w.vec(data_);
  }
  template <class Reader>
  void load(Reader& r) {
    r.pod(max_);
    r.pod(stride_);
    r.pod(count_);
    r.vec(data_);
  }

 private:
  std::size_t max_, stride_ = 1, count_ = 0;
  std::vector<T> data_;
};

}  // namespace jamfarm
