// The device core must not touch the heap while it runs: receive() and tick() in every state.
#include <gtest/gtest.h>

#include <array>
#include <vector>

#include "allocation_counter.hpp"
#include "device_support.hpp"
#include "sea/device/crc.hpp"
#include "sea/device/device.hpp"

namespace sea::device {
namespace {

using testing::allocation_count;

// A HAL that records into fixed storage, so that it allocates nothing itself.
class StaticHal final : public Hal {
 public:
  float read_sensor() override { return y; }
  void write_actuator(float u) override { last_u = u; }
  uint32_t now_us() override { return now; }
  size_t transmit(const uint8_t* data, size_t n) override {
    for (size_t i = 0; i < n; ++i) ring[(bytes + i) % ring.size()] = data[i];
    bytes += n;
    return n;
  }
  bool set_sample_rate_hz(uint32_t) override { return true; }

  float y = 0.1f;
  float last_u = 0.0f;
  uint32_t now = 0;
  size_t bytes = 0;
  std::array<uint8_t, 4096> ring{};
};

TEST(DeviceAllocation, TheAllocationCounterSeesAnAllocation) {
  const uint64_t before = allocation_count();
  static int* volatile sink = nullptr;  // volatile: the compiler may not elide the new/delete pair
  sink = new int(3);
  EXPECT_EQ(allocation_count(), before + 1);
  delete sink;
}

TEST(DeviceAllocation, ReceiveAndTickNeverAllocateWhileExcitingOrRunning) {
  StaticHal hal;
  Device dev(&hal, testing::test_config());
  testing::FakeHal scratch;
  testing::Host host(&scratch);

  // Every byte the host will send, built before counting starts.
  ChirpStartCmd chirp;
  chirp.chirp = testing::short_chirp();
  chirp.chirp.duration_s = 0.5f;
  const std::vector<uint8_t> hello = host.command(HelloCmd{});
  const std::vector<uint8_t> start = host.command(chirp);
  const std::vector<uint8_t> ping = host.command(PingCmd{});
  const std::vector<uint8_t> stop = host.command(StopCmd{});
  const std::vector<uint8_t> blob = testing::test_controller_blob();
  std::vector<std::vector<uint8_t>> upload;
  for (size_t off = 0; off < blob.size(); off += kMaxParamChunk) {
    ParamWriteCmd w;
    w.offset = static_cast<uint16_t>(off);
    w.n = static_cast<uint8_t>(std::min(kMaxParamChunk, blob.size() - off));
    std::copy_n(blob.begin() + static_cast<std::ptrdiff_t>(off), w.n, w.bytes.begin());
    upload.push_back(host.command(w));
  }
  const uint32_t hash = crc32_ieee(blob.data(), blob.size());
  upload.push_back(host.command(ParamCommitCmd{static_cast<uint16_t>(blob.size()), hash}));
  upload.push_back(host.command(ParamReadCmd{0, 48}));
  RunStartCmd run;
  run.param_hash = hash;
  run.reference = ReferenceParams{ReferenceKind::kSine, 0.5f, 2.0f, 0.0f, 0.0f, 0.0f};
  const std::vector<uint8_t> run_start = host.command(run);
  const std::vector<uint8_t> garbage = {0x55, 0x12, 0x00, 0x07, 0x00};

  const auto tick = [&](int n) {
    for (int i = 0; i < n; ++i) {
      dev.tick();
      hal.now += 1000;
      if (i % 40 == 0) dev.receive(ping.data(), ping.size());
    }
  };

  const uint64_t before = allocation_count();
  dev.receive(hello.data(), hello.size());
  dev.receive(garbage.data(), garbage.size());
  dev.receive(start.data(), start.size());
  const State while_exciting = dev.state();
  tick(600);  // the whole chirp, its end, and idle ticks
  for (const auto& b : upload) dev.receive(b.data(), b.size());
  dev.receive(run_start.data(), run_start.size());
  tick(600);
  const State while_running = dev.state();
  dev.receive(stop.data(), stop.size());
  tick(200);  // idle, then a watchdog-free fault path:
  hal.y = 100.0f;
  tick(2);
  const uint64_t after = allocation_count();

  EXPECT_EQ(after, before) << "the device core allocated " << (after - before) << " times";
  // And it really did all of that.
  EXPECT_EQ(while_exciting, State::kExciting);
  EXPECT_EQ(while_running, State::kRunning);
  EXPECT_TRUE(dev.has_verified_params());
  EXPECT_EQ(dev.state(), State::kFault);
  EXPECT_GT(dev.stats().frames_sent, 1000u);
}

}  // namespace
}  // namespace sea::device
