#include "common/view/live_view.hpp"

#include <algorithm>
#include <atomic>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <optional>
#include <sstream>
#include <thread>

#include "common/view/request_guard.hpp"
#include "common/view/sample_ring.hpp"
#include "common/view/view_assets.hpp"

namespace sea::apps::view {
namespace {

namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
namespace net = boost::asio;
using tcp = net::ip::tcp;

// A request's header and body: a page sends nothing larger (the stop is an empty POST).
constexpr std::size_t kHeaderLimitBytes = 8192;
constexpr std::size_t kBodyLimitBytes = 4096;
// A connection that sends no complete request for this long is closed (a stalled or idle browser tab).
constexpr auto kHttpTimeout = std::chrono::seconds(15);
// The largest file /files/ serves (the tools' .dat and .csv files are a few MB at most).
constexpr std::uintmax_t kMaxReportFileBytes = std::uintmax_t{64} * 1024 * 1024;

void append_number(std::string& out, double v, int digits) {
  if (!std::isfinite(v)) {
    out += "null";
    return;
  }
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  out += buf;
}

std::string content_type(std::string_view name) {
  auto ends = [&](std::string_view e) { return name.size() >= e.size() && name.substr(name.size() - e.size()) == e; };
  if (ends(".html")) return "text/html; charset=utf-8";
  if (ends(".js")) return "text/javascript; charset=utf-8";
  if (ends(".css")) return "text/css; charset=utf-8";
  if (ends(".json")) return "application/json";
  if (ends(".png")) return "image/png";
  return "text/plain; charset=utf-8";
}

std::optional<std::string> read_whole_file(const std::filesystem::path& p) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(p, ec);
  if (ec || size > kMaxReportFileBytes) return std::nullopt;
  std::ifstream f(p, std::ios::binary);
  if (!f) return std::nullopt;
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

class WsSession;

}  // namespace

void append_json_string(std::string& out, std::string_view s) {
  out += '"';
  for (const char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\r': out += "\\r"; break;
      case '\t': out += "\\t"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned>(static_cast<unsigned char>(c)));
          out += buf;
        } else {
          out += c;
        }
    }
  }
  out += '"';
}

struct LiveView::Impl {
  ViewOptions opt;
  GuardConfig guard;
  SampleRing<ViewSample> ring;
  std::mutex status_mutex;
  ViewStatus status;
  uint64_t status_version = 0;  // under status_mutex
  uint64_t status_sent = 0;     // server thread only
  std::atomic<bool> stop{false};
  std::atomic<uint64_t> points_sent{0}, frames_built{0}, frames_dropped{0}, http_refused{0};
  std::atomic<std::size_t> clients_now{0}, queued_bytes{0}, connections{0};
  std::atomic<bool> closing{false};
  std::vector<std::weak_ptr<WsSession>> clients;           // server thread only
  std::vector<ViewSample> batch;                           // server thread only
  std::deque<std::shared_ptr<const std::string>> history;  // server thread only: the latest frames
  std::size_t history_size = 0;                            // their bytes
  uint64_t total_seen = 0;                                 // server thread only: samples drained so far

  // Declared last so that they go first: their handlers hold sessions, whose destructors use the atomics.
  net::io_context ioc{1};
  tcp::acceptor acceptor{ioc};
  net::steady_timer timer{ioc};
  std::thread thread;

  explicit Impl(const ViewOptions& o) : opt(o), ring(o.ring_samples) { batch.reserve(o.ring_samples); }

  std::string hello_message() const;
  std::string frame_message();
  void tick();
  void arm_timer();
  void accept();
  void broadcast(const std::shared_ptr<const std::string>& msg);
  http::response<http::string_body> respond(const http::request<http::string_body>& req);
};

namespace {

// One WebSocket client: a bounded queue of frames and one write in flight.
class WsSession : public std::enable_shared_from_this<WsSession> {
 public:
  WsSession(tcp::socket&& socket, LiveView::Impl& view) : ws_(std::move(socket)), view_(view) {
    view_.connections.fetch_add(1);
  }
  ~WsSession() {
    view_.connections.fetch_sub(1);
    view_.queued_bytes.fetch_sub(queued_bytes_);
  }
  WsSession(const WsSession&) = delete;
  WsSession& operator=(const WsSession&) = delete;

  void run(http::request<http::string_body> req) {
    beast::get_lowest_layer(ws_).expires_never();
    ws_.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
    ws_.read_message_max(kBodyLimitBytes);
    auto self = shared_from_this();
    ws_.async_accept(req, [self](beast::error_code ec) {
      if (ec) return;
      self->open_ = true;
      self->view_.clients.push_back(self);
      self->view_.clients_now.store(self->view_.clients.size());
      self->offer(std::make_shared<const std::string>(self->view_.hello_message()), true);
      for (const auto& frame : self->view_.history) self->offer(frame, true);
      self->read();
    });
  }

  // Queues a frame; false (frame dropped for this client) when its queue is full. `replay`: the hello and the
  // history on connection, which the queue's bound does not refuse (history_bytes bounds them).
  bool offer(const std::shared_ptr<const std::string>& msg, bool replay = false) {
    if (!open_) return false;
    if (!replay && queue_.size() >= view_.opt.client_queue_frames) return false;
    queue_.push_back(msg);
    queued_bytes_ += msg->size();
    view_.queued_bytes.fetch_add(msg->size());
    if (!writing_) write_next();
    return true;
  }
  bool open() const { return open_; }
  bool idle() const { return queue_.empty(); }

 private:
  void write_next() {
    writing_ = true;
    ws_.text(true);
    auto self = shared_from_this();
    ws_.async_write(net::buffer(*queue_.front()), [self](beast::error_code ec, std::size_t) {
      const std::size_t n = self->queue_.front()->size();
      self->queue_.pop_front();
      self->queued_bytes_ -= n;
      self->view_.queued_bytes.fetch_sub(n);
      self->writing_ = false;
      if (ec) {
        self->open_ = false;
        return;
      }
      if (!self->queue_.empty()) self->write_next();
    });
  }

  void read() {
    auto self = shared_from_this();
    ws_.async_read(buffer_, [self](beast::error_code ec, std::size_t) {
      if (ec) {
        self->open_ = false;
        return;
      }
      if (beast::buffers_to_string(self->buffer_.data()) == "stop") self->view_.stop.store(true);
      self->buffer_.consume(self->buffer_.size());
      self->read();
    });
  }

  websocket::stream<beast::tcp_stream> ws_;
  LiveView::Impl& view_;
  beast::flat_buffer buffer_;
  std::deque<std::shared_ptr<const std::string>> queue_;
  std::size_t queued_bytes_ = 0;
  bool writing_ = false;
  bool open_ = false;
};

// One HTTP connection: requests in turn (keep-alive), each answered by Impl::respond, or handed over to a
// WsSession on a WebSocket upgrade.
class HttpSession : public std::enable_shared_from_this<HttpSession> {
 public:
  HttpSession(tcp::socket&& socket, LiveView::Impl& view) : stream_(std::move(socket)), view_(view) {
    view_.connections.fetch_add(1);
  }
  ~HttpSession() { view_.connections.fetch_sub(1); }
  HttpSession(const HttpSession&) = delete;
  HttpSession& operator=(const HttpSession&) = delete;

  void read() {
    parser_.emplace();
    parser_->header_limit(kHeaderLimitBytes);
    parser_->body_limit(kBodyLimitBytes);
    stream_.expires_after(kHttpTimeout);
    auto self = shared_from_this();
    http::async_read(stream_, buffer_, *parser_, [self](beast::error_code ec, std::size_t) { self->on_read(ec); });
  }

 private:
  void on_read(beast::error_code ec) {
    if (ec) {
      beast::error_code ignored;
      stream_.socket().shutdown(tcp::socket::shutdown_both, ignored);
      return;
    }
    http::request<http::string_body> req = parser_->release();
    const auto verdict = check_request(view_.guard, req[http::field::host], req.target());
    if (verdict == Verdict::kOk && websocket::is_upgrade(req) && target_path(req.target()) == "/ws") {
      std::make_shared<WsSession>(stream_.release_socket(), view_)->run(std::move(req));
      return;
    }
    http::response<http::string_body> res;
    if (verdict != Verdict::kOk) {
      view_.http_refused.fetch_add(1);
      res = http::response<http::string_body>(http::status::forbidden, req.version());
      res.set(http::field::content_type, "text/plain");
      res.body() = verdict == Verdict::kBadHost ? "403: the Host header does not name this server\n"
                                                : "403: this URL needs the token the tool printed\n";
      res.keep_alive(false);
    } else {
      res = view_.respond(req);
      res.keep_alive(req.keep_alive());
    }
    res.set(http::field::server, "sea-view");
    res.set(http::field::cache_control, "no-store");
    res.set("X-Content-Type-Options", "nosniff");
    res.prepare_payload();
    response_ = std::make_shared<http::response<http::string_body>>(std::move(res));
    auto self = shared_from_this();
    http::async_write(stream_, *response_, [self](beast::error_code wec, std::size_t) {
      if (!wec && self->response_->keep_alive()) {
        self->read();
        return;
      }
      beast::error_code ignored;
      self->stream_.socket().shutdown(tcp::socket::shutdown_both, ignored);
    });
  }

  beast::tcp_stream stream_;
  LiveView::Impl& view_;
  beast::flat_buffer buffer_{kHeaderLimitBytes + kBodyLimitBytes};
  std::optional<http::request_parser<http::string_body>> parser_;
  std::shared_ptr<http::response<http::string_body>> response_;
};

}  // namespace

std::string LiveView::Impl::hello_message() const {
  std::string m = "{\"type\":\"hello\",\"tool\":";
  append_json_string(m, opt.tool);
  m += ",\"channels\":[";
  for (size_t i = 0; i < opt.channels.size(); ++i) {
    if (i > 0) m += ',';
    append_json_string(m, opt.channels[i]);
  }
  m += "],\"meta\":";
  m += opt.meta_json.empty() ? "{}" : opt.meta_json;
  m += '}';
  return m;
}

// {"type":"frame","total":N,"dropped":D,"t":[...],"seq":[...],"v":[[ch0...],[ch1...]],"status":{...}}
std::string LiveView::Impl::frame_message() {
  std::string m = "{\"type\":\"frame\",\"total\":";
  m += std::to_string(total_seen);
  m += ",\"ring_dropped\":";
  m += std::to_string(ring.dropped());
  const size_t n = batch.size();
  const size_t cap = std::max<size_t>(1, opt.max_points_per_frame);
  const size_t stride = (n + cap - 1) / cap;  // every stride-th point, and the last one
  std::vector<size_t> keep;
  for (size_t k = 0; k < n; k += std::max<size_t>(1, stride)) keep.push_back(k);
  if (n > 0 && keep.back() != n - 1) keep.push_back(n - 1);
  points_sent.fetch_add(keep.size());
  m += ",\"t\":[";
  for (size_t i = 0; i < keep.size(); ++i) {
    if (i > 0) m += ',';
    append_number(m, batch[keep[i]].t_s, 9);
  }
  m += "],\"flags\":[";
  for (size_t i = 0; i < keep.size(); ++i) {
    if (i > 0) m += ',';
    m += std::to_string(batch[keep[i]].flags);
  }
  m += "],\"v\":[";
  for (size_t c = 0; c < opt.channels.size(); ++c) {
    if (c > 0) m += ',';
    m += '[';
    for (size_t i = 0; i < keep.size(); ++i) {
      if (i > 0) m += ',';
      append_number(m, static_cast<double>(batch[keep[i]].v[c]), 6);
    }
    m += ']';
  }
  m += ']';
  {
    std::lock_guard lock(status_mutex);
    if (status_version != status_sent) {
      status_sent = status_version;
      m += ",\"status\":{\"state\":";
      append_json_string(m, status.state);
      m += ",\"progress\":";
      append_number(m, status.progress, 4);
      m += ",\"t_s\":";
      append_number(m, status.t_s, 7);
      m += ",\"fault\":";
      append_json_string(m, status.fault);
      m += ",\"fault_t_s\":";
      append_number(m, status.fault_t_s, 7);
      m += ",\"link\":";
      append_json_string(m, status.link);
      m += ",\"device_stats\":";
      append_json_string(m, status.device_stats);
      m += ",\"end\":";
      append_json_string(m, status.end);
      m += '}';
    }
  }
  m += '}';
  return m;
}

void LiveView::Impl::broadcast(const std::shared_ptr<const std::string>& msg) {
  std::erase_if(clients, [](const std::weak_ptr<WsSession>& w) {
    auto s = w.lock();
    return !s || !s->open();
  });
  clients_now.store(clients.size());
  for (const auto& w : clients) {
    if (auto s = w.lock(); s && !s->offer(msg)) frames_dropped.fetch_add(1);
  }
}

void LiveView::Impl::tick() {
  batch.clear();
  total_seen += ring.drain(batch);
  bool status_changed = false;
  {
    std::lock_guard lock(status_mutex);
    status_changed = status_version != status_sent;
  }
  if (batch.empty() && !status_changed) return;
  frames_built.fetch_add(1);
  auto frame = std::make_shared<const std::string>(frame_message());
  broadcast(frame);
  if (opt.history_bytes > 0) {
    history.push_back(frame);
    history_size += frame->size();
    while (history_size > opt.history_bytes) {
      history_size -= history.front()->size();
      history.pop_front();
    }
  }
}

void LiveView::Impl::arm_timer() {
  timer.expires_after(std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(opt.frame_period_s)));
  timer.async_wait([this](beast::error_code ec) {
    if (ec) return;
    tick();
    arm_timer();
  });
}

void LiveView::Impl::accept() {
  acceptor.async_accept([this](beast::error_code ec, tcp::socket socket) {
    if (ec) {
      if (ec != net::error::operation_aborted) accept();
      return;
    }
    if (connections.load() >= opt.max_connections) {
      beast::error_code ignored;
      socket.close(ignored);
    } else {
      std::make_shared<HttpSession>(std::move(socket), *this)->read();
    }
    accept();
  });
}

http::response<http::string_body> LiveView::Impl::respond(const http::request<http::string_body>& req) {
  http::response<http::string_body> res(http::status::ok, req.version());
  const std::string path(target_path(req.target()));
  auto text = [&](http::status st, std::string body) {
    res.result(st);
    res.set(http::field::content_type, "text/plain; charset=utf-8");
    res.body() = std::move(body);
    return res;
  };
  if (path == "/api/stop") {
    if (req.method() != http::verb::post) return text(http::status::method_not_allowed, "POST to stop\n");
    stop.store(true);
    return text(http::status::ok, "stop requested\n");
  }
  if (req.method() != http::verb::get && req.method() != http::verb::head) {
    return text(http::status::method_not_allowed, "GET only\n");
  }
  if (path == "/" || path == "/index.html") {
    const auto page = find_asset(opt.page == "report" ? "report.html" : "live.html");
    std::string html(page.value_or("page missing"));
    for (size_t at = html.find("@TOKEN@"); at != std::string::npos; at = html.find("@TOKEN@", at)) {
      html.replace(at, 7, guard.token);
    }
    for (size_t at = html.find("@TOOL@"); at != std::string::npos; at = html.find("@TOOL@", at)) {
      html.replace(at, 6, opt.tool);
    }
    res.set(http::field::content_type, content_type(".html"));
    res.body() = std::move(html);
    return res;
  }
  if (path == "/chart.js") {
    auto js = read_whole_file(opt.chartjs_path);
    if (!js) return text(http::status::not_found, opt.chartjs_path + " not found: apt install libjs-chart.js\n");
    res.set(http::field::content_type, content_type(".js"));
    res.body() = std::move(*js);
    return res;
  }
  if (path.starts_with("/static/")) {
    const auto a = find_asset(path.substr(8));
    if (!a) return text(http::status::not_found, "no such file\n");
    res.set(http::field::content_type, content_type(path));
    res.body() = std::string(*a);
    return res;
  }
  if (path == "/api/files") {
    std::string body = "{\"dir\":";
    append_json_string(body, opt.report_dir);
    body += ",\"files\":[";
    if (!opt.report_dir.empty()) {
      std::vector<std::string> names;
      std::error_code ec;
      const std::filesystem::path root(opt.report_dir);
      for (auto it = std::filesystem::recursive_directory_iterator(root, ec);
           !ec && it != std::filesystem::recursive_directory_iterator(); it.increment(ec)) {
        if (it.depth() + 1 >= kMaxReportDepth) it.disable_recursion_pending();
        const std::string name = std::filesystem::relative(it->path(), root, ec).generic_string();
        // Listed only if servable: a plain path below the directory, at most kMaxReportFileBytes.
        if (it->is_regular_file(ec) && is_report_path(name) && it->file_size(ec) <= kMaxReportFileBytes && !ec) {
          names.push_back(name);
        }
      }
      std::sort(names.begin(), names.end());
      for (size_t i = 0; i < names.size(); ++i) {
        if (i > 0) body += ',';
        append_json_string(body, names[i]);
      }
    }
    body += "]}";
    res.set(http::field::content_type, content_type(".json"));
    res.body() = std::move(body);
    return res;
  }
  if (path.starts_with("/files/") && !opt.report_dir.empty()) {
    const std::string name = path.substr(7);
    if (!is_report_path(name)) return text(http::status::forbidden, "403: not a file of the report directory\n");
    // The name is checked as text above; a symlink below the directory may still point out of it, so the file
    // served is the resolved path, and it must be a regular file inside the resolved directory.
    std::error_code ec;
    const std::filesystem::path root = std::filesystem::canonical(opt.report_dir, ec);
    const std::filesystem::path file = ec ? std::filesystem::path() : std::filesystem::canonical(root / name, ec);
    const auto rel = file.lexically_relative(root);
    if (ec || rel.empty() || rel.native().starts_with("..") || !std::filesystem::is_regular_file(file, ec)) {
      return text(http::status::forbidden, "403: not a file of the report directory\n");
    }
    auto data = read_whole_file(file);
    if (!data) return text(http::status::not_found, "no such file (or larger than 64 MB)\n");
    res.set(http::field::content_type, content_type(name));
    res.body() = std::move(*data);
    return res;
  }
  return text(http::status::not_found, "not found\n");
}

std::expected<std::unique_ptr<LiveView>, std::string> LiveView::start(const ViewOptions& options) {
  if (options.channels.size() > kMaxChannels) {
    return std::unexpected("the view carries at most " + std::to_string(kMaxChannels) + " channels");
  }
  auto impl = std::make_unique<Impl>(options);
  beast::error_code ec;
  const auto address = net::ip::make_address(options.address, ec);
  if (ec) return std::unexpected("--view-address " + options.address + ": not an IP address");
  const tcp::endpoint endpoint(address, options.port);
  impl->acceptor.open(endpoint.protocol(), ec);
  if (!ec) impl->acceptor.set_option(net::socket_base::reuse_address(true), ec);
  if (!ec) impl->acceptor.bind(endpoint, ec);
  if (!ec) impl->acceptor.listen(net::socket_base::max_listen_connections, ec);
  if (ec) {
    return std::unexpected("cannot listen on " + options.address + ":" + std::to_string(options.port) + ": " +
                           ec.message());
  }
  impl->guard.token = make_token();
  impl->guard.address = options.address;
  impl->guard.port = impl->acceptor.local_endpoint().port();
  impl->accept();
  impl->arm_timer();
  Impl* raw = impl.get();
  impl->thread = std::thread([raw] { raw->ioc.run(); });
  return std::unique_ptr<LiveView>(new LiveView(std::move(impl)));
}

LiveView::LiveView(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

LiveView::~LiveView() {
  // The last samples and status go out in one more frame; then the browsers get linger_s to take them.
  net::post(impl_->ioc, [this] { impl_->tick(); });
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(impl_->opt.linger_s);
  std::this_thread::sleep_for(std::chrono::milliseconds(2 * static_cast<int>(1000.0 * impl_->opt.frame_period_s)));
  while (impl_->queued_bytes.load() > 0 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  impl_->ioc.stop();
  if (impl_->thread.joinable()) impl_->thread.join();
}

std::string LiveView::url() const {
  const std::string host = impl_->opt.address == "0.0.0.0" ? "127.0.0.1" : impl_->opt.address;
  return "http://" + host + ":" + std::to_string(port()) + "/?token=" + impl_->guard.token;
}

uint16_t LiveView::port() const { return impl_->guard.port; }
const std::string& LiveView::token() const { return impl_->guard.token; }

void LiveView::publish(const ViewSample& sample) noexcept { (void)impl_->ring.push(sample); }

bool LiveView::set_status(const ViewStatus& status) noexcept {
  std::unique_lock lock(impl_->status_mutex, std::try_to_lock);
  if (!lock.owns_lock()) return false;  // the server is reading it: the caller's next status goes instead
  try {
    impl_->status = status;
    ++impl_->status_version;
  } catch (...) {  // out of memory copying a line: the page keeps the last status
    return false;
  }
  return true;
}

void LiveView::finish(const ViewStatus& status) {
  std::lock_guard lock(impl_->status_mutex);
  impl_->status = status;
  ++impl_->status_version;
}

bool LiveView::stop_requested() const noexcept { return impl_->stop.load(); }

ViewCounters LiveView::counters() const {
  ViewCounters c;
  c.published = impl_->ring.pushed() + impl_->ring.dropped();
  c.ring_dropped = impl_->ring.dropped();
  c.points_sent = impl_->points_sent.load();
  c.frames_built = impl_->frames_built.load();
  c.frames_dropped = impl_->frames_dropped.load();
  c.http_refused = impl_->http_refused.load();
  c.clients = impl_->clients_now.load();
  c.queued_bytes = impl_->queued_bytes.load();
  return c;
}

}  // namespace sea::apps::view
