#include "sea/io/csv_writer.hpp"

#include <unistd.h>

#include <array>
#include <cassert>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <utility>

#include "sea/io/atomic_file.hpp"

namespace sea::io {

namespace {

std::string system_reason() { return std::strerror(errno); }

void append_number(std::string& out, double v, CsvColumn::Kind kind) {
  if (v == 0.0) v = 0.0;  // no "-0" in a log (a sensor reading of negative zero is just zero)
  std::array<char, 64> buf{};
  std::to_chars_result r{};
  if (kind == CsvColumn::kInteger && std::isfinite(v)) {
    r = std::to_chars(buf.data(), buf.data() + buf.size(), static_cast<long long>(std::llround(v)));
  } else if (kind == CsvColumn::kFloat32) {
    r = std::to_chars(buf.data(), buf.data() + buf.size(), static_cast<float>(v));
  } else {
    r = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  }
  out.append(buf.data(), r.ptr);
}

}  // namespace

void CsvWriter::FileCloser::operator()(std::FILE* f) const {
  if (f != nullptr) std::fclose(f);
}

CsvWriter::CsvWriter(std::string path, std::FILE* file, bool flush_each_row, std::string temp_path,
                     std::string target_path)
    : path_(std::move(path)),
      file_(file),
      flush_each_row_(flush_each_row),
      temp_path_(std::move(temp_path)),
      target_path_(std::move(target_path)) {}

CsvWriter::CsvWriter(CsvWriter&& other) noexcept
    : path_(std::move(other.path_)),
      file_(std::move(other.file_)),
      columns_(std::move(other.columns_)),
      flush_each_row_(other.flush_each_row_),
      temp_path_(std::exchange(other.temp_path_, {})),
      target_path_(std::move(other.target_path_)),
      header_written_(other.header_written_),
      rows_(other.rows_),
      line_(std::move(other.line_)) {}

CsvWriter::~CsvWriter() {
  if (!temp_path_.empty()) ::unlink(temp_path_.c_str());  // never committed: the old file stays
}

Result<CsvWriter> CsvWriter::create(const std::string& path, const CsvWriterOptions& options) {
  // What the path is decides, as for every output (atomic_file.hpp): a link is followed, a device or FIFO is
  // written in place, a directory or a read-only file is refused, an existing file needs overwrite.
  StagedStream s;
  if (options.keep_old_until_first_row) {
    auto staged = open_staged_stream(path, options.overwrite);
    if (!staged) return std::unexpected(staged.error());
    s = std::move(*staged);
  } else {
    auto fd = open_output_stream(path, options.overwrite);
    if (!fd) return std::unexpected(fd.error());
    s.fd = *fd;
  }
  std::FILE* f = ::fdopen(s.fd, "w");
  if (f == nullptr) {
    const std::string reason = system_reason();
    ::close(s.fd);
    discard_staged_stream(&s);
    return fail(ErrorCode::kIo, path + ": cannot open: " + reason);
  }
  return CsvWriter(path, f, options.flush_each_row, std::move(s.temp_path), std::move(s.target_path));
}

Result<void> CsvWriter::put(std::string_view text) {
  if (!file_) return fail(ErrorCode::kIo, path_ + ": write after close");
  if (std::fwrite(text.data(), 1, text.size(), file_.get()) != text.size()) {
    return fail(ErrorCode::kIo, path_ + ": write failed: " + system_reason());
  }
  return {};
}

Result<void> CsvWriter::meta(std::string_view key, std::string_view value) {
  assert(!header_written_);
  std::string line = "# ";
  line.append(key);
  line += ": ";
  for (char c : value) line += (c == '\n' || c == '\r') ? ' ' : c;
  line += '\n';
  return put(line);
}

Result<void> CsvWriter::comment(std::string_view text) {
  std::string line = "# ";
  for (char c : text) line += (c == '\n' || c == '\r') ? ' ' : c;
  line += '\n';
  if (auto r = put(line); !r) return r;
  return flush();
}

Result<void> CsvWriter::header(std::vector<CsvColumn> columns) {
  assert(!header_written_ && !columns.empty());
  columns_ = std::move(columns);
  std::string line;
  for (std::size_t i = 0; i < columns_.size(); ++i) {
    if (i > 0) line += ',';
    line += columns_[i].name;
  }
  line += '\n';
  header_written_ = true;
  if (auto r = put(line); !r) return r;
  return flush();
}

Result<void> CsvWriter::row(std::span<const double> values) {
  assert(header_written_ && values.size() == columns_.size());
  line_.clear();
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i > 0) line_ += ',';
    append_number(line_, values[i], columns_[i].kind);
  }
  line_ += '\n';
  if (auto r = put(line_); !r) return r;
  if (!temp_path_.empty()) {
    // The first row: this log is worth keeping now; it takes the old file's place.
    StagedStream s{-1, std::exchange(temp_path_, {}), target_path_, path_};
    if (auto c = commit_staged_stream(&s); !c) return c;
  }
  ++rows_;
  if (flush_each_row_) return flush();
  return {};
}

Result<void> CsvWriter::flush() {
  if (!file_) return fail(ErrorCode::kIo, path_ + ": flush after close");
  if (std::fflush(file_.get()) != 0) {
    return fail(ErrorCode::kIo, path_ + ": write failed: " + system_reason());
  }
  return {};
}

Result<void> CsvWriter::close() {
  if (!file_) return fail(ErrorCode::kIo, path_ + ": already closed");
  std::FILE* f = file_.release();
  if (!temp_path_.empty()) {
    // Closed without a row: the old file stays as it was.
    ::unlink(temp_path_.c_str());
    temp_path_.clear();
  }
  if (std::fclose(f) != 0) {
    return fail(ErrorCode::kIo, path_ + ": close failed: " + system_reason());
  }
  return {};
}

}  // namespace sea::io
