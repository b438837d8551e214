#pragma once
// Storage for an object a path vertex may or may not construct (the BSDFs
// of extra channels, the proxy BSDF, the medium stack of a path). Unlike
// std::optional, which GCC 12 value-initialises whole (a `rep stos` over
// the payload: 176 bytes per BSDF and 1.2 KB for the medium stack, at
// every path and vertex in MultiChannelPathIntegrator::trace), declaring one
// writes only its flag; the bytes are written by emplace().
#include <new>
#include <utility>

namespace prism::render {

template <class T>
class Deferred {
 public:
  Deferred() {}
  // A copy holds a copy of the object if there is one (and writes nothing
  // else): what lets a struct holding one be returned by value.
  Deferred(const Deferred& o) {
    if (o) emplace(*o);
  }
  Deferred& operator=(const Deferred&) = delete;
  ~Deferred() { reset(); }

  template <class... Args>
  T& emplace(Args&&... args) {
    reset();
    T* p = ::new (static_cast<void*>(storage_)) T(std::forward<Args>(args)...);
    engaged_ = true;
    return *p;
  }
  void reset() {
    if (engaged_) get()->~T();
    engaged_ = false;
  }
  explicit operator bool() const { return engaged_; }
  T* operator->() { return get(); }
  const T* operator->() const { return get(); }
  T& operator*() { return *get(); }
  const T& operator*() const { return *get(); }

 private:
  T* get() { return std::launder(reinterpret_cast<T*>(storage_)); }
  const T* get() const { return std::launder(reinterpret_cast<const T*>(storage_)); }
  alignas(T) unsigned char storage_[sizeof(T)];
  bool engaged_ = false;
};

}  // namespace prism::render
