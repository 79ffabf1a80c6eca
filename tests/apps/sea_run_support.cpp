#include "sea_run_support.hpp"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include <sys/wait.h>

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
  for (const auto& v : design::comparison_variants()) {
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

InProcessRun run_in_process(const device::ControllerParams& params, const plant::PlantConfig& plant,
                            double duration_s, const device::ReferenceParams& reference, uint64_t seed) {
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

std::string tool(const std::string& name) {
  return std::string(SEA_BINARY_DIR) + "/apps/" + name + "/" + name;
}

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
  if (!col("seq", &log.seq) || !col("t", &log.t) || !col("r", &log.r) || !col("y", &log.y) ||
      !col("u", &log.u) || !col("u0", &log.u0) || !col("u_d", &log.u_d) || !col("d_e", &log.d_e) ||
      !col("s2", &log.s2) || !col("flags", &log.flags)) {
    return std::nullopt;
  }
  return log;
}

std::string write_text(const std::string& path, const std::string& text) {
  std::ofstream f(path);
  f << text;
  return path;
}

}  // namespace sea::run_test
