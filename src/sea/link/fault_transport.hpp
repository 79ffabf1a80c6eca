// A Transport that damages the byte stream of another one, for testing what the Session does on a bad link:
//
//   FaultOptions f{.byte_corrupt_rate = 1e-3, .frame_drop_rate = 1e-3, .seed = 7};
//   Session s(std::make_unique<FaultTransport>(std::move(inner), f));
//
// Both directions (host -> device on write(), device -> host on read()) get, independently and at the set
// rates: bytes dropped, corrupted (xor with a random non-zero value), duplicated; whole frames (up to and
// including a 0x00 delimiter) dropped, duplicated or delayed by frame_delay_s (delivered after the frames
// behind them: a late, out-of-order frame); the stream stalled for stall_s (every later byte waits; order
// kept). cut_at_s cuts the link at that time of the inner transport's clock: from then on read() and
// write() fail with kDisconnected. The faults come from a seeded generator, so a test is reproducible; the
// clock is the inner transport's (simulated for `--port sim`, so a test never waits on the wall clock).
// stats() counts what was done, for the test to compare with what the Session reports.
//
// What it does not do: model a particular physical link (bit errors are per byte, not per bit), or
// reorder bytes inside a frame.
#pragma once

#include <cstdint>
#include <deque>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "sea/link/transport.hpp"

namespace sea::link {

struct FaultOptions {
  // Per byte.
  double byte_drop_rate = 0.0;
  double byte_corrupt_rate = 0.0;
  double byte_duplicate_rate = 0.0;
  double stall_rate = 0.0;  // the stream stops for stall_s at this byte
  double stall_s = 0.05;
  // Per frame (bytes up to a 0x00 delimiter).
  double frame_drop_rate = 0.0;
  double frame_duplicate_rate = 0.0;
  double frame_delay_rate = 0.0;
  double frame_delay_s = 0.02;
  // The link is cut (both directions fail with kDisconnected) at this inner-clock time; < 0: never.
  double cut_at_s = -1.0;
  bool host_to_device = true;  // damage what the host writes
  bool device_to_host = true;  // damage what the host reads
  uint64_t seed = 1;

  // An error rate `rate` per byte and per frame, both directions: each byte is dropped, corrupted or
  // duplicated with probability rate / 3 each, and each frame dropped, duplicated or delayed likewise.
  static FaultOptions uniform(double rate, uint64_t seed);
  // Errors: kInvalid naming the field (a rate outside [0, 1], a negative time).
  Result<void> validate() const;
};

struct FaultStats {
  uint64_t bytes_passed = 0;  // bytes delivered (both directions, duplicates included)
  uint64_t bytes_dropped = 0;
  uint64_t bytes_corrupted = 0;
  uint64_t bytes_duplicated = 0;
  uint64_t stalls = 0;
  uint64_t frames_dropped = 0;
  uint64_t frames_duplicated = 0;
  uint64_t frames_delayed = 0;
  bool cut = false;
  uint64_t damaged() const {
    return bytes_dropped + bytes_corrupted + bytes_duplicated + frames_dropped + frames_duplicated + frames_delayed;
  }
};

class FaultTransport final : public Transport {
 public:
  // options must validate() (asserted).
  FaultTransport(std::unique_ptr<Transport> inner, const FaultOptions& options);

  // Errors: those of the inner transport; kDisconnected once the link is cut.
  Result<std::size_t> write(std::span<const std::uint8_t> data) override;
  Result<std::size_t> read(std::span<std::uint8_t> buffer, double timeout_s) override;
  std::string describe() const override { return inner_->describe(); }
  double now_s() const override { return inner_->now_s(); }

  const FaultStats& stats() const { return stats_; }
  Transport& inner() { return *inner_; }

 private:
  struct Held {
    double release_s;
    std::vector<uint8_t> bytes;
  };
  // One direction: bytes in, damage, and a queue of what is due when.
  struct Direction {
    bool enabled = true;
    std::vector<uint8_t> frame;  // the frame being assembled (up to its delimiter)
    std::deque<Held> queue;      // in release order for stalls; delayed frames overtake nothing
    double stalled_until_s = 0.0;
  };
  bool chance(double rate);
  void damage(Direction& d, const uint8_t* data, size_t n);
  void finish_frame(Direction& d);
  void enqueue(Direction& d, std::vector<uint8_t> bytes, double release_s);
  // Moves what is due from d's queue to out (in release order).
  void release(Direction& d, std::vector<uint8_t>* out);
  double next_release_s(const Direction& d) const;
  bool cut_now();
  Result<void> flush_to_device();

  std::unique_ptr<Transport> inner_;
  FaultOptions options_;
  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
  FaultStats stats_;
  Direction to_device_;
  Direction to_host_;
  std::vector<uint8_t> ready_;  // device -> host bytes released, not yet handed to read()
  std::vector<uint8_t> stage_;  // read buffer for the inner transport
};

}  // namespace sea::link
