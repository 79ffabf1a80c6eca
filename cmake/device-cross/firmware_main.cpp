// A minimal "firmware" for the size check of scripts/cross-build-device.sh: one static Device
// behind a HAL of memory-mapped stand-ins. It is linked (with --gc-sections, newlib-nano, no OS)
// only to measure what the device core costs in flash and RAM on a Cortex-M4F and to prove that
// nothing in it needs the heap, exceptions or RTTI; it is not a board port (no clocks, vectors or
// drivers).
#include <cstddef>
#include <cstdint>

#include "sea/device/device.hpp"

namespace {

// Stand-ins for peripheral registers: volatile so the compiler keeps every access.
volatile float g_adc = 0.0f;
volatile float g_pwm = 0.0f;
volatile uint32_t g_timer_us = 0;
volatile uint8_t g_uart_tx = 0;
volatile uint8_t g_uart_rx = 0;
volatile bool g_uart_rx_ready = false;
volatile bool g_tick_due = false;

class BoardHal final : public sea::device::Hal {
 public:
  float read_sensor() override { return g_adc; }
  void write_actuator(float u) override { g_pwm = u; }
  uint32_t now_us() override { return g_timer_us; }
  size_t transmit(const uint8_t* data, size_t n) override {
    for (size_t i = 0; i < n; ++i) g_uart_tx = data[i];
    return n;
  }
  bool set_sample_rate_hz(uint32_t hz) override { return hz >= 50 && hz <= 10000; }
};

BoardHal g_hal;
constexpr sea::device::DeviceConfig kConfig{"sea-m4f", 10000, 12.0f, 10.0f, 100, 1000};
sea::device::Device g_device(&g_hal, kConfig);

}  // namespace

int main() {
  for (;;) {
    if (g_uart_rx_ready) {
      const uint8_t b = g_uart_rx;
      g_uart_rx_ready = false;
      g_device.receive(&b, 1);
    }
    if (g_tick_due) {
      g_tick_due = false;
      g_device.tick();
    }
  }
}
