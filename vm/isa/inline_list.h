// A list of a few values kept in place: up to N without allocating, more on the heap, with the std::vector
// operations its users need. An instruction's sources (isa::Instruction::srcs, codegen's MInst::srcs) are at most
// four, and a std::vector per instruction was a large share of the compiler's allocations; ir::ArgList, the IR's
// arguments, is one too.
#pragma once
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <initializer_list>

namespace hlslc::isa {

template <class T, uint32_t N>
class InlineList {
 public:
  using value_type = T;
  using iterator = T*;
  using const_iterator = const T*;
  InlineList() = default;
  InlineList(std::initializer_list<T> l) { Assign(l.begin(), l.size()); }
  InlineList(const T* p, size_t n) { Assign(p, n); }
  InlineList(const InlineList& o) { Assign(o.data(), o.size_); }
  InlineList(InlineList&& o) noexcept { Steal(o); }
  InlineList& operator=(const InlineList& o) {
    if (this != &o) Assign(o.data(), o.size_);
    return *this;
  }
  InlineList& operator=(InlineList&& o) noexcept {
    if (this != &o) {
      Free();
      Steal(o);
    }
    return *this;
  }
  InlineList& operator=(std::initializer_list<T> l) {
    Assign(l.begin(), l.size());
    return *this;
  }
  ~InlineList() { Free(); }

  size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  T* data() { return heap_ ? heap_ : inline_; }
  const T* data() const { return heap_ ? heap_ : inline_; }
  T* begin() { return data(); }
  T* end() { return data() + size_; }
  const T* begin() const { return data(); }
  const T* end() const { return data() + size_; }
  T& operator[](size_t i) { return data()[i]; }
  const T& operator[](size_t i) const { return data()[i]; }
  T& front() { return data()[0]; }
  T& back() { return data()[size_ - 1]; }
  const T& front() const { return data()[0]; }
  const T& back() const { return data()[size_ - 1]; }
  void clear() { size_ = 0; }
  void push_back(const T& v) {
    if (size_ == cap_) Grow(size_t(cap_) * 2);
    data()[size_++] = v;
  }
  iterator erase(const_iterator first, const_iterator last) {
    T* d = data();
    const size_t a = size_t(first - d), b = size_t(last - d);
    std::copy(d + b, d + size_, d + a);
    size_ -= uint32_t(b - a);
    return d + a;
  }
  iterator erase(const_iterator at) { return erase(at, at + 1); }
  bool operator==(const InlineList& o) const { return size_ == o.size_ && std::equal(begin(), end(), o.begin()); }

 private:
  void Assign(const T* p, size_t n) {
    if (n > cap_) Grow(n);
    std::copy(p, p + n, data());
    size_ = uint32_t(n);
  }
  void Grow(size_t n) {
    T* h = new T[n];
    std::copy(data(), data() + size_, h);
    delete[] heap_;
    heap_ = h;
    cap_ = uint32_t(n);
  }
  void Free() {
    delete[] heap_;
    heap_ = nullptr;
    cap_ = N;
    size_ = 0;
  }
  void Steal(InlineList& o) {
    size_ = o.size_;
    cap_ = o.cap_;
    heap_ = o.heap_;
    if (!heap_) std::copy(o.inline_, o.inline_ + size_, inline_);
    o.heap_ = nullptr;
    o.cap_ = N;
    o.size_ = 0;
  }
  T inline_[N];
  T* heap_ = nullptr;
  uint32_t size_ = 0, cap_ = N;
};

}  // namespace hlslc::isa
