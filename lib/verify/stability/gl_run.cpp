// GL levels for the stability cases, through lib/gl's Driver state code (levels.h).
#include "verify/stability/gl_run.h"

#include "gl/driver.h"
#include "gl/levels.h"
#include "reference/quad.h"
#include "scene/mesh.h"
#include "scene/prepared.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <memory>

namespace lightlab::verify::stability {
namespace {

// A power of two s with |x|·s ≤ 1/2 for every |x| ≤ extent (1 for tiny extents): clip
// coordinates (x − c)·s stay well inside [−1, 1], and x·s is exact.
float scaleFor(float extent) {
  if (!(extent > 1.0f)) return 0.5f;
  int e = 0;
  std::frexp(extent, &e);  // extent < 2^e
  return std::ldexp(1.0f, -(e + 1));
}

// An orthographic projection taking the box centre ± extent into the middle of clip space:
// clip = (x − c)·s per axis, w = 1. With a 1×1 buffer every point inside lands on pixel (0, 0).
glm::mat4 boxProjection(const glm::vec3& centre, const glm::vec3& extent) {
  glm::mat4 p(1.0f);
  for (int i = 0; i < 3; ++i) {
    const float s = scaleFor(extent[i]);
    p[i][i] = s;
    p[3][i] = -(centre[i] * s);
  }
  return p;
}

scene::PreparedScene prepareCase(const Case& c, std::shared_ptr<const scene::Mesh> mesh,
                                 const glm::mat4& clipFromEye) {
  scene::PreparedScene prepared;
  prepared.width = prepared.height = 1;
  prepared.clipFromEye = clipFromEye;
  prepared.eyeFromWorld = glm::mat4(1.0f);
  prepared.objects.push_back({c.eyeFromObject, std::move(mesh)});
  return prepared;
}

std::shared_ptr<const scene::Mesh> caseMesh(const Case& c) {
  auto mesh = std::make_shared<scene::Mesh>();
  for (const Probe& p : c.probes) {
    mesh->positions.push_back(p.position);
    mesh->normals.push_back(p.normal);
  }
  mesh->indices = c.triangles;
  return mesh;
}

struct OneProbe {
  GlProbe result;
  gl::ProbeResult raw;
};

OneProbe probeOne(gl::Backend& backend, const scene::Scene& scene, const Case& c,
                  const std::shared_ptr<const scene::Mesh>& mesh, std::size_t i,
                  const gl::DrawOptions& options = {false}) {
  const Probe& p = c.probes[i];
  const glm::vec3 eye = probeEyePosition(c, p);
  const glm::vec3 extent(std::abs(eye.x), std::abs(eye.y), std::abs(eye.z));
  const scene::PreparedScene prepared = prepareCase(c, mesh, boxProjection(eye, extent));
  OneProbe out;
  out.raw = gl::probePoints(backend, scene, prepared, {0u}, {eye}, {p.normal}, {glm::ivec2(0, 0)},
                            {std::uint8_t(p.back ? 1 : 0)}, options);
  if (out.raw.ok() && !out.raw.colors.empty() && out.raw.landed[0]) {
    out.result.present = true;
    for (int k = 0; k < 4; ++k) out.result.color[k] = out.raw.colors[0][k];
  }
  return out;
}

// The raster level: a triangle in the plane of the probe, its last vertex the probe, covering
// the pixel centre with a margin (window coordinates (3/8, 3/8), (7/8, 3/8), (3/8, 7/8) with the
// probe at the first corner); counter-clockwise (front) or clockwise (back). Flat shading
// writes the provoking vertex's colour as GL lit it.
struct OneRaster {
  GlProbe result;
  gl::DrawResult raw;
};

OneRaster rasterOne(gl::Backend& backend, const scene::Scene& scene, const Case& c, std::size_t i,
                    const gl::DrawOptions& options = {false}) {
  const Probe& p = c.probes[i];
  const glm::vec3 eye = probeEyePosition(c, p);
  const float extent = std::max({std::abs(eye.x), std::abs(eye.y), std::abs(eye.z), 1.0f});
  const float s = scaleFor(extent);
  const float side = 1.0f / s;  // one clip unit in eye space (a power of two)
  const glm::vec3 a = eye + glm::vec3(side, 0.0f, 0.0f);
  const glm::vec3 b = eye + glm::vec3(0.0f, side, 0.0f);
  auto mesh = std::make_shared<scene::Mesh>();
  mesh->positions = {a, b, eye};
  mesh->normals = {p.normal, p.normal, p.normal};
  mesh->indices =
      p.back ? std::vector<std::uint32_t>{1, 0, 2} : std::vector<std::uint32_t>{0, 1, 2};
  const glm::vec3 centre = eye + glm::vec3(0.25f * side, 0.25f * side, 0.0f);
  glm::mat4 projection(1.0f);
  for (int k = 0; k < 3; ++k) {
    projection[k][k] = s;
    projection[3][k] = -(centre[k] * s);
  }
  scene::PreparedScene prepared;
  prepared.width = prepared.height = 1;
  prepared.clipFromEye = projection;
  prepared.eyeFromWorld = glm::mat4(1.0f);
  prepared.objects.push_back({glm::mat4(1.0f), mesh});
  scene::Scene flat = scene;
  flat.render.shade = scene::Shade::Flat;
  flat.image.background = glm::vec4(0.0f);  // alpha 0: not covered (every case's alpha is 1)
  OneRaster out;
  gl::Driver driver(backend);
  out.raw = driver.draw(flat, prepared, options);
  if (out.raw.ok()) {
    float rgba[4] = {0, 0, 0, 0};
    if (std::string e = backend.readPixels(rgba); !e.empty()) {
      out.raw.error = "reading the pixel back: " + e;
      return out;
    }
    for (int k = 0; k < 4; ++k) out.result.color[k] = rgba[k];
    out.result.present = !(rgba[3] == 0.0f);
  }
  return out;
}

std::uint32_t bitsOf(float f) { return std::bit_cast<std::uint32_t>(f); }
float floatOf(std::uint32_t b) { return std::bit_cast<float>(b); }

nlohmann::json probesJson(const std::vector<GlProbe>& probes) {
  nlohmann::json a = nlohmann::json::array();
  for (const GlProbe& p : probes) {
    nlohmann::json q;
    q["present"] = p.present;
    q["bits"] = {bitsOf(p.color[0]), bitsOf(p.color[1]), bitsOf(p.color[2]), bitsOf(p.color[3])};
    a.push_back(q);
  }
  return a;
}
std::vector<GlProbe> probesFromJson(const nlohmann::json& a) {
  std::vector<GlProbe> probes;
  for (const auto& q : a) {
    GlProbe p;
    p.present = q.at("present").get<bool>();
    for (int k = 0; k < 4; ++k) p.color[k] = floatOf(q.at("bits").at(k).get<std::uint32_t>());
    probes.push_back(p);
  }
  return probes;
}

// The calls up to the end of the lit pass (the first glFinish): the id pass after it would
// overwrite the pixel with the probe's id.
gl::CallTrace litPass(const gl::CallTrace& trace) {
  gl::CallTrace t = trace;
  for (std::size_t i = 0; i < t.calls.size(); ++i) {
    if (t.calls[i].name == "glFinish") {
      t.calls.resize(i + 1);
      break;
    }
  }
  return t;
}

}  // namespace

glm::vec3 probeEyePosition(const Case& c, const Probe& p) {
  if (c.eyeFromObject == glm::mat4(1.0f)) return p.position;
  return glm::vec3(reference::eyeFromObjectPosition<float>(c.eyeFromObject, p.position));
}

GlCaseRun runCaseOnGl(gl::Backend& backend, const Case& c, bool feedback) {
  GlCaseRun run;
  const auto mesh = caseMesh(c);
  if (c.prelude && !c.probes.empty()) {
    const OneProbe pre = probeOne(backend, *c.prelude, c, mesh, 0);
    if (!pre.raw.ok()) run.error = "prelude: " + pre.raw.error;
  }
  if (c.refusal) {
    // Valid, invalid, valid again: the second valid draw issues nothing the first did not,
    // since the Driver knows the refused call left GL's state alone; GL must agree.
    run.refusalRun = true;
    const OneProbe before = probeOne(backend, c.scene, c, mesh, 0);
    const OneProbe invalid = probeOne(backend, c.refusal->invalid, c, mesh, 0);
    const OneProbe after = probeOne(backend, c.scene, c, mesh, 0);
    run.refusalError = invalid.raw.error;
    bool same = before.result.present && after.result.present;
    for (int k = 0; k < 4 && same; ++k)
      same = bitsOf(before.result.color[k]) == bitsOf(after.result.color[k]);
    run.stateKept = same && before.raw.ok() && after.raw.ok();
    if (!before.raw.ok()) run.error = before.raw.error;
  }
  if (feedback && c.feedbackLevel) {
    glm::vec3 lo(INFINITY), hi(-INFINITY);
    for (const Probe& p : c.probes) {
      const glm::vec3 e = probeEyePosition(c, p);
      lo = glm::min(lo, e);
      hi = glm::max(hi, e);
    }
    const glm::vec3 centre = 0.5f * lo + 0.5f * hi;
    const glm::vec3 extent = glm::max(hi - centre, centre - lo) * 1.25f + glm::vec3(1e-30f);
    const scene::PreparedScene prepared = prepareCase(c, mesh, boxProjection(centre, extent));
    const gl::FeedbackResult fb = gl::feedbackVertexColors(backend, c.scene, prepared);
    if (!fb.ok()) {
      if (run.error.empty()) run.error = "feedback: " + fb.error;
    } else {
      for (const gl::FeedbackVertex& v : fb.objects.at(0).vertices) {
        GlProbe g;
        g.present = v.present;
        for (int k = 0; k < 4; ++k) g.color[k] = v.color[k];
        run.feedback.push_back(g);
      }
    }
  }
  for (std::size_t i = 0; i < c.probes.size(); ++i) {
    const OneProbe one = probeOne(backend, c.scene, c, mesh, i);
    if (!one.raw.ok() && run.error.empty()) run.error = "probe: " + one.raw.error;
    run.probe.push_back(one.result);
  }
  for (std::size_t i = 0; i < c.probes.size(); ++i) {
    const OneRaster one = rasterOne(backend, c.scene, c, i);
    if (!one.raw.ok() && run.error.empty()) run.error = "raster: " + one.raw.error;
    run.raster.push_back(one.result);
  }
  return run;
}

nlohmann::json toJson(const GlCaseRun& run) {
  nlohmann::json j;
  j["feedback"] = probesJson(run.feedback);
  j["probe"] = probesJson(run.probe);
  j["raster"] = probesJson(run.raster);
  j["error"] = run.error;
  j["refusal_run"] = run.refusalRun;
  j["refusal_error"] = run.refusalError;
  j["state_kept"] = run.stateKept;
  return j;
}

GlCaseRun glCaseRunFromJson(const nlohmann::json& j) {
  GlCaseRun run;
  run.feedback = probesFromJson(j.at("feedback"));
  run.probe = probesFromJson(j.at("probe"));
  run.raster = probesFromJson(j.at("raster"));
  run.error = j.at("error").get<std::string>();
  run.refusalRun = j.at("refusal_run").get<bool>();
  run.refusalError = j.at("refusal_error").get<std::string>();
  run.stateKept = j.at("state_kept").get<bool>();
  return run;
}

Reproduction reproduce(gl::Backend& fresh, const Case& c, std::size_t probe, bool raster,
                       const std::string& title, const std::string& expected) {
  Reproduction r;
  const auto mesh = caseMesh(c);
  const gl::DrawOptions keep{true};
  gl::CallTrace trace;
  bool first = true;
  auto append = [&](const gl::CallTrace& t, bool cut) {
    const gl::CallTrace lit = cut ? litPass(t) : t;
    if (first) {
      trace = lit;
      first = false;
    } else {
      trace.calls.insert(trace.calls.end(), lit.calls.begin(), lit.calls.end());
      trace.blocks.insert(trace.blocks.end(), lit.blocks.begin(), lit.blocks.end());
    }
  };
  if (c.prelude) append(probeOne(fresh, *c.prelude, c, mesh, probe, keep).raw.trace, true);
  const scene::Scene& scene = c.refusal ? c.refusal->invalid : c.scene;
  if (raster) {
    const OneRaster one = rasterOne(fresh, scene, c, probe, keep);
    append(one.raw.trace, false);
    if (!one.raw.ok()) r.error = one.raw.error;
    r.color = one.result.color;
  } else {
    const OneProbe one = probeOne(fresh, scene, c, mesh, probe, keep);
    append(one.raw.trace, true);
    if (!one.raw.ok()) r.error = one.raw.error;
    r.color = one.result.color;
  }
  // The probe's arrays (levels.h names them and does not copy them).
  const Probe& p = c.probes[probe];
  const glm::vec3 eye = probeEyePosition(c, p);
  const glm::vec3 n = p.back ? -p.normal : p.normal;
  if (!raster || c.prelude) {
    trace.blocks.push_back({"probePositions", {eye.x, eye.y, eye.z}, {}});
    trace.blocks.push_back({"probeNormals", {n.x, n.y, n.z}, {}});
  }
  trace.blocksKept = true;
  std::string program = trace.toCProgram(title);
  // Print the pixel: the value to compare with the specification's.
  const std::string anchor = "  OSMesaDestroyContext(context);";
  const std::size_t at = program.find(anchor);
  if (at != std::string::npos) {
    const std::string print =
        "  printf(\"GL:            %.9g %.9g %.9g %.9g\\n\", buffer[0], buffer[1], buffer[2], "
        "buffer[3]);\n  printf(\"specification: " +
        expected + "\\n\");\n";
    program.insert(at, print);
  }
  r.program = program;
  return r;
}

}  // namespace lightlab::verify::stability
