#include "process.h"

#include <dirent.h>
#include <fcntl.h>
#include <poll.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>

extern char** environ;

namespace lightlab::app {
namespace {

// A signal handler can use only what the handler itself can reach, so what it needs is laid
// out here, at start, in fixed arrays: process-wide by nature (one set of dispositions per
// process), written once before any handler is installed and only read afterwards.
constexpr int kMaxPlaces = 64;
constexpr int kPathBytes = 1024;
struct Place {
  char path[kPathBytes];
  int depth;  // levels of subdirectories searched
};
Place gPlaces[kMaxPlaces];
int gPlaceCount = 0;
char gMarker[32];  // ".tmp<pid>": atomic_file.h's temporaries carry it, followed by '.' or end
std::size_t gMarkerLength = 0;
char gProbePrefix[48];  // "lightlab-probes-<pid>-": verify/comparison.cpp's probe files in TMPDIR
std::size_t gProbePrefixLength = 0;

void addPlace(const std::string& path, int depth) {
  if (path.empty() || path.size() >= std::size_t(kPathBytes) || gPlaceCount == kMaxPlaces) return;
  for (int i = 0; i < gPlaceCount; ++i) {
    if (std::strcmp(gPlaces[i].path, path.c_str()) == 0) {
      if (depth > gPlaces[i].depth) gPlaces[i].depth = depth;
      return;
    }
  }
  std::memcpy(gPlaces[gPlaceCount].path, path.c_str(), path.size() + 1);
  gPlaces[gPlaceCount].depth = depth;
  ++gPlaceCount;
}

// Async-signal-safe: no allocation, only system calls (getdents64, openat, unlinkat, close).
bool isOurTemporary(const char* name) {
  if (std::strncmp(name, gProbePrefix, gProbePrefixLength) == 0) return true;
  if (name[0] != '.') return false;
  for (const char* p = name; *p; ++p) {
    if (std::strncmp(p, gMarker, gMarkerLength) == 0 &&
        (p[gMarkerLength] == '.' || p[gMarkerLength] == '\0'))
      return true;
  }
  return false;
}

void removeTemporariesIn(int dir, int depth) {
  alignas(8) char buffer[4096];
  for (;;) {
    const ssize_t n = ::getdents64(dir, buffer, sizeof buffer);
    if (n <= 0) return;
    for (ssize_t offset = 0; offset < n;) {
      const auto* entry = reinterpret_cast<const struct dirent64*>(buffer + offset);
      offset += entry->d_reclen;
      const char* name = entry->d_name;
      if (std::strcmp(name, ".") == 0 || std::strcmp(name, "..") == 0) continue;
      if (entry->d_type == DT_DIR) {
        if (depth <= 0) continue;
        const int sub = ::openat(dir, name, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
        if (sub >= 0) {
          removeTemporariesIn(sub, depth - 1);
          ::close(sub);
        }
      } else if (isOurTemporary(name)) {
        ::unlinkat(dir, name, 0);
      }
    }
  }
}

volatile sig_atomic_t gChild = 0;  // the child runProcess waits for: read by the handler

extern "C" void onTerminatingSignal(int signal) {
  const int saved = errno;
  if (const pid_t child = gChild; child > 0) ::kill(child, signal);  // async-signal-safe
  for (int i = 0; i < gPlaceCount; ++i) {
    const int dir = ::open(gPlaces[i].path, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dir < 0) continue;
    removeTemporariesIn(dir, gPlaces[i].depth);
    ::close(dir);
  }
  errno = saved;
  // SA_RESETHAND gave the signal its default action back; it is blocked until this returns,
  // and then ends the process with the signal's own status.
  ::raise(signal);
}

std::string parentOf(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  return slash == 0 ? "/" : path.substr(0, slash);
}

}  // namespace

void installSignalCleanup(int argc, char** argv) {
  std::snprintf(gMarker, sizeof gMarker, ".tmp%ld", static_cast<long>(::getpid()));
  gMarkerLength = std::strlen(gMarker);
  std::snprintf(gProbePrefix, sizeof gProbePrefix, "lightlab-probes-%ld-",
                static_cast<long>(::getpid()));
  gProbePrefixLength = std::strlen(gProbePrefix);
  addPlace(".", 0);
  const char* tmp = std::getenv("TMPDIR");
  addPlace(tmp && *tmp ? tmp : "/tmp", 0);
  for (int i = 1; i < argc; ++i) {
    std::string arg = argv[i];
    if (arg.starts_with("--") && arg.find('=') != std::string::npos)
      arg = arg.substr(arg.find('=') + 1);
    if (arg.empty() || arg[0] == '-') continue;
    addPlace(parentOf(arg), 0);
    // A directory named on the command line (gallery --out DIR, conform --report DIR), there
    // now or made by the command: searched with two levels below it.
    addPlace(arg, 2);
  }
  struct sigaction action {};
  action.sa_handler = onTerminatingSignal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESETHAND;
  for (int signal : {SIGINT, SIGTERM, SIGHUP}) {
    struct sigaction previous {};
    ::sigaction(signal, nullptr, &previous);
    // A signal the caller set to be ignored (nohup, a background job's SIGINT) stays ignored.
    if (previous.sa_handler == SIG_IGN) continue;
    ::sigaction(signal, &action, nullptr);
  }
  std::signal(SIGXFSZ, SIG_IGN);
}

namespace {

// The child's environment: this process's, with `env` set over it.
std::vector<std::string> childEnvironment(
    const std::vector<std::pair<std::string, std::string>>& env) {
  std::vector<std::string> out;
  for (char** e = environ; e && *e; ++e) {
    const std::string entry = *e;
    bool replaced = false;
    for (const auto& [name, value] : env)
      replaced = replaced || entry.compare(0, name.size() + 1, name + "=") == 0;
    if (!replaced) out.push_back(entry);
  }
  for (const auto& [name, value] : env) out.push_back(name + "=" + value);
  return out;
}

std::vector<char*> pointers(std::vector<std::string>& strings) {
  std::vector<char*> p;
  for (std::string& s : strings) p.push_back(s.data());
  p.push_back(nullptr);
  return p;
}

// The pipes and files of one child, closed however runChild returns.
struct Fds {
  std::vector<int> fds;
  int add(int fd) {
    if (fd >= 0) fds.push_back(fd);
    return fd;
  }
  void close(int& fd) {
    if (fd < 0) return;
    ::close(fd);
    fds.erase(std::remove(fds.begin(), fds.end(), fd), fds.end());
    fd = -1;
  }
  ~Fds() {
    for (int fd : fds) ::close(fd);
  }
};

}  // namespace

std::string ChildResult::status() const {
  if (!started) return startError;
  if (timedOut) {
    char text[64];
    std::snprintf(text, sizeof text, "no result in %g s: killed", timeoutSeconds);
    return text;
  }
  if (signal) return "signal " + std::to_string(signal);
  return "exit status " + std::to_string(exitCode);
}

ChildResult runProcess(const ChildOptions& o) {
  ChildResult r;
  if (o.argv.empty() || o.argv[0].empty()) {
    r.startError = "no program to start";
    return r;
  }
  Fds fds;
  posix_spawn_file_actions_t actions;
  ::posix_spawn_file_actions_init(&actions);
  struct ActionsGuard {
    posix_spawn_file_actions_t* a;
    ~ActionsGuard() { ::posix_spawn_file_actions_destroy(a); }
  } guard{&actions};
  // Per stream (1, 2): the read end of its pipe in this process, −1 for none.
  int readEnd[3] = {-1, -1, -1};
  for (int target : {1, 2}) {
    const ChildStream how = target == 1 ? o.out : o.err;
    const std::string& file = target == 1 ? o.outFile : o.errFile;
    switch (how) {
      case ChildStream::Inherit:
        break;
      case ChildStream::Stdout:
        if (target == 2) ::posix_spawn_file_actions_adddup2(&actions, 1, 2);
        break;
      case ChildStream::Null:
      case ChildStream::File: {
        const int fd =
            fds.add(how == ChildStream::Null
                        ? ::open("/dev/null", O_WRONLY | O_CLOEXEC)
                        : ::open(file.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644));
        if (fd < 0) {
          r.startError = (how == ChildStream::Null ? std::string("/dev/null") : file) + ": " +
                         std::strerror(errno);
          return r;
        }
        ::posix_spawn_file_actions_adddup2(&actions, fd, target);
        break;
      }
      case ChildStream::Capture: {
        int p[2];
        if (::pipe2(p, O_CLOEXEC) != 0) {
          r.startError = std::string("cannot make a pipe: ") + std::strerror(errno);
          return r;
        }
        readEnd[target] = fds.add(p[0]);
        fds.add(p[1]);
        ::posix_spawn_file_actions_adddup2(&actions, p[1], target);
        break;
      }
    }
  }
  if (!o.cwd.empty()) ::posix_spawn_file_actions_addchdir_np(&actions, o.cwd.c_str());
  std::vector<std::string> argv = o.argv;
  std::vector<std::string> env = childEnvironment(o.env);
  std::vector<char*> cargv = pointers(argv), cenv = pointers(env);
  pid_t pid = -1;
  const bool search = o.argv[0].find('/') == std::string::npos;
  const int spawned =
      search ? ::posix_spawnp(&pid, argv[0].c_str(), &actions, nullptr, cargv.data(), cenv.data())
             : ::posix_spawn(&pid, argv[0].c_str(), &actions, nullptr, cargv.data(), cenv.data());
  // The child holds its own copies: only the read ends stay open here.
  for (int fd : std::vector<int>(fds.fds))
    if (fd != readEnd[1] && fd != readEnd[2]) {
      int copy = fd;
      fds.close(copy);
    }
  if (spawned != 0) {
    r.notFound = spawned == ENOENT;
    r.startError = "cannot start " + o.argv[0] + ": " + std::strerror(spawned);
    return r;
  }
  r.started = true;
  gChild = pid;  // a terminating signal to this process reaches the child too
  // The time left before ChildOptions::timeoutSeconds, in poll's milliseconds (-1: no limit;
  // 0 once it has passed).
  timespec begun{};
  ::clock_gettime(CLOCK_MONOTONIC, &begun);
  auto leftMs = [&]() -> int {
    if (o.timeoutSeconds <= 0) return -1;
    timespec now{};
    ::clock_gettime(CLOCK_MONOTONIC, &now);
    const double ran =
        double(now.tv_sec - begun.tv_sec) + 1e-9 * double(now.tv_nsec - begun.tv_nsec);
    const double left = o.timeoutSeconds - ran;
    return left <= 0 ? 0 : int(std::min(left * 1000.0 + 1.0, 1e9));
  };
  auto kill = [&] {
    ::kill(pid, SIGKILL);
    r.timedOut = true;
    r.timeoutSeconds = o.timeoutSeconds;
  };
  char buffer[4096];
  while (readEnd[1] >= 0 || readEnd[2] >= 0) {
    pollfd p[2];
    int n = 0;
    for (int target : {1, 2})
      if (readEnd[target] >= 0) p[n++] = {readEnd[target], POLLIN, 0};
    const int left = leftMs();
    if (left == 0) {
      kill();
      break;
    }
    const int ready = ::poll(p, nfds_t(n), left);
    if (ready < 0) {
      if (errno == EINTR) continue;
      break;
    }
    if (ready == 0) continue;  // the time is up: killed above, next round
    for (int k = 0; k < n; ++k) {
      if (!(p[k].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      const int target = p[k].fd == readEnd[1] ? 1 : 2;
      const ssize_t got = ::read(p[k].fd, buffer, sizeof buffer);
      if (got < 0 && errno == EINTR) continue;
      if (got <= 0) {
        fds.close(readEnd[target]);
        continue;
      }
      const std::string_view chunk(buffer, std::size_t(got));
      if (target == 2 && o.onStderr)
        o.onStderr(chunk);
      else
        (target == 1 ? r.out : r.err).append(chunk);
    }
  }
  int status = 0;
  if (o.timeoutSeconds > 0 && !r.timedOut) {
    // Its pipes are closed (or it had none): wait for it until the time is up.
    for (;;) {
      const pid_t done = ::waitpid(pid, &status, WNOHANG);
      if (done == pid || (done < 0 && errno != EINTR)) break;
      const int left = leftMs();
      if (left == 0) {
        kill();
        break;
      }
      const timespec step{0, 10'000'000};  // 10 ms
      ::nanosleep(&step, nullptr);
    }
  }
  if (r.timedOut || o.timeoutSeconds <= 0)
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
  gChild = 0;
  if (WIFEXITED(status)) r.exitCode = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) r.signal = WTERMSIG(status);
  return r;
}

std::string commandLine(const std::vector<std::string>& argv) {
  std::string line;
  for (const std::string& word : argv) {
    if (!line.empty()) line += ' ';
    if (!word.empty() &&
        word.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                               "0123456789-_./=,:") == std::string::npos) {
      line += word;
      continue;
    }
    line += '\'';
    for (char ch : word) line += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
    line += '\'';
  }
  return line;
}

}  // namespace lightlab::app
