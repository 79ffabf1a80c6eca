#include "sea/device/cobs.hpp"

namespace sea::device {

size_t cobs_encode(const uint8_t* in, size_t n, uint8_t* out, size_t cap) {
  // Each group is a code byte (1 + the number of non-zero bytes that follow it, at most 255) and
  // those bytes; a group of code < 255 stands for its bytes plus one zero, except for the last
  // group of the block.
  if (cap == 0) return 0;
  size_t code_pos = 0;
  size_t w = 1;
  uint8_t code = 1;
  for (size_t i = 0; i < n; ++i) {
    if (in[i] == 0) {
      out[code_pos] = code;
      code_pos = w++;
      code = 1;
      if (code_pos >= cap) return 0;
      continue;
    }
    if (w >= cap) return 0;
    out[w++] = in[i];
    ++code;
    if (code == 0xFF) {
      out[code_pos] = code;
      code_pos = w++;
      code = 1;
      // Standard form: a block that ends right after a full group still gets a final code byte (1).
      if (code_pos >= cap) return 0;
    }
  }
  out[code_pos] = code;
  return w;
}

CobsError cobs_decode(const uint8_t* in, size_t n, uint8_t* out, size_t cap, size_t* out_n) {
  *out_n = 0;
  if (n == 0) return CobsError::kEmpty;
  size_t r = 0;
  size_t w = 0;
  while (r < n) {
    const uint8_t code = in[r++];
    if (code == 0) return CobsError::kZeroInInput;
    const size_t run = static_cast<size_t>(code) - 1;
    if (r + run > n) return CobsError::kTruncated;
    for (size_t i = 0; i < run; ++i) {
      if (in[r] == 0) return CobsError::kZeroInInput;
      if (w >= cap) return CobsError::kOutputTooSmall;
      out[w++] = in[r++];
    }
    // The implicit zero after a group, unless the group is full (code 255) or the block ends here.
    if (code != 0xFF && r < n) {
      if (w >= cap) return CobsError::kOutputTooSmall;
      out[w++] = 0;
    }
  }
  *out_n = w;
  return CobsError::kOk;
}

bool FrameDecoder::push(uint8_t byte) {
  if (byte != 0) {
    if (encoded_size_ < encoded_.size()) {
      encoded_[encoded_size_++] = byte;
    } else {
      overflow_ = true;  // the whole block is dropped at its delimiter
    }
    return false;
  }
  // Delimiter: the block is complete.
  const size_t n = encoded_size_;
  const bool overflow = overflow_;
  encoded_size_ = 0;
  overflow_ = false;
  decoded_size_ = 0;
  if (n == 0 && !overflow) return false;  // repeated delimiter (an idle line, or a sender's leading zero)
  if (overflow) {
    ++dropped_;
    return false;
  }
  size_t out_n = 0;
  if (cobs_decode(encoded_.data(), n, decoded_.data(), decoded_.size(), &out_n) != CobsError::kOk) {
    ++dropped_;
    return false;
  }
  decoded_size_ = out_n;
  return true;
}

void FrameDecoder::reset() {
  encoded_size_ = 0;
  decoded_size_ = 0;
  overflow_ = false;
}

}  // namespace sea::device
