// An uninitialised array on 2 MB-aligned memory advised for transparent huge pages: a dense field of 10^7
// cells then costs a few hundred page faults instead of tens of thousands (half of the build time in a VM),
// and random queries miss the TLB far less often.
#pragma once

#include <sys/mman.h>

#include <cstdlib>
#include <new>

namespace emma {

template <class T>
class HugeBuffer {
 public:
  HugeBuffer() = default;
  explicit HugeBuffer(std::size_t n) : size_(n) {
    constexpr std::size_t kHuge = 2u << 20;
    const std::size_t bytes = ((n * sizeof(T) + kHuge - 1) / kHuge) * kHuge;
    if (bytes == 0) return;
    data_ = static_cast<T*>(std::aligned_alloc(kHuge, bytes));
    if (data_ == nullptr) throw std::bad_alloc();
#ifdef MADV_HUGEPAGE
    madvise(data_, bytes, MADV_HUGEPAGE);  // advice only: without THP it is ordinary memory
#endif
  }
  ~HugeBuffer() {
    std::free(data_);
  }
  HugeBuffer(HugeBuffer&& o) noexcept : data_(o.data_), size_(o.size_) {
    o.data_ = nullptr;
    o.size_ = 0;
  }
  HugeBuffer& operator=(HugeBuffer&& o) noexcept {
    std::swap(data_, o.data_);
    std::swap(size_, o.size_);
    return *this;
  }
  HugeBuffer(const HugeBuffer&) = delete;
  HugeBuffer& operator=(const HugeBuffer&) = delete;

  T* data() noexcept {
    return data_;
  }
  const T* data() const noexcept {
    return data_;
  }
  std::size_t size() const noexcept {
    return size_;
  }
  bool empty() const noexcept {
    return size_ == 0;
  }
  T& operator[](std::size_t i) noexcept {
    return data_[i];
  }
  const T& operator[](std::size_t i) const noexcept {
    return data_[i];
  }

 private:
  T* data_ = nullptr;
  std::size_t size_ = 0;
};

}  // namespace emma
