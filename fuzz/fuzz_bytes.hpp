// The fuzz targets' reader of their input: bytes and doubles in order, zeros past the end.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>

namespace trajsim::fuzz {

class Bytes {
 public:
  Bytes(const uint8_t* data, size_t size) : data_(data), size_(size) {}
  uint8_t byte() { return pos_ < size_ ? data_[pos_++] : 0; }
  double number() {
    double x = 0;
    if (pos_ + sizeof x <= size_) {
      std::memcpy(&x, data_ + pos_, sizeof x);
      pos_ += sizeof x;
    }
    return x;
  }

 private:
  const uint8_t* data_;
  size_t size_, pos_ = 0;
};

}  // namespace trajsim::fuzz
