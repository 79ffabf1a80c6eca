// The shared rules of apps/common for every tool: the one mapping from an error kind to the exit code
// (failure.hpp), how an activity's end is written and exits (activity.hpp), and when a device log touches its
// file (device_log.hpp).
#include "common/activity.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/device_log.hpp"
#include "common/failure.hpp"

namespace sea::apps {
namespace {

std::string read_all(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

TEST(ExitCode, AFileErrorIsThreeWhateverItIs) {
  for (auto c : {io::ErrorCode::kFileNotFound, io::ErrorCode::kParse, io::ErrorCode::kInvalid, io::ErrorCode::kIo}) {
    EXPECT_EQ(exit_code(c), kExitBadInput);
  }
  EXPECT_EQ(failure(io::Error{io::ErrorCode::kIo, "/dev/full: write failed"}).code, kExitBadInput);
}

TEST(ExitCode, LinkErrorsAreFourABadOptionTwoARefusalThreeAFaultFive) {
  EXPECT_EQ(exit_code(link::ErrorCode::kTimeout), kExitLink);
  EXPECT_EQ(exit_code(link::ErrorCode::kDisconnected), kExitLink);
  EXPECT_EQ(exit_code(link::ErrorCode::kProtocol), kExitLink);
  EXPECT_EQ(exit_code(link::ErrorCode::kInvalid), kExitUsage);
  EXPECT_EQ(exit_code(link::ErrorCode::kNack), kExitBadInput);
  EXPECT_EQ(exit_code(link::ErrorCode::kFault), kExitFault);
  const Failure f = failure(link::Error{link::ErrorCode::kTimeout, "no answer"}, "deploy: ", "; run.csv untouched");
  EXPECT_EQ(f.message, "deploy: no answer; run.csv untouched");
}

TEST(ExitCode, IdentifyOptionsAreUsageAFailedFitSixBadDataThree) {
  EXPECT_EQ(exit_code(identify::ErrorCode::kInvalidOptions), kExitUsage);
  EXPECT_EQ(exit_code(identify::ErrorCode::kNoAcceptableModel), kExitNoResult);
  EXPECT_EQ(exit_code(identify::ErrorCode::kDidNotConverge), kExitNoResult);
  EXPECT_EQ(exit_code(identify::ErrorCode::kBadData), kExitBadInput);
}

TEST(ActivityEnd, EachEndingHasItsExitCodeAndLogText) {
  EXPECT_EQ(exit_code(ActivityEnd{}), kExitOk);
  EXPECT_EQ(end_text(ActivityEnd{}), "completed");
  const ActivityEnd stopped{EndKind::kStoppedEarly, "idle after sample 999", device::Fault::kNone};
  EXPECT_EQ(exit_code(stopped), kExitLink);
  EXPECT_EQ(end_text(stopped), "stopped early: idle after sample 999");
  EXPECT_EQ(exit_code(ActivityEnd{EndKind::kFault, "watchdog", device::Fault::kWatchdog}), kExitFault);
  EXPECT_EQ(exit_code(ActivityEnd{EndKind::kSilent, "", device::Fault::kNone}), kExitLink);
  EXPECT_EQ(exit_code(ActivityEnd{EndKind::kLogFailed, "", device::Fault::kNone}), kExitBadInput);
  EXPECT_EQ(exit_code(ActivityEnd{EndKind::kInterrupted, "", device::Fault::kNone}), kExitInterrupted);
}

TEST(ActivityEnd, TheMissingCountSeparatesLinkLossesFromSamplesNeverSent) {
  EXPECT_EQ(planned_rows(4000, 1), 4000u);
  EXPECT_EQ(planned_rows(4000, 3), 1334u);  // 0, 3, ..., 3999: the last sample is a multiple of 3
  EXPECT_EQ(planned_rows(4000, 4), 1001u);  // 0, 4, ..., 3996 and the last, 3999
  EXPECT_EQ(samples_line(4000, 4000, 0), "samples: 4000 of 4000 planned in the log, 0 missing");
  EXPECT_EQ(samples_line(1243, 4000, 0),
            "samples: 1243 of 4000 planned in the log, 2757 missing (0 dropped by the link, 2757 after the activity "
            "ended early)");
  EXPECT_EQ(samples_line(3990, 4000, 10), "samples: 3990 of 4000 planned in the log, 10 missing (dropped by the link)");
  EXPECT_EQ(samples_line(2500, 0, 0), "samples: 2500 in the log, 0 missing");
}

TEST(DeviceLog, DoesNotTouchTheFileBeforeItIsOpened) {
  const std::string path = ::testing::TempDir() + "/device_log_untouched.csv";
  { std::ofstream(path) << "a good log\n"; }
  {
    DeviceLog log(path, true);
    log.meta("tool", "test");
    EXPECT_TRUE(log.close("not started").has_value());
  }
  EXPECT_EQ(read_all(path), "a good log\n");
  std::filesystem::remove(path);
}

TEST(DeviceLog, ARefusedActivityUnderForceKeepsTheOldLog) {
  // --force, the log opened after the handshake, then the device refuses the start: no sample was logged, so
  // the last good log is not replaced by one that says "not started".
  const std::string path = ::testing::TempDir() + "/device_log_refused.csv";
  { std::ofstream(path) << "a good log\n"; }
  {
    DeviceLog log(path, true);
    log.meta("tool", "test");
    ASSERT_TRUE(log.open({{"t", io::CsvColumn::kFloat64}}).has_value());
    EXPECT_TRUE(log.close("not started: run refused").has_value());
  }
  EXPECT_EQ(read_all(path), "a good log\n");
  {
    DeviceLog log(path, true);
    ASSERT_TRUE(log.open({{"t", io::CsvColumn::kFloat64}}).has_value());
    EXPECT_TRUE(log.row({0.5}));
    EXPECT_TRUE(log.close("completed").has_value());
  }
  EXPECT_EQ(read_all(path), "# log_version: 2\nt\n0.5\n# end: completed\n");
  std::filesystem::remove(path);
}

TEST(DeviceLog, WritesItsMetadataHeaderRowsAndClosingEndLine) {
  const std::string path = ::testing::TempDir() + "/device_log_written.csv";
  std::filesystem::remove(path);
  DeviceLog log(path, false);
  log.meta("tool", "test");
  ASSERT_TRUE(log.open({{"t", io::CsvColumn::kFloat64}}).has_value());
  EXPECT_TRUE(log.row({0.5}));
  ASSERT_TRUE(log.close("completed", {"samples: 1 in the log, 0 missing"}).has_value());
  EXPECT_EQ(read_all(path),
            "# tool: test\n# log_version: 2\nt\n0.5\n# end: completed\n# samples: 1 in the log, 0 missing\n");
  std::filesystem::remove(path);
}

TEST(DeviceLog, AFullDiskIsAnIoErrorKeptForTheEnd) {
  DeviceLog log("/dev/full", true);
  const auto r = log.open({{"t", io::CsvColumn::kFloat64}});
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error().code, io::ErrorCode::kIo);
  EXPECT_EQ(exit_code(r.error().code), kExitBadInput);
  EXPECT_FALSE(log.row({1.0}));
}

}  // namespace
}  // namespace sea::apps
