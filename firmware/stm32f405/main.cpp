// The firmware's main loop: clocks, USART1, the sample tick, the I/O (board or plant in the loop),
// the IWDG, and one sea::device::Device fed with the received bytes and ticked once per sample.
//
// Everything the Device does runs here, in thread mode: the SysTick and USART1 interrupts only
// count the tick and move bytes between the UART and its rings, so receive() and tick() never
// preempt each other (the Device is not reentrant). Each pass serves one pending tick, then at most
// 64 received bytes, so a tick waits for at most one short batch (a few frames' decoding) behind it,
// and after a stall the catch-up ticks alternate with the host's bytes. A RUN_START with the jump
// detector also fills its tables in that batch (controller_prepare: O(M^2), once per run, before
// the run's first tick).
#include <cstdint>

#include "clock.hpp"
#include "io.hpp"
#include "iwdg.hpp"
#include "sample_tick.hpp"
#include "sea/device/device.hpp"
#include "usart.hpp"
#if SEA_FW_BENCH
#include "bench.hpp"
#define SEA_FW_MARK(what, entry) fw::bench_mark_##what(entry)
#else
#define SEA_FW_MARK(what, entry) ((void)0)
#endif

namespace {

class FirmwareHal final : public sea::device::Hal {
 public:
  float read_sensor() override {
    SEA_FW_MARK(read, true);
    const float y = fw::io_read_sensor();
    SEA_FW_MARK(read, false);
    return y;
  }
  void write_actuator(float u) override {
    SEA_FW_MARK(write, true);
    fw::io_write_actuator(u);
    SEA_FW_MARK(write, false);
  }
  uint32_t now_us() override { return fw::clock_us(); }
  size_t transmit(const uint8_t* data, size_t n) override {
    SEA_FW_MARK(transmit, true);
    const size_t accepted = fw::usart_write(data, n);
    SEA_FW_MARK(transmit, false);
    return accepted;
  }
  bool set_sample_rate_hz(uint32_t hz) override {
    if (!fw::sample_tick_set_rate(hz)) return false;
    return fw::io_set_rate(hz);
  }
};

constexpr uint32_t kBaud = 921600;

FirmwareHal g_hal;
sea::device::Device g_device(&g_hal, fw::io_device_config());

}  // namespace

extern "C" void firmware_main() {
  const fw::Clocks clocks = fw::clocks_init();
  fw::io_init(clocks);
  fw::usart_init(clocks.apb2_hz, kBaud);
  fw::sample_tick_init(clocks.sysclk_hz, g_device.sample_rate_hz());
  fw::iwdg_start();
#if SEA_FW_BENCH
  fw::bench_init();
#endif
  uint8_t rx[64];
  for (;;) {
    fw::iwdg_feed();
    fw::usart_service();
    bool busy = false;
    if (fw::take_tick()) {
      const sea::device::State before = g_device.state();
      fw::io_activity(before);
#if SEA_FW_BENCH
      fw::bench_tick_begin();
      g_device.tick();
      fw::bench_tick_end(before, g_device.state());
#else
      g_device.tick();
#endif
      fw::io_activity(g_device.state());
      fw::io_after_tick();
      busy = true;
    }
    // Received bytes between ticks, also between the ticks of a catch-up after a stall, so a host that
    // kept talking is heard before the watchdog's turn comes.
    const size_t n = fw::usart_read(rx, sizeof rx);
    if (n > 0) {
      g_device.receive(rx, n);
      busy = true;
    }
    if (busy) continue;
    // Sleep until the next interrupt (a tick or a byte). Interrupts are masked around the last check
    // and WFI (which still wakes on a pending one), so an interrupt between the check and WFI cannot
    // leave its tick or byte waiting for the one after it.
    __asm volatile("cpsid i" ::: "memory");
    if (!fw::tick_pending() && !fw::usart_rx_pending() && !fw::usart_tx_ready()) __asm volatile("wfi");
    __asm volatile("cpsie i" ::: "memory");
  }
}
