#include "common/view/request_guard.hpp"

#include <arpa/inet.h>

#include <array>
#include <random>

namespace sea::apps::view {

std::string make_token() {
  std::random_device rd;
  static constexpr std::array<char, 16> kHex = {'0', '1', '2', '3', '4', '5', '6', '7',
                                                '8', '9', 'a', 'b', 'c', 'd', 'e', 'f'};
  std::string token;
  for (int i = 0; i < 4; ++i) {
    uint32_t word = rd();
    for (int j = 0; j < 8; ++j) {
      token += kHex[word & 0xfu];
      word >>= 4;
    }
  }
  return token;
}

std::optional<std::string> query_param(std::string_view target, std::string_view name) {
  const size_t q = target.find('?');
  if (q == std::string_view::npos) return std::nullopt;
  std::string_view query = target.substr(q + 1);
  while (!query.empty()) {
    const size_t amp = query.find('&');
    const std::string_view pair = query.substr(0, amp);
    const size_t eq = pair.find('=');
    if (pair.substr(0, eq) == name) {
      return eq == std::string_view::npos ? std::string() : std::string(pair.substr(eq + 1));
    }
    if (amp == std::string_view::npos) break;
    query = query.substr(amp + 1);
  }
  return std::nullopt;
}

std::string_view target_path(std::string_view target) { return target.substr(0, target.find('?')); }

namespace {

bool equal_constant_time(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  unsigned diff = 0;
  for (size_t i = 0; i < a.size(); ++i) diff |= static_cast<unsigned>(a[i] ^ b[i]);
  return diff == 0;
}

// "10.0.0.5:PORT" or "[fe80::1]:PORT": an address, not a name (a rebound DNS name is always a name).
bool is_ip_literal_with_port(std::string_view host, const std::string& port) {
  if (host.size() <= port.size() || host.substr(host.size() - port.size()) != port) return false;
  std::string name(host.substr(0, host.size() - port.size()));
  std::array<unsigned char, 16> buf{};
  if (name.size() > 2 && name.front() == '[' && name.back() == ']') {
    return inet_pton(AF_INET6, name.substr(1, name.size() - 2).c_str(), buf.data()) == 1;
  }
  return inet_pton(AF_INET, name.c_str(), buf.data()) == 1;
}

}  // namespace

Verdict check_request(const GuardConfig& config, std::string_view host, std::string_view target) {
  const std::string port = ":" + std::to_string(config.port);
  const bool wildcard = config.address == "0.0.0.0" || config.address == "::";
  const bool host_ok = host == "127.0.0.1" + port || host == "localhost" + port || host == "[::1]" + port ||
                       host == config.address + port || host == "[" + config.address + "]" + port ||
                       (wildcard && is_ip_literal_with_port(host, port));
  if (!host_ok) return Verdict::kBadHost;
  const auto token = query_param(target, "token");
  if (!token || config.token.empty() || !equal_constant_time(*token, config.token)) return Verdict::kBadToken;
  return Verdict::kOk;
}

bool is_plain_file_name(std::string_view name) {
  return !name.empty() && name.front() != '.' && name.find('/') == std::string_view::npos &&
         name.find('\\') == std::string_view::npos && name.find("..") == std::string_view::npos &&
         name.find('\0') == std::string_view::npos;
}

bool is_report_path(std::string_view path) {
  int depth = 0;
  while (true) {
    const size_t slash = path.find('/');
    if (!is_plain_file_name(path.substr(0, slash)) || ++depth > kMaxReportDepth) return false;
    if (slash == std::string_view::npos) return true;
    path = path.substr(slash + 1);
  }
}

}  // namespace sea::apps::view
