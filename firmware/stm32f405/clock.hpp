// The clock tree: 168 MHz SYSCLK from an 8 MHz HSE crystal through the main PLL (M 8, N 336, P 2,
// Q 7: 48 MHz for USB), AHB 168 MHz, APB1 42 MHz (timers 84 MHz), APB2 84 MHz (timers 168 MHz),
// flash at 5 wait states (RM0090 table 10, 2.7-3.6 V).
//
// Every ready bit is polled with a bound (kReadyPolls) so a board whose crystal does not start, or
// an emulator whose RCC is a stub, does not hang in the set-up:
//  - RCC_CR reads 0 even though HSION is set at reset on silicon (reset value 0x0000XX83): the RCC is
//    an emulator stub (QEMU's netduinoplus2 maps RCC as "unimplemented", reads return 0). The PLL
//    set-up is skipped and the emulator's fixed 168 MHz core clock is assumed (QEMU 7.2 clocks the
//    STM32F405 SoC's Cortex-M4 and SysTick at 168 MHz whatever RCC says).
//  - HSE or the PLL never becomes ready on silicon: stay on the 16 MHz HSI (the reset clock) and
//    report it. The tick stays exact (SysTick's reload follows sysclk_hz) and the ADC and PWM keep
//    their rates; USART1 at 921600 baud comes out 2.1 % fast from 16 MHz (BRR 17), at the edge of
//    what USB-serial adapters accept.
#pragma once

#include <cstdint>

namespace fw {

enum class ClockSource : uint8_t {
  kPllHse168MHz,   // the board's crystal through the PLL: the normal case
  kHsi16MHzNoHse,  // HSE or PLL did not become ready: running on the internal RC
  kEmulatorStub,   // RCC registers read as zero: an emulator, assumed 168 MHz
};

struct Clocks {
  ClockSource source;
  uint32_t sysclk_hz;
  uint32_t apb1_hz;
  uint32_t apb2_hz;
  uint32_t apb1_timer_hz;
};

// Polls of a ready bit before giving up: a poll is a peripheral load, a test and a branch (7-10
// cycles), so ~0.1 s at 16 MHz; HSE start-up is typically 2 ms (the datasheet's maximum is the
// crystal's), the bound is ~50x that.
inline constexpr uint32_t kReadyPolls = 200000;

// Configures the clock tree (see above) and returns what it ended up with. Also enables the
// peripheral clocks this port uses (GPIOA, USART1, ADC1, TIM3, TIM5).
Clocks clocks_init();

}  // namespace fw
