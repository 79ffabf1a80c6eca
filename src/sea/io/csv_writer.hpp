// Writing a signal log CSV as it is recorded: `# key: value` metadata lines, one header row, then one row
// per sample, each row flushed to the file as soon as it is written, so an interrupted run (Ctrl-C, a lost
// link, a crash) leaves a valid CSV of everything recorded so far. This is the format csv_reader.hpp reads.
//
// Use: `auto w = CsvWriter::create(path, {.overwrite = force});` then `w->meta("tool", "sea-chirp")` any
// number of times, `w->header({{"seq", kInteger}, {"t", kFloat64}, ...})` once, `w->row({...})` per sample.
// Numbers are written in the shortest form that reads back to the same value (std::to_chars), float32
// columns as float so a device's float reads back bit-exact.
//
// What it does not do: quoting (names and metadata values must not contain newlines; commas are fine in
// metadata), atomic replacement (a log grows in place; documents use write_file_atomic of atomic_file.hpp,
// whose rules for what the path is a log follows too).
#pragma once

#include <cstdio>
#include <initializer_list>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "sea/io/error.hpp"

namespace sea::io {

struct CsvColumn {
  enum Kind { kInteger, kFloat32, kFloat64 };
  std::string name;
  Kind kind = kFloat64;
};

struct CsvWriterOptions {
  bool overwrite = false;      // false: an existing file is an error (kExists), never clobbered
  bool flush_each_row = true;  // false: rows are flushed by flush() / close() only (benchmarks)
  // An existing file (with overwrite) is replaced only when the first row is written: until then the log is a
  // temporary file beside it (atomic_file.hpp open_staged_stream), and a writer closed or destroyed without a
  // row removes it, leaving the old file as it was. A device activity that never produced a sample (a refused
  // start, a device that stopped answering) so never costs the user the log it would have replaced.
  bool keep_old_until_first_row = false;
};

class CsvWriter {
 public:
  // Opens `path` under the output-file policy of atomic_file.hpp (open_output_stream): a new file, an
  // existing one truncated when options.overwrite (else kExists "file exists"), a symlink followed, a
  // character device or FIFO written in place; a directory, a read-only file, a socket refused (kIo, as is
  // a file that cannot be created).
  static Result<CsvWriter> create(const std::string& path, const CsvWriterOptions& options = {});

  CsvWriter(CsvWriter&& other) noexcept;
  CsvWriter& operator=(CsvWriter&&) = delete;
  ~CsvWriter();

  // A `# key: value` line; only before header(). Newlines in the value are replaced by spaces.
  Result<void> meta(std::string_view key, std::string_view value);
  // A free comment line `# text` (e.g. a closing summary appended after the rows).
  Result<void> comment(std::string_view text);
  // The header row; once.
  Result<void> header(std::vector<CsvColumn> columns);
  // One data row: exactly as many values as header columns (asserted). Integers are written without
  // a fraction (the value is rounded), float32 columns in float precision.
  Result<void> row(std::span<const double> values);
  Result<void> row(std::initializer_list<double> values) {
    return row(std::span<const double>(values.begin(), values.size()));
  }
  Result<void> flush();
  // Flushes and closes; further calls are errors. The destructor closes too, ignoring errors.
  Result<void> close();

  const std::string& path() const { return path_; }
  std::size_t rows_written() const { return rows_; }

 private:
  struct FileCloser {
    void operator()(std::FILE* f) const;
  };
  CsvWriter(std::string path, std::FILE* file, bool flush_each_row, std::string temp_path, std::string target_path);
  Result<void> put(std::string_view text);

  std::string path_;
  std::unique_ptr<std::FILE, FileCloser> file_;
  std::vector<CsvColumn> columns_;
  bool flush_each_row_ = true;
  // keep_old_until_first_row with an existing file: the temporary file written until the first row (then
  // renamed over target_path_ and cleared).
  std::string temp_path_;
  std::string target_path_;
  bool header_written_ = false;
  std::size_t rows_ = 0;
  std::string line_;  // reused row buffer
};

}  // namespace sea::io
