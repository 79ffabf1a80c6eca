// Helpers for sea-run's end-to-end tests: the paper's designs, an in-process run through the real link
// (Session + SimTransport + verified upload), running the built tools, and reading run.csv back.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "sea/design/design.hpp"
#include "sea/design/prediction.hpp"
#include "sea/device/controller.hpp"
#include "sea/device/protocol.hpp"
#include "sea/plant/plant_config.hpp"

namespace sea::run_test {

// The paper's G(s) = 0.6945 / (s^2 + 21.57 s + 49.95).
lti::TransferFunction paper_model();
// design_controller() on the paper's model with the options given (default: the paper's ISMC+DOB).
design::Design paper_design(const design::DesignOptions& options = {});
// A named variant of the comparison table ("state feedback", "ISMC sign", "ISMC+DOB sign", ...).
device::ControllerParams variant(const design::Design& d, const std::string& name);

// The paper plant with its d = 200 step at 1 s (what configs/sim.json's demo has).
plant::PlantConfig paper_plant_with_step();

struct InProcessRun {
  std::vector<device::TelemetryRunMsg> frames;
  std::optional<device::Fault> fault;
  bool refused = false;
  std::string message;
};

// Upload + verify + run `duration_s` (reference r) on an in-process virtual SEA, as sea-run does.
InProcessRun run_in_process(const device::ControllerParams& params, const plant::PlantConfig& plant, double duration_s,
                            const device::ReferenceParams& reference = {}, uint64_t seed = 1);

// The built tool's path: SEA_BINARY_DIR/apps/<tool>/<tool>.
std::string tool(const std::string& name);
// A fresh empty directory under the build tree for one test.
std::string scratch_dir(const std::string& test_name);

struct Exec {
  int exit_code = -1;
  std::string out;
  std::string err;
};
// Runs a shell command line, capturing stdout and stderr (through files in scratch dir `dir`).
Exec run_command(const std::string& command, const std::string& dir);

// run.csv read back (via io::read_csv): columns by name, metadata.
struct RunLog {
  std::vector<double> seq, t, r, y, u, u0, u_d, d_e, s2, flags;
  std::vector<std::string> comments;  // every `#` line (metadata and the closing summary)
  std::string text;
};
std::optional<RunLog> read_run_log(const std::string& path);

// Writes a controller.json for params (through io's controller writer, as sea-design does), with the
// prediction sea-design stores: the paper's scenario (d = 200 at 1 s, 6 s) on the nominal plant, y measured.
bool write_controller(const design::Design& d, const device::ControllerParams& params, const std::string& path,
                      bool with_prediction = true);
// The scenario of that prediction.
design::Scenario predicted_scenario();

// A child process (fork + exec), its stdout readable through a pipe.
struct Child {
  int pid = -1;
  int stdout_fd = -1;
};
Child spawn(const std::vector<std::string>& argv, const std::string& stderr_path, const std::string& stdout_path = "");
// The first line of the child's stdout (without the newline), waiting up to timeout_s; "" on timeout.
std::string read_line(const Child& c, double timeout_s);
// Waits up to timeout_s for the child to exit; its exit code (128 + signal when killed), or -1 if still running.
int wait_exit(Child& c, double timeout_s);
// SIGKILL and reap (for cleanup).
void kill_child(Child& c);
// Number of data rows in a growing run.csv (lines not starting with '#', minus the header).
size_t count_rows(const std::string& path);

// Writes a sim config file (JSON text) and returns its path.
std::string write_text(const std::string& path, const std::string& text);

}  // namespace sea::run_test
