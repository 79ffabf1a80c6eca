// The one input-file check (input_file.hpp) that every reader goes through: what a tool refuses to read, by
// name and at once (issue 25, items 6 and 11), and what it reads.
#include "sea/io/input_file.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include "sea/io/controller_json.hpp"
#include "sea/io/csv_reader.hpp"
#include "sea/io/design_config_json.hpp"
#include "sea/io/model_json.hpp"

namespace sea::io {
namespace {

namespace fs = std::filesystem;

class InputFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("sea_input_file_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string put(const std::string& name, const std::string& text) const {
    const std::string p = (dir_ / name).string();
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }
  fs::path dir_;
};

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

TEST_F(InputFile, ReadsARegularFileWithoutItsByteOrderMark) {
  auto text = read_file(put("a.json", "\xEF\xBB\xBF{\"a\": 1}\n"));
  ASSERT_TRUE(text.has_value()) << text.error().message;
  EXPECT_EQ(*text, "{\"a\": 1}\n");
}

TEST_F(InputFile, RefusesADirectoryByNameForEveryReader) {
  const std::string d = (dir_ / "adir").string();
  fs::create_directories(d);
  const std::string want = d + ": is a directory";
  auto csv = read_csv(d);
  ASSERT_FALSE(csv.has_value());
  EXPECT_TRUE(contains(csv.error().message, want + " (expected a CSV log)")) << csv.error().message;
  auto model = read_model(d);
  ASSERT_FALSE(model.has_value());
  EXPECT_TRUE(contains(model.error().message, want)) << model.error().message;
  auto controller = read_controller(d);
  ASSERT_FALSE(controller.has_value());
  EXPECT_TRUE(contains(controller.error().message, want)) << controller.error().message;
  auto config = read_design_config(d);
  ASSERT_FALSE(config.has_value());
  EXPECT_TRUE(contains(config.error().message, want)) << config.error().message;
}

TEST_F(InputFile, RefusesTheZeroDeviceAtOnce) {
  const auto t0 = std::chrono::steady_clock::now();
  auto csv = read_csv("/dev/zero");
  auto doc = read_file("/dev/zero");
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_FALSE(csv.has_value());
  ASSERT_FALSE(doc.has_value());
  EXPECT_TRUE(contains(csv.error().message, "/dev/zero: is a character device, not a file (expected a CSV log)"))
      << csv.error().message;
  EXPECT_LT(s, 0.1);  // refused from stat(), nothing read
}

TEST_F(InputFile, ReadsAFifoUpToItsEnd) {
  const std::string p = (dir_ / "pipe").string();
  ASSERT_EQ(::mkfifo(p.c_str(), 0600), 0);
  std::thread writer([&] {
    const int fd = ::open(p.c_str(), O_WRONLY);
    const std::string text = "t,u,y\n0,1,2\n0.001,1,2\n";
    (void)!::write(fd, text.data(), text.size());
    ::close(fd);
  });
  auto table = read_csv(p);
  writer.join();
  ASSERT_TRUE(table.has_value()) << table.error().message;
  EXPECT_EQ(table->rows(), 2u);
}

TEST_F(InputFile, RefusesAFileLargerThanItsBound) {
  const std::string p = put("big.json", std::string(kDocumentLimits.max_bytes + 1, ' '));
  auto text = read_file(p);
  ASSERT_FALSE(text.has_value());
  EXPECT_TRUE(contains(text.error().message, p + ": larger than 4 MiB, the most a JSON document may have"))
      << text.error().message;
}

TEST_F(InputFile, RefusesAnEndlessFifoAtTheBound) {
  ::signal(SIGPIPE, SIG_IGN);  // the writer's end breaks when the reader gives up
  const std::string p = (dir_ / "endless").string();
  ASSERT_EQ(::mkfifo(p.c_str(), 0600), 0);
  std::thread writer([&] {
    const int fd = ::open(p.c_str(), O_WRONLY);
    const std::string chunk(1 << 16, ' ');
    while (::write(fd, chunk.data(), chunk.size()) > 0) {
    }
    ::close(fd);  // the reader closed its end: EPIPE (SIGPIPE is ignored below)
  });
  auto text = read_file(p);
  ::unlink(p.c_str());
  writer.join();
  ASSERT_FALSE(text.has_value());
  EXPECT_TRUE(contains(text.error().message, "larger than 4 MiB")) << text.error().message;
}

TEST_F(InputFile, RefusesAHugeLineNamingIt) {
  const std::string p = put("wide.csv", "t,u,y\n0,1,2\n" + std::string(std::size_t{2} << 20, '1') + "\n");
  auto table = read_csv(p);
  ASSERT_FALSE(table.has_value());
  EXPECT_TRUE(contains(table.error().message, p + " line 3: a line longer than 1 MiB; expected a CSV log"))
      << table.error().message;
}

TEST_F(InputFile, RefusesBinaryDataNamingTheLine) {
  const std::string p = put("model.json", "{\"a\":\n1,\n\"b\": \"\x89PNG\"}");
  auto text = read_file(p);
  ASSERT_FALSE(text.has_value());
  EXPECT_TRUE(contains(text.error().message, p + " line 3: binary data (byte 15 is not UTF-8 text); expected a JSON "
                                                 "document"))
      << text.error().message;
}

TEST_F(InputFile, ReadsACsvThatStartsWithAByteOrderMark) {
  const std::string p = put("bom.csv", "\xEF\xBB\xBFt,u,y\n0,1,2\n0.001,1,2\n");
  auto table = read_csv(p);
  ASSERT_TRUE(table.has_value()) << table.error().message;
  EXPECT_EQ(table->header, (std::vector<std::string>{"t", "u", "y"}));
  auto parsed = parse_csv("\xEF\xBB\xBF# tool: x\nt,u,y\n0,1,2\n", "text");
  ASSERT_TRUE(parsed.has_value()) << parsed.error().message;
  EXPECT_EQ(parsed->metadata.at("tool"), "x");
}

}  // namespace
}  // namespace sea::io
