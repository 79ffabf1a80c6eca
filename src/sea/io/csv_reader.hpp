// Reading a signal log CSV: optional `#` comment lines (those of the form `# key: value` are kept as
// metadata), one header row of column names, then rows of numbers separated by commas (or, when the
// first row has no comma, by whitespace). Files as they come are accepted: a trailing delimiter on
// every row, spaces or tabs around cells, \r\n line ends, and (with header_optional) no header row
// at all: the first row holds numbers and the columns are named "1", "2", ... read_log() allows that
// when every column it picks is given by number. This is the format
// sea-chirp and sea-run write (csv_writer.hpp), and what most recorders can export.
//
// Use read_csv() for the whole table, or read_log() to pick the time/input/output columns by name (defaults
// t, u, y; a `seq` column is taken too when present). Every error is one line that names the file, the line
// and what was wrong, so an app can print it as is and exit 3.
//
// What it does not do: quoting, other delimiters (';'), text cells. Cells must be numbers; NaN and infinities are
// refused (a log with a hole in it should be fixed or trimmed on purpose, not silently patched). Time checks
// (increasing, uniform) belong to sea::identify::preprocess, which gets the line of each row from here.
#pragma once

#include <cstddef>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "sea/io/error.hpp"

namespace sea::io {

// A parsed log, stored by column.
struct CsvTable {
  std::string path;  // as given; used in messages
  // From `# key: value` lines, before the header and after the rows (a log's closing `# end: completed`); a
  // key before the header wins over the same key after it.
  std::map<std::string, std::string> metadata;
  std::vector<std::string> header;           // column names, trimmed
  std::vector<std::vector<double>> columns;  // columns[c][row], all the same length
  std::vector<int> lines;                    // 1-based file line of each row
  int header_line = 0;                       // 1-based file line of the header row

  std::size_t rows() const { return lines.size(); }
  // Index of the column called `name`, or -1.
  int find(std::string_view name) const;
  // The column called `name`. Errors: kInvalid naming the file, the header line and the columns found.
  Result<const std::vector<double>*> column(std::string_view name) const;
};

// Parses `text` as a log (a leading UTF-8 byte order mark is skipped). `path` is only used in messages.
// Errors (each message names path and line): kParse for an empty file, no header row, a header without data
// rows, a cell that is not a number, a row with a different number of cells than the header, binary content
// or a line too long (check_text() of input_file.hpp, kLogLimits); kInvalid for NaN or infinite cells and
// duplicate or empty column names.
Result<CsvTable> parse_csv(std::string_view text, const std::string& path, bool header_optional = false);

// Reads the file at `path` with the one input-file check (read_file() of input_file.hpp with kLogLimits: a
// regular file or a FIFO of at most 2 GiB) and parses it. Errors: those of read_file and parse_csv.
Result<CsvTable> read_csv(const std::string& path, bool header_optional = false);

// Column names to pick from a log; each may also be a 1-based column number ("2") when no column
// has that name.
struct LogColumns {
  std::string time = "t";
  std::string input = "u";
  std::string output = "y";
  std::string seq = "seq";  // optional: used when the header has it
  // Optional, used when the header has it: the sweep index of each row in a log of several sweeps (sea-chirp
  // --amplitudes), each sweep a record of its own (its time restarts). "": never read.
  std::string sweep = "sweep";
  // The closed loop's reference (sea-run's `r`): optional, used when the header has it; with
  // reference_required the column must exist (a name or a 1-based number, as for the others). "" = never read.
  std::string reference = "r";
  bool reference_required = false;
  // > 0: the log has no time column; t = k * sample_time_s and `time` is not read.
  double sample_time_s = 0.0;
};

// The signals of one input/output log.
struct LogSignals {
  std::string path;
  std::map<std::string, std::string> metadata;
  std::vector<double> t, u, y;
  std::vector<double> seq;    // empty when the log has no seq column
  std::vector<double> sweep;  // empty when the log has no sweep column
  std::vector<double> r;      // the reference column; empty when the log has none (LogColumns::reference)
  std::vector<int> lines;     // 1-based file line of each sample
};

// Reads `path` and picks the columns. Errors: those of read_csv, and kInvalid for a missing column or
// a column number out of range (the message lists the columns the header has).
Result<LogSignals> read_log(const std::string& path, const LogColumns& names = {});

// Same, from an already parsed table.
Result<LogSignals> select_log(const CsvTable& table, const LogColumns& names = {});

}  // namespace sea::io
