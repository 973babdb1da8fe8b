#include "process.h"

#include <dirent.h>
#include <fcntl.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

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
char gProbePrefix[48];  // "lightlab-probes-<pid>-": comparison.cpp's probe files in TMPDIR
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

volatile sig_atomic_t gChild = 0;  // setChildProcess: read by the handler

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

// Address space that loading the image module (OpenImageIO and its libraries) adds: VmSize
// grew by 388 MiB when it loaded into a process holding lightlab's own libraries (Debian 12,
// OpenImageIO 2.4.7), rounded up. Counted even where a command loaded it already: an
// overestimate of a small, fixed part of the limit.
constexpr double kImageModuleBytes = 400.0 * 1024 * 1024;

std::string gib(double bytes) {
  char text[32];
  std::snprintf(text, sizeof text, "%.2f GiB", bytes / double(1u << 30));
  return text;
}

// /proc/meminfo's value for `key`, in bytes; 0 when absent.
std::uint64_t meminfo(const char* key) {
  std::ifstream in("/proc/meminfo");
  std::string name;
  std::uint64_t kib = 0;
  std::string unit;
  while (in >> name >> kib) {
    std::getline(in, unit);
    if (name == key) return kib * 1024u;
  }
  return 0;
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

void setChildProcess(int pid) { gChild = pid; }

std::string checkMemory(const std::string& what, int width, int height, double bytesPerPixel,
                        std::uint64_t fixedBytes) {
  const double need = double(width) * double(height) * bytesPerPixel + double(fixedBytes);
  std::ostringstream reason;
  reason << what << " needs about " << gib(need) << " of memory (" << width << " x " << height
         << " pixels at " << bytesPerPixel << " bytes each)";
  rlimit limit{};
  if (::getrlimit(RLIMIT_AS, &limit) == 0 && limit.rlim_cur != RLIM_INFINITY) {
    // What is mapped now (the libraries, llvmpipe's threads) counts against the limit too, and
    // so does the image module, which loads only to write the result (image_module.h).
    std::uint64_t pages = 0;
    std::ifstream statm("/proc/self/statm");
    statm >> pages;
    const double mapped = double(pages) * double(::sysconf(_SC_PAGESIZE)) + kImageModuleBytes;
    const double left = double(limit.rlim_cur) - mapped;
    if (need > left) {
      reason << "; the address-space limit (ulimit -v) is " << gib(double(limit.rlim_cur))
             << ", of which " << gib(left > 0 ? left : 0) << " is left";
      return reason.str();
    }
  }
  const double available = double(meminfo("MemAvailable:")) + double(meminfo("SwapFree:"));
  if (available > 0 && need > available) {
    reason << "; this machine has " << gib(available) << " available (MemAvailable + SwapFree)";
    return reason.str();
  }
  return {};
}

// Counted buffer by buffer, then checked against the peak RSS of `lightlab render ambient
// --size 4096x4096` less that of a 16x16 render (/usr/bin/time -v, 16.8 Mpixels; docs/
// reliability.md): GL RGBA32F 50 B/px measured (68 counted), RGBA8 31 (36); the reference in
// float 44 (.exr) and 47 (.png), in double 60 — the counts below, with a quarter more for what
// is not counted (the fast path's tiles and bins), lie above every measurement.
double glBytesPerPixel(bool floatBuffer) {
  const double colour = floatBuffer ? 16.0 : 4.0;
  // llvmpipe's render target and OSMesa's buffer (copied into on glFinish), depth/stencil (4),
  // the read-back float Image (16), the 8-bit image (4, RGBA8 only), the writer's copy
  // (PNG: 4 bytes; EXR: OIIO converts to its own float buffer, 16).
  return 2 * colour + 4 + 16 + (floatBuffer ? 16.0 : 8.0);
}

double referenceBytesPerPixel(std::size_t sizeofT, bool rgba8) {
  // Colour in T (4 channels), depth (in T), object and triangle ids (4 + 4), facing (1), the
  // float image written (16) and its 8-bit copy (4).
  return 1.25 * (4.0 * double(sizeofT) + double(sizeofT) + 9 + 16 + (rgba8 ? 4 : 0));
}

}  // namespace lightlab::app
