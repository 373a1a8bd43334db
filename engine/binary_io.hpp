#pragma once
// Raw binary writing and reading of trivially copyable values and vectors of
// them, for exact checkpoints (same machine architecture; not an exchange format).
#include <cstdint>
#include <istream>
#include <ostream>
#include <stdexcept>
#include <type_traits>
#include <utility>

#include <Eigen/Core>
#include <vector>

namespace jamfarm {

// Values whose bytes are the value: trivially copyable types, and Eigen's
// fixed-size vectors (plain arrays of scalars with a user-written copy).
template <class T>
struct BitwiseCopyable : std::is_trivially_copyable<T> {};
template <class S, int R, int C, int O, int MR, int MC>
struct BitwiseCopyable<Eigen::Matrix<S, R, C, O, MR, MC>> : std::bool_constant<(R > 0 && C > 0)> {};
template <class A, class B>
struct BitwiseCopyable<std::pair<A, B>> : std::bool_constant<BitwiseCopyable<A>::value && BitwiseCopyable<B>::value> {};

class BinaryWriter {
 public:
  explicit BinaryWriter(std::ostream& o) : out_(o) {}
  template <class T>
  void pod(const T& v) {
    static_assert(BitwiseCopyable<T>::value);
    out_.write(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  template <class T>
  void vec(const std::vector<T>& v) {
    static_assert(BitwiseCopyable<T>::value);
    pod<std::uint64_t>(v.size());
    out_.write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(v.size() * sizeof(T)));
  }

 private:
  std::ostream& out_;
};

class BinaryReader {
 public:
  explicit BinaryReader(std::istream& i) : in_(i) {}
  template <class T>
  void pod(T& v) {
    static_assert(BitwiseCopyable<T>::value);
    in_.read(reinterpret_cast<char*>(&v), sizeof(T));
    if (!in_) throw std::runtime_error("checkpoint: truncated");
  }
  template <class T>
  void vec(std::vector<T>& v) {
    std::uint64_t n = 0;
    pod(n);
    if (n > (1ull << 32)) throw std::runtime_error("checkpoint: corrupt array length");
    v.resize(n);
    in_.read(reinterpret_cast<char*>(v.data()), static_cast<std::streamsize>(n * sizeof(T)));
    if (!in_) throw std::runtime_error("checkpoint: truncated");
  }

 private:
  std::istream& in_;
};

}  // namespace jamfarm
