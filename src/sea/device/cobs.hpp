// Consistent Overhead Byte Stuffing (COBS): the framing of the wire protocol.
//
// COBS rewrites a block of bytes so that it contains no zero byte, at a cost of one byte per 254
// (plus one). A zero byte then marks the end of every frame on the stream, so a receiver that
// starts mid-stream, or that lost bytes, resynchronises at the next zero. cobs_encode/cobs_decode
// convert whole blocks (the delimiter is not part of the encoded block); FrameDecoder is the
// streaming receiver: push bytes as they arrive, it accumulates them in a fixed buffer and hands
// out each complete decoded block at its delimiter. Blocks that are too long for the buffer or not
// valid COBS are dropped and counted; the decoder continues with the next delimiter. It knows
// nothing about CRCs or message ids (see frame.hpp).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace sea::device {

// Largest encoded size of n input bytes (without the zero delimiter).
constexpr size_t cobs_max_encoded_size(size_t n) { return n + n / 254 + 1; }

enum class CobsError : uint8_t {
  kOk = 0,
  kOutputTooSmall,  // the decoded block does not fit the output buffer
  kZeroInInput,     // an encoded block never contains a zero byte
  kTruncated,       // a code byte points past the end of the block
  kEmpty,           // an encoded block has at least one byte
};

// Encodes in[0..n) into out (capacity cap), without the trailing delimiter. Returns the encoded
// length, or 0 if the encoding does not fit cap (cap >= cobs_max_encoded_size(n) always fits). in
// and out must not overlap.
size_t cobs_encode(const uint8_t* in, size_t n, uint8_t* out, size_t cap);

// Decodes the encoded block in[0..n) (no delimiter) into out (capacity cap); *out_n receives the
// decoded length. out may equal in (decoding in place is safe: the output never runs ahead of the
// input).
CobsError cobs_decode(const uint8_t* in, size_t n, uint8_t* out, size_t cap, size_t* out_n);

// Streaming receiver with a fixed buffer of kCapacity encoded bytes (enough for the protocol's
// largest frame).
class FrameDecoder {
 public:
  static constexpr size_t kCapacity = 64;

  // Feeds one byte. Returns true when `byte` was a delimiter that completed a valid block; the
  // decoded bytes are then in data()[0..size()) until the next call. Empty blocks (repeated
  // delimiters) are ignored silently.
  bool push(uint8_t byte);

  const uint8_t* data() const { return decoded_.data(); }
  size_t size() const { return decoded_size_; }

  // Blocks dropped since construction: longer than kCapacity or not valid COBS.
  uint32_t dropped() const { return dropped_; }

  // Forgets any partial block (e.g. after the link was reopened).
  void reset();

 private:
  std::array<uint8_t, kCapacity> encoded_{};
  std::array<uint8_t, kCapacity> decoded_{};
  size_t encoded_size_ = 0;
  size_t decoded_size_ = 0;
  uint32_t dropped_ = 0;
  bool overflow_ = false;  // the current block outgrew the buffer: drop it at its delimiter
};

}  // namespace sea::device
