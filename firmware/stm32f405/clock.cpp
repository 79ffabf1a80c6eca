#include "clock.hpp"

#include "regs.hpp"

namespace fw {
namespace {

using reg::at;

bool wait_set(uint32_t addr, uint32_t mask) {
  for (uint32_t i = 0; i < kReadyPolls; ++i) {
    if ((at(addr) & mask) != 0) return true;
  }
  return false;
}

void enable_peripheral_clocks() {
  at(reg::kRccAhb1enr) |= 0x1u;                    // GPIOA
  at(reg::kRccApb1enr) |= (1u << 1) | (1u << 3);   // TIM3, TIM5
  at(reg::kRccApb2enr) |= (1u << 4) | (1u << 8);   // USART1, ADC1
  const uint32_t readback = at(reg::kRccApb2enr);  // RM0090 7.3: delays the first access
  (void)readback;
}

}  // namespace

Clocks clocks_init() {
  const Clocks full{ClockSource::kPllHse168MHz, 168000000, 42000000, 84000000, 84000000};
  if (at(reg::kRccCr) == 0) {
    // HSION/HSIRDY read 0 although silicon sets them at reset: the RCC is not there (emulator).
    enable_peripheral_clocks();
    return Clocks{ClockSource::kEmulatorStub, full.sysclk_hz, full.apb1_hz, full.apb2_hz, full.apb1_timer_hz};
  }
  const Clocks hsi{ClockSource::kHsi16MHzNoHse, 16000000, 16000000, 16000000, 16000000};
  at(reg::kRccCr) |= reg::kRccCrHseon;
  if (!wait_set(reg::kRccCr, reg::kRccCrHserdy)) {
    at(reg::kRccCr) &= ~reg::kRccCrHseon;
    enable_peripheral_clocks();
    return hsi;
  }
  // PLL: VCO in = 8 MHz / M 8 = 1 MHz, VCO = 336 MHz, SYSCLK = VCO / 2, USB = VCO / 7 = 48 MHz.
  at(reg::kRccPllcfgr) = 8u | (336u << 6) | (0u << 16) | (1u << 22) | (7u << 24);  // PLLSRC = HSE
  at(reg::kRccCr) |= reg::kRccCrPllon;
  if (!wait_set(reg::kRccCr, reg::kRccCrPllrdy)) {
    at(reg::kRccCr) &= ~(reg::kRccCrPllon | reg::kRccCrHseon);
    enable_peripheral_clocks();
    return hsi;
  }
  // 5 wait states, prefetch, instruction and data caches before raising the clock, and read back
  // (RM0090 3.5.1: the new latency must show in FLASH_ACR before the clock goes up; at 168 MHz with
  // fewer wait states the core would fetch garbage).
  at(reg::kFlashAcr) = 5u | (1u << 8) | (1u << 9) | (1u << 10);
  if ((at(reg::kFlashAcr) & 0x7u) != 5u) {
    at(reg::kRccCr) &= ~(reg::kRccCrPllon | reg::kRccCrHseon);
    enable_peripheral_clocks();
    return hsi;
  }
  // AHB /1, APB1 /4 (PPRE1 = 101), APB2 /2 (PPRE2 = 100), then SW = PLL.
  at(reg::kRccCfgr) = (0x5u << 10) | (0x4u << 13) | 0x2u;
  for (uint32_t i = 0; i < kReadyPolls; ++i) {
    if (((at(reg::kRccCfgr) >> 2) & 0x3u) == 0x2u) {
      enable_peripheral_clocks();
      return full;
    }
  }
  at(reg::kRccCfgr) = 0;  // SWS never showed the PLL: back to HSI with no prescalers
  enable_peripheral_clocks();
  return hsi;
}

}  // namespace fw
