#include "sea/device/frame.hpp"

#include "sea/device/crc.hpp"

namespace sea::device {

size_t encode_frame(MsgId id, uint8_t seq, const uint8_t* payload, size_t n, uint8_t* out, size_t cap) {
  if (n > kMaxPayload) return 0;
  std::array<uint8_t, kMaxRawFrame> raw;  // filled below up to n + 4
  raw[0] = static_cast<uint8_t>(id);
  raw[1] = seq;
  for (size_t i = 0; i < n; ++i) raw[2 + i] = payload[i];
  const uint16_t crc = crc16_ccitt_false(raw.data(), n + 2);
  raw[n + 2] = static_cast<uint8_t>(crc & 0xFFu);
  raw[n + 3] = static_cast<uint8_t>(crc >> 8);
  if (cap == 0) return 0;
  const size_t m = cobs_encode(raw.data(), n + kFrameOverhead, out, cap - 1);
  if (m == 0) return 0;
  out[m] = 0;
  return m + 1;
}

FrameError parse_frame(const uint8_t* raw, size_t n, Frame* out) {
  if (n < kFrameOverhead) return FrameError::kTooShort;
  if (n > kMaxRawFrame) return FrameError::kTooLong;
  const uint16_t expected = static_cast<uint16_t>(raw[n - 2] | (raw[n - 1] << 8));
  if (crc16_ccitt_false(raw, n - 2) != expected) return FrameError::kBadCrc;
  out->id = static_cast<MsgId>(raw[0]);
  out->seq = raw[1];
  out->size = static_cast<uint8_t>(n - kFrameOverhead);
  for (size_t i = 0; i < out->size; ++i) out->payload[i] = raw[2 + i];
  return FrameError::kOk;
}

bool FrameReader::push(uint8_t byte) {
  if (!decoder_.push(byte)) return false;
  if (parse_frame(decoder_.data(), decoder_.size(), &frame_) != FrameError::kOk) {
    ++bad_;
    return false;
  }
  ++good_;
  return true;
}

}  // namespace sea::device
