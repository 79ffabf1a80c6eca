// Who may talk to the view: the checks every HTTP request and WebSocket upgrade passes before anything is
// served. A request must name the server in its Host header as the address it was reached at
// (127.0.0.1:PORT or localhost:PORT, or the --view-address given), so a web page elsewhere cannot reach it
// through a DNS name rebound to 127.0.0.1; and it must carry the random token of the printed URL
// (?token=...), so another local user or a page that guesses the port gets 403. Pure functions, no I/O.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace sea::apps::view {

// 32 hex digits (128 bits) from std::random_device (/dev/urandom on Linux).
std::string make_token();

// The value of `name` in the query of a request target ("/ws?token=abc&x=1"), percent-decoding not needed
// for the token's hex digits; empty when absent.
std::optional<std::string> query_param(std::string_view target, std::string_view name);

// The path of a target, without its query ("/files/fit.dat?token=x" -> "/files/fit.dat").
std::string_view target_path(std::string_view target);

enum class Verdict : uint8_t { kOk = 0, kBadHost, kBadToken };

struct GuardConfig {
  std::string token;
  std::string address;  // the address bound (127.0.0.1 by default)
  uint16_t port = 0;
};

// The Host header must be one of 127.0.0.1:PORT, localhost:PORT, [::1]:PORT or ADDRESS:PORT, or, when bound
// to every interface (0.0.0.0 or ::), any IP address with the port (a browser on another machine reaches it
// by one; a rebound DNS name is never an address); the token must equal config.token (constant-time compare).
Verdict check_request(const GuardConfig& config, std::string_view host, std::string_view target);

// A file name the report server may open from its directory: no slash, no "..", not hidden, not empty.
bool is_plain_file_name(std::string_view name);

// A path the report server may open below its directory: at most kMaxReportDepth plain names joined by '/'
// ("identify/fit.dat"), so nothing above the directory (no "..", no absolute path) is reachable.
inline constexpr int kMaxReportDepth = 2;
bool is_report_path(std::string_view path);

}  // namespace sea::apps::view
