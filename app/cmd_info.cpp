// lightlab info: the GL renderers found, versions, backends and libraries.
// OSMesa reads GALLIUM_DRIVER once per process, so each driver is asked in a child process.
#include "common.h"
#include "process.h"

#include <sys/wait.h>
#include <array>
#include <cstdio>
#include <filesystem>
#include <iostream>

namespace lightlab::app {
namespace {

struct InfoArgs {
  std::string childDriver;  // internal: report one driver's context and exit
  std::string childBackend = "osmesa";
};

int runChild(const InfoArgs& a) {
  gl::BackendOptions options;
  options.kind = a.childBackend == "egl" ? gl::BackendKind::Egl : gl::BackendKind::OSMesa;
  // What cannot run (zink on OSMesa, zink without its Vulkan ICD) is said, not tried.
  std::string refusal = gl::backendRefusal(a.childDriver, options.kind);
  if (refusal.empty()) refusal = gl::driverMissing(a.childDriver);
  if (!refusal.empty()) {
    std::cout << "error\t" << refusal << "\n";
    return kExitEnvironment;
  }
  selectDriver(a.childDriver);
  options.driver = a.childDriver;
  options.width = options.height = 16;
  gl::BackendResult created = gl::createBackend(options);
  if (!created.backend) {
    std::cout << "error\t" << created.error << "\n";
    return kExitEnvironment;
  }
  const gl::ContextInfo info = created.backend->info();
  std::cout << "ok\t" << info.renderer << "\t" << info.version << "\t" << info.vendor << "\n";
  return kExitOk;
}

// Runs this program again as `info --child-driver D` and returns its one line.
std::string askChild(const std::string& backend, const std::string& driver) {
  const std::string self = selfPath();
  if (self.empty()) return "error\tcannot find this program's path";
  ChildOptions child;
  child.argv = {self, "info", "--child-backend", backend, "--child-driver", driver};
  child.out = ChildStream::Capture;
  child.err = ChildStream::Null;
  child.timeoutSeconds = glChildTimeout();
  const ChildResult ran = runProcess(child);
  if (!ran.started) return "error\tcannot start a child process (" + ran.startError + ")";
  std::string line = ran.out;
  if (line.empty()) return "error\t" + glChildFailure("the child process", ran);
  if (!line.empty() && line.back() == '\n') line.pop_back();
  return line;
}

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> parts;
  std::size_t start = 0, tab;
  while ((tab = s.find('\t', start)) != std::string::npos) {
    parts.push_back(s.substr(start, tab - start));
    start = tab + 1;
  }
  parts.push_back(s.substr(start));
  return parts;
}

int runInfo(const InfoArgs& a) {
  if (!a.childDriver.empty()) return runChild(a);
  std::cout << versionString() << "\n\nGL renderers (one child process per driver):\n";
  bool any = false;
  for (const char* backend : {"osmesa", "egl"}) {
    for (const std::string& driver : gl::galliumDrivers()) {
      if (driver == "zink" && std::string(backend) == "osmesa") continue;  // EGL only
      const auto parts = split(askChild(backend, driver));
      std::cout << "  " << backend << " / " << driver << ": ";
      if (parts[0] == "ok" && parts.size() >= 4) {
        any = true;
        std::cout << parts[1] << " — " << parts[2] << " (" << parts[3] << ")\n";
      } else {
        std::cout << "unavailable: " << (parts.size() > 1 ? parts[1] : parts[0]) << "\n";
      }
    }
  }
  // EGL's own offer, asked without initializing a display (queries only).
  const gl::EglInfo egl = gl::queryEgl();
  std::cout << "\nEGL:";
  if (!egl.error.empty()) std::cout << " " << egl.error;
  std::cout << "\n  platforms:";
  for (const auto& p : egl.platforms) std::cout << " " << p;
  if (egl.platforms.empty()) std::cout << " none";
  std::cout << "\n  devices (render --backend egl --egl-device N):";
  if (egl.devices.empty()) std::cout << " none";
  std::cout << "\n";
  for (const auto& d : egl.devices) {
    std::cout << "    " << d.index << ": "
              << (d.software            ? "software (EGL_MESA_device_software)"
                  : d.drmDevice.empty() ? "no DRM device file"
                                        : d.drmDevice)
              << (d.extensions.empty() ? "" : " — " + d.extensions) << "\n";
  }
  std::cout << "\nCPU: " << cpuFeatures() << "\n";
  std::cout << "Libraries: OpenImageIO " << LIGHTLAB_OIIO_VERSION << ", toml++ "
            << LIGHTLAB_TOML_VERSION << ", GLM " << LIGHTLAB_GLM_VERSION << ", CLI11 "
            << LIGHTLAB_CLI11_VERSION << ", nlohmann-json " << LIGHTLAB_JSON_VERSION
            << ", OSMesa API " << LIGHTLAB_OSMESA_VERSION << "\n";
  return any ? kExitOk : kExitEnvironment;
}

}  // namespace

Runner addInfo(CLI::App& cmd) {
  auto a = std::make_shared<InfoArgs>();
  cmd.add_option("--child-driver", a->childDriver)->group("");  // internal
  cmd.add_option("--child-backend", a->childBackend)->group("");
  return [a] { return runInfo(*a); };
}

}  // namespace lightlab::app
