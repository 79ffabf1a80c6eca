#include "usart.hpp"

#include <array>

#include "regs.hpp"

namespace fw {
namespace {

using reg::at;

constexpr uint32_t kRxSize = 1024;  // powers of two: indices wrap with a mask
constexpr uint32_t kTxSize = 4096;
static_assert((kRxSize & (kRxSize - 1)) == 0 && (kTxSize & (kTxSize - 1)) == 0);

std::array<uint8_t, kRxSize> g_rx;
std::array<uint8_t, kTxSize> g_tx;
// Free-running indices (head written by the producer, tail by the consumer).
volatile uint32_t g_rx_head = 0;
volatile uint32_t g_rx_tail = 0;
volatile uint32_t g_tx_head = 0;
volatile uint32_t g_tx_tail = 0;
volatile UsartStats g_stats{};

inline void barrier() { __asm volatile("dmb" ::: "memory"); }

void gpio_af7(uint32_t pin) {
  const uint32_t base = reg::kGpioA;
  at(base + reg::kGpioModer) = (at(base + reg::kGpioModer) & ~(3u << (2 * pin))) | (2u << (2 * pin));
  at(base + reg::kGpioOspeedr) |= 3u << (2 * pin);
  const uint32_t afr = base + (pin < 8 ? reg::kGpioAfrl : reg::kGpioAfrh);
  const uint32_t shift = 4 * (pin % 8);
  at(afr) = (at(afr) & ~(0xFu << shift)) | (7u << shift);
}

// Moves queued bytes into the data register while it is empty, and turns TXEIE off once the ring is
// empty. Called from the USART1 interrupt and, with interrupts masked, from usart_service().
void feed_tx() {
  const uint32_t base = reg::kUsart1;
  uint32_t tail = g_tx_tail;
  const uint32_t head = g_tx_head;
  // One byte per TXE on silicon; an emulator empties the register at once, the bound keeps one
  // call short.
  for (int i = 0; i < 64 && tail != head && (at(base + reg::kUsartSr) & reg::kUsartSrTxe); ++i) {
    at(base + reg::kUsartDr) = g_tx[tail++ & (kTxSize - 1)];
    g_stats.tx_bytes = g_stats.tx_bytes + 1;
  }
  barrier();
  g_tx_tail = tail;
  if (tail == head) at(base + reg::kUsartCr1) &= ~reg::kUsartCr1Txeie;
}

}  // namespace

void usart_service() {
  if (g_tx_head == g_tx_tail) return;
  __asm volatile("cpsid i" ::: "memory");
  feed_tx();
  __asm volatile("cpsie i" ::: "memory");
}

bool usart_tx_ready() { return g_tx_head != g_tx_tail && (at(reg::kUsart1 + reg::kUsartSr) & reg::kUsartSrTxe) != 0; }

void usart_init(uint32_t apb2_hz, uint32_t baud) {
  gpio_af7(9);                                          // PA9  USART1_TX
  gpio_af7(10);                                         // PA10 USART1_RX
  at(reg::kGpioA + reg::kGpioPupdr) |= 1u << (2 * 10);  // pull-up on RX: an open line reads idle
  // Oversampling by 16: BRR = apb2 / baud in 1/16 steps (mantissa << 4 | fraction), rounded.
  at(reg::kUsart1 + reg::kUsartBrr) = (apb2_hz + baud / 2) / baud;
  at(reg::kUsart1 + reg::kUsartCr1) = reg::kUsartCr1Ue | reg::kUsartCr1Te | reg::kUsartCr1Re | reg::kUsartCr1Rxneie;
  // Priority 1 (the 4 implemented bits are the byte's top nibble), below SysTick's 0; enable IRQ 37.
  reg::at8(reg::kNvicIpr0 + reg::kUsart1Irq) = 0x10;
  at(reg::kNvicIser0 + 4 * (reg::kUsart1Irq / 32)) = 1u << (reg::kUsart1Irq % 32);
}

size_t usart_read(uint8_t* out, size_t cap) {
  const uint32_t head = g_rx_head;
  barrier();
  uint32_t tail = g_rx_tail;
  size_t n = 0;
  while (tail != head && n < cap) out[n++] = g_rx[tail++ & (kRxSize - 1)];
  barrier();
  g_rx_tail = tail;
  return n;
}

size_t usart_write(const uint8_t* data, size_t n) {
  const uint32_t head = g_tx_head;
  const uint32_t used = head - g_tx_tail;
  if (n > kTxSize - used) {
    g_stats.tx_refused = g_stats.tx_refused + 1;
    return 0;
  }
  for (size_t i = 0; i < n; ++i) g_tx[(head + i) & (kTxSize - 1)] = data[i];
  barrier();
  g_tx_head = head + static_cast<uint32_t>(n);
  at(reg::kUsart1 + reg::kUsartCr1) |= reg::kUsartCr1Txeie;  // the ISR is the only one to clear it
  return n;
}

bool usart_rx_pending() { return g_rx_head != g_rx_tail; }

size_t usart_tx_pending() { return g_tx_head - g_tx_tail; }

UsartStats usart_stats() {
  return UsartStats{g_stats.rx_bytes, g_stats.rx_overruns, g_stats.tx_bytes, g_stats.tx_refused};
}

}  // namespace fw

extern "C" void usart1_irq_handler() {
  using fw::reg::at;
  const uint32_t base = fw::reg::kUsart1;
  uint32_t sr = at(base + fw::reg::kUsartSr);
  if ((sr & (fw::reg::kUsartSrRxne | fw::reg::kUsartSrOre)) != 0) {
    // Reading DR after SR clears RXNE and ORE.
    const auto b = static_cast<uint8_t>(at(base + fw::reg::kUsartDr));
    if ((sr & fw::reg::kUsartSrOre) != 0) fw::g_stats.rx_overruns = fw::g_stats.rx_overruns + 1;
    const uint32_t head = fw::g_rx_head;
    if (head - fw::g_rx_tail < fw::kRxSize) {
      fw::g_rx[head & (fw::kRxSize - 1)] = b;
      fw::barrier();
      fw::g_rx_head = head + 1;
      fw::g_stats.rx_bytes = fw::g_stats.rx_bytes + 1;
    } else {
      fw::g_stats.rx_overruns = fw::g_stats.rx_overruns + 1;
    }
  }
  if ((at(base + fw::reg::kUsartCr1) & fw::reg::kUsartCr1Txeie) != 0) fw::feed_tx();
}
