#include "verify/memory.h"

#include <sys/resource.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <sstream>

namespace lightlab::verify {
namespace {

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

}  // namespace lightlab::verify
