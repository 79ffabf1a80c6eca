// Running the built tools from a test as a user would: spawn with arguments, stdout and stderr captured
// to files, wait with a timeout, send signals. Used by sea_chirp_e2e_test.cpp (sea-sim + sea-chirp).
#pragma once

#include <sys/types.h>

#include <string>
#include <vector>

namespace sea::chirp_e2e {

std::string tool_path(const std::string& tool);  // SEA_BINARY_DIR/apps/<tool>/<tool>
std::string temp_dir();                          // a fresh directory for this test process

class Process {
 public:
  // Starts `path args...`; stdout and stderr go to files in temp_dir().
  Process(const std::string& path, const std::vector<std::string>& args);
  ~Process();  // SIGKILLs and reaps the child if it still runs
  Process(const Process&) = delete;
  Process& operator=(const Process&) = delete;

  // Exit code (128 + signal if killed by one), or -1 if it did not end within timeout_s.
  int wait(double timeout_s);
  void signal(int sig);
  bool running();
  // The first full line of stdout, waiting up to timeout_s (empty if none).
  std::string first_line(double timeout_s);
  std::string out() const;
  std::string err() const;
  pid_t pid() const { return pid_; }

 private:
  pid_t pid_ = -1;
  int status_ = -1;
  bool reaped_ = false;
  std::string out_path_, err_path_;
};

// Runs to completion; returns the exit code (or -1 on timeout, then kills it).
struct Run {
  int code;
  std::string out;
  std::string err;
};
Run run(const std::string& path, const std::vector<std::string>& args, double timeout_s = 120.0);

}  // namespace sea::chirp_e2e
