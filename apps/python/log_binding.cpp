// read_log: a CSV log as numpy columns, read by sea::io exactly as the tools read it.
#include <pybind11/stl.h>

#include "common/exit_codes.hpp"
#include "module.hpp"
#include "sea-identify/identify_request.hpp"
#include "sea/io/csv_reader.hpp"

namespace sea::python {

void bind_log(py::module_& m) {
  m.def(
      "read_log",
      [](const std::string& path, const std::string& time_col, const std::string& input_col,
         const std::string& output_col, const std::string& seq_col, double sample_time_s) {
        io::LogColumns names;
        names.time = time_col;
        names.input = input_col;
        names.output = output_col;
        names.seq = seq_col;
        names.sample_time_s = sample_time_s;
        io::Result<io::LogSignals> log;
        io::Result<io::CsvTable> table;
        {
          py::gil_scoped_release release;
          log = io::read_log(path, names);
          // Every column by name too (a run log's r, u0, d_e, ...); the file is read a second time for them,
          // with the header optional as read_log allows it.
          if (log) table = io::read_csv(path, true);
        }
        if (!log) raise(apps::failure(log.error()));
        py::dict out;
        out["path"] = log->path;
        out["metadata"] = log->metadata;
        py::dict columns;
        if (table) {
          for (std::size_t c = 0; c < table->header.size(); ++c) {
            columns[py::str(table->header[c])] = to_numpy(std::move(table->columns[c]));
          }
        }
        out["columns"] = columns;
        out["t"] = to_numpy(std::move(log->t));
        out["u"] = to_numpy(std::move(log->u));
        out["y"] = to_numpy(std::move(log->y));
        out["seq"] = to_numpy(std::move(log->seq));
        std::vector<double> lines(log->lines.begin(), log->lines.end());
        out["lines"] = to_numpy(std::move(lines));
        return out;
      },
      py::arg("path"), py::arg("time_col") = "t", py::arg("input_col") = "u", py::arg("output_col") = "y",
      py::arg("seq_col") = "seq", py::arg("sample_time_s") = 0.0,
      "Reads a log (sea::io::read_log): a dict of path, metadata, columns (every column by name) and the "
      "picked t, u, y, seq and the file line of each row. Errors: DataError with the reader's one-line message.");
  m.def(
      "_check_complete",
      [](const std::string& path, const std::map<std::string, std::string>& metadata, bool accept_incomplete) {
        auto checked = identify_app::check_complete(path, metadata, accept_incomplete);
        if (!checked) raise(checked.error());
        return *checked;
      },
      py::arg("path"), py::arg("metadata"), py::arg("accept_incomplete"),
      "sea-identify's check of a log's '# end:' line: DataError for a recording that ended early, or with "
      "accept_incomplete the warning to give ('' when complete).");
}

}  // namespace sea::python
