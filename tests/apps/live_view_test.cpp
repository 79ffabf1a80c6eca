// The view's server as a browser (or an attacker's page) meets it: plain POSIX sockets speaking HTTP/1.1 and
// the WebSocket handshake by hand, so the test does not share the server's library.
#include "common/view/live_view.hpp"

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include "common/view/request_guard.hpp"
#include "common/view/sample_ring.hpp"

namespace sea::apps::view {
namespace {

using namespace std::chrono_literals;

class Socket {
 public:
  explicit Socket(uint16_t port, int rcvbuf_bytes = 0) {
    fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    if (rcvbuf_bytes > 0) ::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &rcvbuf_bytes, sizeof rcvbuf_bytes);
    timeval tv{5, 0};
    ::setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(port);
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    connected_ = ::connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
  }
  ~Socket() { ::close(fd_); }
  Socket(const Socket&) = delete;
  Socket& operator=(const Socket&) = delete;
  bool connected() const { return connected_; }
  void send(const std::string& s) const {
    ASSERT_EQ(::send(fd_, s.data(), s.size(), 0), static_cast<ssize_t>(s.size()));
  }
  // Bytes until `n` have arrived (or the peer closed / 5 s passed).
  std::string read_exactly(size_t n) {
    while (buf_.size() < n) {
      char tmp[65536];
      const ssize_t got = ::recv(fd_, tmp, sizeof tmp, 0);
      if (got <= 0) break;
      buf_.append(tmp, static_cast<size_t>(got));
    }
    std::string out = buf_.substr(0, n);
    buf_.erase(0, out.size());
    return out;
  }
  // An HTTP response's head (through the blank line).
  std::string read_head() {
    while (buf_.find("\r\n\r\n") == std::string::npos) {
      char tmp[4096];
      const ssize_t got = ::recv(fd_, tmp, sizeof tmp, 0);
      if (got <= 0) break;
      buf_.append(tmp, static_cast<size_t>(got));
    }
    const size_t end = buf_.find("\r\n\r\n");
    std::string head = buf_.substr(0, end == std::string::npos ? buf_.size() : end + 4);
    buf_.erase(0, head.size());
    return head;
  }
  // One unmasked server-to-client WebSocket text frame's payload ("" on error).
  std::string read_ws_text() {
    const std::string h = read_exactly(2);
    if (h.size() < 2) return {};
    uint64_t len = static_cast<uint8_t>(h[1]) & 0x7fu;
    if (len == 126) {
      const std::string e = read_exactly(2);
      len = (static_cast<uint64_t>(static_cast<uint8_t>(e[0])) << 8) | static_cast<uint8_t>(e[1]);
    } else if (len == 127) {
      const std::string e = read_exactly(8);
      len = 0;
      for (const char c : e) len = (len << 8) | static_cast<uint8_t>(c);
    }
    return read_exactly(static_cast<size_t>(len));
  }
  int fd() const { return fd_; }

 private:
  int fd_ = -1;
  bool connected_ = false;
  std::string buf_;
};

std::string get(uint16_t port, const std::string& target, const std::string& host) {
  Socket s(port);
  s.send("GET " + target + " HTTP/1.1\r\nHost: " + host + "\r\nConnection: close\r\n\r\n");
  return s.read_head();
}

std::string host_of(const LiveView& v) { return "127.0.0.1:" + std::to_string(v.port()); }

std::unique_ptr<LiveView> start_view(ViewOptions o = {}) {
  if (o.channels.empty()) o.channels = {"y", "u"};
  auto v = LiveView::start(o);
  EXPECT_TRUE(v.has_value()) << (v ? "" : v.error());
  return v ? std::move(*v) : nullptr;
}

// The upgrade request a browser sends (the key is RFC 6455's example).
std::string upgrade_request(const std::string& target, const std::string& host) {
  return "GET " + target + " HTTP/1.1\r\nHost: " + host +
         "\r\nUpgrade: websocket\r\nConnection: Upgrade\r\nSec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\n"
         "Sec-WebSocket-Version: 13\r\n\r\n";
}

TEST(LiveView, RefusesARequestWithoutTheToken) {
  auto v = start_view();
  EXPECT_EQ(get(v->port(), "/", host_of(*v)).substr(0, 12), "HTTP/1.1 403");
  EXPECT_EQ(get(v->port(), "/chart.js", host_of(*v)).substr(0, 12), "HTTP/1.1 403");
  EXPECT_EQ(get(v->port(), "/?token=0123", host_of(*v)).substr(0, 12), "HTTP/1.1 403");
  EXPECT_GE(v->counters().http_refused, 3u);
}

TEST(LiveView, ServesThePageWithTheTokenToTheNamedHost) {
  auto v = start_view();
  EXPECT_EQ(get(v->port(), "/?token=" + v->token(), host_of(*v)).substr(0, 12), "HTTP/1.1 200");
  EXPECT_EQ(get(v->port(), "/?token=" + v->token(), "localhost:" + std::to_string(v->port())).substr(0, 12),
            "HTTP/1.1 200");
  EXPECT_EQ(v->url(), "http://127.0.0.1:" + std::to_string(v->port()) + "/?token=" + v->token());
}

TEST(LiveView, RefusesAHostHeaderThatIsNotItself) {
  // A page on evil.example whose name was rebound to 127.0.0.1 sends its own name as Host.
  auto v = start_view();
  const std::string t = "/?token=" + v->token();
  EXPECT_EQ(get(v->port(), t, "evil.example:" + std::to_string(v->port())).substr(0, 12), "HTTP/1.1 403");
  EXPECT_EQ(get(v->port(), t, "127.0.0.1").substr(0, 12), "HTTP/1.1 403");
  EXPECT_EQ(get(v->port(), t, "127.0.0.1:1").substr(0, 12), "HTTP/1.1 403");
}

TEST(LiveView, RefusesAWebSocketUpgradeWithoutTheToken) {
  auto v = start_view();
  Socket s(v->port());
  s.send(upgrade_request("/ws", host_of(*v)));
  EXPECT_EQ(s.read_head().substr(0, 12), "HTTP/1.1 403");
  Socket w(v->port());
  w.send(upgrade_request("/ws?token=" + v->token(), "evil.example:" + std::to_string(v->port())));
  EXPECT_EQ(w.read_head().substr(0, 12), "HTTP/1.1 403");
}

TEST(LiveView, SendsTheChannelsAndThenEverySampleAsWebSocketFrames) {
  ViewOptions o;
  o.channels = {"r", "y"};
  o.meta_json = R"({"title":"test run"})";
  auto v = start_view(o);
  Socket s(v->port());
  s.send(upgrade_request("/ws?token=" + v->token(), host_of(*v)));
  ASSERT_EQ(s.read_head().substr(0, 12), "HTTP/1.1 101");
  const std::string hello = s.read_ws_text();
  EXPECT_NE(hello.find(R"("channels":["r","y"])"), std::string::npos) << hello;
  EXPECT_NE(hello.find(R"("title":"test run")"), std::string::npos) << hello;
  for (uint32_t k = 0; k < 100; ++k) {
    ViewSample smp;
    smp.seq = k;
    smp.t_s = 0.001 * k;
    smp.v[0] = 1.0f;
    smp.v[1] = static_cast<float>(k);
    v->publish(smp);
  }
  std::string last;
  for (int i = 0; i < 20 && last.find(R"("total":100)") == std::string::npos; ++i) last = s.read_ws_text();
  EXPECT_NE(last.find(R"("total":100)"), std::string::npos) << last;
  EXPECT_NE(last.find(",99]]"), std::string::npos) << "the last y sample: " << last;
  EXPECT_EQ(v->counters().published, 100u);
  EXPECT_EQ(v->counters().ring_dropped, 0u);
}

TEST(LiveView, KeepsAtMostTheScreensPointsPerFrame) {
  ViewOptions o;
  o.max_points_per_frame = 50;
  o.frame_period_s = 0.2;  // all 1000 samples land in one frame
  auto v = start_view(o);
  Socket s(v->port());
  s.send(upgrade_request("/ws?token=" + v->token(), host_of(*v)));
  ASSERT_EQ(s.read_head().substr(0, 12), "HTTP/1.1 101");
  (void)s.read_ws_text();
  for (uint32_t k = 0; k < 1000; ++k) v->publish(ViewSample{.seq = k, .t_s = 0.001 * k});
  std::string frame;
  for (int i = 0; i < 20 && frame.find(R"("total":1000)") == std::string::npos; ++i) frame = s.read_ws_text();
  ASSERT_NE(frame.find(R"("total":1000)"), std::string::npos);
  EXPECT_LE(v->counters().points_sent, 51u * 2u);  // 50 plus the last, in at most two frames
  EXPECT_NE(frame.find("0.999]"), std::string::npos) << "the last sample is always kept: " << frame;
}

TEST(LiveView, AClientThatStopsReadingNeitherBlocksPublishNorGrowsMemory) {
  ViewOptions o;
  o.client_queue_frames = 4;
  o.frame_period_s = 0.005;  // 200 frames/s: the kernel's socket buffers fill within the test
  auto v = start_view(o);
  Socket s(v->port(), 4096);  // a small receive window: the kernel's buffers fill within a second
  s.send(upgrade_request("/ws?token=" + v->token(), host_of(*v)));
  ASSERT_EQ(s.read_head().substr(0, 12), "HTTP/1.1 101");
  // Then it never reads again. 3 s of telemetry at up to 200 kHz (full 400-point frames), each publish timed.
  double worst_publish_s = 0.0;
  uint32_t seq = 0;
  const auto end = std::chrono::steady_clock::now() + 3s;
  size_t worst_queued = 0;
  while (std::chrono::steady_clock::now() < end) {
    for (int i = 0; i < 200; ++i) {
      ViewSample smp{.seq = seq, .t_s = 5e-6 * seq};
      for (auto& x : smp.v) x = 1.2345678f * static_cast<float>(seq);
      ++seq;
      const auto t0 = std::chrono::steady_clock::now();
      v->publish(smp);
      worst_publish_s =
          std::max(worst_publish_s, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    worst_queued = std::max(worst_queued, v->counters().queued_bytes);
    std::this_thread::sleep_for(1ms);
  }
  const ViewCounters c = v->counters();
  // A publish() that waited for the stalled client would wait for the whole test; 50 ms leaves room for the
  // scheduler of a loaded machine preempting the thread inside one (seen up to a few ms at load 10 on 2 cores).
  EXPECT_LT(worst_publish_s, 0.05) << "publish() waited";
  EXPECT_GT(c.frames_dropped, 0u) << "the stalled client should have lost frames (" << c.frames_built << " built)";
  // 4 frames of at most 401 points x 8 channels of ~14 characters each (the queue's bound), plus the replay of
  // the history (empty here: the client connected first).
  EXPECT_LE(worst_queued, 4u * 401u * 9u * 16u);
  EXPECT_EQ(c.ring_dropped, 0u) << "the server kept draining the ring";
}

TEST(LiveView, APageOpenedLaterFirstGetsTheLatestFrames) {
  auto v = start_view();
  for (uint32_t k = 0; k < 50; ++k) v->publish(ViewSample{.seq = k, .t_s = 0.001 * k});
  std::this_thread::sleep_for(200ms);  // the frame is built before anyone is connected
  Socket s(v->port());
  s.send(upgrade_request("/ws?token=" + v->token(), host_of(*v)));
  ASSERT_EQ(s.read_head().substr(0, 12), "HTTP/1.1 101");
  EXPECT_NE(s.read_ws_text().find(R"("type":"hello")"), std::string::npos);
  EXPECT_NE(s.read_ws_text().find(R"("total":50)"), std::string::npos);
}

TEST(LiveView, StopsOnlyOnAStopWithTheToken) {
  auto v = start_view();
  {
    Socket s(v->port());
    s.send("POST /api/stop HTTP/1.1\r\nHost: " + host_of(*v) + "\r\nContent-Length: 0\r\n\r\n");
    EXPECT_EQ(s.read_head().substr(0, 12), "HTTP/1.1 403");
  }
  EXPECT_FALSE(v->stop_requested());
  {
    Socket s(v->port());
    s.send("GET /api/stop?token=" + v->token() + " HTTP/1.1\r\nHost: " + host_of(*v) + "\r\n\r\n");
    EXPECT_EQ(s.read_head().substr(0, 12), "HTTP/1.1 405");
  }
  EXPECT_FALSE(v->stop_requested()) << "a GET (a link, an <img>) must not stop the actuator";
  Socket s(v->port());
  s.send("POST /api/stop?token=" + v->token() + " HTTP/1.1\r\nHost: " + host_of(*v) + "\r\nContent-Length: 0\r\n\r\n");
  EXPECT_EQ(s.read_head().substr(0, 12), "HTTP/1.1 200");
  EXPECT_TRUE(v->stop_requested());
}

TEST(LiveView, StopsOnTheWebSocketStopMessage) {
  auto v = start_view();
  Socket s(v->port());
  s.send(upgrade_request("/ws?token=" + v->token(), host_of(*v)));
  ASSERT_EQ(s.read_head().substr(0, 12), "HTTP/1.1 101");
  // A masked client text frame "stop" (mask 0).
  s.send(std::string("\x81\x84\0\0\0\0stop", 10));
  for (int i = 0; i < 200 && !v->stop_requested(); ++i) std::this_thread::sleep_for(1ms);
  EXPECT_TRUE(v->stop_requested());
}

TEST(LiveView, ServesTheReportDirectoryAndNothingAboveIt) {
  const auto dir = std::filesystem::temp_directory_path() / ("sea_view_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir / "identify");
  std::ofstream(dir / "identify" / "fit.dat") << "# t_s y y_model residual\n0 1 1 0\n";
  std::ofstream(dir / "run.csv") << "t,y\n0,1\n";
  ViewOptions o;
  o.page = "report";
  o.report_dir = dir.string();
  auto v = start_view(o);
  const std::string t = "?token=" + v->token();
  Socket s(v->port());
  s.send("GET /api/files" + t + " HTTP/1.1\r\nHost: " + host_of(*v) + "\r\nConnection: close\r\n\r\n");
  const std::string head = s.read_head();
  EXPECT_EQ(head.substr(0, 12), "HTTP/1.1 200");
  const std::string body = s.read_exactly(4096);
  EXPECT_NE(body.find(R"("identify/fit.dat")"), std::string::npos) << body;
  EXPECT_NE(body.find(R"("run.csv")"), std::string::npos) << body;
  EXPECT_EQ(get(v->port(), "/files/identify/fit.dat" + t, host_of(*v)).substr(0, 12), "HTTP/1.1 200");
  EXPECT_EQ(get(v->port(), "/files/../etc/passwd" + t, host_of(*v)).substr(0, 12), "HTTP/1.1 403");
  EXPECT_EQ(get(v->port(), "/files//etc/passwd" + t, host_of(*v)).substr(0, 12), "HTTP/1.1 403");
  EXPECT_EQ(get(v->port(), "/files/identify/fit.dat", host_of(*v)).substr(0, 12), "HTTP/1.1 403");
  // A symlink below the directory that points out of it is not served (found in review: /etc/shadow was).
  std::filesystem::create_symlink("/etc/passwd", dir / "passwd.dat");
  std::filesystem::create_directory_symlink("/etc", dir / "etc");
  EXPECT_EQ(get(v->port(), "/files/passwd.dat" + t, host_of(*v)).substr(0, 12), "HTTP/1.1 403");
  EXPECT_EQ(get(v->port(), "/files/etc/passwd" + t, host_of(*v)).substr(0, 12), "HTTP/1.1 403");
  std::filesystem::create_symlink(dir / "identify" / "fit.dat", dir / "fit_link.dat");  // inside: served
  EXPECT_EQ(get(v->port(), "/files/fit_link.dat" + t, host_of(*v)).substr(0, 12), "HTTP/1.1 200");
  std::filesystem::remove_all(dir);
}

TEST(LiveView, RefusesAnAddressThatIsNotOne) {
  ViewOptions o;
  o.address = "localhost.example";
  EXPECT_FALSE(LiveView::start(o).has_value());
}

TEST(SampleRing, RefusesAndCountsWhatDoesNotFitAndDrainsInOrder) {
  SampleRing<int> ring(3);
  EXPECT_TRUE(ring.push(1));
  EXPECT_TRUE(ring.push(2));
  EXPECT_TRUE(ring.push(3));
  EXPECT_FALSE(ring.push(4));
  EXPECT_EQ(ring.dropped(), 1u);
  std::vector<int> out;
  EXPECT_EQ(ring.drain(out), 3u);
  EXPECT_EQ(out, (std::vector<int>{1, 2, 3}));
  EXPECT_TRUE(ring.push(5));
  out.clear();
  ring.drain(out);
  EXPECT_EQ(out, (std::vector<int>{5}));
}

TEST(RequestGuard, ReadsTheTokenFromTheQueryOnly) {
  EXPECT_EQ(query_param("/ws?a=1&token=ab12", "token"), "ab12");
  EXPECT_EQ(query_param("/ws?tokenx=ab12", "token"), std::nullopt);
  EXPECT_EQ(query_param("/token=ab12", "token"), std::nullopt);
  EXPECT_EQ(target_path("/files/x.dat?token=1"), "/files/x.dat");
  EXPECT_EQ(make_token().size(), 32u);
  EXPECT_NE(make_token(), make_token());
}

TEST(RequestGuard, AcceptsAnAddressButNoNameWhenBoundToEveryInterface) {
  GuardConfig c{.token = "t", .address = "0.0.0.0", .port = 8080};
  EXPECT_EQ(check_request(c, "192.168.1.5:8080", "/?token=t"), Verdict::kOk);
  EXPECT_EQ(check_request(c, "[fe80::1]:8080", "/?token=t"), Verdict::kOk);
  EXPECT_EQ(check_request(c, "robot.local:8080", "/?token=t"), Verdict::kBadHost);
  EXPECT_EQ(check_request(c, "192.168.1.5:8081", "/?token=t"), Verdict::kBadHost);
  c.address = "127.0.0.1";
  EXPECT_EQ(check_request(c, "192.168.1.5:8080", "/?token=t"), Verdict::kBadHost);
  EXPECT_EQ(check_request(c, "localhost:8080", "/?token=u"), Verdict::kBadToken);
}

TEST(RequestGuard, AcceptsOnlyPathsBelowTheReportDirectory) {
  EXPECT_TRUE(is_report_path("fit.dat"));
  EXPECT_TRUE(is_report_path("identify/fit.dat"));
  EXPECT_FALSE(is_report_path("a/b/c.dat"));
  EXPECT_FALSE(is_report_path("../x"));
  EXPECT_FALSE(is_report_path("/etc/passwd"));
  EXPECT_FALSE(is_report_path("identify/.hidden"));
  EXPECT_FALSE(is_report_path(""));
}

}  // namespace
}  // namespace sea::apps::view
