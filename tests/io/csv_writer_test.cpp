#include "sea/io/csv_writer.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "sea/io/csv_reader.hpp"

namespace sea::io {
namespace {

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("sea_csv_writer_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(CsvWriter, WritesMetadataHeaderAndRowsTheReaderReadsBack) {
  const std::string path = temp_path("roundtrip.csv");
  std::filesystem::remove(path);
  {
    auto w = CsvWriter::create(path);
    ASSERT_TRUE(w.has_value()) << w.error().message;
    ASSERT_TRUE(w->meta("tool", "sea-chirp 0.1.0").has_value());
    ASSERT_TRUE(w->meta("u_unit", "N, of motor force").has_value());
    ASSERT_TRUE(w->header({{"seq", CsvColumn::kInteger},
                           {"t", CsvColumn::kFloat64},
                           {"u", CsvColumn::kFloat32},
                           {"y", CsvColumn::kFloat32}})
                    .has_value());
    ASSERT_TRUE(w->row({0, 0.0, 0.1f, -2.5f}).has_value());
    ASSERT_TRUE(w->row({1, 0.001, 1.0f / 3.0f, 1e-7f}).has_value());
  }
  auto log = read_log(path);
  ASSERT_TRUE(log.has_value()) << log.error().message;
  EXPECT_EQ(log->metadata.at("tool"), "sea-chirp 0.1.0");
  EXPECT_EQ(log->metadata.at("u_unit"), "N, of motor force");
  ASSERT_EQ(log->t.size(), 2u);
  EXPECT_EQ(log->t[1], 0.001);
  EXPECT_EQ(static_cast<float>(log->u[1]), 1.0f / 3.0f) << "float32 columns read back bit-exact";
  EXPECT_EQ(static_cast<float>(log->y[1]), 1e-7f);
  EXPECT_EQ(log->seq[1], 1.0);
  std::filesystem::remove(path);
}

TEST(CsvWriter, RowsAreOnDiskAsSoonAsTheyAreWritten) {
  const std::string path = temp_path("flush.csv");
  std::filesystem::remove(path);
  auto w = CsvWriter::create(path);
  ASSERT_TRUE(w.has_value());
  ASSERT_TRUE(w->header({{"t"}, {"y"}}).has_value());
  ASSERT_TRUE(w->row({0.5, 2.0}).has_value());
  EXPECT_EQ(slurp(path), "t,y\n0.5,2\n") << "no close() yet: a crash now keeps this row";
  std::filesystem::remove(path);
}

TEST(CsvWriter, RefusesToOverwriteAnExistingFileUnlessAsked) {
  const std::string path = temp_path("exists.csv");
  { std::ofstream(path) << "precious\n"; }
  auto w = CsvWriter::create(path);
  ASSERT_FALSE(w.has_value());
  EXPECT_EQ(w.error().code, ErrorCode::kExists);
  EXPECT_NE(w.error().message.find("--force"), std::string::npos);
  EXPECT_EQ(slurp(path), "precious\n");
  auto forced = CsvWriter::create(path, {.overwrite = true});
  ASSERT_TRUE(forced.has_value());
  ASSERT_TRUE(forced->close().has_value());
  EXPECT_EQ(slurp(path), "");
  std::filesystem::remove(path);
}

// Files in the directory whose name starts with `prefix` (the writer's temporary files are ".<name>.tmp...").
int files_starting_with(const std::string& dir, const std::string& prefix) {
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.path().filename().string().rfind(prefix, 0) == 0) ++n;
  }
  return n;
}

TEST(CsvWriter, KeepsTheOldFileUntilTheFirstRowWhenAskedTo) {
  const std::string dir = temp_path("keep_dir");
  std::filesystem::create_directory(dir);
  const std::string path = dir + "/run.csv";
  { std::ofstream(path) << "the last good run\n"; }
  std::filesystem::permissions(path, std::filesystem::perms::owner_read | std::filesystem::perms::owner_write |
                                         std::filesystem::perms::group_read);
  auto w = CsvWriter::create(path, {.overwrite = true, .keep_old_until_first_row = true});
  ASSERT_TRUE(w.has_value()) << w.error().message;
  ASSERT_TRUE(w->meta("tool", "test").has_value());
  ASSERT_TRUE(w->header({{"t", CsvColumn::kFloat64}}).has_value());
  EXPECT_EQ(slurp(path), "the last good run\n");  // no sample yet: the old log is still there
  ASSERT_TRUE(w->row({0.25}).has_value());
  EXPECT_EQ(slurp(path), "# tool: test\nt\n0.25\n");  // the first sample: the new log took its place
  ASSERT_TRUE(w->close().has_value());
  EXPECT_EQ(
      std::filesystem::status(path).permissions() & std::filesystem::perms::all,
      std::filesystem::perms::owner_read | std::filesystem::perms::owner_write | std::filesystem::perms::group_read);
  EXPECT_EQ(files_starting_with(dir, ".run.csv.tmp"), 0);
  std::filesystem::remove_all(dir);
}

TEST(CsvWriter, AWriterThatNeverWroteARowLeavesTheOldFileAndNoTemporary) {
  const std::string dir = temp_path("keep_dir_norow");
  std::filesystem::create_directory(dir);
  const std::string path = dir + "/run.csv";
  { std::ofstream(path) << "the last good run\n"; }
  {
    auto w = CsvWriter::create(path, {.overwrite = true, .keep_old_until_first_row = true});
    ASSERT_TRUE(w.has_value()) << w.error().message;
    ASSERT_TRUE(w->header({{"t", CsvColumn::kFloat64}}).has_value());
    ASSERT_TRUE(w->comment("end: not started").has_value());
    ASSERT_TRUE(w->close().has_value());
  }
  {
    auto w = CsvWriter::create(path, {.overwrite = true, .keep_old_until_first_row = true});
    ASSERT_TRUE(w.has_value());
    ASSERT_TRUE(w->header({{"t", CsvColumn::kFloat64}}).has_value());
  }  // destroyed without close()
  EXPECT_EQ(slurp(path), "the last good run\n");
  EXPECT_EQ(files_starting_with(dir, ".run.csv.tmp"), 0);
  // A new path has no old file to keep: the log is made at once, as without the option.
  const std::string fresh = dir + "/fresh.csv";
  {
    auto w = CsvWriter::create(fresh, {.overwrite = true, .keep_old_until_first_row = true});
    ASSERT_TRUE(w.has_value());
    ASSERT_TRUE(w->header({{"t", CsvColumn::kFloat64}}).has_value());
    EXPECT_EQ(slurp(fresh), "t\n");
  }
  std::filesystem::remove_all(dir);
}

TEST(CsvWriter, ReportsADirectoryThatDoesNotExist) {
  auto w = CsvWriter::create("/nonexistent-dir-sea/x.csv");
  ASSERT_FALSE(w.has_value());
  EXPECT_EQ(w.error().code, ErrorCode::kIo);
  EXPECT_NE(w.error().message.find("/nonexistent-dir-sea/x.csv"), std::string::npos);
}

TEST(CsvWriter, KeepsMetadataOnOneLine) {
  const std::string path = temp_path("newline.csv");
  std::filesystem::remove(path);
  auto w = CsvWriter::create(path);
  ASSERT_TRUE(w.has_value());
  ASSERT_TRUE(w->meta("note", "two\nlines").has_value());
  ASSERT_TRUE(w->close().has_value());
  EXPECT_EQ(slurp(path), "# note: two lines\n");
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace sea::io
