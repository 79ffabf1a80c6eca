// The log of a device activity (sea-chirp's chirp log, sea-run's run log), with one rule for when its file is
// touched: not before the device has answered. Metadata given before open() is kept in memory; open() (called
// once the handshake is done and, for sea-run, the controller verified) creates the file, over an old one only
// with --force, and writes the metadata and the header. A device that never answers therefore leaves whatever
// was at the path as it was, in both tools. An old file is replaced only once the first sample is logged (the
// writer's keep_old_until_first_row): an activity that is refused or ends before its first sample leaves the old
// log in place and its own lines go nowhere (the tool's error says why); at a new path that log is kept.
//
// Rows are flushed as they are written (csv_writer.hpp), so an interrupted activity leaves a valid CSV. The first
// write error is kept (write_error()) and later rows are dropped: the tool stops the activity and exits 3.
// close() appends the closing lines: `# end: ...` (activity.hpp end_text) and the summary.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "sea/io/csv_writer.hpp"

namespace sea::apps {

// The last metadata line of every device log: `# log_version: 2`. Version 2 logs close with `# end:`, so one
// without that line was cut off (the tool killed, the file copied while recording); a log without the key is
// older (or from another recorder) and is taken as it is (sea-identify's check_complete).
inline constexpr const char* kLogVersionKey = "log_version";
inline constexpr int kLogVersion = 2;

class DeviceLog {
 public:
  DeviceLog(std::string path, bool overwrite) : path_(std::move(path)), overwrite_(overwrite) {}

  // A `# key: value` line, written by open().
  void meta(const std::string& key, const std::string& value);
  // Creates the file and writes the metadata and `columns`. Errors: those of CsvWriter::create and its writes.
  io::Result<void> open(std::vector<io::CsvColumn> columns);
  bool opened() const { return writer_.has_value(); }

  // One row; false once a write failed (the error is in write_error()).
  bool row(std::span<const double> values);
  bool row(std::initializer_list<double> values) { return row(std::span<const double>(values.begin(), values.size())); }
  const std::optional<io::Error>& write_error() const { return error_; }

  // `# end: <end>` and one `# line` per summary line, then closes. Nothing when the log was never opened.
  // Errors: the first write error of the log (also one from row()).
  io::Result<void> close(const std::string& end, const std::vector<std::string>& summary = {});

  const std::string& path() const { return path_; }
  std::size_t rows() const { return writer_ ? writer_->rows_written() : 0; }

 private:
  void note(const io::Result<void>& r);
  std::string path_;
  bool overwrite_ = false;
  std::vector<std::pair<std::string, std::string>> meta_;
  std::optional<io::CsvWriter> writer_;
  std::optional<io::Error> error_;
};

}  // namespace sea::apps
