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

// A sim that fell this far behind its wall-clock target (the process was suspended, the machine was busy)
// resumes from now instead of running a burst of catch-up samples.
constexpr double kMaxCatchUpS = 0.25;

}  // namespace

PtyServer::PtyServer(VirtualSea* sea, Pty* pty, const ServeOptions& options)
    : sea_(sea), pty_(pty), options_(options), clock_(options.clock) {
  const bool fast = options_.clock.mode == ClockMode::kFast;
  sea_->set_tx_capacity(fast ? 0 : options_.uart_buffer_bytes);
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
    pollfd p{pty_->master_fd(), static_cast<short>(POLLIN | (wire_head_ < wire_.size() ? POLLOUT : 0)),
             0};
    const timespec ts{static_cast<time_t>(w), static_cast<long>((w - std::floor(w)) * 1e9)};
    ::ppoll(&p, 1, &ts, nullptr);
  }
  stats_.dropped_frames = sea_->tx_dropped_frames();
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
  credit_sim_s_ = sea_->time_s();
  credit_bytes_ = 0.0;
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
  if (connected_) {
    if (auto r = write_host(); !r) return r;
  } else {
    sea_->discard_output();
  }
  stats_.dropped_frames = sea_->tx_dropped_frames();
  return {};
}

Result<void> PtyServer::read_host() {
  std::array<uint8_t, 4096> buf{};
  for (;;) {
    const ssize_t n = ::read(pty_->master_fd(), buf.data(), buf.size());
    if (n > 0) {
      sea_->host_write(buf.data(), static_cast<size_t>(n));
      stats_.bytes_in += static_cast<uint64_t>(n);
      last_rx_sim_s_ = sea_->time_s();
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
}

void PtyServer::run_samples(double wall_s) {
  const double period_s = sea_->sample_period_s();
  double target_s = 0.0;
  if (!connected_) {
    // Nobody listens: real-time pace, so an active device's watchdog fires after watchdog_ms.
    target_s = disconnected_sim_s_ + (wall_s - disconnected_wall_s_);
  } else {
    target_s = clock_.target_sim_s(wall_s, sea_->time_s(), sea_->active(), last_rx_sim_s_);
  }
  const bool fast = connected_ && options_.clock.mode == ClockMode::kFast && sea_->active();
  if (!fast && target_s - sea_->time_s() > kMaxCatchUpS) {
    // Far behind: drop the backlog of wall time instead of bursting.
    const double resume_s = sea_->time_s();
    if (connected_) {
      clock_.anchor(wall_s, resume_s);
    } else {
      disconnected_wall_s_ = wall_s;
      disconnected_sim_s_ = resume_s;
    }
    target_s = resume_s + period_s;
  }
  target_sim_s_ = target_s;
  // In fast mode, a batch between I/O turns keeps the host's commands (STOP, pings) from waiting long.
  constexpr int kFastBatch = 256;
  int steps = 0;
  while (sea_->time_s() + period_s * 0.5 <= target_s) {
    if (fast && (sea_->tx_pending() + (wire_.size() - wire_head_) >= options_.fast_high_water_bytes ||
                 steps >= kFastBatch)) {
      break;
    }
    sea_->step_sample();
    ++stats_.samples;
    ++steps;
    if (!connected_) {
      sea_->discard_output();
    } else if (!fast && sea_->tx_pending() >= options_.uart_buffer_bytes / 2) {
      // A burst of catch-up samples (the process was not scheduled for a while): drain as the UART would
      // have during those samples, so only a host that really stops reading loses telemetry.
      (void)write_host();
    }
  }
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
    const bool can_step = sea_->tx_pending() + (wire_.size() - wire_head_) <
                              options_.fast_high_water_bytes &&
                          !clock_.stalled();
    return can_step ? 0.0 : 0.0005;
  }
  // Until the next sample is due (at least 50 us, at most 2 ms so new host bytes are handled quickly).
  const bool sped_up = options_.clock.mode == ClockMode::kRealTime && connected_;
  const double speed = sped_up ? options_.clock.speed : 1.0;
  const double ahead_s = sea_->time_s() + period_s - target_sim_s_;
  return std::clamp(ahead_s / speed, 5e-5, 0.002);
}

}  // namespace sea::sim
