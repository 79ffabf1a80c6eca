// CRC checksums used by the wire protocol and the parameter upload.
//
// crc16_ccitt_false: CRC-16/CCITT-FALSE (poly 0x1021, init 0xFFFF, not reflected, xorout 0);
// published check value 0x29B1 for the ASCII bytes "123456789". Protects every frame (id + seq +
// payload).
// crc32_ieee: CRC-32/IEEE 802.3 as in zlib (poly 0x04C11DB7 reflected, init and xorout
// 0xFFFFFFFF); check value 0xCBF43926. It is the hash of an uploaded controller parameter set.
//
// Both are table driven (the tables are built at compile time and live in flash on the MCU: 512 +
// 1024 bytes); both can be computed incrementally by passing the previous result (see below).
// They detect corruption; they are not cryptographic and do not authenticate anything.
#pragma once

#include <cstddef>
#include <cstdint>

namespace sea::device {

inline constexpr uint16_t kCrc16Init = 0xFFFF;
inline constexpr uint16_t kCrc16Check = 0x29B1;       // crc16_ccitt_false("123456789")
inline constexpr uint32_t kCrc32Check = 0xCBF43926u;  // crc32_ieee("123456789")

// CRC-16/CCITT-FALSE of data[0..n). Continue a running CRC by passing the previous value as `crc`.
uint16_t crc16_ccitt_false(const uint8_t* data, size_t n, uint16_t crc = kCrc16Init);

// CRC-32/IEEE of data[0..n). Incremental use:
//   crc32_ieee(b, nb, crc32_ieee(a, na)) == crc32_ieee(a followed by b).
uint32_t crc32_ieee(const uint8_t* data, size_t n, uint32_t previous = 0);

}  // namespace sea::device
