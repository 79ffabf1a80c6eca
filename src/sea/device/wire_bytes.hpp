// Little-endian field writer and reader for the wire protocol (and anything else the device
// serialises).
//
// WireWriter appends fields to a caller-owned buffer byte by byte; WireReader reads them back.
// Floats travel as their IEEE-754 binary32 bit pattern (std::bit_cast), so the encoding does not
// depend on the host's byte order or struct layout, and no buffer is ever reinterpret_cast to a
// struct. Neither class checks bounds on its own: callers check the total size first (every message
// has a fixed or computed length), and debug builds assert.
#pragma once

#include <bit>
#include <cassert>
#include <cstddef>
#include <cstdint>

namespace sea::device {

class WireWriter {
 public:
  WireWriter(uint8_t* out, size_t cap) : out_(out), cap_(cap) {}

  void u8(uint8_t v) {
    assert(pos_ < cap_);
    out_[pos_++] = v;
  }
  void u16(uint16_t v) {
    u8(static_cast<uint8_t>(v & 0xFFu));
    u8(static_cast<uint8_t>(v >> 8));
  }
  void u32(uint32_t v) {
    for (int i = 0; i < 4; ++i) u8(static_cast<uint8_t>((v >> (8 * i)) & 0xFFu));
  }
  void f32(float v) { u32(std::bit_cast<uint32_t>(v)); }
  void bytes(const uint8_t* data, size_t n) {
    for (size_t i = 0; i < n; ++i) u8(data[i]);
  }
  size_t size() const { return pos_; }

 private:
  uint8_t* out_;
  [[maybe_unused]] size_t cap_;  // read by the assert only (not in a release build)
  size_t pos_ = 0;
};

class WireReader {
 public:
  WireReader(const uint8_t* in, size_t n) : in_(in), n_(n) {}

  uint8_t u8() {
    assert(pos_ < n_);
    return in_[pos_++];
  }
  uint16_t u16() {
    const uint16_t lo = u8();
    const uint16_t hi = u8();
    return static_cast<uint16_t>(lo | (hi << 8));
  }
  uint32_t u32() {
    uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v |= static_cast<uint32_t>(u8()) << (8 * i);
    return v;
  }
  float f32() { return std::bit_cast<float>(u32()); }
  void bytes(uint8_t* out, size_t n) {
    for (size_t i = 0; i < n; ++i) out[i] = u8();
  }
  size_t position() const { return pos_; }
  size_t remaining() const { return n_ - pos_; }

 private:
  const uint8_t* in_;
  size_t n_;
  size_t pos_ = 0;
};

}  // namespace sea::device
