#include "sea/link/serial_port.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <vector>

#include "sea/sim/pty.hpp"

namespace sea::link {
namespace {

TEST(SerialPort, KnowsTheStandardBaudRatesIncluding921600) {
  EXPECT_NE(baud_constant(115200), 0u);
  EXPECT_NE(baud_constant(921600), 0u);
  EXPECT_EQ(baud_constant(12345), 0u);
}

TEST(SerialPort, RefusesANonStandardBaudRate) {
  auto p = SerialPort::open("/dev/null", 12345);
  ASSERT_FALSE(p.has_value());
  EXPECT_EQ(p.error().code, ErrorCode::kInvalid);
}

TEST(SerialPort, RefusesAMissingPortNamingIt) {
  auto p = SerialPort::open("/dev/ttyDOESNOTEXIST9", 115200);
  ASSERT_FALSE(p.has_value());
  EXPECT_EQ(p.error().code, ErrorCode::kOpen);
  EXPECT_NE(p.error().message.find("/dev/ttyDOESNOTEXIST9"), std::string::npos);
}

TEST(SerialPort, RefusesAFileThatIsNotATerminal) {
  auto p = SerialPort::open("/dev/null", 115200);
  ASSERT_FALSE(p.has_value());
  EXPECT_EQ(p.error().code, ErrorCode::kOpen);
}

TEST(SerialPort, MovesBytesBothWaysOverAPty) {
  auto pty = sim::Pty::open();
  ASSERT_TRUE(pty.has_value()) << pty.error().message;
  auto port = SerialPort::open(pty->slave_path(), 921600);
  ASSERT_TRUE(port.has_value()) << port.error().message;
  // All 256 byte values, zeros and line-editing characters included, arrive unchanged (raw mode).
  std::vector<uint8_t> all(256);
  for (int i = 0; i < 256; ++i) all[i] = static_cast<uint8_t>(i);
  ASSERT_EQ(::write(pty->master_fd(), all.data(), all.size()), 256);
  std::vector<uint8_t> got;
  std::array<uint8_t, 512> buf{};
  for (int i = 0; i < 50 && got.size() < 256; ++i) {
    auto n = (*port)->read(buf, 0.1);
    ASSERT_TRUE(n.has_value()) << n.error().message;
    got.insert(got.end(), buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(*n));
  }
  EXPECT_EQ(got, all);
  ASSERT_TRUE((*port)->write(all).has_value());
  std::vector<uint8_t> back;
  for (int i = 0; i < 100 && back.size() < 256; ++i) {
    ssize_t n = ::read(pty->master_fd(), buf.data(), buf.size());
    if (n > 0)
      back.insert(back.end(), buf.begin(), buf.begin() + n);
    else
      ::usleep(1000);
  }
  EXPECT_EQ(back, all);
}

TEST(SerialPort, ReadTimesOutWithZeroBytes) {
  auto pty = sim::Pty::open();
  ASSERT_TRUE(pty.has_value());
  auto port = SerialPort::open(pty->slave_path(), 115200);
  ASSERT_TRUE(port.has_value());
  std::array<uint8_t, 16> buf{};
  auto n = (*port)->read(buf, 0.01);
  ASSERT_TRUE(n.has_value());
  EXPECT_EQ(*n, 0u);
}

TEST(SerialPort, LocksThePortAgainstASecondOpen) {
  auto pty = sim::Pty::open();
  ASSERT_TRUE(pty.has_value());
  auto first = SerialPort::open(pty->slave_path(), 115200);
  ASSERT_TRUE(first.has_value());
  auto second = SerialPort::open(pty->slave_path(), 115200);
  ASSERT_FALSE(second.has_value());
  EXPECT_EQ(second.error().code, ErrorCode::kBusy);
}

TEST(SerialPort, ReportsADisconnectWhenTheOtherSideCloses) {
  auto pty = sim::Pty::open();
  ASSERT_TRUE(pty.has_value());
  auto port = SerialPort::open(pty->slave_path(), 115200);
  ASSERT_TRUE(port.has_value());
  *pty = sim::Pty::open().value();  // closes the original master
  std::array<uint8_t, 16> buf{};
  auto n = (*port)->read(buf, 0.1);
  ASSERT_FALSE(n.has_value());
  EXPECT_EQ(n.error().code, ErrorCode::kDisconnected);
}

}  // namespace
}  // namespace sea::link
