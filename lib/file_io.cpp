#include "file_io.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <climits>
#include <csignal>
#include <cstdio>
#include <cstring>

#include "errors.hpp"

namespace sj {

std::string display_name(const std::string& path, bool output) {
  if (path == "-" || path.empty()) return output ? "<stdout>" : "<stdin>";
  return path;
}

std::vector<unsigned char> read_all(const std::string& path) {
  const std::string name = display_name(path);
  int fd = 0;
  if (path == "-" || path.empty()) {
    if (isatty(0)) throw UsageError("no input given and stdin is a terminal (give a file, or pipe one in)");
  } else {
    fd = ::open(path.c_str(), O_RDONLY);
    if (fd < 0) throw NoInputError(name, std::strerror(errno));
  }
  std::vector<unsigned char> buf;
  unsigned char chunk[1 << 16];
  for (;;) {
    const ssize_t got = ::read(fd, chunk, sizeof chunk);
    if (got < 0) {
      if (errno == EINTR) continue;
      const int e = errno;
      if (fd) ::close(fd);
      throw NoInputError(name, std::strerror(e));
    }
    if (got == 0) break;
    buf.insert(buf.end(), chunk, chunk + got);
  }
  if (fd) ::close(fd);
  if (buf.empty()) throw DataError(name, "empty input");
  return buf;
}

namespace {
void write_fully(int fd, const void* bytes, size_t size, const std::string& name) {
  const char* p = static_cast<const char*>(bytes);
  while (size > 0) {
    const ssize_t put = ::write(fd, p, size);
    if (put < 0) {
      if (errno == EINTR) continue;
      throw OutputError(name, std::string("write failed: ") + std::strerror(errno));
    }
    p += put;
    size -= (size_t)put;
  }
}
}  // namespace

namespace {

// Temporary files of this target left by a writer that was killed (SIGKILL, power loss):
// named PATH.tmp.PID.XXXXXX, they are removed when no process PID exists any more, so they
// cannot pile up; a live writer's are left alone.
// The temporary name's stem: the target's name, cut so that stem + ".tmp.PID.XXXXXX" stays
// within NAME_MAX (a 250-character name could not be written before).
std::string temporary_stem(const std::string& path) {
  const size_t slash = path.rfind('/');
  const std::string dir = slash == std::string::npos ? "" : path.substr(0, slash + 1);
  const std::string base = slash == std::string::npos ? path : path.substr(slash + 1);
  const size_t room = NAME_MAX - 28;  // ".tmp." + up to 15 digits of PID + ".XXXXXX" + margin
  return dir + base.substr(0, std::min(base.size(), room)) + ".tmp.";
}

// The temporary files not yet committed, for the signal handler (fixed storage: a handler
// may not allocate).
constexpr int kMaxPending = 16;
char pending_names[kMaxPending][PATH_MAX];
volatile sig_atomic_t pending_count = 0;

extern "C" void remove_pending_and_die(int sig) {
  for (int k = 0; k < pending_count; ++k)
    if (pending_names[k][0]) ::unlink(pending_names[k]);
  ::signal(sig, SIG_DFL);
  ::raise(sig);
}

// SIGTERM, SIGINT and SIGHUP during a write remove its temporary files, then end the process
// as the signal would have (the previous handlers come back when the write is done).
class SignalGuard {
 public:
  SignalGuard() {
    struct sigaction sa {};
    sa.sa_handler = remove_pending_and_die;
    sigemptyset(&sa.sa_mask);
    for (int k = 0; k < 3; ++k) ::sigaction(kSignals[k], &sa, &old_[k]);
  }
  ~SignalGuard() {
    for (int k = 0; k < 3; ++k) ::sigaction(kSignals[k], &old_[k], nullptr);
    pending_count = 0;
  }
  SignalGuard(const SignalGuard&) = delete;
  SignalGuard& operator=(const SignalGuard&) = delete;

 private:
  static constexpr int kSignals[3] = {SIGTERM, SIGINT, SIGHUP};
  struct sigaction old_[3];
};

void register_pending(const std::string& name) {
  if (pending_count >= kMaxPending || name.size() >= PATH_MAX) return;
  std::memcpy(pending_names[pending_count], name.c_str(), name.size() + 1);
  pending_count = pending_count + 1;
}

void remove_stale_temporaries(const std::string& path) {
  const std::string stem = temporary_stem(path);
  const size_t slash = stem.rfind('/');
  const std::string dir = slash == std::string::npos ? "." : stem.substr(0, slash + 1);
  const std::string prefix = slash == std::string::npos ? stem : stem.substr(slash + 1);
  DIR* d = ::opendir(dir.c_str());
  if (!d) return;
  while (const dirent* e = ::readdir(d)) {
    const std::string name = e->d_name;
    if (name.compare(0, prefix.size(), prefix) != 0) continue;
    char* end = nullptr;
    const long pid = std::strtol(name.c_str() + prefix.size(), &end, 10);
    if (pid <= 0 || *end != '.' || std::strlen(end) != 7) continue;
    if (::kill((pid_t)pid, 0) == 0 || errno != ESRCH) continue;  // alive (or not ours to judge)
    ::unlink((slash == std::string::npos ? name : dir + name).c_str());
  }
  ::closedir(d);
}

// A file written under a temporary name beside its target (same directory: the rename is
// atomic), renamed into place by commit; removed when never committed.
class PendingFile {
 public:
  PendingFile(const std::string& path, const void* bytes, size_t size)
      : path_(path), tmp_(temporary_stem(path) + std::to_string((long)::getpid()) + ".XXXXXX") {
    remove_stale_temporaries(path);
    // Created and registered with the signals held back, so that no signal falls between.
    sigset_t hold, before;
    sigemptyset(&hold);
    for (int sig : {SIGTERM, SIGINT, SIGHUP}) sigaddset(&hold, sig);
    ::sigprocmask(SIG_BLOCK, &hold, &before);
    const int fd = mkstemp(tmp_.data());
    if (fd >= 0) register_pending(tmp_);
    const int err = errno;
    ::sigprocmask(SIG_SETMASK, &before, nullptr);
    if (fd < 0) throw CantCreateError(path, std::strerror(err));
    try {
      write_fully(fd, bytes, size, path);
      if (::close(fd) != 0) throw OutputError(path, std::string("close failed: ") + std::strerror(errno));
    } catch (...) {
      ::close(fd);
      ::unlink(tmp_.c_str());
      throw;
    }
    // mkstemp makes 0600; the output gets what the umask allows a new file (0644 under 022,
    // 0600 under 077), as any other writer's would.
    const mode_t mask = ::umask(0);
    ::umask(mask);
    ::chmod(tmp_.c_str(), 0666 & ~mask);
    live_ = true;
  }
  PendingFile(PendingFile&& o) noexcept : path_(std::move(o.path_)), tmp_(std::move(o.tmp_)), live_(o.live_) {
    o.live_ = false;
  }
  PendingFile(const PendingFile&) = delete;
  ~PendingFile() {
    if (live_) ::unlink(tmp_.c_str());
  }
  void commit() {
    if (std::rename(tmp_.c_str(), path_.c_str()) != 0) throw CantCreateError(path_, std::strerror(errno));
    live_ = false;
  }

 private:
  std::string path_, tmp_;
  bool live_ = false;
};

bool is_stdout(const std::string& path) { return path == "-" || path.empty(); }

// An existing device or pipe (/dev/null, a FIFO): written in place, never replaced by a
// renamed temporary file.
bool is_special(const std::string& path) {
  struct stat st;
  return !is_stdout(path) && ::stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode) && !S_ISDIR(st.st_mode);
}

void write_special(const std::string& path, const void* bytes, size_t size) {
  const int fd = ::open(path.c_str(), O_WRONLY);
  if (fd < 0) throw CantCreateError(path, std::strerror(errno));
  try {
    write_fully(fd, bytes, size, path);
  } catch (...) {
    ::close(fd);
    throw;
  }
  if (::close(fd) != 0) throw OutputError(path, std::string("close failed: ") + std::strerror(errno));
}

void check_terminal(const std::string& path, const std::string& binary) {
  if (is_stdout(path) && !binary.empty() && isatty(1))
    throw UsageError("refusing to write binary " + binary + " to a terminal (use -o FILE, a pipe, or --format xyz)");
}

}  // namespace

void write_outputs(const std::vector<OutputPart>& parts) {
  for (const OutputPart& p : parts) check_terminal(p.path, p.binary);
  const SignalGuard guard;
  // Every file first, under temporary names: a failure here leaves the targets as they were.
  std::vector<PendingFile> files;
  for (const OutputPart& p : parts)
    if (!is_stdout(p.path) && !is_special(p.path)) files.emplace_back(p.path, p.bytes.data(), p.bytes.size());
  // Then stdout and devices (which cannot be taken back), then the renames.
  for (const OutputPart& p : parts)
    if (is_stdout(p.path)) {
      std::fflush(stdout);
      write_fully(1, p.bytes.data(), p.bytes.size(), "<stdout>");
    } else if (is_special(p.path)) {
      write_special(p.path, p.bytes.data(), p.bytes.size());
    }
  for (PendingFile& f : files) f.commit();
}

void write_output(const std::string& path, const void* bytes, size_t size, const std::string& binary) {
  check_terminal(path, binary);
  if (is_stdout(path)) {
    std::fflush(stdout);
    write_fully(1, bytes, size, "<stdout>");
    return;
  }
  if (is_special(path)) {
    write_special(path, bytes, size);
  } else {
    const SignalGuard guard;
    PendingFile(path, bytes, size).commit();
  }
}

}  // namespace sj
