#include "sea/link/fault_transport.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

namespace sea::link {

FaultOptions FaultOptions::uniform(double rate, uint64_t seed) {
  FaultOptions o;
  o.byte_drop_rate = o.byte_corrupt_rate = o.byte_duplicate_rate = rate / 3.0;
  o.frame_drop_rate = o.frame_duplicate_rate = o.frame_delay_rate = rate / 3.0;
  o.seed = seed;
  return o;
}

Result<void> FaultOptions::validate() const {
  const std::pair<const char*, double> rates[] = {
      {"byte_drop_rate", byte_drop_rate},           {"byte_corrupt_rate", byte_corrupt_rate},
      {"byte_duplicate_rate", byte_duplicate_rate}, {"stall_rate", stall_rate},
      {"frame_drop_rate", frame_drop_rate},         {"frame_duplicate_rate", frame_duplicate_rate},
      {"frame_delay_rate", frame_delay_rate}};
  for (const auto& [name, r] : rates) {
    if (!(r >= 0.0 && r <= 1.0)) {
      return fail(ErrorCode::kInvalid,
                  std::string("fault injection: ") + name + " must be in [0, 1], got " + std::to_string(r));
    }
  }
  if (!(stall_s >= 0.0) || !(frame_delay_s >= 0.0) || !std::isfinite(stall_s) || !std::isfinite(frame_delay_s)) {
    return fail(ErrorCode::kInvalid, "fault injection: stall_s and frame_delay_s must be finite and >= 0");
  }
  return {};
}

FaultTransport::FaultTransport(std::unique_ptr<Transport> inner, const FaultOptions& options)
    : inner_(std::move(inner)), options_(options), rng_(options.seed), stage_(4096) {
  assert(inner_ != nullptr);
  assert(options_.validate().has_value());
  to_device_.enabled = options_.host_to_device;
  to_host_.enabled = options_.device_to_host;
}

bool FaultTransport::chance(double rate) { return rate > 0.0 && uniform_(rng_) < rate; }

bool FaultTransport::cut_now() {
  if (options_.cut_at_s >= 0.0 && inner_->now_s() >= options_.cut_at_s) stats_.cut = true;
  return stats_.cut;
}

void FaultTransport::enqueue(Direction& d, std::vector<uint8_t> bytes, double release_s) {
  // Stable: after everything due at or before release_s.
  auto at = std::upper_bound(d.queue.begin(), d.queue.end(), release_s,
                             [](double t, const Held& h) { return t < h.release_s; });
  d.queue.insert(at, Held{release_s, std::move(bytes)});
}

void FaultTransport::finish_frame(Direction& d) {
  std::vector<uint8_t> frame = std::move(d.frame);
  d.frame.clear();
  if (chance(options_.frame_drop_rate)) {
    ++stats_.frames_dropped;
    return;
  }
  const double release_s = std::max(inner_->now_s(), d.stalled_until_s);
  const bool duplicate = chance(options_.frame_duplicate_rate);
  if (chance(options_.frame_delay_rate)) {
    ++stats_.frames_delayed;
    if (duplicate) enqueue(d, frame, release_s + options_.frame_delay_s);
    enqueue(d, std::move(frame), release_s + options_.frame_delay_s);
  } else {
    if (duplicate) enqueue(d, frame, release_s);
    enqueue(d, std::move(frame), release_s);
  }
  if (duplicate) ++stats_.frames_duplicated;
}

void FaultTransport::damage(Direction& d, const uint8_t* data, size_t n) {
  for (size_t i = 0; i < n; ++i) {
    uint8_t b = data[i];
    if (chance(options_.stall_rate)) {
      ++stats_.stalls;
      d.stalled_until_s = std::max(d.stalled_until_s, inner_->now_s() + options_.stall_s);
    }
    if (chance(options_.byte_drop_rate)) {
      ++stats_.bytes_dropped;
      continue;
    }
    if (chance(options_.byte_corrupt_rate)) {
      ++stats_.bytes_corrupted;
      b = static_cast<uint8_t>(b ^ static_cast<uint8_t>(1 + rng_() % 255));
    }
    int copies = 1;
    if (chance(options_.byte_duplicate_rate)) {
      ++stats_.bytes_duplicated;
      copies = 2;
    }
    for (int c = 0; c < copies; ++c) {
      d.frame.push_back(b);
      // A corrupted byte may end a frame early, or hide its delimiter: as on a real line.
      if (b == 0x00) finish_frame(d);
    }
  }
}

void FaultTransport::release(Direction& d, std::vector<uint8_t>* out) {
  const double now = inner_->now_s();
  while (!d.queue.empty() && d.queue.front().release_s <= now) {
    out->insert(out->end(), d.queue.front().bytes.begin(), d.queue.front().bytes.end());
    d.queue.pop_front();
  }
}

double FaultTransport::next_release_s(const Direction& d) const {
  return d.queue.empty() ? std::numeric_limits<double>::infinity() : d.queue.front().release_s;
}

Result<void> FaultTransport::flush_to_device() {
  std::vector<uint8_t> due;
  release(to_device_, &due);
  if (due.empty()) return {};
  stats_.bytes_passed += due.size();
  auto w = inner_->write(due);
  if (!w) return std::unexpected(w.error());
  return {};
}

Result<std::size_t> FaultTransport::write(std::span<const std::uint8_t> data) {
  if (cut_now()) return fail(ErrorCode::kDisconnected, describe() + ": link cut (fault injection)");
  if (to_device_.enabled) {
    damage(to_device_, data.data(), data.size());
  } else {
    enqueue(to_device_, std::vector<uint8_t>(data.begin(), data.end()), inner_->now_s());
  }
  if (auto f = flush_to_device(); !f) return std::unexpected(f.error());
  return data.size();
}

Result<std::size_t> FaultTransport::read(std::span<std::uint8_t> buffer, double timeout_s) {
  const double deadline_s = inner_->now_s() + timeout_s;
  for (;;) {
    if (cut_now()) return fail(ErrorCode::kDisconnected, describe() + ": link cut (fault injection)");
    if (auto f = flush_to_device(); !f) return std::unexpected(f.error());
    release(to_host_, &ready_);
    if (!ready_.empty()) {
      const size_t k = std::min(buffer.size(), ready_.size());
      std::copy_n(ready_.begin(), k, buffer.begin());
      ready_.erase(ready_.begin(), ready_.begin() + static_cast<std::ptrdiff_t>(k));
      stats_.bytes_passed += k;
      return k;
    }
    const double now = inner_->now_s();
    const double left = deadline_s - now;
    if (left <= 0.0) return std::size_t{0};
    // Wake up for the next held frame of either direction (a delayed host frame must reach the device on
    // time even while the host only reads).
    const double next = std::min(next_release_s(to_host_), next_release_s(to_device_));
    const double wait = std::min(left, std::max(next - now, 1e-6));
    auto r = inner_->read(stage_, wait);
    if (!r) return std::unexpected(r.error());
    if (to_host_.enabled) {
      damage(to_host_, stage_.data(), *r);
    } else if (*r > 0) {
      enqueue(to_host_, std::vector<uint8_t>(stage_.begin(), stage_.begin() + static_cast<std::ptrdiff_t>(*r)), now);
    }
  }
}

}  // namespace sea::link
