#include "run_store.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <filesystem>

#include "sea/io/atomic_file.hpp"

namespace sea::run {
namespace {

constexpr std::size_t kRecordBytes = 24;

std::array<unsigned char, kRecordBytes> pack(const SpoolRecord& r) {
  std::array<unsigned char, kRecordBytes> b{};
  std::memcpy(b.data(), &r.e, 8);
  std::memcpy(b.data() + 8, &r.u, 4);
  std::memcpy(b.data() + 12, &r.s2, 4);
  std::memcpy(b.data() + 16, &r.d_e, 4);
  b[20] = r.flags;
  return b;
}

SpoolRecord unpack(const unsigned char* b) {
  SpoolRecord r;
  std::memcpy(&r.e, b, 8);
  std::memcpy(&r.u, b + 8, 4);
  std::memcpy(&r.s2, b + 12, 4);
  std::memcpy(&r.d_e, b + 16, 4);
  r.flags = b[20];
  return r;
}

}  // namespace

io::Result<SampleSpool> SampleSpool::for_log(const std::string& log_path) {
  const auto target = io::resolve_output(log_path);
  if (!target || target->kind == io::OutputTarget::kInPlace) return create("");
  const std::filesystem::path dir = std::filesystem::path(target->path).parent_path();
  return create(dir.empty() ? "." : dir.string());
}

io::Result<SampleSpool> SampleSpool::create(const std::string& dir) {
  std::FILE* f = nullptr;
  // dir "": no directory of the log's; std::tmpfile() ($TMPDIR).
  const int fd = dir.empty() ? -1 : ::open(dir.c_str(), O_TMPFILE | O_RDWR | O_CLOEXEC, 0600);
  if (fd >= 0) {
    f = ::fdopen(fd, "w+b");
    if (f == nullptr) ::close(fd);
  }
  if (f == nullptr) f = std::tmpfile();
  if (f == nullptr) {
    return io::fail(io::ErrorCode::kIo, "cannot create a temporary file for the run's samples (in " + dir +
                                            " or $TMPDIR): " + std::strerror(errno));
  }
  return SampleSpool(f);
}

io::Result<void> SampleSpool::push(const SpoolRecord& r) {
  const auto b = pack(r);
  if (std::fwrite(b.data(), 1, b.size(), file_.get()) != b.size()) {
    return io::fail(io::ErrorCode::kIo,
                    std::string("cannot write the run's samples to a temporary file: ") + std::strerror(errno));
  }
  ++size_;
  dirty_ = true;
  return {};
}

io::Result<void> SampleSpool::read(std::size_t begin, std::vector<SpoolRecord>* out) const {
  if (dirty_) {
    if (std::fflush(file_.get()) != 0) {
      return io::fail(io::ErrorCode::kIo,
                      std::string("cannot write the run's samples to a temporary file: ") + std::strerror(errno));
    }
    dirty_ = false;
  }
  std::vector<unsigned char> bytes(out->size() * kRecordBytes);
  std::size_t done = 0;
  const int fd = ::fileno(file_.get());
  while (done < bytes.size()) {
    const ssize_t n =
        ::pread(fd, bytes.data() + done, bytes.size() - done, static_cast<off_t>(begin * kRecordBytes + done));
    if (n <= 0) {
      return io::fail(io::ErrorCode::kIo, std::string("cannot read the run's samples back from the temporary file: ") +
                                              (n == 0 ? "short file" : std::strerror(errno)));
    }
    done += static_cast<std::size_t>(n);
  }
  for (std::size_t i = 0; i < out->size(); ++i) (*out)[i] = unpack(bytes.data() + i * kRecordBytes);
  return {};
}

void PlotCopy::push(const PlotPoint& p) {
  if (seen_++ % stride_ != 0) return;
  if (points_.size() == kMaxPoints) {
    // Keep every other point and take every (2 stride)-th from now on.
    std::size_t k = 0;
    for (std::size_t i = 0; i < points_.size(); i += 2) points_[k++] = points_[i];
    points_.resize(k);
    stride_ *= 2;
    if ((seen_ - 1) % stride_ != 0) return;
  }
  points_.push_back(p);
}

}  // namespace sea::run
