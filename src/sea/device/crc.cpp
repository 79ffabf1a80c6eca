#include "sea/device/crc.hpp"

#include <array>

namespace sea::device {
namespace {

// Tables built at compile time: one entry per byte value, as in the classic table-driven CRC.
constexpr std::array<uint16_t, 256> make_crc16_table() {
  std::array<uint16_t, 256> t{};
  for (unsigned i = 0; i < 256; ++i) {
    unsigned c = i << 8;
    for (int b = 0; b < 8; ++b) c = (c & 0x8000u) ? ((c << 1) ^ 0x1021u) : (c << 1);
    t[i] = static_cast<uint16_t>(c & 0xFFFFu);
  }
  return t;
}

constexpr std::array<uint32_t, 256> make_crc32_table() {
  std::array<uint32_t, 256> t{};
  for (uint32_t i = 0; i < 256; ++i) {
    uint32_t c = i;
    for (int b = 0; b < 8; ++b) c = (c & 1u) ? ((c >> 1) ^ 0xEDB88320u) : (c >> 1);
    t[i] = c;
  }
  return t;
}

constexpr std::array<uint16_t, 256> kCrc16Table = make_crc16_table();
constexpr std::array<uint32_t, 256> kCrc32Table = make_crc32_table();

}  // namespace

uint16_t crc16_ccitt_false(const uint8_t* data, size_t n, uint16_t crc) {
  for (size_t i = 0; i < n; ++i) {
    const auto index = static_cast<uint8_t>((crc >> 8) ^ data[i]);
    crc = static_cast<uint16_t>((crc << 8) ^ kCrc16Table[index]);
  }
  return crc;
}

uint32_t crc32_ieee(const uint8_t* data, size_t n, uint32_t previous) {
  uint32_t c = ~previous;
  for (size_t i = 0; i < n; ++i) c = (c >> 8) ^ kCrc32Table[(c ^ data[i]) & 0xFFu];
  return ~c;
}

}  // namespace sea::device
