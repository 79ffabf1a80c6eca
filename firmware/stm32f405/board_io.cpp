// The real board's I/O (pin map in README.md): the SEA's potentiometer on PA1 (ADC1 channel 1) and a
// two-input H-bridge (DRV8871-style IN1/IN2) on PA6/PA7 (TIM3 channels 1 and 2, 20 kHz PWM).
//
// Units: y is the wiper voltage minus mid-supply, in volts (the pot spans 0..3.3 V over the spring's
// travel, zero deflection at mid-travel): y = (code - 2048) * 3.3 / 4096. u is the signed PWM duty,
// -1..1: u > 0 drives IN1 with duty u and holds IN2 low, u < 0 the reverse (drive/coast PWM).
#include <cmath>
#include <cstring>

#include "io.hpp"
#include "regs.hpp"

namespace fw {
namespace {

using reg::at;

constexpr uint32_t kPwmHz = 20000;
constexpr float kVoltsPerCode = 3.3f / 4096.0f;
constexpr uint32_t kAdcPolls = 2000;  // a conversion takes 96 ADC cycles (4.6 us at 21 MHz)
uint32_t g_arr = 0;
float g_last_y = 0.0f;

void gpio_mode(uint32_t port, uint32_t pin, uint32_t mode, uint32_t af) {
  at(port + reg::kGpioModer) = (at(port + reg::kGpioModer) & ~(3u << (2 * pin))) | (mode << (2 * pin));
  if (mode == 2) {
    const uint32_t afr = port + (pin < 8 ? reg::kGpioAfrl : reg::kGpioAfrh);
    const uint32_t shift = 4 * (pin % 8);
    at(afr) = (at(afr) & ~(0xFu << shift)) | (af << shift);
  }
}

}  // namespace

sea::device::DeviceConfig io_device_config() {
  sea::device::DeviceConfig c;
  std::memcpy(c.name, "stm32f405-sea", sizeof "stm32f405-sea");
  c.max_sample_rate_hz = 10000;
  c.u_max = 0.95f;  // keep 5 % off full duty (the bridge's minimum off time)
  c.y_max = 1.5f;   // 0.15 V short of either end of the pot: a runaway stops before the end stops
  c.watchdog_ms = 100;
  c.default_sample_rate_hz = 1000;
  return c;
}

void io_init(const Clocks& clocks) {
  // PA1 analog; PA6, PA7 alternate function 2 (TIM3_CH1, TIM3_CH2).
  gpio_mode(reg::kGpioA, 1, 3, 0);
  gpio_mode(reg::kGpioA, 6, 2, 2);
  gpio_mode(reg::kGpioA, 7, 2, 2);
  // ADC1: prescaler /4 (APB2 84 MHz -> 21 MHz, below the 36 MHz maximum), 12 bits, one conversion
  // of channel 1 with 84 cycles of sampling (the pot's source impedance, a few kOhm, needs > 15).
  at(reg::kAdcCcr) = 1u << 16;
  at(reg::kAdc1 + reg::kAdcCr1) = 0;
  at(reg::kAdc1 + reg::kAdcSmpr2) = 4u << (3 * 1);
  at(reg::kAdc1 + reg::kAdcSqr1) = 0;  // L = 0: one conversion
  at(reg::kAdc1 + reg::kAdcSqr3) = 1;  // SQ1 = channel 1
  at(reg::kAdc1 + reg::kAdcCr2) = reg::kAdcCr2Adon;
  // TIM3: PWM mode 1 on CH1 and CH2 with preload, ARR for 20 kHz from the APB1 timer clock.
  g_arr = clocks.apb1_timer_hz / kPwmHz - 1;
  at(reg::kTim3 + reg::kTimPsc) = 0;
  at(reg::kTim3 + reg::kTimArr) = g_arr;
  at(reg::kTim3 + reg::kTimCcmr1) = (6u << 4) | (1u << 3) | (6u << 12) | (1u << 11);
  at(reg::kTim3 + reg::kTimCcr1) = 0;
  at(reg::kTim3 + reg::kTimCcr2) = 0;
  at(reg::kTim3 + reg::kTimCcer) = (1u << 0) | (1u << 4);
  at(reg::kTim3 + reg::kTimEgr) = 1;               // load the preloaded registers
  at(reg::kTim3 + reg::kTimCr1) = (1u << 7) | 1u;  // ARPE, counter on
}

float io_read_sensor() {
  at(reg::kAdc1 + reg::kAdcCr2) = reg::kAdcCr2Adon | reg::kAdcCr2Swstart;
  for (uint32_t i = 0; i < kAdcPolls; ++i) {
    if ((at(reg::kAdc1 + reg::kAdcSr) & reg::kAdcSrEoc) != 0) {
      const auto code = static_cast<int32_t>(at(reg::kAdc1 + reg::kAdcDr) & 0xFFFu);
      g_last_y = static_cast<float>(code - 2048) * kVoltsPerCode;
      return g_last_y;
    }
  }
  // No end of conversion: a broken ADC is a sensor fault (the device latches kSensor on NaN).
  return NAN;
}

void io_write_actuator(float u) {
  if (!std::isfinite(u)) u = 0.0f;
  const float duty = std::fabs(u) > 1.0f ? 1.0f : std::fabs(u);
  const auto ccr = static_cast<uint32_t>(duty * static_cast<float>(g_arr + 1) + 0.5f);
  at(reg::kTim3 + reg::kTimCcr1) = u > 0.0f ? ccr : 0u;
  at(reg::kTim3 + reg::kTimCcr2) = u < 0.0f ? ccr : 0u;
}

void io_fault_stop() {
  // PA6/PA7 from TIM3 to general-purpose outputs at 0 (ODR first, then the mode): IN1 = IN2 = 0, coast.
  at(reg::kGpioA + reg::kGpioBsrr) = (1u << (16 + 6)) | (1u << (16 + 7));
  gpio_mode(reg::kGpioA, 6, 1, 0);
  gpio_mode(reg::kGpioA, 7, 1, 0);
}

bool io_set_rate(uint32_t /*rate_hz*/) { return true; }
void io_activity(sea::device::State /*state*/) {}
void io_after_tick() {}

}  // namespace fw
