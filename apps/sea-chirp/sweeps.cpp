#include "sweeps.hpp"

#include <algorithm>

#include "common/link_summary.hpp"
#include "sea/base/format.hpp"

namespace sea::chirp_app {
namespace {

using apps::ActivityEnd;
using apps::EndKind;

std::string where(std::size_t k, std::size_t n, float amplitude) {
  return " (in sweep " + std::to_string(k) + " of " + std::to_string(n) + ", amplitude " + amplitude_list({amplitude}) +
         ")";
}

}  // namespace

std::expected<SweepsRecording, apps::Failure> record_sweeps(link::Session& session, apps::DeviceLog& log,
                                                            const Plan& plan, double pause_s, const ChirpHooks& hooks) {
  SweepsRecording out;
  const std::size_t n = plan.amplitudes.size();
  ActivityEnd end;
  std::size_t failed = n;
  uint64_t planned_rows = 0;
  std::vector<std::string> sweep_lines;
  for (std::size_t k = 0; k < n; ++k) {
    const float a = plan.amplitudes[k];
    if (k > 0) {
      // The rest between sweeps: the same watch as during one (Ctrl-C, a fault, a lost link).
      if (auto e = rest(session, pause_s, hooks)) {
        end = *e;
        failed = k;
        break;
      }
    }
    device::ChirpParams p = plan.cfg.chirp;
    p.amplitude = a;
    ChirpRecorder recorder(&log, p, static_cast<int>(k));
    auto act = run_chirp(session, &log, recorder, p, hooks);
    if (!act) {
      (void)log.close("not started: " + act.error().message + where(k, n, a), sweep_lines);
      return std::unexpected(act.error());
    }
    SweepRecord s;
    s.amplitude = a;
    s.stats = recorder.stats();
    s.achieved_rate_hz = recorder.achieved_rate_hz();
    s.end = act->end;
    const uint64_t rows_planned = apps::planned_rows(device::chirp_sample_count(p), p.decimate);
    planned_rows += rows_planned;
    sweep_lines.push_back("sweep_" + std::to_string(k) + ": amplitude " + amplitude_list({a}) + "; " +
                          apps::end_text(act->end) + "; samples: " + std::to_string(s.stats.samples) + " of " +
                          std::to_string(rows_planned) + " planned");
    out.all.wall_elapsed_s += act->wall_elapsed_s;
    out.all.rows += s.stats.samples;
    out.sweeps.push_back(s);
    if (!act->end.completed()) {
      end = act->end;
      failed = k;
      break;
    }
  }
  if (failed < n) {
    end.reason += where(failed, n, plan.amplitudes[failed]);
    // The sweeps never started are planned rows that are missing.
    for (std::size_t k = out.sweeps.size(); k < n; ++k) {
      device::ChirpParams p = plan.cfg.chirp;
      p.amplitude = plan.amplitudes[k];
      planned_rows += apps::planned_rows(device::chirp_sample_count(p), p.decimate);
    }
  }
  out.all.closing = sweep_lines;
  out.all.closing.push_back(apps::samples_line(out.all.rows, planned_rows, session.stats().missing_samples));
  out.all.closing.push_back(apps::link_summary(session.stats()));
  if (auto c = log.close(apps::end_text(end), out.all.closing); !c && end.kind != EndKind::kLogFailed) {
    end = {EndKind::kLogFailed, c.error().message, device::Fault::kNone};
  }
  out.all.end = end;
  return out;
}

RecorderStats combined(const std::vector<SweepRecord>& sweeps) {
  RecorderStats all;
  for (const auto& s : sweeps) {
    const RecorderStats& r = s.stats;
    all.samples += r.samples;
    all.saturated += r.saturated;
    all.u_min = std::min(all.u_min, r.u_min);
    all.u_max = std::max(all.u_max, r.u_max);
    all.y_min = std::min(all.y_min, r.y_min);
    all.y_max = std::max(all.y_max, r.y_max);
    if (r.max_u_deviation >= all.max_u_deviation) {
      all.max_u_deviation = r.max_u_deviation;
      all.max_u_deviation_t_s = r.max_u_deviation_t_s;
    }
    all.max_t_error_s = std::max(all.max_t_error_s, r.max_t_error_s);
    all.done = r.done;
    all.fault_flag = all.fault_flag || r.fault_flag;
  }
  return all;
}

}  // namespace sea::chirp_app
