#include "common/device_log.hpp"

namespace sea::apps {

void DeviceLog::meta(const std::string& key, const std::string& value) {
  if (!writer_) meta_.emplace_back(key, value);
}

void DeviceLog::note(const io::Result<void>& r) {
  if (!r && !error_) error_ = r.error();
}

io::Result<void> DeviceLog::open(std::vector<io::CsvColumn> columns) {
  auto w = io::CsvWriter::create(path_, {.overwrite = overwrite_, .keep_old_until_first_row = true});
  if (!w) {
    error_ = w.error();
    return std::unexpected(w.error());
  }
  writer_.emplace(std::move(*w));
  for (const auto& [k, v] : meta_) note(writer_->meta(k, v));
  note(writer_->meta(kLogVersionKey, std::to_string(kLogVersion)));
  meta_.clear();
  note(writer_->header(std::move(columns)));
  if (error_) return std::unexpected(*error_);
  return {};
}

bool DeviceLog::row(std::span<const double> values) {
  if (!writer_ || error_) return false;
  note(writer_->row(values));
  return !error_;
}

io::Result<void> DeviceLog::close(const std::string& end, const std::vector<std::string>& summary) {
  if (!writer_) return {};
  if (!error_) note(writer_->comment("end: " + end));
  for (const auto& line : summary) {
    if (!error_) note(writer_->comment(line));
  }
  note(writer_->close());
  writer_.reset();
  if (error_) return std::unexpected(*error_);
  return {};
}

}  // namespace sea::apps
