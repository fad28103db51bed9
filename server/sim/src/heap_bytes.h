// What a container holds on the heap, for the heap_bytes() accounts: its capacity, since
// that is what the allocator gave it.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace svc::sim {

template <class T>
std::size_t heap_bytes_of(const std::vector<T>& v) {
  return v.capacity() * sizeof(T);
}

// A short string lives inside the object (no heap at all); counting its capacity anyway
// keeps the account simple and errs on the safe side by a few bytes.
inline std::size_t heap_bytes_of(const std::string& s) {
  return s.capacity();
}

template <class... Containers>
std::size_t heap_bytes_of(const Containers&... c) {
  return (heap_bytes_of(c) + ...);
}

}  // namespace svc::sim
