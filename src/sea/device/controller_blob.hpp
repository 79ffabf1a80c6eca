// The controller parameter blob: ControllerParams as the bytes PARAM_WRITE uploads and PARAM_COMMIT checks
// (its CRC-32 is the set's hash). decode() checks the layout only; validate() (controller_params.hpp) the
// content.
#pragma once

#include <cstddef>
#include <cstdint>

#include "sea/device/controller_params.hpp"
#include "sea/device/wire_fields.hpp"

namespace sea::device {

// Blob layout: magic "SC" (2 bytes), schema version u16, then the fields of ControllerParams::kFields in order,
// little-endian, floats as IEEE-754 binary32, bools and enums as one byte, arrays at their full fixed size.
// Always exactly kParamBytes long.
inline constexpr size_t kParamHeaderBytes = 4;
inline constexpr size_t kParamBytes = kParamHeaderBytes + wire_fixed_size<ControllerParams>();
static_assert(kParamBytes == 303, "the blob layout changed: bump kParamSchemaVersion and the spec");
inline constexpr size_t kMaxParamBytes = 512;
static_assert(kParamBytes <= kMaxParamBytes);

// Returns the bytes written (kParamBytes), or 0 if cap < kParamBytes.
size_t encode(const ControllerParams& p, uint8_t* buf, size_t cap);
// Decodes and checks layout (length, magic, version, enums); call validate() for the content.
ParamError decode(const uint8_t* buf, size_t n, ControllerParams* out);

}  // namespace sea::device
