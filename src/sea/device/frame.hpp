// One frame of the wire protocol: [msg_id u8][seq u8][payload 0..56][crc16 LE], COBS encoded, then
// 0x00.
//
// encode_frame() builds the bytes to transmit (delimiter included); FrameReader is the receiver:
// push the bytes of the stream in any split, and it returns each frame whose COBS and
// CRC-16/CCITT-FALSE (over id, seq and payload) check out. Corrupt, truncated or oversize frames
// are dropped and counted; the next delimiter resynchronises. The message layer (protocol.hpp)
// gives meaning to id and payload; this file does not.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "sea/device/cobs.hpp"

namespace sea::device {

enum class MsgId : uint8_t;

inline constexpr size_t kMaxPayload = 56;
inline constexpr size_t kFrameOverhead = 4;                           // id, seq, crc16
inline constexpr size_t kMaxRawFrame = kMaxPayload + kFrameOverhead;  // 60 bytes before COBS
// Largest frame on the wire: COBS of 60 bytes plus the delimiter.
inline constexpr size_t kMaxWireFrame = cobs_max_encoded_size(kMaxRawFrame) + 1;
static_assert(kMaxWireFrame <= 64, "a frame must fit one 64-byte USB packet");
static_assert(cobs_max_encoded_size(kMaxRawFrame) <= FrameDecoder::kCapacity);

// Bytes on the wire for a payload of n bytes, worst case (delimiter included).
constexpr size_t wire_frame_size(size_t payload_n) { return cobs_max_encoded_size(payload_n + kFrameOverhead) + 1; }

struct Frame {
  MsgId id{};
  uint8_t seq = 0;
  uint8_t size = 0;  // payload bytes
  std::array<uint8_t, kMaxPayload> payload{};
};

enum class FrameError : uint8_t { kOk = 0, kTooShort, kTooLong, kBadCrc };

// Builds the wire bytes of one frame into out (cap >= kMaxWireFrame always suffices). Returns the
// number of bytes including the trailing 0x00, or 0 if n > kMaxPayload or cap is too small.
size_t encode_frame(MsgId id, uint8_t seq, const uint8_t* payload, size_t n, uint8_t* out, size_t cap);

// Checks and splits a COBS-decoded frame (no delimiter): length, CRC, then id/seq/payload into
// *out.
FrameError parse_frame(const uint8_t* raw, size_t n, Frame* out);

// Streaming receiver: COBS + CRC. Counters let a host or the device report link quality.
class FrameReader {
 public:
  // Feeds one byte; returns true when it completed a good frame, now in frame().
  bool push(uint8_t byte);
  const Frame& frame() const { return frame_; }

  uint32_t good_frames() const { return good_; }
  // Frames dropped: bad COBS or oversize (from the decoder) plus too short / bad CRC.
  uint32_t bad_frames() const { return decoder_.dropped() + bad_; }
  void reset() { decoder_.reset(); }

 private:
  FrameDecoder decoder_;
  Frame frame_{};
  uint32_t good_ = 0;
  uint32_t bad_ = 0;
};

}  // namespace sea::device
