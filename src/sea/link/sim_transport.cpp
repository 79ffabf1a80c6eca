#include "sea/link/sim_transport.hpp"

#include <array>
#include <charconv>
#include <cmath>

#include "sea/device/protocol.hpp"

namespace sea::link {

Result<SimMisbehaviour> parse_sim_misbehaviour(std::string_view text) {
  SimMisbehaviour m;
  if (text.empty()) return m;
  if (text == "mute") {
    m.mute = true;
    return m;
  }
  const auto at = text.find('@');
  double s = -1.0;
  if (at != std::string_view::npos) {
    const std::string_view number = text.substr(at + 1);
    const auto r = std::from_chars(number.data(), number.data() + number.size(), s);
    if (r.ec != std::errc() || r.ptr != number.data() + number.size() || !std::isfinite(s) || s < 0.0) s = -1.0;
  }
  const std::string_view kind = text.substr(0, at);
  if (s >= 0.0 && kind == "stop") {
    m.stop_after_s = s;
    return m;
  }
  if (s >= 0.0 && kind == "silent") {
    m.silent_after_s = s;
    return m;
  }
  if (s >= 0.0 && kind == "deaf") {
    m.deaf_after_s = s;
    return m;
  }
  return fail(
      ErrorCode::kInvalid,
      "--sim-misbehave: expected stop@SECONDS, silent@SECONDS, deaf@SECONDS or mute, got '" + std::string(text) + "'");
}

SimTransport::SimTransport(const plant::PlantConfig& plant, const device::DeviceConfig& device, uint64_t seed)
    : sea_(plant, device, seed) {
  sea_.set_tx_capacity(0);  // unbounded: the host drains it synchronously
}

Result<std::size_t> SimTransport::write(std::span<const std::uint8_t> data) {
  const bool deaf = misbehaviour_.deaf_after_s >= 0.0 && activity_seen_ &&
                    sea_.time_s() - activity_start_s_ >= misbehaviour_.deaf_after_s;
  if (!deaf) sea_.host_write(data.data(), data.size());
  return data.size();
}

void SimTransport::misbehave() {
  const bool active = sea_.active();
  if (active && !was_active_) {
    activity_start_s_ = sea_.time_s();
    activity_seen_ = true;
  }
  was_active_ = active;
  const double into_s = sea_.time_s() - activity_start_s_;
  if (active && !stop_sent_ && misbehaviour_.stop_after_s >= 0.0 && into_s >= misbehaviour_.stop_after_s) {
    // Another host's STOP: its own sequence number (0, which this host never uses), its ACK ignored here.
    std::array<uint8_t, device::kMaxWireFrame> frame{};
    const size_t n = device::encode_message(device::StopCmd{}, 0, frame.data(), frame.size());
    sea_.host_write(frame.data(), n);
    stop_sent_ = true;
  }
  const bool silent = misbehaviour_.mute ||
                      (misbehaviour_.silent_after_s >= 0.0 && activity_seen_ && into_s >= misbehaviour_.silent_after_s);
  if (silent) sea_.discard_output();
}

Result<std::size_t> SimTransport::read(std::span<std::uint8_t> buffer, double timeout_s) {
  const double deadline_s = sea_.time_s() + timeout_s;
  for (;;) {
    misbehave();
    if (sea_.tx_pending() != 0 || sea_.time_s() >= deadline_s) break;
    sea_.step_sample();
  }
  return sea_.host_read(buffer.data(), buffer.size());
}

}  // namespace sea::link
