// The stability cases. Geometry is designed in double and rounded to float once: the truth is
// computed on the floats GL receives, so a probe's label ("n·L = 2^-12") is its intent, not an
// exact value. docs/stability.md lists every case and why it is there.
#include "verify/stability/cases.h"

#include "scene/ranges.h"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <stdexcept>

namespace lightlab::verify::stability {

const char* familyName(Family f) { return f == Family::Stiff ? "stiff" : "extreme"; }

namespace {

using D3 = glm::dvec3;
constexpr double kPi = 3.14159265358979323846;
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

D3 unit(const D3& v) { return v / std::sqrt(glm::dot(v, v)); }
glm::vec3 f3(const D3& v) { return glm::vec3(float(v.x), float(v.y), float(v.z)); }
// The unit vector at angle `a` (radians) from `axis`, turned towards `towards`.
D3 tilt(const D3& axis, const D3& towards, double a) {
  const D3 x = unit(axis);
  D3 t = towards - glm::dot(towards, x) * x;
  if (glm::dot(t, t) < 1e-18 * glm::dot(towards, towards)) {  // parallel: any perpendicular
    const D3 other = std::abs(x.x) < 0.9 ? D3(1, 0, 0) : D3(0, 0, 1);
    t = other - glm::dot(other, x) * x;
  }
  t = unit(t);
  return std::cos(a) * x + std::sin(a) * t;
}
// A unit vector n with n·l = c (l unit), in the plane of l and `side`.
D3 withDot(const D3& l, const D3& side, double c) {
  const D3 x = unit(l);
  const D3 t = unit(side - glm::dot(side, x) * x);
  return c * x + std::sqrt(std::max(0.0, 1.0 - c * c)) * t;
}
// θ with 1 − cos θ = 2^-k: the distance from a power's peak.
double fromPeak(int k) { return std::acos(1.0 - std::ldexp(1.0, -k)); }
std::string signedPow2(double sign, int k) {
  return (sign < 0 ? "-2^-" : "+2^-") + std::to_string(k);
}

std::uint64_t hashName(const std::string& s) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : s) h = (h ^ c) * 1099511628211ull;
  return h;
}

class Random {
 public:
  explicit Random(std::uint64_t seed) : g_(seed) {}
  double uniform(double a, double b) { return std::uniform_real_distribution<double>(a, b)(g_); }
  int integer(int a, int b) { return std::uniform_int_distribution<int>(a, b)(g_); }
  double sign() { return integer(0, 1) ? 1.0 : -1.0; }
  D3 direction() {
    for (;;) {
      const D3 v(uniform(-1, 1), uniform(-1, 1), uniform(-1, 1));
      const double l = glm::dot(v, v);
      if (l > 0.01 && l <= 1.0) return unit(v);
    }
  }

 private:
  std::mt19937_64 g_;
};

const glm::vec4 kWhite(1.0f, 1.0f, 1.0f, 1.0f);
const glm::vec4 kBlack(0.0f, 0.0f, 0.0f, 1.0f);
const glm::vec4 kDiffuse(0.8f, 0.6f, 0.4f, 1.0f);
const glm::vec4 kSpecular(0.9f, 0.7f, 0.5f, 1.0f);
glm::vec4 grey(float v) { return glm::vec4(v, v, v, 1.0f); }

// One case under construction: a scene with GL's defaults except the scene ambient and the
// material (all black: each case turns on only the terms it studies), no lights.
class Maker {
 public:
  Maker(std::uint64_t seed, std::string name, Family family, std::string what, std::string spec)
      : random_(seed ^ hashName(name)) {
    c_.name = std::move(name);
    c_.family = family;
    c_.what = std::move(what);
    c_.spec = std::move(spec);
    scene::Scene& s = c_.scene;
    s.name = "stability-" + c_.name;
    s.info.title = "stability case " + c_.name;
    s.image.width = s.image.height = 64;
    s.camera.projection = scene::Projection::Ortho;
    s.camera.eye = glm::vec3(0.0f);
    s.camera.center = glm::vec3(0.0f, 0.0f, -1.0f);
    s.camera.ortho = glm::vec4(-4.0f, 4.0f, -4.0f, 4.0f);
    s.camera.zNear = -8.0f;
    s.camera.zFar = 8.0f;
    s.model.ambient = kBlack;
    scene::Object o;
    o.front.ambient = o.front.diffuse = o.front.specular = o.front.emission = kBlack;
    o.front.shininess = 0.0f;
    s.objects.push_back(o);
  }

  Case& c() { return c_; }
  Random& random() { return random_; }
  scene::Material& material() { return c_.scene.objects[0].front; }
  scene::Material& backMaterial() {
    scene::Object& o = c_.scene.objects[0];
    if (!o.back) o.back = o.front;
    return *o.back;
  }
  scene::LightModel& model() { return c_.scene.model; }
  // A light with every colour black (GL_LIGHT0's white defaults are not assumed).
  scene::Light& light(const glm::vec4& position) {
    scene::Light l;
    l.position = position;
    l.ambient = l.diffuse = l.specular = kBlack;
    c_.scene.lights.push_back(l);
    return c_.scene.lights.back();
  }
  scene::Light& directional(const D3& towards) {
    const glm::vec3 d = f3(towards);
    return light(glm::vec4(d, 0.0f));
  }
  scene::Light& positional(const D3& at) { return light(glm::vec4(f3(at), 1.0f)); }
  void probe(const glm::vec3& p, const glm::vec3& n, std::string label, bool back = false) {
    Probe q;
    q.position = p;
    q.normal = n;
    q.back = back;
    q.label = std::move(label);
    c_.probes.push_back(q);
  }
  void probe(const D3& p, const D3& n, std::string label, bool back = false) {
    probe(f3(p), f3(n), std::move(label), back);
  }
  void undefined(std::string why) { c_.undefinedWhy = std::move(why); }
  // The refused variant: the case's scene with `edit` applied.
  template <class F>
  void refuse(std::string call, F edit) {
    Refusal r;
    r.invalid = c_.scene;
    edit(r.invalid);
    r.call = std::move(call);
    r.value = c_.what.substr(c_.what.find("refuse ") + 7);
    c_.refusal = std::move(r);
  }

 private:
  Case c_;
  Random random_;
};

// --- stiff -----------------------------------------------------------------------------------

// Directional light, infinite viewer: ĥ = normalize(L + (0,0,1)) is a CPU constant; normals at
// 1 − cos θ = 2^-k from it. The specular power s multiplies the relative error of n·ĥ by s.
Case specularPeakDirectional(std::uint64_t seed) {
  Maker m(seed, "specular-128-peak-directional", Family::Stiff,
          "(n·h)^128 at 1 - n·h = 2^-k, directional light, infinite viewer",
          "(n⊙h)^s with s = 128: condition 128 on n·h (§2.14.1)");
  const D3 l = unit(D3(0.0, 0.6, 0.8));
  const D3 h = unit(l + D3(0, 0, 1));
  scene::Light& light = m.directional(l);
  light.diffuse = grey(0.1f);
  light.specular = kWhite;
  m.material().diffuse = grey(0.2f);
  m.material().specular = kSpecular;
  m.material().shininess = 128.0f;
  m.probe(D3(0, 0, -3), h, "n = h");
  for (int k : {1, 2, 3, 4, 5, 6, 8, 10, 12, 14, 16, 18, 20, 22, 24})
    m.probe(D3(0, 0, -3), tilt(h, D3(1, 0, 0), fromPeak(k)), "1 - n·h = 2^-" + std::to_string(k));
  for (int i = 0; i < 4; ++i) {
    const int k = m.random().integer(1, 24);
    m.probe(D3(0, 0, -3), tilt(h, m.random().direction(), fromPeak(k)),
            "random: 1 - n·h = 2^-" + std::to_string(k));
  }
  return m.c();
}

// Positional light; ĥ per vertex: local viewer normalize(VP + VE), or VP + (0,0,1).
Case specularPeakPositional(std::uint64_t seed, bool localViewer) {
  Maker m(seed, localViewer ? "specular-128-peak-local-viewer" : "specular-128-peak-positional",
          Family::Stiff,
          localViewer ? "(n·h)^128 near the peak, positional light, local viewer"
                      : "(n·h)^128 near the peak, positional light, infinite viewer",
          "(n⊙h)^128; h = normalize(VP + VE) or normalize(VP + (0,0,1)) (§2.14.1, p. 63)");
  const D3 p(2.0, 3.0, 1.0);
  scene::Light& light = m.positional(p);
  light.diffuse = grey(0.1f);
  light.specular = kWhite;
  m.model().localViewer = localViewer;
  m.material().diffuse = grey(0.2f);
  m.material().specular = kSpecular;
  m.material().shininess = 128.0f;
  auto half = [&](const D3& v) {
    const D3 vp = unit(p - v);
    return unit(vp + (localViewer ? unit(-v) : D3(0, 0, 1)));
  };
  int i = 0;
  for (int k : {0, 2, 4, 6, 8, 10, 12, 14, 16, 18, 20, 24}) {
    const D3 v(0.1 * i - 0.5, 0.2 + 0.05 * i, -4.0);
    const D3 h = half(v);
    const D3 n = k == 0 ? h : tilt(h, D3(1, -0.5, 0.2), fromPeak(k));
    m.probe(v, n, k == 0 ? "n = h" : "1 - n·h = 2^-" + std::to_string(k));
    ++i;
  }
  for (int j = 0; j < 4; ++j) {
    const D3 v(m.random().uniform(-2, 2), m.random().uniform(-2, 2), m.random().uniform(-6, -2));
    const int k = m.random().integer(2, 24);
    m.probe(v, tilt(half(v), m.random().direction(), fromPeak(k)),
            "random: 1 - n·h = 2^-" + std::to_string(k));
  }
  return m.c();
}

// A spot at the origin looking down −z: spot = cos^e θ at 1 − cos θ = 2^-k.
Case spotPeak(std::uint64_t seed, bool attenuated) {
  Maker m(seed, attenuated ? "spot-128-peak-attenuated" : "spot-128-peak", Family::Stiff,
          attenuated ? "(-VP·s)^128 near the spot's axis, with distance attenuation"
                     : "(-VP·s)^128 near the spot's axis",
          "spot = (P_pliV ⊙ ŝ)^e, e = 128: condition 128 on the dot (§2.14.1, p. 63)");
  scene::Light& light = m.positional(D3(0, 0, 0));
  light.diffuse = kWhite;
  light.spotDirection = glm::vec3(0.0f, 0.0f, -1.0f);
  light.spotCutoff = 30.0f;
  light.spotExponent = 128.0f;
  if (attenuated) light.attenuation = glm::vec3(0.5f, 0.25f, 0.125f);
  m.material().diffuse = kDiffuse;
  auto at = [&](double theta, double phi, const std::string& label) {
    const D3 v = 3.0 * D3(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                          -std::cos(theta));
    m.probe(v, unit(-v), label);
  };
  at(0.0, 0.0, "on the axis");
  for (int k = 3; k <= 24; k += 2) at(fromPeak(k), 0.3 * k, "1 - cos θ = 2^-" + std::to_string(k));
  for (int j = 0; j < 4; ++j) {
    const int k = m.random().integer(3, 24);
    at(fromPeak(k), m.random().uniform(0, 2 * kPi), "random: 1 - cos θ = 2^-" + std::to_string(k));
  }
  return m.c();
}

// n·L → 0: L exactly along x (every product with a zero is exact, §2.1.1, so the sign of n·L is
// certain and f_i is decided), or a generic direction (the sign is uncertain near 0).
Case nlZero(std::uint64_t seed, const std::string& name, double sign, bool generic, bool positional,
            float shininess) {
  Maker m(seed, name, Family::Stiff,
          std::string("n·L = ") + (sign > 0 ? "+" : "-") + "2^-k" +
              (generic ? ", generic direction" : ", L along an axis") +
              (positional ? ", positional light" : ", directional light") +
              (shininess == 0.0f ? ", shininess 0" : ""),
          "diffuse max(n·L, 0); specular only where n·L > 0 (f_i, §2.14.1 p. 63)");
  const D3 l = generic ? unit(D3(1.0, 0.3, 0.2)) : D3(1, 0, 0);
  const D3 v(0.0, 0.0, -3.0);
  scene::Light& light = positional ? m.positional(v + 5.0 * l) : m.directional(l);
  light.diffuse = kWhite;
  light.specular = kWhite;
  m.material().diffuse = kDiffuse;
  m.material().specular = kSpecular;
  m.material().shininess = shininess;
  std::vector<int> ks = {1, 2, 4, 6, 8, 10, 12, 14, 16, 18, 20, 22, 24};
  if (!generic) ks.insert(ks.end(), {30, 60, 100, 126, 140});
  for (int k : ks)
    m.probe(v, withDot(l, D3(0, 0, 1), sign * std::ldexp(1.0, -k)), "n·L = " + signedPow2(sign, k));
  for (int j = 0; j < 4; ++j) {
    const int k = m.random().integer(1, 24);
    m.probe(v, withDot(l, m.random().direction(), sign * std::ldexp(1.0, -k)),
            "random: n·L = " + signedPow2(sign, k));
  }
  return m.c();
}

// Vertices at the cone's edge, θ = cutoff ± 2^-k rad: the spot factor jumps there.
Case spotEdge(std::uint64_t seed, const std::string& name, float cutoff, float exponent,
              bool attenuated) {
  Maker m(seed, name, Family::Stiff,
          "vertices at the spot cone's edge (cutoff " + std::to_string(int(cutoff)) +
              ", exponent " + std::to_string(int(exponent)) + ") ± 2^-k rad",
          "inside iff -VP·ŝ ≥ cos(cutoff) (§2.14.1 p. 63); the factor jumps at the edge");
  scene::Light& light = m.positional(D3(0, 0, 0));
  light.diffuse = kWhite;
  light.spotDirection = glm::vec3(0.0f, 0.0f, -1.0f);
  light.spotCutoff = cutoff;
  light.spotExponent = exponent;
  if (attenuated) light.attenuation = glm::vec3(1.0f, 0.1f, 0.0f);
  m.material().diffuse = kDiffuse;
  const double edge = double(cutoff) * kPi / 180.0;
  auto at = [&](double theta, double phi, const std::string& label) {
    const D3 v = 3.0 * D3(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                          -std::cos(theta));
    m.probe(v, unit(-v), label);
  };
  at(edge, 0.0, "on the edge");
  for (int k = 4; k <= 24; k += 4) {
    at(edge - std::ldexp(1.0, -k), 0.5 * k, "inside by 2^-" + std::to_string(k) + " rad");
    at(edge + std::ldexp(1.0, -k), 0.5 * k + 1, "outside by 2^-" + std::to_string(k) + " rad");
  }
  for (int j = 0; j < 4; ++j) {
    const int k = m.random().integer(4, 24);
    const double s = m.random().sign();
    at(edge + s * std::ldexp(1.0, -k), m.random().uniform(0, 2 * kPi),
       std::string("random: ") + (s > 0 ? "outside" : "inside") + " by 2^-" + std::to_string(k));
  }
  return m.c();
}

// Sums at the [0, 1] clamp: 1 ± 2^-k, or 0 ± 2^-k with a negative light.
Case clampEdge(std::uint64_t seed, bool atOne) {
  Maker m(seed, atOne ? "clamp-edge-one" : "clamp-edge-zero", Family::Stiff,
          atOne ? "a lit colour at 1 ± 2^-k (the clamp's upper edge)"
                : "a lit colour at 0 ± 2^-k, a negative light against an ambient one",
          "every component clamped to [0, 1] (§2.14.6): a kink, not a jump");
  const D3 l = unit(D3(0.3, 0.4, 0.866));
  scene::Light& light = m.directional(l);
  if (atOne) {
    light.diffuse = grey(1.25f);
    m.material().diffuse = glm::vec4(1.0f, 0.999f, 1.001f, 1.0f);
  } else {
    light.ambient = grey(0.5f);
    light.diffuse = grey(-1.0f);
    m.material().ambient = kWhite;
    m.material().diffuse = glm::vec4(0.625f, 0.626f, 0.624f, 1.0f);
  }
  const double target = atOne ? 1.0 / 1.25 : 0.5 / 0.625;  // n·L that lands on the edge
  for (int k = 4; k <= 24; k += 2)
    for (double s : {1.0, -1.0})
      m.probe(D3(0, 0, -3), withDot(l, D3(0, 1, 0), target * (1.0 + s * std::ldexp(1.0, -k))),
              std::string("edge ") + (s > 0 ? "+" : "-") + " 2^-" + std::to_string(k));
  for (int j = 0; j < 4; ++j) {
    const int k = m.random().integer(4, 24);
    const double s = m.random().sign();
    m.probe(D3(0, 0, -3),
            withDot(l, m.random().direction(), target * (1.0 + s * std::ldexp(1.0, -k))),
            std::string("random: edge ") + (s > 0 ? "+" : "-") + " 2^-" + std::to_string(k));
  }
  return m.c();
}

// L ≈ −V: VP + VE nearly cancels, so ĥ's direction is ill-conditioned.
Case halfOpposite(std::uint64_t seed, int kind) {
  const char* names[] = {"half-vector-opposite-infinite", "half-vector-opposite-local",
                         "half-vector-opposite-directional"};
  const char* whats[] = {
      "positional light behind the vertex: VP ≈ -(0,0,1), infinite viewer",
      "light straight behind the vertex seen from the eye: VP ≈ -VE, local viewer",
      "directional light at ≈ (0,0,-1): the CPU's half vector normalize(L + (0,0,1)) ≈ 0"};
  Maker m(seed, names[kind], Family::Stiff, whats[kind],
          "h = normalize(VP + VE): VP + VE cancels; condition ≈ 1/θ (§2.14.1 p. 63)");
  m.model().localViewer = kind == 1;
  const D3 n = unit(D3(0.6, 0.0, -0.8));
  m.material().diffuse = grey(0.2f);
  m.material().specular = kSpecular;
  m.material().shininess = 10.0f;
  auto dir = [](double theta, double phi) {
    return D3(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), -std::cos(theta));
  };
  if (kind == 2) {
    // Directional lights are constants of the whole draw: three lights at θ = 2^-6, 2^-12,
    // 2^-18 from (0, 0, -1), one per colour channel, so that each channel isolates one θ.
    const int ks[3] = {6, 12, 18};
    for (int i = 0; i < 3; ++i) {
      scene::Light& light = m.directional(dir(std::ldexp(1.0, -ks[i]), 0.0));
      glm::vec4 c(0.0f, 0.0f, 0.0f, 1.0f);
      c[i] = 1.0f;
      light.diffuse = 0.5f * c;
      light.diffuse.w = 1.0f;
      light.specular = c;
    }
    for (int j = 0; j < 12; ++j)
      m.probe(D3(0, 0, -3), tilt(n, D3(0, 1, 0), 0.05 * j),
              "θ = 2^-6 / 2^-12 / 2^-18 (r / g / b), normal " + std::to_string(j));
    return m.c();
  }
  // Positional lights: one light, the vertex moves so that VP sweeps θ = 2^-k around −z.
  scene::Light& light = m.positional(D3(0, 0, -6));
  light.diffuse = grey(0.5f);
  light.specular = kWhite;
  const D3 p(0, 0, -6);
  for (int k = 2; k <= 22; k += 2) {
    // V on the sphere of radius 4 around P, so that VP = dir(θ).
    const D3 vk = p - 4.0 * dir(std::ldexp(1.0, -k), 0.7 * k);
    m.probe(vk, n, "θ = 2^-" + std::to_string(k));
  }
  for (int j = 0; j < 4; ++j) {
    const int k = m.random().integer(2, 22);
    const D3 vk = p - 4.0 * dir(std::ldexp(1.0, -k), m.random().uniform(0, 2 * kPi));
    m.probe(vk, tilt(n, m.random().direction(), 0.2), "random: θ = 2^-" + std::to_string(k));
  }
  return m.c();
}

// The light close to the surface: d = |P − V| = 2^-k.
Case lightTouching(std::uint64_t seed, bool inverseSquare) {
  Maker m(seed, inverseSquare ? "light-touching-inverse-square" : "light-touching-surface",
          Family::Stiff,
          inverseSquare ? "a light at d = 2^-10 … 2^10 with attenuation 1/d² (k = (0, 0, 1))"
                        : "a light at d = 2^-k above the vertex (P − V cancels), k = (1, 1, 1)",
          "VP = normalize(P − V), att = 1/(k0 + k1 d + k2 d²) (eq. 2.4)");
  const D3 v = inverseSquare ? D3(0, 0, 0) : D3(0, 0, -1);
  const D3 dir = unit(D3(0.6, 0.0, 0.8));
  // One light; the vertex moves so that P − V = d·dir.
  const D3 p = v + dir;
  scene::Light& light = m.positional(p);
  light.diffuse = kWhite;
  light.attenuation = inverseSquare ? glm::vec3(0.0f, 0.0f, 1.0f) : glm::vec3(1.0f, 1.0f, 1.0f);
  m.material().diffuse = kDiffuse;
  const D3 pf = D3(f3(p));
  const int lo = inverseSquare ? -10 : 0, hi = inverseSquare ? 10 : 20;
  for (int k = lo; k <= hi; k += 2) {
    const double d = std::ldexp(1.0, -k);
    m.probe(pf - d * dir, D3(0, 0, 1), "d = 2^" + std::to_string(-k));
  }
  for (int j = 0; j < 4; ++j) {
    const int k = m.random().integer(lo, hi);
    const D3 w = tilt(dir, m.random().direction(), 0.5);
    m.probe(pf - std::ldexp(1.0, -k) * w, D3(0, 0, 1), "random: d = 2^" + std::to_string(-k));
  }
  return m.c();
}

Case farLocalViewer(std::uint64_t seed) {
  Maker m(seed, "far-geometry-local-viewer", Family::Stiff,
          "vertices 2^8 … 2^31 from the eye, local viewer: VE = -normalize(V)",
          "h = normalize(VP + VE) with VE = -V/|V| (§2.14.1); |V|² up to 2^62");
  const D3 l = unit(D3(0.2, 0.5, 0.84));
  scene::Light& light = m.directional(l);
  light.diffuse = grey(0.3f);
  light.specular = kWhite;
  m.model().localViewer = true;
  m.material().diffuse = kDiffuse;
  m.material().specular = kSpecular;
  m.material().shininess = 32.0f;
  const D3 dir = unit(D3(0.6, 0.48, -0.64));
  for (int k : {8, 12, 16, 20, 24, 28, 31}) {
    const D3 v = std::ldexp(1.0, k) * dir;
    const D3 h = unit(l + unit(-v));
    m.probe(v, tilt(h, D3(0, 1, 0), std::ldexp(1.0, -6)), "|V| = 2^" + std::to_string(k));
  }
  for (int j = 0; j < 4; ++j) {
    const int k = m.random().integer(8, 31);
    const D3 v = std::ldexp(1.0, k) * tilt(dir, m.random().direction(), 0.3);
    m.probe(v, tilt(unit(l + unit(-v)), m.random().direction(), 0.05),
            "random: |V| = 2^" + std::to_string(k));
  }
  return m.c();
}

Case farNearLight(std::uint64_t seed) {
  Maker m(seed, "far-geometry-positional-near-light", Family::Stiff,
          "vertex and light at 2^22 from the origin, 1 to 3 units apart (P − V cancels)",
          "VP = P − V between points of magnitude 2^22 (§2.14.1)");
  const D3 base(std::ldexp(1.0, 22), std::ldexp(1.0, 21), -std::ldexp(1.0, 22));
  const D3 p = base + D3(1.0, 0.5, 2.0);
  scene::Light& light = m.positional(p);
  light.diffuse = kWhite;
  light.specular = kWhite;
  light.attenuation = glm::vec3(1.0f, 0.5f, 0.25f);
  m.material().diffuse = kDiffuse;
  m.material().specular = kSpecular;
  m.material().shininess = 20.0f;
  for (int i = 0; i < 10; ++i) {
    const D3 v = base + D3(0.5 * (i % 4), -0.5 * (i / 4), 0.0);
    const D3 vp = unit(D3(f3(p)) - D3(f3(v)));
    m.probe(v, tilt(vp, D3(0, 0, 1), 0.1 * i), "offset " + std::to_string(i));
  }
  for (int j = 0; j < 4; ++j) {
    const D3 v = base + D3(0.5 * m.random().integer(-4, 4), 0.5 * m.random().integer(-4, 4),
                           0.5 * m.random().integer(-4, 0));
    m.probe(v, m.random().direction(), "random offset");
  }
  return m.c();
}

// The feedback level sees object-space vertices and a modelview translation: the eye position
// M·v carries rounding at 2^12, which the light 1–2 units away amplifies (P − V cancellation).
Case farTranslated(std::uint64_t seed) {
  Maker m(seed, "far-geometry-translated", Family::Stiff,
          "object translated by (2^12, 2^11, -2^12), the light 2 units from the vertices",
          "V = M·v (rounded at 2^12) then P − V: condition |V|/|P − V| on VP (§2.14.1)");
  const D3 t(4096.0, 2048.0, -4096.0);
  m.c().eyeFromObject = glm::translate(glm::mat4(1.0f), f3(t));
  const D3 p = t + D3(1.25, 0.5, 1.5);
  scene::Light& light = m.positional(p);
  light.diffuse = kWhite;
  light.specular = kWhite;
  m.material().diffuse = kDiffuse;
  m.material().specular = kSpecular;
  m.material().shininess = 16.0f;
  for (int i = 0; i < 12; ++i) {
    const D3 v(0.1 * (i % 4) - 0.15, 0.1 * (i / 4) - 0.1, 0.05 * i - 0.3);
    const D3 vp = unit(p - (t + v));
    m.probe(v, tilt(vp, D3(0, 1, 0), 0.08 * i), "vertex " + std::to_string(i));
  }
  for (int j = 0; j < 4; ++j) {
    const D3 v(m.random().uniform(-0.5, 0.5), m.random().uniform(-0.5, 0.5),
               m.random().uniform(-0.5, 0.5));
    m.probe(v, tilt(unit(p - (t + v)), m.random().direction(), 0.3), "random vertex");
  }
  return m.c();
}

Case attenuationCoefficients(std::uint64_t seed, bool huge) {
  Maker m(seed, huge ? "attenuation-huge-coefficients" : "attenuation-tiny-coefficients",
          Family::Stiff,
          huge ? "k0, k1, k2 = 2^32 (three lights), colours 2^10: att ≈ 2^-32"
               : "k = (2^-30, 2^-30, 2^-30), d = 1 … 2^10: att from 2^30 to 2^10",
          "att = 1/(k0 + k1 d + k2 d²) (eq. 2.4); coefficients up to 2^32 (§2.1.1)");
  const D3 p(0, 0, 0);
  const float big = std::ldexp(1.0f, 32);
  if (huge) {
    const glm::vec3 ks[3] = {{big, 0, 0}, {0, big, 0}, {0, 0, big}};
    const glm::vec4 colours[3] = {{1024, 0, 0, 1}, {0, 1024, 0, 1}, {0, 0, 1024, 1}};
    for (int i = 0; i < 3; ++i) {
      scene::Light& light = m.positional(p);
      light.diffuse = colours[i];
      light.attenuation = ks[i];
    }
    m.material().diffuse = glm::vec4(1024.0f, 1024.0f, 1024.0f, 1.0f);
  } else {
    scene::Light& light = m.positional(p);
    const float tiny = std::ldexp(1.0f, -30);
    light.attenuation = glm::vec3(tiny, tiny, tiny);
    light.diffuse =
        glm::vec4(std::ldexp(1.0f, -20), std::ldexp(1.0f, -21), std::ldexp(1.0f, -22), 1);
    m.material().diffuse = kWhite;
  }
  const D3 dir = unit(D3(0.3, -0.2, -0.93));
  const int lo = huge ? -4 : 0, hi = huge ? 4 : 10;
  for (int k = lo; k <= hi; ++k) {
    const D3 v = std::ldexp(1.0, k) * dir;
    m.probe(v, tilt(unit(-v), D3(0, 1, 0), 0.3), "d = 2^" + std::to_string(k));
  }
  for (int j = 0; j < 4; ++j) {
    const D3 v = std::ldexp(1.0, m.random().integer(lo, hi)) * m.random().direction();
    m.probe(v, tilt(unit(-v), m.random().direction(), 0.4), "random distance");
  }
  return m.c();
}

Case colourCancellation(std::uint64_t seed) {
  Maker m(seed, "colour-cancellation-1024", Family::Stiff,
          "two lights of diffuse +1024 and -1023.5…: the lit colour is a small difference",
          "c = Σ (n·L) d_cm d_cli: condition (Σ|terms|)/|c| ≈ 4096 (§2.14.1)");
  const D3 l = unit(D3(0.2, 0.3, 0.93));
  scene::Light& a = m.directional(l);
  a.diffuse = glm::vec4(1024.0f, 1024.0f, 1024.0f, 1.0f);
  scene::Light& b = m.directional(l);
  b.diffuse = glm::vec4(-1023.5f, -1023.75f, -1023.875f, 1.0f);
  m.material().diffuse = kWhite;
  for (int i = 1; i <= 10; ++i)
    m.probe(D3(0, 0, -3), withDot(l, D3(1, 0, 0), 0.1 * i), "n·L = " + std::to_string(0.1 * i));
  for (int j = 0; j < 4; ++j)
    m.probe(D3(0, 0, -3), withDot(l, m.random().direction(), m.random().uniform(0.05, 1.0)),
            "random n·L");
  return m.c();
}

Case twoSidedShininess(std::uint64_t seed) {
  Maker m(seed, "two-sided-high-shininess", Family::Stiff,
          "two-sided: front shininess 128, back 1; back faces near the back's highlight",
          "a back face uses the back material and -n (§2.14.1 p. 64)");
  const D3 l = unit(D3(0.0, 0.6, 0.8));
  const D3 h = unit(l + D3(0, 0, 1));
  scene::Light& light = m.directional(l);
  light.diffuse = grey(0.3f);
  light.specular = kWhite;
  m.model().twoSide = true;
  m.material().diffuse = kDiffuse;
  m.material().specular = kSpecular;
  m.material().shininess = 128.0f;
  scene::Material& back = m.backMaterial();
  back.diffuse = glm::vec4(0.3f, 0.5f, 0.7f, 1.0f);
  back.specular = glm::vec4(0.4f, 0.6f, 0.8f, 1.0f);
  back.shininess = 1.0f;
  for (int k : {0, 2, 4, 8, 12, 16, 20, 24}) {
    const D3 n = k == 0 ? h : tilt(h, D3(1, 0, 0), fromPeak(k));
    m.probe(D3(0, 0, -3), n, "front: 1 - n·h = 2^-" + std::to_string(k));
    m.probe(D3(0, 0, -3), -n, "back: 1 - (-n)·h = 2^-" + std::to_string(k), true);
  }
  return m.c();
}

// Directional spots: the factor (−L·ŝ)^128 is the same at every vertex; four lights with axes
// 1 − cos θ = 2^-k away from −L, each its own colour.
Case directionalSpot(std::uint64_t seed) {
  Maker m(seed, "directional-spot-128", Family::Stiff,
          "four directional spots, exponent 128, axes 2^-4 … 2^-16 from the light direction",
          "spot_i applies to directional lights too (§2.14.1 p. 63), condition 128");
  const D3 l = unit(D3(0.1, 0.2, 1.0));
  const glm::vec4 colours[4] = {{1, 0, 0, 1}, {0, 1, 0, 1}, {0, 0, 1, 1}, {0.5f, 0.5f, 0.5f, 1}};
  const int ks[4] = {4, 8, 12, 16};
  for (int i = 0; i < 4; ++i) {
    scene::Light& light = m.directional(l);
    light.diffuse = colours[i];
    light.spotCutoff = 20.0f;
    light.spotExponent = 128.0f;
    light.spotDirection = f3(tilt(-l, D3(1, 0, 0), fromPeak(ks[i])));
  }
  m.material().diffuse = kWhite;
  for (int j = 0; j < 8; ++j)
    m.probe(D3(0, 0, -3), withDot(l, D3(0, 1, 0), 0.3 + 0.09 * j), "normal " + std::to_string(j));
  return m.c();
}

Case localViewerNearEye(std::uint64_t seed) {
  Maker m(seed, "local-viewer-near-eye", Family::Stiff,
          "local viewer, vertices 2^-2 … 2^-56 from the eye: VE = -normalize(V)",
          "VE = -V/|V| for any V ≠ 0 (§2.14.1); |V|² stays above 2^-126");
  const D3 l = unit(D3(0.1, 0.3, 0.95));
  scene::Light& light = m.directional(l);
  light.diffuse = grey(0.3f);
  light.specular = kWhite;
  m.model().localViewer = true;
  m.material().diffuse = kDiffuse;
  m.material().specular = kSpecular;
  m.material().shininess = 20.0f;
  const D3 dir = unit(D3(0.3, 0.4, -0.866));
  for (int k = 2; k <= 56; k += 6) {
    const D3 v = std::ldexp(1.0, -k) * dir;
    m.probe(v, tilt(unit(l + unit(-v)), D3(1, 0, 0), 0.1), "|V| = 2^-" + std::to_string(k));
  }
  for (int j = 0; j < 4; ++j) {
    const int k = m.random().integer(2, 56);
    const D3 v = std::ldexp(1.0, -k) * tilt(dir, m.random().direction(), 0.5);
    m.probe(v, tilt(unit(l + unit(-v)), m.random().direction(), 0.2),
            "random: |V| = 2^-" + std::to_string(k));
  }
  return m.c();
}

Case separateSpecular(std::uint64_t seed) {
  Maker m(seed, "separate-specular-sum", Family::Stiff,
          "separate specular colour: primary ≈ 0.9, secondary ≈ 0.9, their sum ≈ 1.8",
          "c_pri and c_sec are clamped each (§2.14.6); their sum is not clamped in a float "
          "buffer (GL 3.0 CLAMP_FRAGMENT_COLOR FIXED_ONLY)");
  const D3 l = unit(D3(0.2, 0.3, 0.9));
  const D3 h = unit(l + D3(0, 0, 1));
  scene::Light& light = m.directional(l);
  light.diffuse = kWhite;
  light.specular = kWhite;
  m.model().colorControl = scene::ColorControl::SeparateSpecular;
  m.material().diffuse = grey(0.95f);
  m.material().specular = grey(0.95f);
  m.material().shininess = 4.0f;
  for (int j = 0; j < 10; ++j)
    m.probe(D3(0, 0, -3), tilt(h, D3(1, 0, 0), 0.03 * j), "normal " + std::to_string(j));
  for (int j = 0; j < 4; ++j)
    m.probe(D3(0, 0, -3), tilt(h, m.random().direction(), m.random().uniform(0, 0.5)),
            "random normal");
  return m.c();
}

Case tinyShininess(std::uint64_t seed) {
  Maker m(seed, "shininess-tiny-near-zero", Family::Stiff,
          "shininess 2^-10 with n·h → 0: x^s jumps from ≈ 1 to 0 at x = 0",
          "(n⊙h)^s, s = 2^-10: the derivative s·x^(s-1) is unbounded at 0 (§2.14.1)");
  // L along x, viewer along z: h = (1, 0, 1)/√2; n at n·L > 0 sweeping n·h through 0.
  const D3 l(1, 0, 0);
  const D3 h = unit(D3(1, 0, 1));
  scene::Light& light = m.directional(l);
  light.specular = kWhite;
  m.material().specular = kSpecular;
  m.material().shininess = std::ldexp(1.0f, -10);
  for (int k : {1, 4, 8, 12, 16, 20, 24, 30}) {
    // n ⟂-ish to h with n·h = ±2^-k and n·L > 0: n = c h + s t, t = (1, 0, -1)/√2.
    for (double s : {1.0, -1.0}) {
      const double c = s * std::ldexp(1.0, -k);
      const D3 n = c * h + std::sqrt(1 - c * c) * unit(D3(1, 0, -1));
      m.probe(D3(0, 0, -3), n, "n·h = " + signedPow2(s, k));
    }
  }
  m.probe(D3(0, 0, -3), unit(D3(1, 0, -1)), "n·h = 0");
  return m.c();
}

// --- extreme ---------------------------------------------------------------------------------

Case positions2p32(std::uint64_t seed) {
  Maker m(seed, "positions-2^32", Family::Extreme,
          "vertices and light at 2^32 (the largest position GL must represent), local viewer",
          "positions up to 2^32 must be representable (§2.1.1)");
  const double b = std::ldexp(1.0, 32);
  scene::Light& light = m.positional(D3(b, 0.5 * b, -b));
  light.diffuse = kWhite;
  light.specular = kWhite;
  light.attenuation = glm::vec3(1.0f, std::ldexp(1.0f, -32), std::ldexp(1.0f, -64));
  m.model().localViewer = true;
  m.material().diffuse = kDiffuse;
  m.material().specular = kSpecular;
  m.material().shininess = 16.0f;
  const D3 vs[] = {{-b, -b, -b},       {b, b, -b},        {0.5 * b, -b, -0.5 * b},
                   {-b, 0.25 * b, -b}, {b, -0.5 * b, -b}, {0, 0, -b}};
  int i = 0;
  for (const D3& v : vs) {
    const D3 vp = unit(D3(f3(D3(b, 0.5 * b, -b))) - v);
    m.probe(v, tilt(vp, D3(0, 1, 0), 0.2 * i), "vertex " + std::to_string(i));
    ++i;
  }
  for (int j = 0; j < 4; ++j) {
    const D3 v = b * D3(m.random().uniform(-1, 1), m.random().uniform(-1, 1), -1.0);
    m.probe(v, m.random().direction(), "random vertex");
  }
  return m.c();
}

Case normals2p32(std::uint64_t seed, int variant) {
  const char* names[] = {"normals-2^32", "normals-2^32-specular-overflow",
                         "normals-2^32-normalize"};
  const char* whats[] = {"normals of length 2^32 (no GL_NORMALIZE), products 2^-33",
                         "normals of length 2^32 with shininess 128: (n·h)^128 overflows",
                         "normals of length 2^32 under GL_NORMALIZE: |n|² = 2^64"};
  Maker m(seed, names[variant], Family::Extreme, whats[variant],
          "normal coordinates up to 2^32 must be representable (§2.1.1)");
  const D3 l = unit(D3(0.3, 0.2, 0.93));
  const D3 h = unit(l + D3(0, 0, 1));
  scene::Light& light = m.directional(l);
  light.specular = kWhite;
  const double b = std::ldexp(1.0, 32);
  if (variant == 0) {
    light.diffuse = kWhite;
    m.material().diffuse =
        glm::vec4(std::ldexp(0.8f, -33), std::ldexp(0.6f, -33), std::ldexp(0.4f, -33), 1.0f);
    m.material().specular = glm::vec4(std::ldexp(0.9f, -33), std::ldexp(0.7f, -33), 0.0f, 1.0f);
    m.material().shininess = 1.0f;
  } else if (variant == 1) {
    light.diffuse = grey(0.25f);
    m.material().diffuse = grey(std::ldexp(1.0f, -34));
    m.material().specular = glm::vec4(1.0f, 0.0f, 0.5f, 1.0f);
    m.material().shininess = 128.0f;
  } else {
    light.diffuse = kWhite;
    m.c().scene.render.normalize = scene::NormalMode::Normalize;
    m.material().diffuse = kDiffuse;
    m.material().specular = kSpecular;
    m.material().shininess = 50.0f;
  }
  for (int j = 0; j < 10; ++j)
    m.probe(D3(0, 0, -3), b * tilt(h, D3(1, 0, 0), 0.12 * j),
            "|n| = 2^32, normal " + std::to_string(j));
  for (int j = 0; j < 4; ++j)
    m.probe(D3(0, 0, -3), b * tilt(h, m.random().direction(), m.random().uniform(0, 1.2)),
            "random normal");
  return m.c();
}

Case tinyNormals(std::uint64_t seed, bool underflow) {
  Maker m(seed, underflow ? "normals-underflow-normalize" : "normals-tiny-normalize",
          Family::Extreme,
          underflow ? "GL_NORMALIZE of normals 2^-64 … denormal: |n|² underflows"
                    : "GL_NORMALIZE of normals 2^-10 … 2^-60: |n|² down to 2^-120",
          underflow ? "n/|n| is well defined, but the specification sets no smallest magnitude "
                      "(§2.1.1): a GL that flushes |n|² < 2^-126 to 0 may return anything"
                    : "n' = n/|n| (§2.11.3); every intermediate stays a normal float");
  const D3 l = unit(D3(0.3, 0.2, 0.93));
  const D3 h = unit(l + D3(0, 0, 1));
  scene::Light& light = m.directional(l);
  light.diffuse = kWhite;
  light.specular = kWhite;
  m.c().scene.render.normalize = scene::NormalMode::Normalize;
  m.material().diffuse = kDiffuse;
  m.material().specular = kSpecular;
  m.material().shininess = 20.0f;
  std::vector<int> ks = underflow ? std::vector<int>{64, 70, 100, 130, 140}
                                  : std::vector<int>{10, 20, 30, 40, 50, 60};
  int j = 0;
  for (int k : ks) {
    const D3 n = std::ldexp(1.0, -k) * tilt(h, D3(1, 0, 0), 0.15 * j++);
    m.probe(D3(0, 0, -3), n, "|n| = 2^-" + std::to_string(k));
  }
  return m.c();
}

Case denormalNormals(std::uint64_t seed) {
  Maker m(seed, "normals-denormal", Family::Extreme,
          "denormal normal components (no GL_NORMALIZE): n·L ≈ 1e-40",
          "a denormal input gives predictable results (§2.1.1); n·L > 0 by 1e-40 turns f_i on");
  const D3 l = unit(D3(0.3, 0.2, 0.93));
  scene::Light& light = m.directional(l);
  light.ambient = grey(0.25f);
  light.diffuse = kWhite;
  light.specular = kWhite;
  m.material().ambient = kWhite;
  m.material().diffuse = kDiffuse;
  m.material().specular = kSpecular;
  m.material().shininess = 1.0f;
  const float d = 1e-40f;
  const glm::vec3 ns[] = {{d, 0, 0}, {0, d, 0},    {0, 0, d},
                          {d, d, d}, {-d, -d, -d}, {3 * d, -d, 2 * d}};
  int i = 0;
  for (const glm::vec3& n : ns)
    m.probe(glm::vec3(0, 0, -3), n, "denormal normal " + std::to_string(i++));
  return m.c();
}

Case colours2p10(std::uint64_t seed, int variant) {
  const char* names[] = {"colours-2^10", "colours-negative", "colours-denormal"};
  const char* whats[] = {"light colours 1024 against material colours 2^-10 … 2^-13",
                         "negative light and material colours (sums partly below 0)",
                         "denormal light, material and emission colours"};
  Maker m(seed, names[variant], Family::Extreme, whats[variant],
          "colours up to 2^10 must be representable, any sign (§2.1.1); clamp to [0, 1]");
  const D3 l = unit(D3(-0.2, 0.4, 0.9));
  const D3 h = unit(l + D3(0, 0, 1));
  scene::Light& light = m.directional(l);
  scene::Material& mat = m.material();
  mat.shininess = 8.0f;
  if (variant == 0) {
    light.ambient = glm::vec4(1024.0f, 1024.0f, 1024.0f, 1.0f);
    light.diffuse = glm::vec4(1024.0f, 1024.0f, 1024.0f, 1.0f);
    light.specular = glm::vec4(1024.0f, 512.0f, 256.0f, 1.0f);
    mat.ambient = glm::vec4(std::ldexp(0.25f, -10), std::ldexp(0.125f, -10), 0.0f, 1.0f);
    mat.diffuse = glm::vec4(std::ldexp(1.0f, -11), std::ldexp(1.0f, -12), std::ldexp(1.0f, -13), 1);
    mat.specular = glm::vec4(std::ldexp(0.5f, -10), std::ldexp(0.5f, -9), std::ldexp(0.5f, -8), 1);
    mat.emission = glm::vec4(-1024.0f, 0.0f, 0.0f, 1.0f);
    m.model().ambient = glm::vec4(1024.0f, 0.0f, -1024.0f, 1.0f);
  } else if (variant == 1) {
    light.ambient = glm::vec4(0.5f, -0.5f, 0.25f, 1.0f);
    light.diffuse = glm::vec4(1.0f, -1.0f, 0.5f, 1.0f);
    light.specular = glm::vec4(-0.5f, 1.0f, 1.0f, 1.0f);
    mat.ambient = glm::vec4(1.0f, 0.5f, -1.0f, 1.0f);
    mat.diffuse = glm::vec4(-0.5f, -0.8f, 0.9f, 1.0f);
    mat.specular = glm::vec4(0.7f, -0.9f, 0.6f, 1.0f);
    mat.emission = glm::vec4(0.3f, 0.9f, -0.2f, 1.0f);
    m.model().ambient = glm::vec4(0.3f, -0.3f, 0.3f, 1.0f);
  } else {
    light.ambient = grey(1e-40f);
    light.diffuse = grey(1e-39f);
    light.specular = grey(2e-41f);
    mat.ambient = grey(1e-41f);
    mat.diffuse = grey(0.5f);
    mat.specular = grey(1e-39f);
    mat.emission = glm::vec4(1e-45f, 1e-42f, 1e-39f, 1.0f);
  }
  for (int j = 0; j < 8; ++j)
    m.probe(D3(0, 0, -3), tilt(h, D3(1, 0.5, 0), 0.15 * j), "normal " + std::to_string(j));
  for (int j = 0; j < 4; ++j)
    m.probe(D3(0, 0, -3), tilt(h, m.random().direction(), m.random().uniform(0, 1.4)),
            "random normal");
  return m.c();
}

// Light positions with w ≠ 1: P/w is the point (§2.14.1, homogeneous).
Case lightW(std::uint64_t seed, int variant) {
  const char* names[] = {"light-w-tiny", "light-w-tiny-normal-range", "light-w-denormal",
                         "light-w-negative"};
  const char* whats[] = {"w = 2^-32, xyz ≈ 0.5: the light at 2^31 (within 2^32)",
                         "w = 2^-100 and xyz = 2^-100·(1, 2, -3): P/w = (1, 2, -3)",
                         "w = 2^-130 (denormal) and xyz = 2^-130·(1, 2, -3): P/w = (1, 2, -3)",
                         "w < 0: (-1, -2, 3, -1) and (2^-20, 2^-19, -3·2^-20, -2^-20)"};
  const char* specs[] = {"positions to 2^32 (§2.1.1); P/w the light's point",
                         "P/w = (1, 2, -3) exactly; every input is a normal float",
                         ("P/w = (1, 2, -3), but w is below 2^-126: a GL may flush it to 0 "
                          "(directional); the specification sets no smallest magnitude"),
                         "P/w for w < 0 is the same point as for -w (§2.14.1)"};
  Maker m(seed, names[variant], Family::Extreme, whats[variant], specs[variant]);
  glm::vec4 positions[2];
  int count = 1;
  if (variant == 0) {
    positions[0] = glm::vec4(0.5f, 0.25f, -0.5f, std::ldexp(1.0f, -32));
  } else if (variant == 1) {
    const float s = std::ldexp(1.0f, -100);
    positions[0] = glm::vec4(s, 2 * s, -3 * s, s);
  } else if (variant == 2) {
    const float s = std::ldexp(1.0f, -130);
    positions[0] = glm::vec4(s, 2 * s, -3 * s, s);
  } else {
    const float s = std::ldexp(1.0f, -20);
    positions[0] = glm::vec4(-1.0f, -2.0f, 3.0f, -1.0f);
    positions[1] = glm::vec4(s, 2 * s, -3 * s, -s);
    count = 2;
  }
  for (int i = 0; i < count; ++i) {
    scene::Light& light = m.light(positions[i]);
    light.diffuse = i == 0 ? grey(0.7f) : glm::vec4(0.2f, 0.3f, 0.1f, 1.0f);
    light.specular = kWhite;
    light.attenuation = glm::vec3(1.0f, 0.05f, 0.0f);
  }
  m.material().diffuse = kDiffuse;
  m.material().specular = kSpecular;
  m.material().shininess = 12.0f;
  const glm::vec4 p0 = positions[0];
  const D3 p = D3(p0.x, p0.y, p0.z) / double(p0.w);
  for (int j = 0; j < 8; ++j) {
    const D3 v(0.2 * j - 0.8, 0.1 * j, -2.0 - 0.1 * j);
    m.probe(v, tilt(unit(p - v), D3(0, 0, 1), 0.1 * j), "vertex " + std::to_string(j));
  }
  return m.c();
}

Case zeroNormal(std::uint64_t seed, bool normalize) {
  Maker m(seed, normalize ? "zero-normal-normalize" : "zero-normal", Family::Extreme,
          normalize ? "a zero normal under GL_NORMALIZE: 0/|0|"
                    : "a zero normal (no GL_NORMALIZE): n·VP = 0 exactly",
          normalize ? "normalizing a zero vector has no value (§2.11.3)"
                    : "n·VP = 0: no diffuse, f_i = 0: no specular, only ambient and emission");
  if (normalize) {
    m.c().scene.render.normalize = scene::NormalMode::Normalize;
    m.undefined("n/|n| with |n| = 0 (§2.11.3 divides by the length)");
  }
  m.model().ambient = grey(0.1f);
  scene::Light& a = m.directional(unit(D3(0.3, 0.2, 0.93)));
  a.ambient = grey(0.25f);
  a.diffuse = kWhite;
  a.specular = kWhite;
  scene::Light& b = m.positional(D3(1, 2, 0));
  b.diffuse = kWhite;
  b.specular = kWhite;
  b.attenuation = glm::vec3(2.0f, 0.0f, 0.0f);
  m.material().ambient = kDiffuse;
  m.material().diffuse = kDiffuse;
  m.material().specular = kSpecular;
  m.material().emission = glm::vec4(0.05f, 0.1f, 0.15f, 1.0f);
  m.material().shininess = 0.0f;
  const glm::vec3 zero(0.0f), negZero(-0.0f, -0.0f, -0.0f);
  m.probe(glm::vec3(0, 0, -3), zero, "n = (0, 0, 0)");
  m.probe(glm::vec3(1, -1, -2), zero, "n = (0, 0, 0), other vertex");
  m.probe(glm::vec3(0.5f, 0.5f, -4), negZero, "n = (-0, -0, -0)");
  return m.c();
}

// Shininess 0: (n⊙ĥ)^0 = 0⁰ = 1 (§2.1.1), so the specular term is f_i·s_cm·s_cli wherever
// n·VP > 0, also where n·ĥ ≤ 0.
Case shininessZero(std::uint64_t seed, int variant) {
  const char* names[] = {"shininess-0-directional",    "shininess-0-attenuated",
                         "shininess-0-spot",           "shininess-0-two-sided-front",
                         "shininess-0-two-sided-back", "shininess-0-directional-spot"};
  const char* whats[] = {
      "shininess 0, directional light: specular = f_i·s, n·h > 0, = 0 and < 0",
      "shininess 0 with an attenuated light (k0 = 2)",
      "shininess 0 with a spot (cutoff 90, exponent 1)",
      "two-sided, front shininess 0, back 10: front colour where n·L > 0 and n·h ≤ 0",
      "two-sided, front shininess 10, back 0: back colour where -n·L > 0 and -n·h ≤ 0",
      "shininess 0 with a directional spot (cutoff 60, exponent 1)"};
  Maker m(seed, names[variant], Family::Extreme, whats[variant],
          "(n⊙h)^0 = 1: 0⁰ = 1 (§2.1.1), the specular term is f_i·s_cm·s_cli (§2.14.1)");
  const D3 l(1, 0, 0);
  m.material().specular = kSpecular;
  m.material().shininess = variant == 4 ? 10.0f : 0.0f;
  m.material().diffuse = grey(0.1f);
  scene::Light* light = nullptr;
  D3 v(0, 0, -3);
  if (variant == 1) {
    light = &m.positional(v + 4.0 * l);
    light->attenuation = glm::vec3(2.0f, 0.0f, 0.0f);
  } else if (variant == 2) {
    light = &m.positional(v + 4.0 * l);
    light->spotDirection = glm::vec3(-1.0f, 0.0f, 0.0f);
    light->spotCutoff = 90.0f;
    light->spotExponent = 1.0f;
  } else if (variant == 5) {
    light = &m.directional(l);
    light->spotDirection = f3(tilt(-l, D3(0, 1, 0), 0.2));
    light->spotCutoff = 60.0f;
    light->spotExponent = 1.0f;
  } else {
    light = &m.directional(l);
  }
  light->diffuse = grey(0.5f);
  light->specular = kWhite;
  if (variant == 3 || variant == 4) {
    m.model().twoSide = true;
    scene::Material& back = m.backMaterial();
    back.specular = glm::vec4(0.4f, 0.6f, 0.8f, 1.0f);
    back.diffuse = grey(0.2f);
    back.shininess = variant == 4 ? 0.0f : 10.0f;
  }
  // n = (cos a, 0, sin a): n·L = cos a; with h = (1,0,1)/√2, n·h = (cos a + sin a)/√2.
  const double as[] = {0.0, 0.4, -0.4, -0.7, -kPi / 4, -0.9, -1.2, -1.5, 1.2, 2.0, -2.0, 3.0};
  for (double a : as) {
    const D3 n(std::cos(a), 0.0, std::sin(a));
    const bool back = variant == 4;
    m.probe(v, back ? -n : n,
            (back ? "back, -n = " : "n = ") + std::string("(cos a, 0, sin a), a = ") +
                std::to_string(a),
            back);
  }
  return m.c();
}

Case spotExponentZero(std::uint64_t seed) {
  Maker m(seed, "spot-exponent-0", Family::Extreme,
          "spot exponent 0, cutoff 60: spot = 1 inside the cone, 0 outside",
          "(−VP·ŝ)^0 = 1 inside (0⁰ = 1 also on the edge), 0 outside (§2.14.1)");
  scene::Light& light = m.positional(D3(0, 0, 0));
  light.diffuse = kWhite;
  light.spotDirection = glm::vec3(0.0f, 0.0f, -1.0f);
  light.spotCutoff = 60.0f;
  light.spotExponent = 0.0f;
  m.material().diffuse = kDiffuse;
  for (double deg : {0.0, 10.0, 30.0, 50.0, 59.0, 59.9, 60.1, 61.0, 90.0, 120.0, 179.0}) {
    const double t = deg * kPi / 180.0;
    const D3 v = 3.0 * D3(std::sin(t), 0.0, -std::cos(t));
    m.probe(v, unit(-v), "θ = " + std::to_string(deg) + "°");
  }
  return m.c();
}

Case spotCutoff(std::uint64_t seed, int cutoff) {
  Maker m(seed, "spot-cutoff-" + std::to_string(cutoff), Family::Extreme,
          cutoff == 0 ? "cutoff 0: only the axis is lit" : "cutoff 90: a half-space is lit",
          "inside iff -VP·ŝ ≥ cos(cutoff): cos 0 = 1, cos 90 = 0 (§2.14.1)");
  scene::Light& light = m.positional(D3(0, 0, 0));
  light.diffuse = kWhite;
  light.spotDirection = glm::vec3(0.0f, 0.0f, -1.0f);
  light.spotCutoff = float(cutoff);
  light.spotExponent = 2.0f;
  m.material().diffuse = kDiffuse;
  auto at = [&](double t, const std::string& label) {
    D3 v = 3.0 * D3(std::sin(t), 0.0, -std::cos(t));
    if (std::abs(t - kPi / 2) < 1e-12) v = D3(3, 0, 0);  // exactly on the plane
    if (t == 0.0) v = D3(0, 0, -3);
    m.probe(v, unit(-v), label);
  };
  if (cutoff == 0) {
    at(0.0, "on the axis");
    for (int k : {4, 8, 12, 16, 20, 24})
      at(std::ldexp(1.0, -k), "2^-" + std::to_string(k) + " rad");
    at(0.5, "0.5 rad");
  } else {
    for (double deg : {0.0, 45.0, 80.0, 89.0, 90.0, 91.0, 100.0, 135.0, 179.0})
      at(deg * kPi / 180.0, "θ = " + std::to_string(deg) + "°");
  }
  return m.c();
}

Case spotCutoff180(std::uint64_t seed) {
  Maker m(seed, "spot-cutoff-180-ignores-exponent", Family::Extreme,
          "cutoff 180 after a spot with exponent 128: GL keeps the exponent, the spot is off",
          "cutoff 180: spot_i = 1, whatever the exponent (§2.14.1 p. 63)");
  scene::Light& light = m.positional(D3(0, 0, 0));
  light.diffuse = kWhite;
  light.spotDirection = glm::vec3(0.0f, 0.0f, -1.0f);
  light.spotCutoff = 180.0f;
  light.spotExponent = 128.0f;  // not issued while the cutoff is 180; the prelude sets it
  m.material().diffuse = kDiffuse;
  scene::Scene prelude = m.c().scene;
  prelude.lights[0].spotCutoff = 45.0f;
  m.c().prelude = prelude;
  for (double deg : {0.0, 20.0, 45.0, 60.0, 90.0, 120.0, 170.0}) {
    const double t = deg * kPi / 180.0;
    const D3 v = 3.0 * D3(std::sin(t), 0.2, -std::cos(t));
    m.probe(v, unit(-v), "θ = " + std::to_string(deg) + "°");
  }
  return m.c();
}

Case eightLights(std::uint64_t seed, bool saturated) {
  Maker m(seed, saturated ? "eight-lights-1024" : "eight-lights-mixed", Family::Extreme,
          saturated ? "eight lights of diffuse ±1024 in cancelling pairs: the colour ≈ 0.5"
                    : "eight lights of every kind, local viewer, two-sided, separate specular, "
                      "GL_NORMALIZE",
          "Σ over eight lights (GL_MAX_LIGHTS ≥ 8, §2.14.1)");
  Random& r = m.random();
  if (saturated) {
    // Four pairs along four directions: +1024 and -(1024 - (i + 1)/16): each pair leaves
    // (i + 1)/16·(n·L_i), the sum ≈ 0.5 from terms of 1024 (condition ≈ 10⁴).
    for (int i = 0; i < 4; ++i) {
      const D3 l = unit(D3(0.1 * i - 0.15, 0.2, 1.0));
      const float small = float(i + 1) / 16.0f;
      scene::Light& plus = m.directional(l);
      plus.diffuse = glm::vec4(1024.0f, 1024.0f, 1024.0f, 1.0f);
      scene::Light& minus = m.directional(l);
      minus.diffuse = glm::vec4(-(1024.0f - small), -(1024.0f - 0.5f * small),
                                -(1024.0f - 0.25f * small), 1.0f);
    }
    m.material().diffuse = kWhite;
  } else {
    m.model().localViewer = true;
    m.model().twoSide = true;
    m.model().colorControl = scene::ColorControl::SeparateSpecular;
    m.model().ambient = grey(0.05f);
    m.c().scene.render.normalize = scene::NormalMode::Normalize;
    for (int i = 0; i < 8; ++i) {
      const D3 at(r.uniform(-3, 3), r.uniform(-3, 3), r.uniform(-1, 2));
      scene::Light& light = i % 4 == 0 ? m.directional(r.direction()) : m.positional(at);
      light.ambient = grey(0.02f);
      light.diffuse = glm::vec4(float(r.uniform(0, 0.3)), float(r.uniform(0, 0.3)),
                                float(r.uniform(0, 0.3)), 1.0f);
      light.specular = grey(float(r.uniform(0.2, 0.5)));
      if (i % 3 == 1) {
        light.spotDirection = f3(unit(D3(0, 0, -3) - at));
        light.spotCutoff = float(r.uniform(20, 90));
        light.spotExponent = float(r.uniform(0, 64));
      }
      if (i % 4 == 2 || i % 4 == 3) light.attenuation = glm::vec3(1.0f, 0.1f, 0.02f);
    }
    m.material().ambient = grey(0.3f);
    m.material().diffuse = kDiffuse;
    m.material().specular = kSpecular;
    m.material().shininess = 40.0f;
    scene::Material& back = m.backMaterial();
    back.diffuse = glm::vec4(0.2f, 0.5f, 0.8f, 1.0f);
    back.shininess = 5.0f;
  }
  for (int j = 0; j < 14; ++j) {
    const D3 v(r.uniform(-1.5, 1.5), r.uniform(-1.5, 1.5), r.uniform(-4, -2));
    const D3 n = saturated ? tilt(D3(0, 0.2, 1), r.direction(), r.uniform(0, 0.6))
                           : r.direction() * r.uniform(0.5, 2.0);
    m.probe(v, n, "random " + std::to_string(j), !saturated && j % 2 == 1);
  }
  return m.c();
}

// Degenerate triangles: face normals from cross products of (nearly) collinear edges, lengths
// 2^-20 … 2^-50, normalized by GL. The feedback mesh holds the triangles themselves.
Case degenerateTriangles(std::uint64_t seed) {
  Maker m(seed, "degenerate-triangles", Family::Extreme,
          "sliver and zero-area triangles: face normals of length 2^-20 … 2^-50, GL_NORMALIZE",
          "n/|n| for any |n| > 0 with |n|² a normal float (§2.11.3)");
  const D3 l = unit(D3(0.3, 0.2, 0.93));
  scene::Light& light = m.directional(l);
  light.diffuse = kWhite;
  light.specular = kWhite;
  m.c().scene.render.normalize = scene::NormalMode::Normalize;
  m.material().diffuse = kDiffuse;
  m.material().specular = kSpecular;
  m.material().shininess = 8.0f;
  int t = 0;
  for (int k : {20, 30, 40, 50}) {
    // A sliver: a = (0,0,-3), b = a + (1, 0, 0), c = a + (0.5, 2^-k, 0): cross = (0, 0, 2^-k).
    const glm::vec3 a(0.25f * t, 0.0f, -3.0f);
    const glm::vec3 b = a + glm::vec3(1.0f, 0.0f, 0.0f);
    const glm::vec3 c = a + glm::vec3(0.5f, std::ldexp(1.0f, -k), 0.0f);
    const glm::vec3 n = glm::cross(b - a, c - a);
    const std::uint32_t first = std::uint32_t(m.c().probes.size());
    const std::string label = "sliver 2^-" + std::to_string(k);
    m.probe(a, n, label + " vertex a");
    m.probe(b, n, label + " vertex b");
    m.probe(c, n, label + " vertex c");
    m.c().triangles.insert(m.c().triangles.end(), {first, first + 1, first + 2});
    ++t;
  }
  // Zero area: three equal vertices (the triangle's normal is the vertices' own, unit).
  const std::uint32_t first = std::uint32_t(m.c().probes.size());
  for (int i = 0; i < 3; ++i)
    m.probe(glm::vec3(1.0f, 1.0f, -3.0f), f3(unit(D3(0.1, 0.2, 1.0))), "zero-area triangle");
  m.c().triangles.insert(m.c().triangles.end(), {first, first + 1, first + 2});
  return m.c();
}

Case eyePlane(std::uint64_t seed) {
  Maker m(seed, "eye-plane-vertices", Family::Extreme,
          "vertices on and near the eye plane z = 0, local viewer, positional light",
          "nothing special at z = 0 for lighting (§2.14.1); VE = -V/|V|");
  scene::Light& light = m.positional(D3(0.5, 1.0, -1.0));
  light.diffuse = kWhite;
  light.specular = kWhite;
  m.model().localViewer = true;
  m.material().diffuse = kDiffuse;
  m.material().specular = kSpecular;
  m.material().shininess = 10.0f;
  const double zs[] = {0.0,
                       -0.0,
                       std::ldexp(1.0, -20),
                       -std::ldexp(1.0, -20),
                       std::ldexp(1.0, -60),
                       -std::ldexp(1.0, -60),
                       1e-3,
                       -1e-3};
  const D3 p(0.5, 1.0, -1.0);
  int i = 0;
  for (double z : zs) {
    const D3 v(1.0 - 0.1 * i, 0.5, z);
    // Facing between the light and the eye, so that diffuse and specular both show.
    m.probe(v, tilt(unit(unit(p - v) + unit(-v)), D3(1, 0, 0), 0.1 * i),
            "z = " + std::to_string(z));
    ++i;
  }
  const D3 v(std::ldexp(1.0, -20), 0, 0);
  m.probe(v, unit(unit(p - v) + unit(-v)), "V = (2^-20, 0, 0)");
  return m.c();
}

Case undefinedCase(std::uint64_t seed, int variant) {
  const char* names[] = {"vertex-at-eye",
                         "eye-vertex-underflow",
                         "light-at-vertex",
                         "attenuation-zero",
                         "half-vector-exactly-opposite",
                         "nan-normal",
                         "inf-light-position",
                         "nan-shininess",
                         "nan-spot-cutoff",
                         "spot-direction-zero",
                         "light-direction-zero"};
  const char* whats[] = {"local viewer, V = (0, 0, 0): VE = -normalize(0)",
                         "local viewer, |V| = 2^-64 … 2^-75: |V|² underflows float",
                         "a positional light exactly at the vertex: VP = normalize(0)",
                         "attenuation (0, 0, 0): att = 1/0",
                         "directional light (0, 0, -1), infinite viewer: h = normalize(0)",
                         "a NaN normal component",
                         "a light position with an infinite coordinate",
                         "shininess NaN (no range check can reject it)",
                         "spot cutoff NaN (no range check can reject it)",
                         "a spot direction of (0, 0, 0), cutoff 45",
                         "a directional light towards (0, 0, 0): position (0, 0, 0, 0)"};
  const char* whys[] = {"VE = -V/|V| with V = 0 (§2.14.1)",
                        "",
                        "VP = (P - V)/|P - V| with P = V (§2.14.1)",
                        "1/(k0 + k1 d + k2 d²) with k = 0 (eq. 2.4)",
                        "h = normalize(VP + (0, 0, 1)) with VP = (0, 0, -1) (§2.14.1)",
                        "NaN input: unspecified, must not terminate GL (§2.1.1)",
                        "infinite input: unspecified, must not terminate GL (§2.1.1)",
                        "NaN input: unspecified, must not terminate GL (§2.1.1)",
                        "NaN input: unspecified, must not terminate GL (§2.1.1)",
                        "ŝ = normalize(0) (§2.14.1): no direction, no cone",
                        "VP = normalize(0) for w = 0 (§2.14.1): no direction"};
  Maker m(seed, names[variant], Family::Extreme, whats[variant],
          variant == 1 ? "VE is well defined, but the specification sets no smallest magnitude "
                         "(§2.1.1): a GL that flushes |V|² < 2^-126 to 0 may return anything"
                       : "no value: GL must not crash or stop");
  if (whys[variant][0] != '\0') m.undefined(whys[variant]);
  m.material().ambient = grey(0.2f);
  m.material().diffuse = kDiffuse;
  m.material().specular = kSpecular;
  m.material().shininess = 10.0f;
  m.model().ambient = grey(0.2f);
  const D3 v(0.5, 0.25, -2.0);
  const D3 n = unit(D3(0.2, 0.3, 0.9));
  scene::Light* light = nullptr;
  switch (variant) {
    case 0:
    case 1:
      m.model().localViewer = true;
      light = &m.directional(unit(D3(0.2, 0.3, 0.9)));
      break;
    case 2:
      light = &m.positional(v);
      break;
    case 3:
      light = &m.positional(D3(1, 1, 0));
      light->attenuation = glm::vec3(0.0f);
      break;
    case 4:
      light = &m.directional(D3(0, 0, -1));
      break;
    case 5:
      light = &m.directional(unit(D3(0.2, 0.3, 0.9)));
      break;
    case 6:
      light = &m.light(glm::vec4(kInf, 0.0f, 0.0f, 1.0f));
      break;
    case 7:
      light = &m.directional(unit(D3(0.2, 0.3, 0.9)));
      m.material().shininess = kNaN;
      break;
    case 10:
      light = &m.light(glm::vec4(0.0f));
      break;
    default:
      light = &m.positional(D3(1, 1, 0));
      light->spotDirection = variant == 8 ? f3(unit(D3(-0.3, -0.3, -1))) : glm::vec3(0.0f);
      light->spotCutoff = variant == 8 ? kNaN : 45.0f;
      light->spotExponent = 2.0f;
      break;
  }
  light->diffuse = kWhite;
  light->specular = kWhite;
  switch (variant) {
    case 0:
      m.probe(glm::vec3(0.0f), f3(n), "V = (0, 0, 0)");
      m.probe(glm::vec3(-0.0f, 0.0f, -0.0f), f3(-n), "V = (-0, 0, -0)");
      break;
    case 1:
      for (int k : {64, 66, 70, 75})
        m.probe(std::ldexp(1.0, -k) * D3(0.6, 0.0, -0.8), n, "|V| = 2^-" + std::to_string(k));
      break;
    case 2:
      m.probe(v, n, "V = P");
      break;
    case 4:
      m.probe(v, unit(D3(0.6, 0.0, -0.8)), "n·L = 0.8");
      m.probe(v, unit(D3(0.0, 0.6, -0.8)), "n·L = 0.8, other normal");
      break;
    case 5:
      m.probe(glm::vec3(v), glm::vec3(kNaN, 0.0f, 1.0f), "n = (NaN, 0, 1)");
      break;
    default:
      m.probe(v, n, "a vertex");
      m.probe(v + D3(1, 0, 0), -n, "another vertex");
      break;
  }
  return m.c();
}

// Values GL must refuse (Table 2.10 ranges, §2.14.1): GL_INVALID_VALUE and the state unchanged.
Case refused(std::uint64_t seed, int variant) {
  struct Row {
    const char* name;
    const char* what;
    const char* call;
  };
  const Row rows[] = {
      {"refused-shininess-above-128", "shininess 128.00002 (the float after 128)",
       "glMaterialf(GL_FRONT_AND_BACK, GL_SHININESS"},
      {"refused-shininess-negative", "shininess -2^-149 (the negative float nearest 0)",
       "glMaterialf(GL_FRONT_AND_BACK, GL_SHININESS"},
      {"refused-spot-exponent-above-128", "spot exponent 128.00002",
       "glLightf(GL_LIGHT0, GL_SPOT_EXPONENT"},
      {"refused-spot-exponent-negative", "spot exponent -1",
       "glLightf(GL_LIGHT0, GL_SPOT_EXPONENT"},
      {"refused-spot-cutoff-above-90", "spot cutoff 90.00001 (the float after 90)",
       "glLightf(GL_LIGHT0, GL_SPOT_CUTOFF"},
      {"refused-spot-cutoff-below-180", "spot cutoff 179.99998 (the float before 180)",
       "glLightf(GL_LIGHT0, GL_SPOT_CUTOFF"},
      {"refused-spot-cutoff-above-180", "spot cutoff 180.00002 (the float after 180)",
       "glLightf(GL_LIGHT0, GL_SPOT_CUTOFF"},
      {"refused-spot-cutoff-negative", "spot cutoff -2^-149", "glLightf(GL_LIGHT0, GL_SPOT_CUTOFF"},
      {"refused-attenuation-negative", "linear attenuation -2^-149",
       "glLightf(GL_LIGHT0, GL_LINEAR_ATTENUATION"},
  };
  const Row& row = rows[variant];
  Maker m(seed, row.name, Family::Extreme, std::string("GL must refuse ") + row.what,
          "GL_INVALID_VALUE, and the call leaves the state as it was (§2.5, Table 2.10 ranges)");
  scene::Light& light = m.positional(D3(1, 2, 1));
  light.diffuse = kWhite;
  light.specular = kWhite;
  light.spotDirection = f3(unit(D3(-0.2, -0.4, -1)));
  light.spotCutoff = 45.0f;
  light.spotExponent = 10.0f;
  light.attenuation = glm::vec3(1.0f, 0.25f, 0.0f);
  m.material().diffuse = kDiffuse;
  m.material().specular = kSpecular;
  m.material().shininess = 20.0f;
  m.probe(D3(0.2, 0.1, -3.0), unit(D3(0.3, 0.5, 1.0)), "a vertex");
  m.probe(D3(-0.1, 0.3, -2.5), unit(D3(0.1, 0.2, 1.0)), "another vertex");
  // Just outside GL's ranges (scene/ranges.h, the one table the loader and the editor use).
  const float afterShininess = std::nextafter(scene::kGlMaxShininess, 200.0f);
  const float afterSpotExponent = std::nextafter(scene::kGlMaxSpotExponent, 200.0f);
  const float tinyNegative = -std::numeric_limits<float>::denorm_min();
  m.refuse(row.call, [&](scene::Scene& s) {
    scene::Light& l = s.lights[0];
    scene::Material& mat = s.objects[0].front;
    switch (variant) {
      case 0:
        mat.shininess = afterShininess;
        break;
      case 1:
        mat.shininess = tinyNegative;
        break;
      case 2:
        l.spotExponent = afterSpotExponent;
        break;
      case 3:
        l.spotExponent = -1.0f;
        break;
      case 4:
        l.spotCutoff = std::nextafter(scene::kGlMaxSpotCutoff, 100.0f);
        break;
      case 5:
        l.spotCutoff = std::nextafter(scene::kGlNoSpotCutoff, 0.0f);
        break;
      case 6:
        l.spotCutoff = std::nextafter(scene::kGlNoSpotCutoff, 200.0f);
        break;
      case 7:
        l.spotCutoff = tinyNegative;
        break;
      default:
        l.attenuation.y = tinyNegative;
        break;
    }
  });
  m.c().feedbackLevel = false;
  return m.c();
}

Case acceptedLimits(std::uint64_t seed, bool negativeZero) {
  Maker m(seed, negativeZero ? "accepted-negative-zero" : "accepted-range-limits", Family::Extreme,
          negativeZero ? "shininess, spot exponent and cutoff -0.0: in range, must be accepted"
                       : "shininess 128, spot exponent 128, cutoff 90, attenuation (0, 0, 1): "
                         "the range limits, must be accepted",
          negativeZero ? "-0 = 0 is in every range: cutoff 0 (the axis only), 0⁰ = 1 (§2.1.1)"
                       : "the ranges are closed: [0, 128], [0, 90] ∪ {180}, [0, ∞) (Table 2.10)");
  scene::Light& light = m.positional(D3(0, 0, 0));
  light.diffuse = kWhite;
  light.specular = kWhite;
  light.spotDirection = glm::vec3(0.0f, 0.0f, -1.0f);
  const float nz = -0.0f;
  light.spotCutoff = negativeZero ? nz : scene::kGlMaxSpotCutoff;
  light.spotExponent = negativeZero ? nz : scene::kGlMaxSpotExponent;
  light.attenuation = negativeZero ? glm::vec3(1.0f, nz, nz) : glm::vec3(0.0f, 0.0f, 1.0f);
  m.material().diffuse = kDiffuse;
  m.material().specular = kSpecular;
  m.material().shininess = negativeZero ? nz : scene::kGlMaxShininess;
  m.probe(D3(0, 0, -3), D3(0, 0, 1), "on the axis, n = (0, 0, 1)");
  m.probe(D3(0, 0, -2), unit(D3(0.1, 0, 1)), "on the axis, tilted normal");
  m.probe(D3(1, 0, -2), unit(D3(-1, 0, 2)), "off the axis");
  m.probe(D3(2, 1, -1), unit(D3(-2, -1, 1)), "off the axis, far");
  return m.c();
}

Case rescaleNormal(std::uint64_t seed) {
  Maker m(seed, "rescale-normal-identity", Family::Extreme,
          "GL_RESCALE_NORMAL under the identity modelview, normals of length 0.5 and 2",
          "the rescale factor of the identity is 1: normals are used as given (§2.11.3)");
  const D3 l = unit(D3(0.3, 0.2, 0.93));
  scene::Light& light = m.directional(l);
  light.diffuse = grey(0.4f);
  light.specular = kWhite;
  m.c().scene.render.normalize = scene::NormalMode::Rescale;
  m.material().diffuse = kDiffuse;
  m.material().specular = kSpecular;
  m.material().shininess = 3.0f;
  const D3 h = unit(l + D3(0, 0, 1));
  for (int j = 0; j < 6; ++j) {
    const double len = j % 2 == 0 ? 0.5 : 2.0;
    m.probe(D3(0, 0, -3), len * tilt(h, D3(1, 0, 0), 0.2 * j),
            "|n| = " + std::to_string(len) + ", normal " + std::to_string(j));
  }
  return m.c();
}

// The Driver issues attenuation only for positional lights; after a positional past (the
// prelude) GL still holds k = (2, 1, 1) for a light that is now directional. Mesa's key marks
// such a light attenuated (it compares k with (1, 0, 0) whatever w is).
Case directionalKeepsAttenuation(std::uint64_t seed) {
  Maker m(seed, "directional-light-keeps-attenuation", Family::Extreme,
          "a directional light whose GL state still holds attenuation (2, 1, 1), shininess 0",
          "att_i = 1 for a directional light whatever k (eq. 2.4); (n⊙h)^0 = 1 (§2.1.1)");
  const D3 l = unit(D3(0.3, 0.2, 0.93));
  scene::Light& light = m.directional(l);
  light.diffuse = grey(0.6f);
  light.specular = kWhite;
  light.attenuation = glm::vec3(2.0f, 1.0f, 1.0f);  // not issued while w = 0: the prelude sets it
  m.material().diffuse = kDiffuse;
  m.material().specular = kSpecular;
  m.material().shininess = 0.0f;
  scene::Scene prelude = m.c().scene;
  prelude.lights[0].position = glm::vec4(1.0f, 1.0f, 1.0f, 1.0f);
  m.c().prelude = prelude;
  for (int j = 0; j < 8; ++j)
    m.probe(D3(0, 0, -3), withDot(l, D3(0, 1, 0), 0.9 - 0.2 * j),
            "n·L = " + std::to_string(0.9 - 0.2 * j));
  return m.c();
}

Case spotDirectionTiny(std::uint64_t seed) {
  Maker m(seed, "spot-direction-tiny", Family::Extreme,
          "spot directions of length 2^-70 and 2^40: GL normalizes them (|s|² = 2^-140, 2^80)",
          "ŝ = s/|s| for any s ≠ 0 (§2.14.1); |s|² of 2^-140 is below the required range");
  const D3 dirs[2] = {unit(D3(0.1, -0.2, -1.0)), unit(D3(-0.2, 0.1, -1.0))};
  const double scales[2] = {std::ldexp(1.0, -70), std::ldexp(1.0, 40)};
  const glm::vec4 colours[2] = {{0.7f, 0.1f, 0.0f, 1}, {0.0f, 0.1f, 0.7f, 1}};
  for (int i = 0; i < 2; ++i) {
    scene::Light& light = m.positional(D3(0, 0, 0));
    light.diffuse = colours[i];
    light.spotDirection = f3(scales[i] * dirs[i]);
    light.spotCutoff = 40.0f;
    light.spotExponent = 4.0f;
  }
  m.material().diffuse = kWhite;
  for (int j = 0; j < 8; ++j) {
    const D3 v = 3.0 * tilt(D3(0, 0, -1), D3(std::cos(j), std::sin(j), 0), 0.05 * j);
    m.probe(v, unit(-v), "vertex " + std::to_string(j));
  }
  return m.c();
}

Case noLights(std::uint64_t seed) {
  Maker m(seed, "no-lights", Family::Extreme,
          "lighting on, no light enabled: emission + a_cm·a_cs only, sums and alpha above 1",
          "c = e_cm + a_cm·a_cs, clamped; alpha = d_cm's, clamped (§2.14.1, §2.14.6)");
  m.model().ambient = glm::vec4(0.5f, 1.0f, 4.0f, 1.0f);
  m.material().ambient = glm::vec4(0.4f, 0.7f, 0.1f, 1.0f);
  m.material().emission = glm::vec4(0.1f, 0.5f, -0.5f, 1.0f);
  m.material().diffuse = glm::vec4(0.0f, 0.0f, 0.0f, 1.5f);
  for (int j = 0; j < 3; ++j)
    m.probe(D3(0.3 * j, 0, -3), D3(0, 0, 1), "vertex " + std::to_string(j));
  return m.c();
}

Case alphaOutsideUnit(std::uint64_t seed) {
  Maker m(seed, "alpha-outside-unit", Family::Extreme,
          "material diffuse alpha 1024: the lit alpha is clamped to 1",
          "alpha = the alpha of d_cm (§2.14.1), clamped to [0, 1] (§2.14.6)");
  scene::Light& light = m.directional(unit(D3(0.3, 0.2, 0.93)));
  light.diffuse = kWhite;
  m.material().diffuse = glm::vec4(0.8f, 0.6f, 0.4f, 1024.0f);
  for (int j = 0; j < 4; ++j)
    m.probe(D3(0, 0, -3), tilt(D3(0, 0, 1), D3(1, 0, 0), 0.2 * j), "normal " + std::to_string(j));
  return m.c();
}

scene::LightingKey caseKey(const Case& c) { return c.scene.key(0); }

}  // namespace

std::vector<Case> stabilityCases(std::uint64_t seed) {
  std::vector<Case> cases;
  // stiff
  cases.push_back(specularPeakDirectional(seed));
  cases.push_back(specularPeakPositional(seed, false));
  cases.push_back(specularPeakPositional(seed, true));
  cases.push_back(spotPeak(seed, false));
  cases.push_back(spotPeak(seed, true));
  cases.push_back(nlZero(seed, "nl-zero-from-above-axis", 1.0, false, false, 10.0f));
  cases.push_back(nlZero(seed, "nl-zero-from-below-axis", -1.0, false, false, 10.0f));
  cases.push_back(nlZero(seed, "nl-zero-from-above", 1.0, true, false, 10.0f));
  cases.push_back(nlZero(seed, "nl-zero-from-below", -1.0, true, false, 10.0f));
  cases.push_back(nlZero(seed, "nl-zero-positional-above", 1.0, true, true, 10.0f));
  cases.push_back(nlZero(seed, "nl-zero-positional-below", -1.0, true, true, 10.0f));
  cases.push_back(nlZero(seed, "nl-zero-shininess-0-above", 1.0, true, false, 0.0f));
  cases.push_back(nlZero(seed, "nl-zero-shininess-0-below", -1.0, true, false, 0.0f));
  cases.push_back(spotEdge(seed, "spot-cone-edge-45-exponent-0", 45.0f, 0.0f, false));
  cases.push_back(spotEdge(seed, "spot-cone-edge-30-exponent-8", 30.0f, 8.0f, true));
  cases.push_back(spotEdge(seed, "spot-cone-edge-90-exponent-0", 90.0f, 0.0f, false));
  cases.push_back(clampEdge(seed, true));
  cases.push_back(clampEdge(seed, false));
  cases.push_back(halfOpposite(seed, 0));
  cases.push_back(halfOpposite(seed, 1));
  cases.push_back(halfOpposite(seed, 2));
  cases.push_back(lightTouching(seed, false));
  cases.push_back(lightTouching(seed, true));
  cases.push_back(farLocalViewer(seed));
  cases.push_back(farNearLight(seed));
  cases.push_back(farTranslated(seed));
  cases.push_back(attenuationCoefficients(seed, true));
  cases.push_back(attenuationCoefficients(seed, false));
  cases.push_back(colourCancellation(seed));
  cases.push_back(twoSidedShininess(seed));
  cases.push_back(directionalSpot(seed));
  cases.push_back(localViewerNearEye(seed));
  cases.push_back(separateSpecular(seed));
  cases.push_back(tinyShininess(seed));
  // extreme
  cases.push_back(positions2p32(seed));
  for (int v = 0; v < 3; ++v) cases.push_back(normals2p32(seed, v));
  cases.push_back(tinyNormals(seed, false));
  cases.push_back(tinyNormals(seed, true));
  cases.push_back(denormalNormals(seed));
  for (int v = 0; v < 3; ++v) cases.push_back(colours2p10(seed, v));
  for (int v = 0; v < 4; ++v) cases.push_back(lightW(seed, v));
  cases.push_back(zeroNormal(seed, false));
  cases.push_back(zeroNormal(seed, true));
  for (int v = 0; v < 6; ++v) cases.push_back(shininessZero(seed, v));
  cases.push_back(directionalKeepsAttenuation(seed));
  cases.push_back(spotDirectionTiny(seed));
  cases.push_back(noLights(seed));
  cases.push_back(alphaOutsideUnit(seed));
  cases.push_back(spotExponentZero(seed));
  cases.push_back(spotCutoff(seed, 0));
  cases.push_back(spotCutoff(seed, 90));
  cases.push_back(spotCutoff180(seed));
  cases.push_back(eightLights(seed, false));
  cases.push_back(eightLights(seed, true));
  cases.push_back(degenerateTriangles(seed));
  cases.push_back(eyePlane(seed));
  for (int v = 0; v < 11; ++v) cases.push_back(undefinedCase(seed, v));
  for (int v = 0; v < 9; ++v) cases.push_back(refused(seed, v));
  cases.push_back(acceptedLimits(seed, false));
  cases.push_back(acceptedLimits(seed, true));
  cases.push_back(rescaleNormal(seed));

  std::set<std::string> names;
  for (const Case& c : cases)
    if (!names.insert(c.name).second) throw std::logic_error("duplicate case " + c.name);
  return cases;
}

std::vector<std::string> keyFeatures(const scene::LightingKey& key) {
  std::vector<std::string> f;
  bool positional = false, spot = false, attenuated = false;
  for (const scene::LightKey& k : key.lights) {
    if (!k.enabled) continue;
    positional = positional || k.positional;
    spot = spot || k.spot;
    attenuated = attenuated || k.attenuated;
  }
  if (positional) f.push_back("positional");
  if (spot) f.push_back("spot");
  if (attenuated) f.push_back("attenuated");
  if (key.localViewer) f.push_back("local-viewer");
  if (key.twoSide) f.push_back("two-side");
  if (key.separateSpecular) f.push_back("separate-specular");
  if (key.normalize) f.push_back("normalize");
  if (key.rescale) f.push_back("rescale");
  if (key.specular) f.push_back("specular");
  return f;
}

std::vector<std::string> stabilityCasesFor(const scene::LightingKey& key) {
  const std::vector<std::string> have = keyFeatures(key);
  std::vector<std::string> names;
  for (const Case& c : stabilityCases()) {
    bool concerns = true;
    for (const std::string& need : keyFeatures(caseKey(c)))
      concerns = concerns && std::find(have.begin(), have.end(), need) != have.end();
    if (concerns) names.push_back(c.name);
  }
  return names;
}

}  // namespace lightlab::verify::stability
