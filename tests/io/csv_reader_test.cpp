#include "sea/io/csv_reader.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace sea::io {
namespace {

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

TEST(CsvReader, ReadsMetadataHeaderAndRows) {
  const std::string text =
      "# tool: sea-chirp 0.1.0\n# sample_rate_hz: 1000\n# a free comment without key\n"
      "seq,t,u,y\n0,0.000,1.5,0.0\n1,0.001,-2e-1,+3.25\r\n\n2,0.002,0,1\n";
  auto table = parse_csv(text, "log.csv");
  ASSERT_TRUE(table) << table.error().message;
  EXPECT_EQ(table->metadata.at("tool"), "sea-chirp 0.1.0");
  EXPECT_EQ(table->metadata.at("sample_rate_hz"), "1000");
  EXPECT_EQ(table->metadata.size(), 2U);
  ASSERT_EQ(table->header.size(), 4U);
  EXPECT_EQ(table->header_line, 4);
  ASSERT_EQ(table->rows(), 3U);
  EXPECT_DOUBLE_EQ(table->columns[2][1], -0.2);
  EXPECT_DOUBLE_EQ(table->columns[3][1], 3.25);
  EXPECT_EQ(table->lines[2], 8);
}

TEST(CsvReader, SelectsColumnsByNameAndTakesSeqWhenPresent) {
  auto table = parse_csv("time,force,cmd,seq\n0,1,2,0\n0.5,3,4,1\n", "x.csv");
  ASSERT_TRUE(table);
  auto log = select_log(*table, LogColumns{"time", "cmd", "force", "seq"});
  ASSERT_TRUE(log) << log.error().message;
  EXPECT_EQ(log->u, (std::vector<double>{2, 4}));
  EXPECT_EQ(log->y, (std::vector<double>{1, 3}));
  EXPECT_EQ(log->seq, (std::vector<double>{0, 1}));
  auto noseq = parse_csv("t,u,y\n0,1,2\n", "x.csv");
  ASSERT_TRUE(noseq);
  auto log2 = select_log(*noseq);
  ASSERT_TRUE(log2);
  EXPECT_TRUE(log2->seq.empty());
}

TEST(CsvReader, MissingColumnNamesTheColumnsFound) {
  auto table = parse_csv("# x: 1\nt,u,force\n0,1,2\n", "log.csv");
  ASSERT_TRUE(table);
  auto log = select_log(*table);
  ASSERT_FALSE(log);
  EXPECT_EQ(log.error().code, ErrorCode::kInvalid);
  EXPECT_EQ(log.error().message, "log.csv line 2: no column 'y' in the header (columns found: t, u, force)");
}

TEST(CsvReader, RejectsEmptyFile) {
  auto r = parse_csv("", "e.csv");
  ASSERT_FALSE(r);
  EXPECT_TRUE(contains(r.error().message, "e.csv line 1: empty file")) << r.error().message;
  EXPECT_FALSE(parse_csv(" \n\n", "e.csv"));
}

TEST(CsvReader, RejectsHeaderOnly) {
  auto r = parse_csv("# a: b\nt,u,y\n", "h.csv");
  ASSERT_FALSE(r);
  EXPECT_TRUE(contains(r.error().message, "h.csv line 2: header only")) << r.error().message;
}

// Regression (found by tests/fuzz/csv_reader_fuzz): a header as the last line without a newline made the
// reader reserve ~2^64 doubles (std::length_error, a crash in the tools) instead of saying what is wrong.
TEST(CsvReader, RejectsAHeaderOnlyFileWithoutFinalNewline) {
  for (const std::string text : {"t,u,y", "# tool: x\nt,u,y", "t,u,y\n"}) {
    auto table = parse_csv(text, "log.csv");
    ASSERT_FALSE(table) << text;
    EXPECT_TRUE(contains(table.error().message, "header only")) << table.error().message;
  }
  auto one = parse_csv("t,u,y\n0,1,2", "log.csv");  // the last row without a newline is a row
  ASSERT_TRUE(one) << one.error().message;
  EXPECT_EQ(one->rows(), 1u);
}

TEST(CsvReader, RejectsCommentsOnly) {
  auto r = parse_csv("# a: b\n# c: d\n", "c.csv");
  ASSERT_FALSE(r);
  EXPECT_TRUE(contains(r.error().message, "no header row")) << r.error().message;
}

TEST(CsvReader, RejectsANonNumberCellNamingLineAndColumn) {
  auto r = parse_csv("t,u,y\n0,1,2\n0.001,abc,2\n", "n.csv");
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, ErrorCode::kParse);
  EXPECT_EQ(r.error().message, "n.csv line 3: column 'u': 'abc' is not a number");
  auto trailing = parse_csv("t,u,y\n0,1x,2\n", "n.csv");
  ASSERT_FALSE(trailing);
  auto empty_cell = parse_csv("t,u,y\n0,,2\n", "n.csv");
  ASSERT_FALSE(empty_cell);
  EXPECT_TRUE(contains(empty_cell.error().message, "line 2: column 'u'"));
}

TEST(CsvReader, RejectsNaNAndInfinity) {
  auto r = parse_csv("t,u,y\n0,1,2\n0.001,1,nan\n", "nan.csv");
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, ErrorCode::kInvalid);
  EXPECT_TRUE(contains(r.error().message, "nan.csv line 3: column 'y'")) << r.error().message;
  EXPECT_TRUE(contains(r.error().message, "NaN")) << r.error().message;
  EXPECT_FALSE(parse_csv("t,u,y\n0,inf,2\n", "i.csv"));
}

TEST(CsvReader, RejectsRaggedRows) {
  auto shorter = parse_csv("t,u,y\n0,1,2\n1,2\n", "r.csv");
  ASSERT_FALSE(shorter);
  EXPECT_EQ(shorter.error().message, "r.csv line 3: 2 cells, expected 3 as in the header");
  auto longer = parse_csv("t,u,y\n0,1,2,3\n", "r.csv");
  ASSERT_FALSE(longer);
  EXPECT_TRUE(contains(longer.error().message, "r.csv line 2: more cells"));
}

TEST(CsvReader, RejectsBinaryContent) {
  std::string png = "\x89PNG\r\n\x1a\n";
  png.push_back('\0');
  png += "rest";
  auto r = parse_csv(png, "plot.png");
  ASSERT_FALSE(r);
  EXPECT_TRUE(contains(r.error().message, "plot.png line 1: binary data")) << r.error().message;
  std::string nul = "t,u,y\n0,1,2\n";
  nul.push_back('\0');
  auto r2 = parse_csv(nul, "z.csv");
  ASSERT_FALSE(r2);
  EXPECT_TRUE(contains(r2.error().message, "z.csv line 3: binary data")) << r2.error().message;
}

TEST(CsvReader, AcceptsUtf8Comments) {
  auto r = parse_csv("# operator: J\xc3\xbcrgen \xe2\x80\x94 lab 2\nt,u,y\n0,1,2\n", "u.csv");
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_EQ(r->metadata.at("operator"), "J\xc3\xbcrgen \xe2\x80\x94 lab 2");
}

TEST(CsvReader, RejectsANumericHeaderAndDuplicateNames) {
  EXPECT_FALSE(parse_csv("0,1,2\n0,1,2\n", "n.csv"));
  auto dup = parse_csv("t,u,t\n0,1,2\n", "d.csv");
  ASSERT_FALSE(dup);
  EXPECT_TRUE(contains(dup.error().message, "appears twice"));
}

TEST(CsvReader, ReadsAFileAndReportsAMissingOne) {
  const auto path = std::filesystem::temp_directory_path() / "sea_csv_reader_test.csv";
  {
    std::ofstream f(path);
    f << "t,u,y\n";
    for (int i = 0; i < 1000; ++i) f << i * 0.001 << "," << (i % 7) << "," << i * 2 << "\n";
  }
  auto log = read_log(path.string());
  ASSERT_TRUE(log) << log.error().message;
  EXPECT_EQ(log->t.size(), 1000U);
  EXPECT_DOUBLE_EQ(log->y[999], 1998.0);
  std::filesystem::remove(path);
  auto missing = read_log("/nonexistent/dir/log.csv");
  ASSERT_FALSE(missing);
  EXPECT_EQ(missing.error().code, ErrorCode::kFileNotFound);
  EXPECT_TRUE(contains(missing.error().message, "/nonexistent/dir/log.csv"));
}

}  // namespace
}  // namespace sea::io

namespace sea::io {
namespace {

TEST(CsvReader, ReadLogCanUseOneColumnTwice) {
  const auto path = std::filesystem::temp_directory_path() / "sea_csv_reader_twice.csv";
  {
    std::ofstream f(path);
    f << "t,u,y\n0,1,2\n0.001,3,4\n";
  }
  auto log = read_log(path.string(), LogColumns{"t", "y", "y", "seq"});
  ASSERT_TRUE(log) << log.error().message;
  EXPECT_EQ(log->u, (std::vector<double>{2, 4}));
  EXPECT_EQ(log->y, (std::vector<double>{2, 4}));
  EXPECT_EQ(log->t, (std::vector<double>{0, 0.001}));
  EXPECT_TRUE(log->seq.empty());
  auto missing = read_log(path.string(), LogColumns{"t", "force", "y", "seq"});
  ASSERT_FALSE(missing);
  EXPECT_TRUE(missing.error().message.find("no column 'force'") != std::string::npos);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace sea::io

namespace sea::io {
namespace {

TEST(CsvReaderAsTheyCome, AcceptsATrailingDelimiterWhitespaceAndCrLf) {
  auto r = parse_csv("t, u ,y,\r\n0, 1 , 2,\r\n0.5,\t3,4 ,\r\n", "x.csv");
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_EQ(r->header, (std::vector<std::string>{"t", "u", "y"}));
  ASSERT_EQ(r->rows(), 2U);
  EXPECT_DOUBLE_EQ(r->columns[1][1], 3.0);
  EXPECT_DOUBLE_EQ(r->columns[2][1], 4.0);
  // A trailing delimiter on the rows only is accepted too; a real extra cell is not.
  EXPECT_TRUE(parse_csv("t,u,y\n0,1,2,\n", "x.csv"));
  // Quoted names (as exporters write them) and an empty trailing cell on some rows.
  auto quoted = parse_csv("\"uEst\",\"yEst\",\"Ts\",\n3.2,5.2,4,\n3.1,5.3,,\n", "q.csv");
  ASSERT_FALSE(quoted);  // the empty Ts cell of row 2 is a missing value, not a trailing delimiter
  auto q2 = parse_csv("\"uEst\",\"yEst\",\n3.2,5.2,\n3.1,5.3,\n", "q.csv");
  ASSERT_TRUE(q2) << q2.error().message;
  EXPECT_EQ(q2->header, (std::vector<std::string>{"uEst", "yEst"}));
  auto extra = parse_csv("t,u,y\n0,1,2,3\n", "x.csv");
  ASSERT_FALSE(extra);
  EXPECT_NE(extra.error().message.find("x.csv line 2: more cells"), std::string::npos) << extra.error().message;
}

TEST(CsvReaderAsTheyCome, ReadsWhitespaceSeparatedColumns) {
  auto r = parse_csv("t   u\ty\n0  1   2\n0.5\t3 4\n", "w.txt");
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_EQ(r->header, (std::vector<std::string>{"t", "u", "y"}));
  EXPECT_DOUBLE_EQ(r->columns[2][1], 4.0);
}

TEST(CsvReaderAsTheyCome, PicksColumnsByNumberAndGeneratesTimeFromTheSampleTime) {
  auto table = parse_csv("force,cmd\n1,2\n3,4\n5,6\n", "x.csv");
  ASSERT_TRUE(table);
  LogColumns cols;
  cols.input = "2";
  cols.output = "1";
  cols.sample_time_s = 0.01;
  auto log = select_log(*table, cols);
  ASSERT_TRUE(log) << log.error().message;
  EXPECT_EQ(log->u, (std::vector<double>{2, 4, 6}));
  EXPECT_EQ(log->y, (std::vector<double>{1, 3, 5}));
  ASSERT_EQ(log->t.size(), 3U);
  EXPECT_DOUBLE_EQ(log->t[2], 0.02);
  cols.input = "3";
  auto out = select_log(*table, cols);
  ASSERT_FALSE(out);
  EXPECT_NE(out.error().message.find("column number 3 is out of range (the log has 2 columns)"), std::string::npos)
      << out.error().message;
  // Without a time column and without a sample time, the message says what to give.
  cols.input = "cmd";
  cols.sample_time_s = 0.0;
  auto no_t = select_log(*table, cols);
  ASSERT_FALSE(no_t);
  EXPECT_NE(no_t.error().message.find("--sample-time-s"), std::string::npos) << no_t.error().message;
}

TEST(CsvReaderAsTheyCome, ReadsAFileWithoutHeaderWhenEveryColumnIsPickedByNumber) {
  const auto path = std::filesystem::temp_directory_path() / "sea_csv_reader_headerless.txt";
  {
    std::ofstream f(path);
    f << "0.5 1.0\n0.25 2.0\n0.125 3.0\n";
  }
  LogColumns cols;
  cols.input = "1";
  cols.output = "2";
  cols.sample_time_s = 0.08;
  auto log = read_log(path.string(), cols);
  ASSERT_TRUE(log) << log.error().message;
  EXPECT_EQ(log->u, (std::vector<double>{0.5, 0.25, 0.125}));
  EXPECT_EQ(log->y, (std::vector<double>{1.0, 2.0, 3.0}));
  EXPECT_EQ(log->lines[0], 1);
  // By name, the same file is refused with a hint.
  auto named = read_log(path.string());
  ASSERT_FALSE(named);
  EXPECT_NE(named.error().message.find("pick its columns by number"), std::string::npos) << named.error().message;
  std::filesystem::remove(path);
}

TEST(CsvReader, ReadLogTakesTheSweepColumnOfAMultiSweepLogWhenPresent) {
  const std::string text = "seq,t,u,y,sweep\n0,0,1,2,0\n1,0.001,1,2,0\n0,0,3,4,1\n";
  auto table = parse_csv(text, "two.csv");
  ASSERT_TRUE(table) << table.error().message;
  auto log = select_log(*table);
  ASSERT_TRUE(log) << log.error().message;
  EXPECT_EQ(log->sweep, (std::vector<double>{0, 0, 1}));
  LogColumns none;
  none.sweep = "";
  EXPECT_TRUE(select_log(*table, none)->sweep.empty());
  auto plain = parse_csv("seq,t,u,y\n0,0,1,2\n", "one.csv");
  ASSERT_TRUE(plain);
  EXPECT_TRUE(select_log(*plain)->sweep.empty());
}

}  // namespace
}  // namespace sea::io
