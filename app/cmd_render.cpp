// lightlab render SCENE -o FILE: one image; the format follows the extension.
#include "common.h"

#include "reference/models.h"
#include "reference/renderer.h"
#include "scene/prepared.h"
#include "verify/memory.h"

#include <filesystem>
#include <iostream>

namespace lightlab::app {
namespace {

using verify::checkMemory;
using verify::referenceBytesPerPixel;

struct RenderArgs {
  std::string scene, output, renderer = "gl", backend, driver = "llvmpipe", size;
  std::string precision = "float";
  int threads = 0;
  int eglDevice = -1;
};

// The reference in T: the same meshes and float matrices as GL, rasterized as llvmpipe does in
// OSMesa's y-down buffer; .png quantized as llvmpipe writes RGBA8.
template <class T>
int renderReference(const scene::Scene& scene, const RenderArgs& a, int width, int height, bool png,
                    const std::string& hash) {
  const scene::PreparedScene prepared = scene::prepare(scene, width, height);
  if (std::string memory = checkMemory("the reference render (" + a.precision + ")", prepared.width,
                                       prepared.height, referenceBytesPerPixel(sizeof(T), png));
      !memory.empty()) {
    std::cerr << "lightlab render: error: " << memory << "\n";
    return kExitBadInput;
  }
  reference::RenderOptions options;
  options.rgba8 = png;
  options.threads = a.threads;
  reference::RenderOutput<T> out = reference::renderScene<T>(scene, prepared, options);
  if (!out.error.empty()) {
    std::cerr << "lightlab render: error: reference: " << out.error << "\n";
    return kExitFailed;
  }
  Provenance p{"lightlab reference (" + a.precision + ")",
               "OpenGL 2.1 §2.14.1",
               verify::commit(),
               cpuFeatures(),
               "",
               hash};
  const std::string error = png ? image::writePng(a.output, out.color8, metadataFor(p))
                                : image::writeExr(a.output, out.color, metadataFor(p));
  if (!error.empty()) {
    std::cerr << "lightlab render: error: " << error << "\n";
    return imageWriteExit(error);
  }
  return kExitOk;
}

int runRender(const RenderArgs& a) {
  const std::string ext = std::filesystem::path(a.output).extension().string();
  if (ext != ".png" && ext != ".exr") {
    std::cerr << "lightlab render: error: -o " << a.output
              << ": the extension must be .png (8-bit render) or .exr (float render)\n";
    return kExitBadInput;
  }
  std::string text;
  auto scene = loadSceneArg(a.scene, &text);
  if (!scene) return kExitBadInput;
  int width = 0, height = 0;
  if (!a.size.empty()) {
    std::string error;
    if (!parseSize(a.size, width, height, error)) {
      std::cerr << "lightlab render: error: " << error << "\n";
      return kExitBadInput;
    }
  }
  const bool png = ext == ".png";
  if (a.renderer == "reference") {
    const std::string hash = sceneHash(text);
    if (a.precision == "double")
      return renderReference<double>(*scene, a, width, height, png, hash);
    if (a.precision == "long-double")
      return renderReference<long double>(*scene, a, width, height, png, hash);
    return renderReference<float>(*scene, a, width, height, png, hash);
  }
  const gl::BackendKind backend = a.backend.empty()    ? gl::defaultBackend(a.driver)
                                  : a.backend == "egl" ? gl::BackendKind::Egl
                                                       : gl::BackendKind::OSMesa;
  if (int e = useDriver("render", a.driver, backend); e != kExitOk) return e;
  GlRender r = renderGl(*scene, png ? gl::PixelFormat::RGBA8 : gl::PixelFormat::RGBA32F, width,
                        height, a.driver, backend, a.eglDevice, /*rgba8AsFloat=*/false);
  if (!r.error.empty()) {
    std::cerr << "lightlab render: error: " << r.error << "\n";
    return r.exitCode;
  }
  Provenance p{r.context.renderer,
               r.context.version,
               verify::commit(),
               cpuFeatures(),
               std::getenv("LP_NUM_THREADS") ? std::getenv("LP_NUM_THREADS") : "",
               sceneHash(text)};
  const std::string error = png ? image::writePng(a.output, r.color8, metadataFor(p))
                                : image::writeExr(a.output, r.color, metadataFor(p));
  if (!error.empty()) {
    std::cerr << "lightlab render: error: " << error << "\n";
    return imageWriteExit(error);
  }
  return kExitOk;
}

}  // namespace

Runner addRender(CLI::App& cmd) {
  auto a = std::make_shared<RenderArgs>();
  cmd.footer(
      "Exit status: 0 the image was written; 1 the render failed; 2 bad usage, scene or output "
      "path; 3 environment (no GL context, no image module for .exr).");
  cmd.add_option("scene", a->scene, "scene file or built-in scene name")->required();
  cmd.add_option("-o,--out,--output", a->output,
                 "output image: .png (RGBA8 render) or .exr (RGBA32F)")
      ->required();
  cmd.add_option("--renderer", a->renderer,
                 "gl: genuine OpenGL; reference: the CPU pipeline (also renders target = "
                 "\"reference\" scenes)")
      ->check(CLI::IsMember({"gl", "reference"}))
      ->capture_default_str();
  cmd.add_option("--precision", a->precision, "the reference's arithmetic")
      ->check(CLI::IsMember({"float", "double", "long-double"}))
      ->capture_default_str();
  cmd.add_option("--threads", a->threads, "the reference's threads (0: every core)");
  cmd.add_option("--backend", a->backend, "GL backend (default: osmesa; egl for --driver zink)")
      ->check(CLI::IsMember({"osmesa", "egl"}));
  cmd.add_option("--egl-device", a->eglDevice,
                 "with --backend egl: the EGL_EXT_platform_device device to use (lightlab info "
                 "lists them); -1, the default, is Mesa's surfaceless platform")
      ->check(CLI::Range(-1, 63));
  addDriverOption(cmd, a->driver);
  cmd.add_option("--size", a->size, "image size WxH (default: the scene's)");
  return [a] { return runRender(*a); };
}

}  // namespace lightlab::app
