// Whole-or-nothing file output for documents a later step reads (model.json, controller.json).
// The content goes to a temporary file beside the target, is flushed and fsync'ed, and is renamed over the
// target only when complete, so a crash or a full disk never leaves a half file over a good one.
// Not for logs: those are appended and flushed as they grow (see csv_writer.hpp).
#pragma once

#include <string>

#include "sea/io/error.hpp"

namespace sea::io {

// Writes `content` to `path` atomically. Errors: kIo (cannot create, write, sync or rename; the message
// names the path and the system's reason). On error the previous file at `path`, if any, is untouched.
Result<void> write_file_atomic(const std::string& path, const std::string& content);

// Reads a whole text file. Errors: kFileNotFound (cannot open), kIo (read failed).
Result<std::string> read_file(const std::string& path);

}  // namespace sea::io
