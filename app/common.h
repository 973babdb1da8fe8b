// What the subcommands share: exit codes, scene resolution, GL set-up, provenance.
#pragma once

#include "gl/backend.h"
#include "image/image.h"
#include "scene/load.h"
#include "scene/scene.h"
#include "verify/comparison.h"
#include "verify/gl_render.h"
#include "verify/outcome.h"
#include "verify/provenance.h"

#include <CLI/CLI.hpp>

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace lightlab::app {

struct ChildResult;  // process.h

// Exit codes: 0 ok, 1 a comparison failed or a deviation was found, 2 bad input (usage, scene,
// option, output path), 3 the environment (no GL context, no EGL display, no window display).
// They are the outcomes the verification results carry (verify/outcome.h).
using verify::imageWriteExit;
using verify::kExitBadInput;
using verify::kExitEnvironment;
using verify::kExitFailed;
using verify::kExitOk;

using verify::GlRender;  // one GL render of a scene (verify/gl_render.h)
using verify::renderGl;

// A scene argument is a file path or the name of a built-in gallery scene.
struct LoadedScene {
  std::optional<scene::Scene> scene;
  std::string text;  // the source, for hashing
};
// Loads and prints diagnostics to stderr; nullopt on error.
std::optional<scene::Scene> loadSceneArg(const std::string& arg, std::string* text = nullptr);
// All built-in scenes, loaded (diagnostics printed; a broken built-in is a bug: nullopt).
std::optional<std::vector<scene::Scene>> loadGallery();

// "WxH" → width, height; false with a message on bad input.
bool parseSize(const std::string& text, int& width, int& height, std::string& error);

// Selects the Gallium driver for this process (must precede the first context): sets
// gl::driverEnvironment(driver) (GALLIUM_DRIVER; for zink LIBGL_ALWAYS_SOFTWARE and the pinned
// lavapipe ICD).
void selectDriver(const std::string& driver);

// --driver, the same for every command that runs GL: llvmpipe | softpipe | zink, checked.
CLI::Option* addDriverOption(CLI::App& cmd, std::string& driver,
                             const std::string& help =
                                 "Mesa's Gallium driver (GALLIUM_DRIVER); "
                                 "zink (GL on Vulkan) runs through EGL");
// A command's driver, before its first context: refused on `backend` (zink with OSMesa: exit
// 2), missing (zink without lavapipe's Vulkan ICD: exit 3), each with a message on stderr
// naming `command`; else selected (selectDriver) and kExitOk.
int useDriver(const std::string& command, const std::string& driver, gl::BackendKind backend);
int useDriver(const std::string& command, const std::string& driver);  // its default backend

// Why the vertex level (GL_FEEDBACK) does not run on `driver`, one line for stdout: softpipe
// and zink crash in feedback mode (zink may also never return). "" on llvmpipe, or when `levels`
// (compare --level) leave the vertex level out.
std::string vertexLevelSkipped(const std::string& driver, const std::vector<std::string>& levels);

// Seconds a GL child process may run before it is killed with a message (ChildOptions::
// timeoutSeconds): a driver can spin forever (GL_FEEDBACK on zink, docs/zink.md). 1800 s, a
// margin of more than 30 over the whole of `conform` on the gallery (48 s here, every child
// included); LIGHTLAB_GL_CHILD_TIMEOUT (seconds) overrides it.
double glChildTimeout();
// "the softpipe child process failed (no result in 1800 s: killed; the limit is
// LIGHTLAB_GL_CHILD_TIMEOUT's, in seconds)" and the like, for a GL child that failed; `what`
// names it.
std::string glChildFailure(const std::string& what, const ChildResult& ran);

// This program's own path (/proc/self/exe), to start child processes of it.
std::string selfPath();
// The probe level's other driver: this program again, `compare SCENE --probe-child-in …` with
// GALLIUM_DRIVER set, its stdout discarded (verify::CompareOptions::probeChild).
verify::ProbeChildRunner probeChildProcess();
// A list of known deviations checked in under tests/ (expected_deviations.json,
// expected_stability.json) as the binary carries it: "built-in:tests/NAME" (builtin_lists.h),
// the same wherever the binary runs.
std::string builtinListName(const std::string& file);
// "built-in:tests/expected_stability.json".
std::string defaultStabilityExpectedFile();
// The text of a list named so (built-in) or of a file. False with `error` saying why
// ("no such file", "no built-in list 'X'").
bool readListText(const std::string& name, std::string& text, std::string& error);
// The whole of a file; false when it cannot be opened.
bool readTextFile(const std::string& path, std::string& text);

// 64-bit FNV-1a of a scene's source, hex: identifies the scene in reports.
std::string sceneHash(const std::string& text);

struct Provenance {
  std::string renderer, version, commit, cpuFeatures, lpNumThreads, sceneHash;
};
using verify::cpuFeatures;  // "fma avx2" as this CPU has them
image::Metadata metadataFor(const Provenance& p);

// Registers --version-style options shared by commands.
std::string versionString();

// Progress on stderr, only when stderr is a terminal.
class Progress {
 public:
  Progress(std::string what, std::size_t total);
  void step(const std::string& item);
  ~Progress();

 private:
  std::string what_;
  std::size_t total_, done_ = 0;
  bool tty_;
};

// Subcommands: each registers its options and returns the function that runs it.
using Runner = std::function<int()>;
Runner addReport(CLI::App& cmd);
Runner addRender(CLI::App& app);
Runner addTrace(CLI::App& app);
Runner addGallery(CLI::App& app);
Runner addCheck(CLI::App& app);
Runner addInfo(CLI::App& app);
Runner addCompare(CLI::App& app);
Runner addWindow(CLI::App& app);
Runner addConform(CLI::App& app);
Runner addStudy(CLI::App& app);
Runner addInspect(CLI::App& app);
Runner addStability(CLI::App& app);

}  // namespace lightlab::app
