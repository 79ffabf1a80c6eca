#include "common/activity.hpp"

#include <algorithm>
#include <cstdio>

#include "common/exit_codes.hpp"

namespace sea::apps {

std::string end_text(const ActivityEnd& end) {
  auto with = [&end](const char* kind) { return end.reason.empty() ? std::string(kind) : kind + (": " + end.reason); };
  switch (end.kind) {
    case EndKind::kCompleted: return "completed";
    case EndKind::kInterrupted: return with("interrupted");
    case EndKind::kStoppedEarly: return with("stopped early");
    case EndKind::kFault: return with("fault");
    case EndKind::kSilent: return with("device silent");
    case EndKind::kLinkLost: return with("link lost");
    case EndKind::kLogFailed: return with("log write failed");
  }
  return "unknown";
}

int exit_code(const ActivityEnd& end) {
  switch (end.kind) {
    case EndKind::kCompleted: return kExitOk;
    case EndKind::kInterrupted: return kExitInterrupted;
    case EndKind::kFault: return kExitFault;
    case EndKind::kStoppedEarly:
    case EndKind::kSilent:
    case EndKind::kLinkLost: return kExitLink;
    case EndKind::kLogFailed: return kExitBadInput;
  }
  return kExitLink;
}

ActivityEnd end_from_poll_error(const link::Error& error, const link::Session& session) {
  ActivityEnd end;
  if (error.code == link::ErrorCode::kFault) {
    end.kind = EndKind::kFault;
    end.fault = session.last_fault() ? session.last_fault()->code : session.reported_fault();
    end.reason = device::to_string(end.fault);
    if (session.last_fault()) {
      char at[48];
      std::snprintf(at, sizeof at, " at t = %.3f s", static_cast<double>(session.last_fault()->t_us) * 1e-6);
      end.reason += at;
    }
  } else {
    end.kind = EndKind::kLinkLost;
    end.reason = error.message;
  }
  return end;
}

uint64_t planned_rows(uint64_t samples, uint64_t decimate) {
  if (samples == 0) return 0;
  if (decimate <= 1) return samples;
  const uint64_t last = samples - 1;
  return last / decimate + 1 + (last % decimate != 0 ? 1 : 0);
}

uint64_t missing_rows(uint64_t rows, uint64_t planned, uint64_t lost_on_link) {
  if (planned == 0) return lost_on_link;
  return planned > rows ? planned - rows : 0;
}

std::string samples_line(uint64_t rows, uint64_t planned, uint64_t lost_on_link) {
  const uint64_t missing = missing_rows(rows, planned, lost_on_link);
  std::string s = "samples: " + std::to_string(rows);
  if (planned > 0) s += " of " + std::to_string(planned) + " planned";
  s += " in the log, " + std::to_string(missing) + " missing";
  const uint64_t lost = std::min(lost_on_link, missing);
  if (missing > lost) {
    s += " (" + std::to_string(lost) + " dropped by the link, " + std::to_string(missing - lost) +
         " after the activity ended early)";
  } else if (missing > 0) {
    s += " (dropped by the link)";
  }
  return s;
}

ActivityMonitor::ActivityMonitor(link::Session& session, const Options& options)
    : session_(session), options_(options), last_data_s_(session.transport().now_s()) {}

void ActivityMonitor::started() { last_data_s_ = session_.transport().now_s(); }

void ActivityMonitor::sample(uint32_t seq, bool last) {
  any_ = true;
  last_seq_ = seq;
  last_seen_ = last_seen_ || last;
  last_data_s_ = session_.transport().now_s();
}

std::optional<ActivityEnd> ActivityMonitor::check() {
  if (last_seen_) return ActivityEnd{};
  const double quiet_s = session_.transport().now_s() - last_data_s_;
  const auto state = session_.reported_state();
  if (quiet_s > options_.stall_s && state) {
    if (*state == device::State::kFault) {
      const device::Fault f = session_.reported_fault();
      return ActivityEnd{EndKind::kFault,
                         std::string(device::to_string(f)) + " (reported by a ping reply: the FAULT frame was lost)",
                         f};
    }
    if (*state == device::State::kIdle) {
      const uint64_t next = any_ ? static_cast<uint64_t>(last_seq_) + 1 : 0;
      if (options_.planned_samples > 0 && next + options_.tail_tolerance_samples >= options_.planned_samples) {
        return ActivityEnd{};  // it ended where planned; its last frames were lost on the link
      }
      std::string where = any_ ? "after sample " + std::to_string(last_seq_) : std::string("before its first sample");
      if (options_.planned_samples > 0) where += " of " + std::to_string(options_.planned_samples);
      return ActivityEnd{EndKind::kStoppedEarly,
                         "the device went idle " + where +
                             " without a fault: it was stopped by a command (a STOP from another program on " +
                             session_.port() + "?) or ended the activity itself"};
    }
  }
  if (quiet_s > options_.silence_s) {
    char seconds[32];
    std::snprintf(seconds, sizeof seconds, "%.1f", options_.silence_s);
    return ActivityEnd{EndKind::kSilent,
                       "no telemetry from the device on " + session_.port() + " for " + seconds + " s"};
  }
  return std::nullopt;
}

}  // namespace sea::apps
