// The GL side of a stability case, run inside a child process per Gallium driver (OSMesa reads
// GALLIUM_DRIVER once per process), in a 1×1 float buffer so that every probe lands on the one
// pixel whatever its magnitude:
//   feedback  the case's vertices as points in GL_FEEDBACK (llvmpipe only: softpipe crashes)
//   probe     levels.h's probe points, one draw per probe
//   raster    one flat-shaded triangle per probe whose last (provoking) vertex is the probe,
//             covering the pixel centre: GL's own colour of that vertex, written as is, with
//             the triangle's real facing (front, or back for a back probe). Probe points cannot
//             stand for a back face exactly: they set the back material as the front one, which
//             changes Mesa's state key (material_shininess_is_zero compares both faces).
// and the refusal protocol for the values GL must refuse, and the reproduction of one probe in
// a fresh context as a standalone C program.
#pragma once

#include "gl/backend.h"
#include "verify/stability/cases.h"

#include <nlohmann/json.hpp>

#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace lightlab::verify::stability {

struct GlProbe {
  bool present = false;  // feedback: not clipped; probe: landed on its pixel
  std::array<float, 4> color{};
};

struct GlCaseRun {
  std::vector<GlProbe> feedback;  // empty when the level was not run
  std::vector<GlProbe> probe;
  std::vector<GlProbe> raster;
  std::string error;  // a GL error from the case's own (valid) calls, or a harness failure
  // Refusal cases: what GL said to the invalid value ("" = accepted), and whether the valid
  // scene drawn again gave the same bits (a refused call must leave the state unchanged).
  bool refusalRun = false;
  std::string refusalError;
  bool stateKept = false;
  // Set by the parent when the child process died during this case.
  bool crashed = false;
  std::string crash;
};

// The eye position the probe level gives GL (the vertex program's M·v in float).
glm::vec3 probeEyePosition(const Case& c, const Probe& p);

// Runs the case on `backend` (a 1×1 RGBA32F context). `feedback`: also the feedback level.
GlCaseRun runCaseOnGl(gl::Backend& backend, const Case& c, bool feedback);

nlohmann::json toJson(const GlCaseRun& run);
GlCaseRun glCaseRunFromJson(const nlohmann::json& j);

// One probe of the case, drawn in `fresh` (a context nothing was drawn in yet), its calls
// recorded: the C program (OSMesa) that issues them and prints the pixel, and what GL gave.
struct Reproduction {
  std::string program;
  std::array<float, 4> color{};
  std::string error;
};
// `raster`: the flat-shaded triangle (else the probe point).
Reproduction reproduce(gl::Backend& fresh, const Case& c, std::size_t probe, bool raster,
                       const std::string& title, const std::string& expected);

}  // namespace lightlab::verify::stability
