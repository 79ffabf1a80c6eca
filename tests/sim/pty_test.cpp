#include "sea/sim/pty.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

namespace sea::sim {
namespace {

TEST(Pty, OpensAndNamesItsSlave) {
  auto pty = Pty::open();
  ASSERT_TRUE(pty.has_value()) << pty.error().message;
  EXPECT_EQ(pty->slave_path().rfind("/dev/pts/", 0), 0u) << pty->slave_path();
  EXPECT_GE(pty->master_fd(), 0);
}

TEST(Pty, SeesAHostConnectAndLeave) {
  auto pty = Pty::open();
  ASSERT_TRUE(pty.has_value());
  EXPECT_FALSE(pty->host_connected());
  int fd = ::open(pty->slave_path().c_str(), O_RDWR | O_NOCTTY);
  ASSERT_GE(fd, 0);
  EXPECT_TRUE(pty->host_connected());
  ::close(fd);
  EXPECT_FALSE(pty->host_connected());
}

TEST(Pty, MakesAndRemovesTheSymlink) {
  const std::string link =
      (std::filesystem::temp_directory_path() / ("sea_pty_link_" + std::to_string(::getpid()))).string();
  {
    auto pty = Pty::open();
    ASSERT_TRUE(pty.has_value());
    ASSERT_TRUE(pty->make_link(link).has_value());
    EXPECT_EQ(std::filesystem::read_symlink(link).string(), pty->slave_path());
  }
  EXPECT_FALSE(std::filesystem::exists(std::filesystem::symlink_status(link)));
}

TEST(Pty, RefusesToReplaceARegularFileWithTheLink) {
  const std::string path =
      (std::filesystem::temp_directory_path() / ("sea_pty_file_" + std::to_string(::getpid()))).string();
  {
    std::FILE* f = std::fopen(path.c_str(), "w");
    std::fclose(f);
  }
  auto pty = Pty::open();
  ASSERT_TRUE(pty.has_value());
  auto r = pty->make_link(path);
  EXPECT_FALSE(r.has_value());
  EXPECT_TRUE(std::filesystem::is_regular_file(path));
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace sea::sim
