// The hardware abstraction: the device core's only way out.
//
// A board port implements it with registers (ADC, PWM, a microsecond timer, the UART's transmit
// buffer, flash); the virtual SEA implements it with the simulated plant. The Device never owns or
// deletes a Hal: the caller keeps it alive for the Device's lifetime. The destructor is protected
// and non-virtual (a Device never destroys its Hal, and a virtual destructor would pull operator
// delete into a heap-free firmware), so declare implementations `final`, which keeps
// -Wnon-virtual-dtor quiet.
#pragma once

#include <cstddef>
#include <cstdint>

namespace sea::device {

class Hal {
 public:
  // The sensor reading now (y, in the units of y_max).
  virtual float read_sensor() = 0;
  // Commands the actuator (u, in the units of u_max); held until the next call.
  virtual void write_actuator(float u) = 0;
  // Free-running microsecond clock (wraps at 2^32 us, ~71.6 min; the device only uses differences).
  virtual uint32_t now_us() = 0;
  // Queues bytes for the host. Returns how many were accepted. A driver should accept a whole frame
  // or none: the device counts a frame that was not accepted whole as dropped (the host's COBS
  // decoder discards a cut frame at the next delimiter, so only that frame is lost).
  virtual size_t transmit(const uint8_t* data, size_t n) = 0;
  // Reprograms the sample timer that calls Device::tick(). False if the rate is unsupported.
  virtual bool set_sample_rate_hz(uint32_t hz) = 0;
  // Optional persistent storage; the default has none.
  virtual bool storage_read(uint32_t /*addr*/, uint8_t* /*data*/, size_t /*n*/) { return false; }
  virtual bool storage_write(uint32_t /*addr*/, const uint8_t* /*data*/, size_t /*n*/) { return false; }

 protected:
  ~Hal() = default;
};

}  // namespace sea::device
