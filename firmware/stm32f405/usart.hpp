// USART1 (PA9 TX, PA10 RX, AF7; 8N1) with interrupt-driven receive and transmit ring buffers.
//
// Receive: the RXNE interrupt moves each byte into a 1 kB ring; the main loop drains it with
// usart_read(). At 921600 baud a byte arrives every ~11 us, the ring holds ~11 ms of a continuous
// stream, far more than the main loop's longest pause (one tick, < 0.2 ms). A byte that finds the
// ring full is dropped and counted (rx_overruns), as is a hardware overrun (ORE).
// Transmit: usart_write() queues a whole block or nothing (the Hal's contract: a frame is sent whole
// or counted as dropped) into a 4 kB ring and enables the TXE interrupt, which feeds the data
// register until the ring is empty. 4 kB is ~90 run-telemetry frames: ~45 ms of 1 kHz telemetry at
// 921600 baud if the host stops reading.
// QEMU 7.2's STM32F2xx USART model raises no TXE interrupt (its CR1 write only re-checks RXNEIE),
// so the main loop also calls usart_service(), which feeds the data register while it is empty; on
// silicon it finds TXE mostly clear and the interrupt does the work. Both run with interrupts
// masked against each other.
// Single producer, single consumer per ring (main loop and the USART1 interrupt); the indices are
// only ever written by one side, so no critical section is needed beyond enabling TXEIE.
#pragma once

#include <cstddef>
#include <cstdint>

namespace fw {

struct UsartStats {
  uint32_t rx_bytes;
  uint32_t rx_overruns;  // bytes lost: ring full or hardware overrun
  uint32_t tx_bytes;
  uint32_t tx_refused;  // blocks refused because the ring had no room for all of them
};

// apb2_hz: the USART1 kernel clock. baud: e.g. 921600.
void usart_init(uint32_t apb2_hz, uint32_t baud);
// Moves up to cap received bytes to out; returns how many.
size_t usart_read(uint8_t* out, size_t cap);
bool usart_rx_pending();
// Queues all n bytes, or none if they do not fit; returns n or 0.
size_t usart_write(const uint8_t* data, size_t n);
// Bytes queued for transmission.
size_t usart_tx_pending();
// Feeds the transmitter from thread mode (see above); call every main-loop pass.
void usart_service();
// Bytes are queued and the transmitter could take one now (the main loop must not sleep).
bool usart_tx_ready();
UsartStats usart_stats();

}  // namespace fw
