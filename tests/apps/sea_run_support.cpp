#include "sea_run_support.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <thread>

#include "sea/io/controller_json.hpp"
#include "sea/io/csv_reader.hpp"
#include "sea/link/controller_upload.hpp"
#include "sea/link/session.hpp"
#include "sea/link/sim_transport.hpp"
#include "sea/sim/virtual_sea.hpp"

namespace sea::run_test {

lti::TransferFunction paper_model() {
  lti::TransferFunction g;
  g.num = Eigen::VectorXd::Constant(1, 0.6945);
  g.den = Eigen::Vector3d(1.0, 21.57, 49.95);
  return g;
}

design::Design paper_design(const design::DesignOptions& options) {
  auto d = design::design_controller(paper_model(), options);
  if (!d) {
    std::fprintf(stderr, "paper_design: %s\n", d.error().message.c_str());
    std::abort();
  }
  return *d;
}

device::ControllerParams variant(const design::Design& d, const std::string& name) {
  for (const auto& v : design::comparison_variants(d)) {
    if (v.name == name) return design::variant_params(d, v);
  }
  std::fprintf(stderr, "variant: no controller named '%s'\n", name.c_str());
  std::abort();
}

plant::PlantConfig paper_plant_with_step() {
  plant::PlantConfig p = plant::PlantConfig::paper();
  p.disturbance.kind = plant::DisturbanceKind::kStep;
  p.disturbance.amplitude = 200.0;
  p.disturbance.start_s = 1.0;
  return p;
}

InProcessRun run_in_process(const device::ControllerParams& params, const plant::PlantConfig& plant, double duration_s,
                            const device::ReferenceParams& reference, uint64_t seed) {
  InProcessRun out;
  auto transport = std::make_unique<link::SimTransport>(plant, sim::default_device_config(plant), seed);
  link::Session session(std::move(transport));
  if (auto h = session.handshake(); !h) {
    out.refused = true;
    out.message = h.error().message;
    return out;
  }
  auto set = link::upload_controller(session, params);
  if (!set) {
    out.refused = true;
    out.message = set.error().message;
    return out;
  }
  session.on_run([&](const device::TelemetryRunMsg& m) { out.frames.push_back(m); });
  session.on_fault([&](const device::FaultMsg& f) { out.fault = f.code; });
  link::RunRequest req;
  req.reference = reference;
  req.reference.duration_s = static_cast<float>(duration_s);
  if (auto s = link::start_run(session, *set, req); !s) {
    out.refused = true;
    out.message = s.error().message;
    return out;
  }
  while (!out.fault && (out.frames.empty() || (out.frames.back().flags & device::kFlagLast) == 0)) {
    auto p = session.poll(0.05);
    if (!p) {
      out.message = p.error().message;
      break;
    }
  }
  return out;
}

std::string tool(const std::string& name) { return std::string(SEA_BINARY_DIR) + "/apps/" + name + "/" + name; }

std::string scratch_dir(const std::string& test_name) {
  const std::filesystem::path dir = std::filesystem::path(SEA_BINARY_DIR) / "test-scratch" / "sea_run" / test_name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

namespace {
std::string slurp(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}
}  // namespace

Exec run_command(const std::string& command, const std::string& dir) {
  const std::string out_path = dir + "/cmd.stdout";
  const std::string err_path = dir + "/cmd.stderr";
  const std::string line = command + " > '" + out_path + "' 2> '" + err_path + "'";
  const int status = std::system(line.c_str());
  Exec e;
  e.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  e.out = slurp(out_path);
  e.err = slurp(err_path);
  return e;
}

std::optional<RunLog> read_run_log(const std::string& path) {
  auto table = io::read_csv(path);
  if (!table) return std::nullopt;
  RunLog log;
  log.text = slurp(path);
  std::istringstream lines(log.text);
  for (std::string l; std::getline(lines, l);) {
    if (!l.empty() && l[0] == '#') log.comments.push_back(l);
  }
  auto col = [&](const char* name, std::vector<double>* out) {
    auto c = table->column(name);
    if (!c) return false;
    *out = **c;
    return true;
  };
  if (!col("seq", &log.seq) || !col("t", &log.t) || !col("r", &log.r) || !col("y", &log.y) || !col("u", &log.u) ||
      !col("u0", &log.u0) || !col("u_d", &log.u_d) || !col("d_e", &log.d_e) || !col("s2", &log.s2) ||
      !col("flags", &log.flags)) {
    return std::nullopt;
  }
  return log;
}

design::Scenario predicted_scenario() {
  design::Scenario sc = design::paper_scenario();
  sc.full_state = false;
  return sc;
}

bool write_controller(const design::Design& d, const device::ControllerParams& params, const std::string& path,
                      bool with_prediction) {
  io::ControllerDocument doc = io::make_controller_document(d);
  doc.params = params;
  doc.tool_version = "test";
  if (with_prediction) {
    const design::Scenario sc = predicted_scenario();
    const design::Trace tr = design::simulate_loop(params, plant::PlantConfig::paper(), sc);
    doc.has_prediction = true;
    doc.predicted.scenario = sc.name;
    doc.predicted.duration_s = sc.duration_s;
    doc.predicted.disturbance = "step";
    doc.predicted.disturbance_amplitude = sc.disturbance.amplitude;
    doc.predicted.disturbance_start_s = sc.disturbance.start_s;
    doc.predicted.metrics = design::trace_metrics(tr);
    design::Scenario full = sc;
    full.full_state = true;
    doc.predicted.full_state_metrics =
        design::trace_metrics(design::simulate_loop(params, plant::PlantConfig::paper(), full));
    double sum = 0.0;
    for (double v : tr.d_e) sum += v;
    doc.predicted.mean_d_e = tr.d_e.empty() ? 0.0 : sum / static_cast<double>(tr.d_e.size());
  }
  auto w = io::write_controller(doc, path);
  if (!w) std::fprintf(stderr, "write_controller: %s\n", w.error().message.c_str());
  return w.has_value();
}

Child spawn(const std::vector<std::string>& argv, const std::string& stderr_path, const std::string& stdout_path) {
  Child c;
  int fds[2] = {-1, -1};
  if (stdout_path.empty() && ::pipe(fds) != 0) return c;
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int err = ::open(stderr_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (err >= 0) ::dup2(err, 2);
    if (stdout_path.empty()) {
      ::dup2(fds[1], 1);
      ::close(fds[0]);
      ::close(fds[1]);
    } else {
      const int out = ::open(stdout_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (out >= 0) ::dup2(out, 1);
    }
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    ::execv(args[0], args.data());
    ::_exit(127);
  }
  if (stdout_path.empty()) {
    ::close(fds[1]);
    c.stdout_fd = fds[0];
  }
  c.pid = pid;
  return c;
}

std::string read_line(const Child& c, double timeout_s) {
  std::string line;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < deadline) {
    pollfd p{c.stdout_fd, POLLIN, 0};
    if (::poll(&p, 1, 50) <= 0) continue;
    char ch = 0;
    if (::read(c.stdout_fd, &ch, 1) != 1) return "";
    if (ch == '\n') return line;
    line += ch;
  }
  return "";
}

int wait_exit(Child& c, double timeout_s) {
  if (c.pid <= 0) return -1;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  for (;;) {
    int status = 0;
    const pid_t r = ::waitpid(c.pid, &status, WNOHANG);
    if (r == c.pid) {
      c.pid = -1;
      if (c.stdout_fd >= 0) ::close(c.stdout_fd);
      c.stdout_fd = -1;
      return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    }
    if (std::chrono::steady_clock::now() >= deadline) return -1;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

void kill_child(Child& c) {
  if (c.pid <= 0) return;
  ::kill(c.pid, SIGKILL);
  (void)wait_exit(c, 5.0);
}

size_t count_rows(const std::string& path) {
  std::ifstream f(path);
  size_t n = 0;
  bool header = false;
  for (std::string l; std::getline(f, l);) {
    if (l.empty() || l[0] == '#') continue;
    if (!header) {
      header = true;
      continue;
    }
    ++n;
  }
  return n;
}

std::string write_text(const std::string& path, const std::string& text) {
  std::ofstream f(path);
  f << text;
  return path;
}

}  // namespace sea::run_test
