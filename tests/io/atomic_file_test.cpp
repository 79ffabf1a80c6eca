// The one output-file policy (atomic_file.hpp): what each kind of path becomes when a tool writes to it.
// CI runs as root, where the device-node cases (issue 25, item 1) apply; elsewhere they are skipped.
#include "sea/io/atomic_file.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/un.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "sea/io/csv_writer.hpp"

namespace sea::io {
namespace {

namespace fs = std::filesystem;

class OutputPolicy : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("sea_output_policy_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::permissions(dir_, fs::perms::owner_all, fs::perm_options::add, ec);
    fs::remove_all(dir_, ec);
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  static std::string slurp(const std::string& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }
  static void put(const std::string& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }
  static mode_t mode_of(const std::string& p) {
    struct stat st {};
    EXPECT_EQ(::lstat(p.c_str(), &st), 0) << p;
    return st.st_mode;
  }
  // Only the temporary files of a failed or finished write would be left: none may be.
  std::size_t leftovers() const {
    std::size_t n = 0;
    for (const auto& e : fs::directory_iterator(dir_))
      n += e.path().filename().string().find(".tmp") != std::string::npos;
    return n;
  }

  fs::path dir_;
};

TEST_F(OutputPolicy, ANewFileGetsTheContentAndTheUmasksMode) {
  const mode_t old = ::umask(022);
  ASSERT_TRUE(write_file_atomic(path("model.json"), "{}\n").has_value());
  ::umask(old);
  EXPECT_EQ(slurp(path("model.json")), "{}\n");
  EXPECT_EQ(mode_of(path("model.json")) & 07777, 0644u);
  EXPECT_EQ(leftovers(), 0u);
}

TEST_F(OutputPolicy, AReplacedFileKeepsItsMode) {
  put(path("model.json"), "old");
  ::chmod(path("model.json").c_str(), 0600);
  ASSERT_TRUE(write_file_atomic(path("model.json"), "new").has_value());
  EXPECT_EQ(slurp(path("model.json")), "new");
  EXPECT_EQ(mode_of(path("model.json")) & 07777, 0600u);
  ::chmod(path("model.json").c_str(), 0640);
  ASSERT_TRUE(write_file_atomic(path("model.json"), "newer").has_value());
  EXPECT_EQ(mode_of(path("model.json")) & 07777, 0640u);
}

TEST_F(OutputPolicy, ASymlinkIsFollowedAndStaysALink) {
  fs::create_directories(dir_ / "models");
  put(path("models/real.json"), "old");
  ::chmod(path("models/real.json").c_str(), 0600);
  fs::create_symlink("models/real.json", dir_ / "link.json");  // relative to the link's directory
  ASSERT_TRUE(write_file_atomic(path("link.json"), "new").has_value());
  EXPECT_TRUE(S_ISLNK(mode_of(path("link.json"))));
  EXPECT_EQ(slurp(path("models/real.json")), "new");
  EXPECT_EQ(mode_of(path("models/real.json")) & 07777, 0600u);
  EXPECT_EQ(leftovers(), 0u);
  // The temporary file went beside the final target (the rename is within its directory).
  for (const auto& e : fs::directory_iterator(dir_ / "models")) {
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
  }
}

TEST_F(OutputPolicy, AChainOfLinksAndADanglingLinkReachTheFinalTarget) {
  fs::create_symlink("b.json", dir_ / "a.json");
  fs::create_symlink("c.json", dir_ / "b.json");  // c.json does not exist yet
  ASSERT_TRUE(write_file_atomic(path("a.json"), "x").has_value());
  EXPECT_TRUE(S_ISLNK(mode_of(path("a.json"))));
  EXPECT_TRUE(S_ISLNK(mode_of(path("b.json"))));
  EXPECT_EQ(slurp(path("c.json")), "x");
}

TEST_F(OutputPolicy, ALinkLoopIsRefusedByName) {
  fs::create_symlink("loop2", dir_ / "loop1");
  fs::create_symlink("loop1", dir_ / "loop2");
  auto w = write_file_atomic(path("loop1"), "x");
  ASSERT_FALSE(w.has_value());
  EXPECT_NE(w.error().message.find(path("loop1") + ": too many levels of symbolic links"), std::string::npos)
      << w.error().message;
}

TEST_F(OutputPolicy, AReadOnlyFileIsRefusedByNameAndLeftAsItIs) {
  put(path("model.json"), "precious");
  ::chmod(path("model.json").c_str(), 0444);
  auto w = write_file_atomic(path("model.json"), "new");
  ASSERT_FALSE(w.has_value());
  EXPECT_EQ(w.error().code, ErrorCode::kIo);  // an output that cannot be written: exit 3
  EXPECT_NE(w.error().message.find(path("model.json") + ": is read-only (mode 0444)"), std::string::npos)
      << w.error().message;
  EXPECT_EQ(slurp(path("model.json")), "precious");
  EXPECT_EQ(mode_of(path("model.json")) & 07777, 0444u);
  EXPECT_EQ(leftovers(), 0u);
  // The same for a log, even with overwrite (--force).
  auto log = open_output_stream(path("model.json"), /*overwrite=*/true);
  ASSERT_FALSE(log.has_value());
  EXPECT_NE(log.error().message.find("is read-only"), std::string::npos) << log.error().message;
  EXPECT_EQ(slurp(path("model.json")), "precious");
}

TEST_F(OutputPolicy, ADirectoryIsRefusedByName) {
  fs::create_directories(dir_ / "out");
  auto w = write_file_atomic(path("out"), "x");
  ASSERT_FALSE(w.has_value());
  EXPECT_NE(w.error().message.find(path("out") + ": is a directory"), std::string::npos) << w.error().message;
  auto log = open_output_stream(path("out"), /*overwrite=*/true);
  ASSERT_FALSE(log.has_value());
  EXPECT_NE(log.error().message.find(path("out") + ": is a directory"), std::string::npos) << log.error().message;
  EXPECT_TRUE(fs::is_directory(dir_ / "out"));
}

TEST_F(OutputPolicy, AMissingDirectoryIsRefusedByName) {
  auto w = write_file_atomic(path("no/such/model.json"), "x");
  ASSERT_FALSE(w.has_value());
  EXPECT_NE(w.error().message.find("the directory '" + path("no/such") + "' does not exist"), std::string::npos)
      << w.error().message;
}

TEST_F(OutputPolicy, ACharacterDeviceIsWrittenInPlaceNeverReplaced) {
  // /dev/null itself: writing to it must leave it a character device (as any user).
  ASSERT_TRUE(write_file_atomic("/dev/null", "discarded").has_value());
  EXPECT_TRUE(S_ISCHR(mode_of("/dev/null")));
  fs::create_symlink("/dev/null", dir_ / "null-link");
  ASSERT_TRUE(write_file_atomic(path("null-link"), "discarded").has_value());
  EXPECT_TRUE(S_ISLNK(mode_of(path("null-link"))));
  if (::geteuid() != 0) GTEST_SKIP() << "mknod needs root (CI runs as root)";
  ASSERT_EQ(::mknod(path("n").c_str(), S_IFCHR | 0666, ::makedev(1, 3)), 0) << std::strerror(errno);
  ASSERT_TRUE(write_file_atomic(path("n"), "discarded").has_value());
  EXPECT_TRUE(S_ISCHR(mode_of(path("n"))));
  auto fd = open_output_stream(path("n"), /*overwrite=*/false);  // a device is not "an existing file"
  ASSERT_TRUE(fd.has_value()) << fd.error().message;
  ::close(*fd);
  EXPECT_TRUE(S_ISCHR(mode_of(path("n"))));
  EXPECT_EQ(leftovers(), 0u);
}

TEST_F(OutputPolicy, AFifoWithAReaderIsWrittenInPlaceAndOneWithoutIsRefused) {
  ASSERT_EQ(::mkfifo(path("pipe").c_str(), 0600), 0);
  auto none = write_file_atomic(path("pipe"), "x");  // nobody reads: refused at once, not a hang
  ASSERT_FALSE(none.has_value());
  EXPECT_NE(none.error().message.find(path("pipe") + ": a FIFO without a reader"), std::string::npos)
      << none.error().message;
  const int reader = ::open(path("pipe").c_str(), O_RDONLY | O_NONBLOCK);
  ASSERT_GE(reader, 0);
  ASSERT_TRUE(write_file_atomic(path("pipe"), "through").has_value());
  char buf[16] = {};
  EXPECT_EQ(::read(reader, buf, sizeof buf), 7);
  EXPECT_EQ(std::string(buf, 7), "through");
  ::close(reader);
  EXPECT_TRUE(S_ISFIFO(mode_of(path("pipe"))));
}

TEST_F(OutputPolicy, ASocketIsRefusedByName) {
  const int s = ::socket(AF_UNIX, SOCK_STREAM, 0);
  ASSERT_GE(s, 0);
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  const std::string p = path("sock");
  if (p.size() >= sizeof addr.sun_path) GTEST_SKIP() << "temporary path too long for a socket";
  std::memcpy(addr.sun_path, p.c_str(), p.size() + 1);
  ASSERT_EQ(::bind(s, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
  auto w = write_file_atomic(p, "x");
  ::close(s);
  ASSERT_FALSE(w.has_value());
  EXPECT_NE(w.error().message.find(p + ": is a socket"), std::string::npos) << w.error().message;
}

TEST_F(OutputPolicy, AStreamedLogFollowsTheSameRules) {
  // A link is followed: the log grows at its target, the link stays.
  fs::create_symlink("real.csv", dir_ / "run.csv");
  {
    auto w = CsvWriter::create(path("run.csv"));
    ASSERT_TRUE(w.has_value()) << w.error().message;
    ASSERT_TRUE(w->header({{"t"}, {"y"}}).has_value());
    ASSERT_TRUE(w->row({0.0, 1.0}).has_value());
  }
  EXPECT_TRUE(S_ISLNK(mode_of(path("run.csv"))));
  EXPECT_EQ(slurp(path("real.csv")), "t,y\n0,1\n");
  // An existing log needs overwrite; with it, the file keeps its mode (it is rewritten in place).
  ::chmod(path("real.csv").c_str(), 0600);
  auto again = CsvWriter::create(path("run.csv"));
  ASSERT_FALSE(again.has_value());
  EXPECT_NE(again.error().message.find("file exists (use --force to overwrite it)"), std::string::npos);
  ASSERT_TRUE(CsvWriter::create(path("run.csv"), {.overwrite = true}).has_value());
  EXPECT_EQ(mode_of(path("real.csv")) & 07777, 0600u);
  // /dev/null is written in place, without overwrite.
  auto null = CsvWriter::create("/dev/null");
  ASSERT_TRUE(null.has_value()) << null.error().message;
  EXPECT_TRUE(S_ISCHR(mode_of("/dev/null")));
}

TEST_F(OutputPolicy, TheEarlyCheckOfALogPathRefusesWhatOpeningWould) {
  EXPECT_TRUE(check_output_stream(path("new.csv"), false).has_value());
  EXPECT_FALSE(fs::exists(path("new.csv")));  // nothing created
  put(path("old.csv"), "x");
  auto exists = check_output_stream(path("old.csv"), false);
  ASSERT_FALSE(exists.has_value());
  EXPECT_EQ(exists.error().code, ErrorCode::kExists);  // the one refusal --force lifts
  EXPECT_TRUE(check_output_stream(path("old.csv"), true).has_value());
  EXPECT_TRUE(check_output_stream("/dev/null", false).has_value());  // a device is not an existing file
  fs::create_directories(dir_ / "d");
  EXPECT_FALSE(check_output_stream(path("d"), true).has_value());
}

}  // namespace
}  // namespace sea::io
