// lightlab render SCENE -o FILE: one image; the format follows the extension.
#include "common.h"

#include <filesystem>
#include <iostream>

namespace lightlab::app {
namespace {

struct RenderArgs {
  std::string scene, output, renderer = "gl", backend = "osmesa", driver = "llvmpipe", size;
};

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
  selectDriver(a.driver);
  const bool png = ext == ".png";
  GlRender r =
      renderGl(*scene, png ? gl::PixelFormat::RGBA8 : gl::PixelFormat::RGBA32F, width, height,
               a.driver, a.backend == "egl" ? gl::BackendKind::Egl : gl::BackendKind::OSMesa);
  if (!r.error.empty()) {
    std::cerr << "lightlab render: error: " << r.error << "\n";
    return r.exitCode;
  }
  Provenance p{r.context.renderer,
               r.context.version,
               LIGHTLAB_COMMIT,
               cpuFeatures(),
               std::getenv("LP_NUM_THREADS") ? std::getenv("LP_NUM_THREADS") : "",
               sceneHash(text)};
  const std::string error = png ? image::writePng(a.output, r.color8, metadataFor(p))
                                : image::writeExr(a.output, r.color, metadataFor(p));
  if (!error.empty()) {
    std::cerr << "lightlab render: error: " << error << "\n";
    return kExitBadInput;
  }
  return kExitOk;
}

}  // namespace

Runner addRender(CLI::App& cmd) {
  auto a = std::make_shared<RenderArgs>();
  cmd.add_option("scene", a->scene, "scene file or built-in scene name")->required();
  cmd.add_option("-o,--output", a->output, "output image: .png (RGBA8 render) or .exr (RGBA32F)")
      ->required();
  cmd.add_option("--renderer", a->renderer, "gl")
      ->check(CLI::IsMember({"gl"}))
      ->capture_default_str();
  cmd.add_option("--backend", a->backend, "GL backend")
      ->check(CLI::IsMember({"osmesa", "egl"}))
      ->capture_default_str();
  cmd.add_option("--driver", a->driver, "OSMesa's Gallium driver")
      ->check(CLI::IsMember({"llvmpipe", "softpipe"}))
      ->capture_default_str();
  cmd.add_option("--size", a->size, "image size WxH (default: the scene's)");
  return [a] { return runRender(*a); };
}

}  // namespace lightlab::app
