// lightlab inspect SCENE X Y: every term of the lighting equation at one pixel, from the
// reference (float, and long double as the yardstick) — the tool for finding out who is wrong.
#include "common.h"

#include "compare/policy.h"
#include "gl/levels.h"
#include "reference/lighting.h"
#include "reference/lighting_setup.h"
#include "reference/renderer.h"
#include "scene/prepared.h"

#include <cmath>
#include <cstdio>
#include <iostream>

namespace lightlab::app {
namespace {

struct InspectArgs {
  std::string scene, size;
  int x = -1, y = -1;
};

void printColor(const char* name, const glm::vec4& f, const glm::vec<4, long double>& ld) {
  std::printf("  %-26s float (%.9g, %.9g, %.9g)   long double (%.12Lg, %.12Lg, %.12Lg)\n", name,
              f.r, f.g, f.b, ld.r, ld.g, ld.b);
}

int runInspect(const InspectArgs& a) {
  auto scene = loadSceneArg(a.scene);
  if (!scene) return kExitBadInput;
  int width = 0, height = 0;
  if (!a.size.empty()) {
    std::string error;
    if (!parseSize(a.size, width, height, error)) {
      std::cerr << "lightlab inspect: error: " << error << "\n";
      return kExitBadInput;
    }
  }
  const scene::PreparedScene prepared = scene::prepare(*scene, width, height);
  if (a.x < 0 || a.y < 0 || a.x >= prepared.width || a.y >= prepared.height) {
    std::cerr << "lightlab inspect: error: pixel (" << a.x << ", " << a.y
              << ") is outside the image (" << prepared.width << "×" << prepared.height
              << "; row 0 at the top)\n";
    return kExitBadInput;
  }
  reference::RenderOptions ro;
  ro.keepSurface = true;
  ro.shade = scene::Shade::Phong;  // the point's own interpolated position and normal
  const reference::RenderOutput<float> out = reference::render<float>(*scene, prepared, ro);
  if (!out.error.empty()) {
    std::cerr << "lightlab inspect: error: reference: " << out.error << "\n";
    return kExitFailed;
  }
  const std::size_t i = out.index(a.x, a.y);
  std::printf("%s, pixel (%d, %d) (row 0 at the top):\n", scene->name.c_str(), a.x, a.y);
  if (out.object[i] == reference::kNoObject) {
    std::printf("  background: nothing is drawn here\n");
    return kExitOk;
  }
  const std::size_t object = std::size_t(out.object[i]);
  const bool back = !out.frontFacing[i] && scene->model.twoSide;
  const glm::vec3 p = out.eyePosition[i], n = out.eyeNormal[i];
  std::printf("  object %zu, triangle %d, %s face%s\n", object, out.triangle[i],
              out.frontFacing[i] ? "front" : "back", back ? " (two-sided: back material, −n)" : "");
  std::printf("  eye-space position (%.9g, %.9g, %.9g), normal (%.9g, %.9g, %.9g)\n", p.x, p.y, p.z,
              n.x, n.y, n.z);

  const auto setupF = reference::makeSetup<float>(*scene, prepared, object);
  const auto setupL = reference::makeSetup<long double>(*scene, prepared, object);
  const auto termsF = reference::Lighting<float>(setupF).terms(glm::vec4(p, 1.0f), n, back);
  const auto termsL = reference::Lighting<long double>(setupL).terms(
      glm::vec<4, long double>(glm::vec<3, long double>(p), 1.0L), glm::vec<3, long double>(n),
      back);
  printColor("emission e_cm", termsF.emission, termsL.emission);
  printColor("scene ambient a_cm·a_cs", termsF.sceneAmbient, termsL.sceneAmbient);
  const auto lightIndices = reference::enabledLights(*scene, object);
  for (std::size_t l = 0; l < termsF.lights.size(); ++l) {
    const auto& f = termsF.lights[l];
    const auto& d = termsL.lights[l];
    std::printf("  GL_LIGHT%d: attenuation %.9g, spot %.9g, n·VP %.9g, n·h %.9g, f·(n·h)^s %.9g\n",
                lightIndices[l], f.attenuation, f.spot, f.nDotL, f.nDotH, f.specularPower);
    printColor("    ambient", f.ambient, d.ambient);
    printColor("    diffuse", f.diffuse, d.diffuse);
    printColor("    specular", f.specular, d.specular);
  }
  printColor("primary colour (clamped)", termsF.result.primary, termsL.result.primary);
  if (scene->model.colorControl == scene::ColorControl::SeparateSpecular)
    printColor("secondary colour", termsF.result.secondary, termsL.result.secondary);
  // GL's own equation at the same inputs: one probe point (lib/gl/levels.h), llvmpipe.
  if (scene::glRefusals(*scene).empty()) {
    selectDriver("llvmpipe");
    auto created = gl::createBackend({gl::BackendKind::OSMesa, "llvmpipe", prepared.width,
                                      prepared.height, gl::PixelFormat::RGBA32F});
    if (!created.backend) {
      std::cerr << "lightlab inspect: error: " << created.error << "\n";
      return kExitEnvironment;
    }
    const gl::ProbeResult probe =
        gl::probePoints(*created.backend, *scene, prepared, {std::uint32_t(object)}, {p}, {n},
                        {glm::ivec2(a.x, a.y)}, {std::uint8_t(back)});
    if (!probe.ok()) {
      std::cerr << "lightlab inspect: error: probe: " << probe.error << "\n";
      return kExitFailed;
    }
    const glm::vec4 g = probe.colors[0];
    const glm::vec4 r = termsF.result.primary + termsF.result.secondary;
    std::printf(
        "  GL probe point (%s)%s: (%.9g, %.9g, %.9g); |GL − reference float| = (%.3g, "
        "%.3g, %.3g)\n",
        created.backend->info().renderer.c_str(), probe.landed[0] ? "" : " [missed its pixel]", g.r,
        g.g, g.b, std::fabs(g.r - r.r), std::fabs(g.g - r.g), std::fabs(g.b - r.b));
    std::printf("  GL's allowance here (docs/tolerance.md): %.3g\n",
                compare::glAllowance(compare::profileOf(*scene)));
  }
  const float* px = out.color.at(a.x, a.y);
  std::printf("  the pixel as rendered (%s shading): (%.9g, %.9g, %.9g)\n",
              scene->render.shade == scene::Shade::Flat     ? "flat"
              : scene->render.shade == scene::Shade::Smooth ? "Gouraud: the above is per pixel"
                                                            : "Phong",
              px[0], px[1], px[2]);
  return kExitOk;
}

}  // namespace

Runner addInspect(CLI::App& cmd) {
  auto a = std::make_shared<InspectArgs>();
  cmd.add_option("scene", a->scene, "scene file or built-in scene name")->required();
  cmd.add_option("x", a->x, "pixel column (0 at the left)")->required();
  cmd.add_option("y", a->y, "pixel row (0 at the top)")->required();
  cmd.add_option("--size", a->size, "image size WxH (default: the scene's)");
  return [a] { return runInspect(*a); };
}

}  // namespace lightlab::app
