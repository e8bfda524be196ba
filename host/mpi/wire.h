// Plain bytes in and out of the results that ranks send to rank 0 (mpi/task_dealer.h): trivially copyable values
// and strings, in the order they were written. Every rank runs the same build on the same kind of machine.
#pragma once
#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>
#include <vector>

#include "core/error.h"

namespace phongcl {

template <class T>
void put(std::vector<char>& out, const T& v) {
  static_assert(std::is_trivially_copyable_v<T>);
  const char* p = reinterpret_cast<const char*>(&v);
  out.insert(out.end(), p, p + sizeof(T));
}

inline void put(std::vector<char>& out, const std::string& s) {
  put(out, static_cast<std::uint64_t>(s.size()));
  out.insert(out.end(), s.begin(), s.end());
}

class WireReader {
 public:
  WireReader(const char* data, std::size_t bytes) : p_(data), end_(data + bytes) {}
  template <class T>
  T get() {
    static_assert(std::is_trivially_copyable_v<T>);
    PHONGCL_CHECK(static_cast<std::size_t>(end_ - p_) >= sizeof(T), "wire: a result shorter than its fields");
    T v;
    std::memcpy(&v, p_, sizeof(T));
    p_ += sizeof(T);
    return v;
  }
  std::string get_string() {
    const auto n = get<std::uint64_t>();
    PHONGCL_CHECK(static_cast<std::size_t>(end_ - p_) >= n, "wire: a string longer than its result");
    std::string s(p_, p_ + n);
    p_ += n;
    return s;
  }
  const char* here() const { return p_; }
  std::size_t left() const { return static_cast<std::size_t>(end_ - p_); }

 private:
  const char* p_;
  const char* end_;
};

}  // namespace phongcl
