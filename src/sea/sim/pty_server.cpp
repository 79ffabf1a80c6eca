#include "sea/sim/pty_server.hpp"

#include <poll.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>

namespace sea::sim {

namespace {

double wall_now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// Fast mode reads the PTY every this many ticks (a read that finds nothing costs about a microsecond,
// a tick about as much); real time reads before every tick.
constexpr int kFastReadEvery = 8;
// In fast mode, a batch between output turns.
constexpr int kFastBatch = 256;
// The least host input taken per read, whatever the output queue holds (see read_budget()).
constexpr size_t kMinReadBytes = 64;

}  // namespace

PtyServer::PtyServer(VirtualSea* sea, Pty* pty, const ServeOptions& options)
    : sea_(sea), pty_(pty), options_(options), clock_(options.clock) {
  const bool fast = options_.clock.mode == ClockMode::kFast;
  sea_->set_tx_capacity(fast ? options_.fast_queue_bytes : options_.uart_buffer_bytes);
}

Result<void> PtyServer::serve(const std::atomic<bool>& stop) {
  const double wall0 = wall_now_s();
  clock_.anchor(wall0, sea_->time_s());
  disconnected_wall_s_ = wall0;
  disconnected_sim_s_ = sea_->time_s();
  while (!stop.load(std::memory_order_relaxed)) {
    const double wall = wall_now_s();
    if (auto r = turn(wall); !r) return r;
    const double w = wait_s(wall_now_s());
    if (!connected_) {
      // The master reports POLLHUP continuously while no host has the slave open: sleep instead of polling.
      const auto ns = static_cast<long>(std::min(w, 0.005) * 1e9);
      timespec ts{0, ns};
      ::nanosleep(&ts, nullptr);
      continue;
    }
    if (w <= 0.0) continue;
    // While the output has no room for even the smallest read's replies (a host flooding commands and
    // not reading), wait for the host to read instead of spinning on its input.
    const bool choked = output_capacity() < output_pending() + 8 * kMinReadBytes;
    const short events = static_cast<short>((choked ? 0 : POLLIN) | (wire_head_ < wire_.size() ? POLLOUT : 0));
    pollfd p{pty_->master_fd(), events, 0};
    const timespec ts{static_cast<time_t>(w), static_cast<long>((w - std::floor(w)) * 1e9)};
    ::ppoll(&p, 1, &ts, nullptr);
  }
  return {};
}

void PtyServer::on_connect(double wall_s) {
  connected_ = true;
  ++stats_.connections;
  sea_->discard_output();
  wire_.clear();
  wire_head_ = 0;
  clock_.anchor(wall_s, sea_->time_s());
  last_rx_sim_s_ = sea_->time_s();
  last_rx_wall_s_ = wall_s;
  credit_sim_s_ = sea_->time_s();
  credit_bytes_ = 0.0;
  late_ = false;
}

Result<void> PtyServer::turn(double wall_s) {
  const bool host = pty_->host_connected();
  if (host && !connected_) on_connect(wall_s);
  if (!host && connected_) {
    connected_ = false;
    ++stats_.disconnects;
    disconnected_wall_s_ = wall_s;
    disconnected_sim_s_ = sea_->time_s();
  }
  if (connected_) {
    if (auto r = read_host(); !r) return r;
  }
  run_samples(wall_s);
  if (read_error_) return std::unexpected(*read_error_);
  if (connected_) {
    if (auto r = write_host(); !r) return r;
  } else {
    sea_->discard_output();
  }
  return {};
}

size_t PtyServer::output_pending() const { return sea_->tx_pending() + (wire_.size() - wire_head_); }

size_t PtyServer::output_capacity() const {
  return options_.clock.mode == ClockMode::kFast ? options_.fast_queue_bytes : options_.uart_buffer_bytes;
}

size_t PtyServer::read_budget() const {
  // Host bytes taken at once are bounded by the room for their replies (a 6-byte command can ask for a
  // 62-byte reply; 8x covers every command but PARAM_READ), so a host that floods commands while reading
  // gets its answers instead of a full queue, and by a floor, so a host that floods without reading still
  // feeds the watchdog. In fast mode the room is counted to the high-water mark, so replies to a flood
  // leave the samples their share of the queue and the activity goes on.
  const size_t pending = output_pending();
  const size_t cap =
      options_.clock.mode == ClockMode::kFast ? options_.fast_high_water_bytes : options_.uart_buffer_bytes;
  const size_t room = cap > pending ? cap - pending : 0;
  return std::clamp<size_t>(room / 8, kMinReadBytes, options_.read_budget_bytes);
}

Result<void> PtyServer::read_host() {
  std::array<uint8_t, 4096> buf{};
  size_t taken = 0;
  const size_t budget = read_budget();
  while (taken < budget) {
    const size_t want = std::min(buf.size(), budget - taken);
    const ssize_t n = ::read(pty_->master_fd(), buf.data(), want);
    if (n > 0) {
      sea_->host_write(buf.data(), static_cast<size_t>(n));
      stats_.bytes_in += static_cast<uint64_t>(n);
      taken += static_cast<size_t>(n);
      last_rx_sim_s_ = sea_->time_s();
      last_rx_wall_s_ = wall_now_s();
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && errno == EAGAIN) return {};
    if (n == 0 || errno == EIO) {
      // The last host closed the slave: a disconnect (turn() notices it through host_connected()).
      return {};
    }
    return fail(ErrorCode::kIo, std::string("reading the PTY master failed: ") + std::strerror(errno));
  }
  return {};
}

void PtyServer::run_samples(double wall_s) {
  const double period_s = sea_->sample_period_s();
  const bool fast_mode = options_.clock.mode == ClockMode::kFast;
  const auto target_now = [&]() {
    if (!connected_) return disconnected_sim_s_ + (wall_s - disconnected_wall_s_);
    return clock_.target_sim_s(wall_s, sea_->time_s(), sea_->active(), last_rx_sim_s_, last_rx_wall_s_);
  };
  double target_s = target_now();
  const bool fast = connected_ && fast_mode && sea_->active();
  const double backlog_s = target_s - sea_->time_s();
  const double speed = fast_mode ? 1.0 : std::max(1.0, options_.clock.speed);
  if (!fast && std::isfinite(backlog_s) && backlog_s > options_.catch_up_max_s * speed) {
    // Far behind the wall clock (the process was stopped or not scheduled): skip the backlog, as if
    // the clock had paused, instead of bursting through it. Counted: the device sees an overrun.
    const double resume_s = sea_->time_s();
    if (connected_) {
      clock_.anchor(wall_s, resume_s);
      ++stats_.stalls_skipped;
      stats_.skipped_s += backlog_s;
      sea_->device().note_overrun();
    } else {
      disconnected_wall_s_ = wall_s;
      disconnected_sim_s_ = resume_s;
    }
    late_ = false;
    target_s = resume_s + period_s;
  } else if (!fast && backlog_s > 2.0 * period_s) {
    if (!late_ && connected_) {
      ++stats_.stalls_caught_up;
      sea_->device().note_overrun();
    }
    late_ = true;
  } else if (!fast) {
    late_ = false;
  }
  target_sim_s_ = target_s;
  int steps = 0;
  while (sea_->time_s() + period_s * 0.5 <= target_s) {
    if (fast && (output_pending() >= options_.fast_high_water_bytes || steps >= kFastBatch)) {
      break;
    }
    if (connected_ && steps > 0 && (!fast || steps % kFastReadEvery == 0)) {
      // Host bytes that arrived during the batch reach the device before the next tick, and may
      // move the clock's lead limit on.
      const double rx_before = last_rx_sim_s_;
      if (auto r = read_host(); !r) {
        read_error_ = r.error();
        return;
      }
      if (last_rx_sim_s_ != rx_before) target_s = std::max(target_s, target_now());
    }
    const device::State before = sea_->device().state();
    sea_->step_sample();
    ++stats_.samples;
    ++steps;
    if (before != device::State::kFault && sea_->device().state() == device::State::kFault &&
        sea_->device().fault() == device::Fault::kWatchdog) {
      ++stats_.watchdog_faults;
      stats_.host_silence_at_fault_s = wall_now_s() - last_rx_wall_s_;
    }
    if (!connected_) {
      sea_->discard_output();
    } else if (!fast && sea_->tx_pending() >= options_.uart_buffer_bytes / 2) {
      // A burst of catch-up samples: drain as the UART would have during those samples, so only a
      // host that really stops reading loses telemetry.
      (void)write_host();
    }
  }
  target_sim_s_ = target_s;
}

Result<void> PtyServer::write_host() {
  const bool fast = options_.clock.mode == ClockMode::kFast;
  const bool paced = options_.baud > 0 && !fast;
  if (paced) {
    const double bytes_per_s = options_.baud / 10.0;
    credit_bytes_ += (sea_->time_s() - credit_sim_s_) * bytes_per_s;
    credit_sim_s_ = sea_->time_s();
    // A UART cannot save up idle time: allow one frame or 2 ms of bytes, whichever is larger.
    credit_bytes_ = std::min(credit_bytes_, std::max(64.0, bytes_per_s * 0.002));
  }
  for (;;) {
    if (wire_head_ == wire_.size()) {
      wire_.clear();
      wire_head_ = 0;
      size_t want = sea_->tx_pending();
      if (paced) want = std::min(want, static_cast<size_t>(std::max(0.0, credit_bytes_)));
      if (want == 0) return {};
      wire_.resize(want);
      wire_.resize(sea_->host_read(wire_.data(), want));
      if (paced) credit_bytes_ -= static_cast<double>(wire_.size());
    }
    const ssize_t n = ::write(pty_->master_fd(), wire_.data() + wire_head_, wire_.size() - wire_head_);
    if (n > 0) {
      wire_head_ += static_cast<size_t>(n);
      stats_.bytes_out += static_cast<uint64_t>(n);
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && (errno == EAGAIN || errno == EIO)) return {};  // host not reading / just left
    return fail(ErrorCode::kIo, std::string("writing the PTY master failed: ") + std::strerror(errno));
  }
}

double PtyServer::wait_s(double wall_s) const {
  (void)wall_s;
  const double period_s = sea_->sample_period_s();
  if (options_.clock.mode == ClockMode::kFast && connected_ && sea_->active()) {
    const bool can_step = output_pending() < options_.fast_high_water_bytes && !clock_.stalled();
    return can_step ? 0.0 : 0.0005;
  }
  // Until the next sample is due (at least 50 us, at most 2 ms so new host bytes are handled quickly).
  const bool sped_up = options_.clock.mode == ClockMode::kRealTime && connected_;
  const double speed = sped_up ? options_.clock.speed : 1.0;
  const double ahead_s = sea_->time_s() + period_s - target_sim_s_;
  return std::clamp(ahead_s / speed, 5e-5, 0.002);
}

}  // namespace sea::sim
