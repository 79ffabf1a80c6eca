#include "common/tool.hpp"

#include <signal.h>

#include <algorithm>
#include <cctype>
#include <csignal>
#include <ctime>
#include <iostream>
#include <string_view>

#include "common/exit_codes.hpp"
#include "sea/version.hpp"

namespace sea::apps {

void Tool::error(std::string_view message) const { std::cerr << name_ << ": error: " << message << "\n"; }

int Tool::fail(std::string_view message, int code) const {
  error(message);
  return code;
}

void Tool::warn(std::string_view message) const { std::cerr << name_ << ": warning: " << message << "\n"; }

void Tool::note(std::string_view message) const { std::cerr << name_ << ": note: " << message << "\n"; }

void Tool::say(std::string_view message) const { std::cerr << name_ << ": " << message << "\n"; }

void Tool::add_version_flag(CLI::App& app) const {
  app.set_version_flag("--version", name_ + " " + sea::kVersion, "print the version and exit");
}

std::optional<int> Tool::parse(CLI::App& app, int argc, char** argv) const {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);  // prints the help, the version or the complaint
    return rc == 0 ? kExitOk : kExitUsage;
  }
  return std::nullopt;
}

void install_stop_handlers(void (*handler)(int)) {
  struct sigaction sa {};
  sa.sa_handler = handler;  // no SA_RESTART
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  signal(SIGPIPE, SIG_IGN);
}

std::string utc_timestamp() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::string shell_word(const std::string& word) {
  const bool plain = !word.empty() && std::all_of(word.begin(), word.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) != 0 ||
           std::string_view("_./:=,+-@%").find(c) != std::string_view::npos;
  });
  if (plain) return word;
  std::string out = "'";
  for (const char c : word) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

}  // namespace sea::apps
