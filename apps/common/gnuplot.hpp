// The tools' one way to draw a plot: gnuplot started with posix_spawn and an argument vector (no shell, so
// no path is ever parsed as a command), stdin and stdout on /dev/null, its stderr captured for the message.
// Paths inside a script are gnuplot string literals: write them with gnuplot_quote(), or write the script
// with names relative to its directory and run it there (the tools' plot directories, which a person can
// then restyle and rerun with `gnuplot plots.gp`).
#pragma once

#include <expected>
#include <filesystem>
#include <string>
#include <string_view>

namespace sea::apps {

// Runs `gnuplot SCRIPT` in `working_dir` (empty: the current directory; a relative script path is taken
// from the current directory either way) and waits for it. The error is one line: "gnuplot is not
// installed (...)", or "gnuplot failed on SCRIPT: <the last line gnuplot wrote on stderr>".
std::expected<void, std::string> run_gnuplot(const std::filesystem::path& script,
                                             const std::filesystem::path& working_dir = {});

// Whether `gnuplot --version` runs (found on PATH and exits 0), started the same way.
bool gnuplot_available();

// `text` as a gnuplot string literal that reads back as exactly `text`: single-quoted, 'it''s' (gnuplot
// doubles a quote inside one; nothing else is special there), unless `text` has a control character (a
// newline would end the command): then double-quoted, with \" \\ and \ooo (octal) escapes: "N\012m".
std::string gnuplot_quote(std::string_view text);

}  // namespace sea::apps
