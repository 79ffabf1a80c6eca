// A scripted fake of the device for Session tests (the libfranka MockServer idea): the test queues the
// bytes the "device" will send and a rule that answers frames as they are written, and inspects every frame
// the host sent. Its clock is simulated: a read that finds nothing advances it by the timeout, so retry and
// timeout tests are exact and take no wall time.
#pragma once

#include <cstdint>
#include <deque>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "sea/device/frame.hpp"
#include "sea/device/protocol.hpp"
#include "sea/link/transport.hpp"

namespace sea::link::testing {

class ScriptedPeer final : public Transport {
 public:
  // Called for each frame the host writes; may queue replies with send().
  std::function<void(const device::Frame&, ScriptedPeer&)> on_frame;

  Result<std::size_t> write(std::span<const std::uint8_t> data) override;
  Result<std::size_t> read(std::span<std::uint8_t> buffer, double timeout_s) override;
  std::string describe() const override { return "scripted"; }
  double now_s() const override { return now_s_; }

  // Queues one frame for the host to read.
  template <class M>
  void send(const M& m, uint8_t seq) {
    std::array<uint8_t, device::kMaxWireFrame> wire{};
    const size_t n = device::encode_message(m, seq, wire.data(), wire.size());
    rx_.insert(rx_.end(), wire.begin(), wire.begin() + static_cast<std::ptrdiff_t>(n));
  }
  void send_raw(const std::vector<uint8_t>& bytes) { rx_.insert(rx_.end(), bytes.begin(), bytes.end()); }
  void disconnect() { disconnected_ = true; }
  void advance(double s) { now_s_ += s; }

  // Everything the host sent, decoded.
  std::vector<device::Frame> sent;
  size_t count_sent(device::MsgId id) const;

 private:
  std::deque<uint8_t> rx_;
  device::FrameReader reader_;
  double now_s_ = 0.0;
  bool disconnected_ = false;
};

// A well-formed INFO as the real device would send it.
device::InfoMsg make_info();

}  // namespace sea::link::testing
