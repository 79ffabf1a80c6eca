// The one output-file policy of every tool: what happens to the path given to -o (model.json, controller.json,
// an exported snippet, plot data, a streamed log). What is at the path decides, after following symlinks to
// their final target (a link is never replaced by a file; a dangling link creates its target):
//
//   nothing          a new file, mode 0666 minus the umask (0644 usually)
//   a regular file   documents: replaced atomically (a temporary file beside the final target, written,
//                    fsync'ed, given the old file's mode and owner, renamed over it; the directory fsync'ed),
//                    so a crash or a full disk never leaves a half file over a good one. Streamed logs:
//                    truncated and rewritten in place (only with overwrite; else "file exists").
//                    A read-only file (no write bit, or not writable by this user) is refused by name and
//                    left as it is, as `cp` and editors do without force; the tools' --force does not lift
//                    that (make it writable with chmod u+w, or choose another path).
//   a character      written in place: opened for writing, never renamed over (`-o /dev/null` as root
//   device, a FIFO   keeps /dev/null a device). A FIFO without a reader is refused instead of waiting.
//   anything else    refused by name: a directory, a block device, a socket.
//
// A missing directory is refused by name. What it does not do: create directories, lock, or append.
#pragma once

#include <sys/types.h>

#include <string>

#include "sea/io/error.hpp"
#include "sea/io/input_file.hpp"  // read_file(), for the callers that found it here

namespace sea::io {

// What an output path names, after following symlinks.
struct OutputTarget {
  enum Kind { kAbsent, kRegular, kInPlace };  // kInPlace: a character device or a FIFO
  std::string path;                           // the final target (the path given when it is not a link)
  Kind kind = kAbsent;
  mode_t mode = 0;  // kRegular: the permission bits to keep
  uid_t uid = 0;
  gid_t gid = 0;
};

// Where an output to `path` goes. Errors: kIo (an output that cannot be written, exit 3 in every tool), each
// naming the path given (and the link's target) and what is there: a directory, a block device, a socket, a
// read-only regular file, a link loop, a missing directory, a path that cannot be inspected.
Result<OutputTarget> resolve_output(const std::string& path);

// Writes `content` to `path` whole or not at all under the policy above. Errors: those of resolve_output, kIo
// (cannot create, write, sync or rename; the message names the path and the system's reason). On error the
// previous file at `path`, if any, is untouched.
Result<void> write_file_atomic(const std::string& path, const std::string& content);

// Opens `path` for a log written as it grows: a new or (with `overwrite`) truncated regular file at the final
// target, or a character device / FIFO in place (a FIFO without a reader: kIo). Returns the file descriptor
// (O_CLOEXEC; the caller closes it). Errors: those of resolve_output; kExists "file exists (use --force to
// overwrite it)" for an existing regular file without `overwrite` (the one refusal a flag lifts); kIo when
// it cannot be opened.
Result<int> open_output_stream(const std::string& path, bool overwrite);

// A log that replaces an existing file only once it holds something worth keeping (CsvWriterOptions::
// keep_old_until_first_row): for an existing regular file (with `overwrite`) the stream is a new temporary file
// beside the final target, with the old file's mode and owner, and commit_staged_stream() renames it over the old
// file; discard_staged_stream() removes it and leaves the old file as it was. For a new file, a device or a FIFO
// the stream is opened as open_output_stream() opens it and there is nothing to commit (temp_path is empty).
// A crash before the commit leaves the temporary file (".<name>.tmp<pid>-<n>") beside the old one.
struct StagedStream {
  int fd = -1;            // O_CLOEXEC; the caller closes it
  std::string temp_path;  // empty: fd writes the final target itself
  std::string target_path;
  std::string shown;  // how messages name the output (the path given, and where a link led)
};
// Errors: those of open_output_stream, and kIo when the temporary file cannot be made or given the old mode.
Result<StagedStream> open_staged_stream(const std::string& path, bool overwrite);
// Renames the temporary file over the target (nothing when temp_path is empty) and clears temp_path. Errors:
// kIo (the rename failed; the temporary file is removed, the old file untouched).
Result<void> commit_staged_stream(StagedStream* s);
// Removes the temporary file (nothing when temp_path is empty) and clears temp_path.
void discard_staged_stream(StagedStream* s);

// The refusals of open_output_stream without opening anything: a tool's early check of its -o before it
// connects to a device (a device node or a FIFO is not "an existing file"; --force is not needed for it).
Result<void> check_output_stream(const std::string& path, bool overwrite);

}  // namespace sea::io
