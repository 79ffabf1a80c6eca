// The exit codes every sea-toolchain tool returns, as documented in README.md ("Exit codes"): one
// definition, so the tools and the table cannot drift apart. Library code never exits; each tool maps the
// error values of the libraries onto these codes in its main().
#pragma once

namespace sea::apps {

inline constexpr int kExitOk = 0;
inline constexpr int kExitInternal = 1;       // an exception nothing else caught (a bug: the message says what)
inline constexpr int kExitUsage = 2;          // bad flags or arguments
inline constexpr int kExitBadInput = 3;       // bad input file or config (also: an output that cannot be written)
inline constexpr int kExitLink = 4;           // link or device failure: port, handshake, protocol, no answer
inline constexpr int kExitFault = 5;          // the device stopped on a fault
inline constexpr int kExitNoResult = 6;       // the data were read but no acceptable result was found
inline constexpr int kExitInterrupted = 130;  // interrupted by the user (Ctrl-C)

}  // namespace sea::apps
