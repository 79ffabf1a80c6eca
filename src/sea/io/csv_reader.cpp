#include "sea/io/csv_reader.hpp"

#include <charconv>
#include <cmath>
#include <system_error>

#include "sea/io/input_file.hpp"

namespace sea::io {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

std::string where(const std::string& path, int line) { return path + " line " + std::to_string(line) + ": "; }

// The cell delimiter of a table: a comma when the first row holds one, else whitespace (runs of
// spaces and tabs, as in many exported data sets).
struct Splitter {
  bool whitespace = false;
  // The end of the cell that starts at `start` (npos: the last cell of the row).
  std::size_t next(std::string_view row, std::size_t start) const {
    if (!whitespace) return row.find(',', start);
    return row.find_first_of(" \t", start);
  }
  // Where the cell after a delimiter at `at` starts.
  std::size_t after(std::string_view row, std::size_t at) const {
    if (!whitespace) return at + 1;
    const std::size_t p = row.find_first_not_of(" \t", at);
    return p == std::string_view::npos ? row.size() : p;
  }
};

bool looks_numeric(std::string_view cell) {
  if (cell.empty()) return false;
  const char first = cell.front();
  return (first >= '0' && first <= '9') || first == '-' || first == '+' || first == '.';
}

// `keep_existing`: a key already given is not replaced (closing lines after the rows never override the
// metadata before the header).
void parse_metadata(std::string_view comment, std::map<std::string, std::string>* metadata,
                    bool keep_existing = false) {
  comment.remove_prefix(1);  // '#'
  const std::size_t colon = comment.find(':');
  if (colon == std::string_view::npos) return;
  const std::string_view key = trim(comment.substr(0, colon));
  if (key.empty() || key.find(' ') != std::string_view::npos) return;  // prose, not a key
  if (keep_existing && metadata->contains(std::string(key))) return;
  (*metadata)[std::string(key)] = std::string(trim(comment.substr(colon + 1)));
}

}  // namespace

int CsvTable::find(std::string_view name) const {
  for (std::size_t c = 0; c < header.size(); ++c) {
    if (header[c] == name) return static_cast<int>(c);
  }
  return -1;
}

Result<const std::vector<double>*> CsvTable::column(std::string_view name) const {
  const int c = find(name);
  if (c < 0) {
    std::string found;
    for (const auto& h : header) found += (found.empty() ? "" : ", ") + h;
    return fail(ErrorCode::kInvalid, where(path, header_line) + "no column '" + std::string(name) +
                                         "' in the header (columns found: " + found + ")");
  }
  return &columns[static_cast<std::size_t>(c)];
}

namespace {

// parse_csv on text that has passed check_text() (read_file does it).
Result<CsvTable> parse_checked(std::string_view text, const std::string& path, bool header_optional) {
  CsvTable table;
  table.path = path;
  if (text.find_first_not_of(" \t\r\n") == std::string_view::npos) {
    return fail(ErrorCode::kParse, where(path, 1) +
                                       "empty file; expected a header row (e.g. t,u,y) "
                                       "and rows of numbers");
  }

  std::size_t pos = 0;
  int line = 0;
  bool have_header = false;
  Splitter split;
  std::size_t ncols = 0;
  // Splits a data row into the columns; false with *error set when it does not fit the header.
  auto parse_row = [&](std::string_view row, std::string* error) {
    std::size_t start = 0;
    std::size_t c = 0;
    while (true) {
      const std::size_t comma = split.next(row, start);
      const std::string_view cell =
          trim(row.substr(start, comma == std::string_view::npos ? row.size() - start : comma - start));
      if (c >= ncols) {
        if (cell.empty() && comma == std::string_view::npos) break;  // a trailing delimiter
        *error = where(path, line) + "more cells than the " + std::to_string(ncols) + " columns of the header";
        return false;
      }
      const char* first = cell.data();
      const char* last = cell.data() + cell.size();
      if (first != last && *first == '+') ++first;  // from_chars refuses a leading '+'
      double value = 0.0;
      const auto [ptr, ec] = std::from_chars(first, last, value);
      if (cell.empty() || ec != std::errc() || ptr != last) {
        *error = where(path, line) + "column '" + table.header[c] + "': '" + std::string(cell) + "' is not a number";
        return false;
      }
      if (!std::isfinite(value)) {
        *error = "!" + where(path, line) + "column '" + table.header[c] + "': " + std::string(cell) +
                 " (NaN or infinite values are refused)";
        return false;
      }
      table.columns[c].push_back(value);
      ++c;
      if (comma == std::string_view::npos) break;
      start = split.after(row, comma);
    }
    if (c != ncols) {
      *error =
          where(path, line) + std::to_string(c) + " cells, expected " + std::to_string(ncols) + " as in the header";
      return false;
    }
    table.lines.push_back(line);
    return true;
  };
  auto row_error = [](const std::string& e) {
    if (!e.empty() && e.front() == '!') return fail(ErrorCode::kInvalid, e.substr(1));
    return fail(ErrorCode::kParse, e);
  };
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view raw = text.substr(pos, end - pos);
    pos = end + 1;
    ++line;
    const std::string_view row = trim(raw);
    if (row.empty()) continue;
    if (row.front() == '#') {
      parse_metadata(row, &table.metadata, have_header);
      continue;
    }
    if (!have_header) {
      split.whitespace = row.find(',') == std::string_view::npos;
      std::vector<std::string_view> names;
      std::size_t start = 0;
      while (true) {
        const std::size_t comma = split.next(row, start);
        names.push_back(trim(row.substr(start, comma == std::string_view::npos ? row.size() - start : comma - start)));
        if (comma == std::string_view::npos) break;
        start = split.after(row, comma);
      }
      if (names.size() > 1 && names.back().empty()) names.pop_back();  // a trailing delimiter
      // No header row: the first row holds numbers. The columns are named by number (1-based), so
      // --input-col 2 picks the second.
      const bool headerless = header_optional && looks_numeric(names.front());
      for (std::size_t c = 0; c < names.size(); ++c) {
        std::string_view raw_name = names[c];
        // "uEst" as many exporters quote names: the quotes are not part of the name.
        if (raw_name.size() >= 2 && raw_name.front() == '"' && raw_name.back() == '"') {
          raw_name = raw_name.substr(1, raw_name.size() - 2);
        }
        const std::string name = headerless ? std::to_string(c + 1) : std::string(raw_name);
        if (name.empty()) {
          return fail(ErrorCode::kInvalid, where(path, line) + "empty column name in the header row");
        }
        if (!headerless && looks_numeric(name)) {
          return fail(ErrorCode::kParse, where(path, line) + "expected a header row of column names, got '" + name +
                                             "' (a file without a header: pick its columns by number)");
        }
        if (table.find(name) >= 0) {
          return fail(ErrorCode::kInvalid, where(path, line) + "column '" + name + "' appears twice in the header");
        }
        table.header.push_back(name);
      }
      ncols = table.header.size();
      table.columns.resize(ncols);
      table.header_line = line;
      have_header = true;
      // A typical log line is ~30 bytes; reserving avoids regrowing 60 000-row columns.
      // (pos is past the end when the header is the last line and has no newline.)
      const std::size_t guess = (pos < text.size() ? text.size() - pos : 0) / 24 + 16;
      for (auto& col : table.columns) col.reserve(guess);
      table.lines.reserve(guess);
      if (headerless) {
        std::string e;
        if (!parse_row(row, &e)) return row_error(e);
      }
      continue;
    }
    std::string e;
    if (!parse_row(row, &e)) return row_error(e);
  }
  if (!have_header) {
    return fail(ErrorCode::kParse, where(path, line) + "no header row (only comment lines)");
  }
  if (table.lines.empty()) {
    return fail(ErrorCode::kParse, where(path, table.header_line) + "header only, no data rows");
  }
  return table;
}

}  // namespace

Result<CsvTable> parse_csv(std::string_view text, const std::string& path, bool header_optional) {
  text = skip_bom(text);
  if (auto checked = check_text(text, path, kLogLimits); !checked) return std::unexpected(checked.error());
  return parse_checked(text, path, header_optional);
}

Result<CsvTable> read_csv(const std::string& path, bool header_optional) {
  auto text = read_file(path, kLogLimits);  // the file-level checks, the BOM skipped
  if (!text) return std::unexpected(text.error());
  return parse_checked(*text, path, header_optional);
}

namespace {

// The column a LogColumns entry means: a header name, else a 1-based column number. -1 with *error
// set when neither.
int resolve(const CsvTable& table, const std::string& name, std::string* error) {
  const int c = table.find(name);
  if (c >= 0) return c;
  int number = 0;
  const auto [p, ec] = std::from_chars(name.data(), name.data() + name.size(), number);
  if (ec == std::errc() && p == name.data() + name.size() && !name.empty()) {
    if (number >= 1 && number <= static_cast<int>(table.header.size())) return number - 1;
    *error = where(table.path, table.header_line) + "column number " + name + " is out of range (the log has " +
             std::to_string(table.header.size()) + " columns)";
    return -1;
  }
  auto missing = table.column(name);
  *error = missing ? std::string() : missing.error().message;
  return -1;
}

struct Picked {
  int t = -1, u = -1, y = -1, seq = -1, sweep = -1, r = -1;
};

Result<Picked> pick(const CsvTable& table, const LogColumns& names) {
  Picked p;
  std::string error;
  if (names.sample_time_s <= 0.0) {
    p.t = resolve(table, names.time, &error);
    if (p.t < 0) {
      return fail(ErrorCode::kInvalid, error + "; a log without a time column needs --sample-time-s");
    }
  }
  p.u = resolve(table, names.input, &error);
  if (p.u < 0) return fail(ErrorCode::kInvalid, error);
  p.y = resolve(table, names.output, &error);
  if (p.y < 0) return fail(ErrorCode::kInvalid, error);
  if (!names.seq.empty()) p.seq = table.find(names.seq);
  if (!names.sweep.empty()) p.sweep = table.find(names.sweep);
  if (names.reference_required) {
    p.r = resolve(table, names.reference, &error);
    if (p.r < 0) return fail(ErrorCode::kInvalid, error + " (the reference column)");
  } else if (!names.reference.empty()) {
    p.r = table.find(names.reference);
  }
  return p;
}

std::vector<double> uniform_time(std::size_t rows, double sample_time_s) {
  std::vector<double> t(rows);
  for (std::size_t k = 0; k < rows; ++k) t[k] = static_cast<double>(k) * sample_time_s;
  return t;
}

}  // namespace

Result<LogSignals> select_log(const CsvTable& table, const LogColumns& names) {
  auto p = pick(table, names);
  if (!p) return std::unexpected(p.error());
  LogSignals out;
  out.path = table.path;
  out.metadata = table.metadata;
  out.lines = table.lines;
  out.t = p->t >= 0 ? table.columns[static_cast<std::size_t>(p->t)] : uniform_time(table.rows(), names.sample_time_s);
  out.u = table.columns[static_cast<std::size_t>(p->u)];
  out.y = table.columns[static_cast<std::size_t>(p->y)];
  if (p->seq >= 0) out.seq = table.columns[static_cast<std::size_t>(p->seq)];
  if (p->sweep >= 0) out.sweep = table.columns[static_cast<std::size_t>(p->sweep)];
  if (p->r >= 0) out.r = table.columns[static_cast<std::size_t>(p->r)];
  return out;
}

Result<LogSignals> read_log(const std::string& path, const LogColumns& names) {
  // Columns picked by number only: the file may have no header row.
  auto is_number = [](const std::string& n) {
    return !n.empty() && n.find_first_not_of("0123456789") == std::string::npos;
  };
  const bool by_number =
      (names.sample_time_s > 0.0 || is_number(names.time)) && is_number(names.input) && is_number(names.output);
  auto table = read_csv(path, by_number);
  if (!table) return std::unexpected(table.error());
  // Check the names on the table, then move the columns out instead of copying them.
  auto p = pick(*table, names);
  if (!p) return std::unexpected(p.error());
  LogSignals out;
  out.path = table->path;
  out.metadata = std::move(table->metadata);
  const std::size_t rows = table->rows();
  out.lines = std::move(table->lines);
  // Moves each column out; a column named twice (e.g. --input-col y) is copied from where it went.
  std::vector<const std::vector<double>*> owner(table->columns.size(), nullptr);
  auto take = [&](int c, std::vector<double>* dst) {
    const auto i = static_cast<std::size_t>(c);
    if (owner[i]) {
      *dst = *owner[i];
    } else {
      *dst = std::move(table->columns[i]);
      owner[i] = dst;
    }
  };
  if (p->t >= 0) {
    take(p->t, &out.t);
  } else {
    out.t = uniform_time(rows, names.sample_time_s);
  }
  take(p->u, &out.u);
  take(p->y, &out.y);
  if (p->seq >= 0) take(p->seq, &out.seq);
  if (p->sweep >= 0) take(p->sweep, &out.sweep);
  if (p->r >= 0) take(p->r, &out.r);
  return out;
}

}  // namespace sea::io
