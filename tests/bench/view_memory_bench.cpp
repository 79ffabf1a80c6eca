// The web view's memory whatever the browsers do: sea-run's 7 channels published at `rate_hz` for
// `seconds` into a LiveView with two WebSocket clients, one that reads everything and one that completed the
// handshake and never reads again (a 4 kB receive window), printing the process's resident memory (VmRSS)
// every 5 s, the view's counters, and the worst publish() time. Bounded means: the RSS stops growing once the
// history (2 MB) is full, and the stalled client's queue stays at its 8 frames.
//
//   build/ci/tests/bench/view_memory_bench [seconds=60] [rate_hz=1000]
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <thread>

#include "common/view/live_view.hpp"

namespace {

long rss_kb() {
  std::ifstream f("/proc/self/status");
  std::string line;
  while (std::getline(f, line)) {
    if (line.rfind("VmRSS:", 0) == 0) return std::strtol(line.c_str() + 6, nullptr, 10);
  }
  return 0;
}

int ws_client(uint16_t port, const std::string& token, int rcvbuf) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  if (rcvbuf > 0) ::setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &rcvbuf, sizeof rcvbuf);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) return -1;
  const std::string req = "GET /ws?token=" + token + " HTTP/1.1\r\nHost: 127.0.0.1:" + std::to_string(port) +
                          "\r\nUpgrade: websocket\r\nConnection: Upgrade\r\nSec-WebSocket-Key: "
                          "dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n\r\n";
  (void)::send(fd, req.data(), req.size(), 0);
  char buf[256];
  (void)::recv(fd, buf, sizeof buf, 0);
  return fd;
}

}  // namespace

int main(int argc, char** argv) {
  const double seconds = argc > 1 ? std::atof(argv[1]) : 60.0;
  const double rate_hz = argc > 2 ? std::atof(argv[2]) : 1000.0;
  sea::apps::view::ViewOptions o;
  o.channels = {"r", "y", "u", "u0", "u_d", "d_e", "s2"};
  auto v = sea::apps::view::LiveView::start(o);
  if (!v) {
    std::fprintf(stderr, "view_memory_bench: %s\n", v.error().c_str());
    return 1;
  }
  auto& view = **v;
  std::printf("view_memory_bench: before any client: RSS %ld kB\n", rss_kb());
  const int stalled = ws_client(view.port(), view.token(), 4096);
  const int reader = ws_client(view.port(), view.token(), 0);
  std::atomic<bool> done{false};
  std::atomic<uint64_t> read_bytes{0};
  std::thread drain([&] {
    char buf[65536];
    while (!done.load()) {
      const ssize_t n = ::recv(reader, buf, sizeof buf, 0);
      if (n <= 0) break;
      read_bytes.fetch_add(static_cast<uint64_t>(n));
    }
  });
  const auto t0 = std::chrono::steady_clock::now();
  double worst_publish_s = 0.0;
  uint32_t seq = 0;
  double next_report_s = 5.0;
  while (true) {
    const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (t >= seconds) break;
    while (seq < static_cast<uint32_t>(t * rate_hz)) {
      sea::apps::view::ViewSample s;
      s.seq = seq;
      s.t_s = seq / rate_hz;
      for (size_t c = 0; c < 7; ++c) s.v[c] = 0.001f * static_cast<float>(seq % 1000) + static_cast<float>(c);
      const auto p0 = std::chrono::steady_clock::now();
      view.publish(s);
      worst_publish_s =
          std::max(worst_publish_s, std::chrono::duration<double>(std::chrono::steady_clock::now() - p0).count());
      ++seq;
    }
    if (t >= next_report_s) {
      const auto c = view.counters();
      std::printf(
          "view_memory_bench: t %3.0f s: RSS %ld kB; published %llu, ring dropped %llu, frames %llu, frames dropped "
          "(stalled client) %llu, queued %zu bytes, reader got %.1f MB\n",
          t, rss_kb(), static_cast<unsigned long long>(c.published), static_cast<unsigned long long>(c.ring_dropped),
          static_cast<unsigned long long>(c.frames_built), static_cast<unsigned long long>(c.frames_dropped),
          c.queued_bytes, static_cast<double>(read_bytes.load()) / 1e6);
      std::fflush(stdout);
      next_report_s += 5.0;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  std::printf("view_memory_bench: worst publish() %.1f us over %u samples at %.0f Hz\n", 1e6 * worst_publish_s, seq,
              rate_hz);
  done.store(true);
  ::shutdown(reader, SHUT_RDWR);
  drain.join();
  ::close(reader);
  ::close(stalled);
  return 0;
}
