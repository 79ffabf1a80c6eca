// The local web view of a tool: a small HTTP + WebSocket server (Boost.Beast on one thread of its own) that
// serves one page, the Debian copy of Chart.js, and, to the page's WebSocket, the telemetry as it arrives.
//
//   auto v = LiveView::start(options);           // binds, prints nothing (the caller prints v->url())
//   v->publish(sample);                          // per telemetry frame, from the device loop: never waits
//   v->set_status(status);                       // state, progress, link statistics, fault
//   if (v->stop_requested()) ...                 // the page's stop button: the caller sends STOP
//
// The device loop never waits for the view: publish() is a wait-free push into a bounded ring (full: the
// sample is dropped for the view, counted, and the CSV log is unaffected), set_status() a try-lock. The
// server thread drains the ring 30 times a second, keeps at most max_points_per_frame points of what came
// (every n-th: the page is a screen, not a log), and offers the frame to every browser; a browser whose
// queue holds client_queue_frames unsent frames (it stopped reading) loses the new ones. So memory is
// bounded (ring + history + clients x queue x frame size) whatever the browser does. A page opened during the
// run first gets the latest frames (history_bytes of them: sea-run's 7 channels at 1 kHz make 53 kB of frames
// per second, so about 40 s; tests/bench/view_memory_bench).
//
// Safe by default: binds 127.0.0.1; every request presents the URL's random token and a Host header naming
// the server (request_guard.hpp), else 403. With report_dir set (sea-view), /api/files lists the plain
// files of that directory and /files/NAME serves one of them; nothing else of the file system is reachable.
#pragma once

#include <array>
#include <cstdint>
#include <expected>
#include <memory>
#include <string>
#include <vector>

namespace sea::apps::view {

inline constexpr std::size_t kMaxChannels = 8;

struct ViewSample {
  uint32_t seq = 0;
  double t_s = 0.0;
  std::array<float, kMaxChannels> v{};  // the channels named in ViewOptions::channels, in that order
  uint8_t flags = 0;
};

// What the page shows beside the plots. Strings are short lines.
// Appends `s` as a JSON string literal (quotes, escapes, control characters as \u00XX): every text a page gets.
void append_json_string(std::string& out, std::string_view s);

struct ViewStatus {
  std::string state;         // "running", "exciting", "idle", "fault", "stopped", "completed"
  double progress = -1.0;    // 0..1, < 0 unknown (a run until STOP)
  double t_s = 0.0;          // device time of the last sample
  std::string fault;         // fault name, "" when none
  double fault_t_s = 0.0;    // device time when the fault was seen
  std::string link;          // the host's link counters (link_summary)
  std::string device_stats;  // the device's STATS line, when read
  std::string end;           // "" while running; why it ended
};

struct ViewOptions {
  std::string tool = "sea-run";
  std::string page = "live";  // "live" (a device run) or "report" (sea-view)
  std::string address = "127.0.0.1";
  uint16_t port = 0;                  // 0: a free port chosen by the system
  std::vector<std::string> channels;  // names of ViewSample::v's entries (at most kMaxChannels)
  std::string meta_json = "{}";       // a JSON object sent to the page once (title, prediction, units)
  std::string report_dir;             // sea-view: the directory served under /files/
  std::string chartjs_path = "/usr/share/javascript/chart.js/chart.min.js";  // libjs-chart.js
  std::size_t ring_samples = 16384;        // the handoff from the device loop (about 16 s at 1 kHz)
  std::size_t max_points_per_frame = 400;  // per 1/30 s frame: 12 kpoints/s per channel on screen
  std::size_t client_queue_frames = 8;     // unsent frames per browser before it loses frames
  std::size_t history_bytes = 2u << 20;    // the latest frames, replayed to a page opened later (0: none)
  std::size_t max_connections = 16;        // HTTP + WebSocket; more are closed at once
  double frame_period_s = 1.0 / 30.0;
  double linger_s = 0.3;  // at close: how long the last frames may take to reach the browsers
};

// What the view did, for the tests and the figures.
struct ViewCounters {
  uint64_t published = 0;     // samples handed to publish()
  uint64_t ring_dropped = 0;  // refused by the full ring
  uint64_t points_sent = 0;   // points put into frames (after the screen's decimation)
  uint64_t frames_built = 0;
  uint64_t frames_dropped = 0;   // frames a slow browser did not get (its queue was full)
  uint64_t http_refused = 0;     // 403s (token or Host)
  std::size_t clients = 0;       // WebSocket clients now
  std::size_t queued_bytes = 0;  // bytes waiting in the clients' queues now
};

class LiveView {
 public:
  // Binds address:port and starts the server thread. Errors: one line (bad address, port in use, too many
  // channels).
  static std::expected<std::unique_ptr<LiveView>, std::string> start(const ViewOptions& options);
  // Sends what is queued (for up to linger_s), then stops the thread and closes every connection.
  ~LiveView();
  LiveView(const LiveView&) = delete;
  LiveView& operator=(const LiveView&) = delete;

  // http://ADDRESS:PORT/?token=TOKEN
  std::string url() const;
  uint16_t port() const;
  const std::string& token() const;

  void publish(const ViewSample& sample) noexcept;
  // Never waits: false (nothing changed) when the server thread is reading the status at that moment.
  bool set_status(const ViewStatus& status) noexcept;
  // The last status (the run's end, a fault): waits for the lock. Not for the device loop.
  void finish(const ViewStatus& status);
  // True once a browser pressed stop (POST /api/stop or the WebSocket message "stop").
  bool stop_requested() const noexcept;
  ViewCounters counters() const;

  struct Impl;

 private:
  explicit LiveView(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace sea::apps::view
