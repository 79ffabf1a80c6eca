// A bounded single-producer single-consumer ring: the handoff from a tool's telemetry thread (the producer,
// which must never wait) to the view's server thread (the consumer). push() is wait-free: when the ring is
// full it refuses the item and counts it, so a server that falls behind costs the view samples, never the
// control link a sample's time. The capacity is fixed at construction (one allocation, before the run).
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace sea::apps::view {

template <class T>
class SampleRing {
 public:
  explicit SampleRing(std::size_t capacity) : slots_(capacity + 1) {}

  // Producer only. False (and counted in dropped()) when full.
  bool push(const T& item) noexcept {
    const std::size_t head = head_.load(std::memory_order_relaxed);
    const std::size_t next = head + 1 == slots_.size() ? 0 : head + 1;
    if (next == tail_.load(std::memory_order_acquire)) {
      dropped_.fetch_add(1, std::memory_order_relaxed);
      return false;
    }
    slots_[head] = item;
    head_.store(next, std::memory_order_release);
    pushed_.fetch_add(1, std::memory_order_relaxed);
    return true;
  }

  // Consumer only: appends everything queued to `out`; returns how many.
  std::size_t drain(std::vector<T>& out) {
    std::size_t tail = tail_.load(std::memory_order_relaxed);
    const std::size_t head = head_.load(std::memory_order_acquire);
    std::size_t n = 0;
    while (tail != head) {
      out.push_back(slots_[tail]);
      tail = tail + 1 == slots_.size() ? 0 : tail + 1;
      ++n;
    }
    tail_.store(tail, std::memory_order_release);
    return n;
  }

  std::size_t capacity() const { return slots_.size() - 1; }
  uint64_t pushed() const { return pushed_.load(std::memory_order_relaxed); }
  uint64_t dropped() const { return dropped_.load(std::memory_order_relaxed); }

 private:
  std::vector<T> slots_;
  std::atomic<std::size_t> head_{0};  // next slot the producer writes
  std::atomic<std::size_t> tail_{0};  // next slot the consumer reads
  std::atomic<uint64_t> pushed_{0};
  std::atomic<uint64_t> dropped_{0};
};

}  // namespace sea::apps::view
