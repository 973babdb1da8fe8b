// Truth, bounds and the reference's float and double results for one case.
#include "verify/stability/evaluate.h"

#include "reference/bound.h"
#include "reference/lighting.h"
#include "reference/lighting_setup.h"
#include "reference/quad.h"
#include "scene/prepared.h"

#include <cmath>
#include <stdexcept>

namespace lightlab::verify::stability {
namespace {

using reference::DoubleArithmetic;
using reference::FloatArithmetic;
using reference::GlSpecification;
using reference::Lighting;
using reference::LightingSetup;
using reference::LitColor;
using reference::Quad;
template <class M>
using QB = reference::Bound<Quad, M>;  // the model M judged against the __float128 truth

constexpr long double kFloatUnit = 0x1p-24L;

template <class T>
glm::vec<3, T> widen3(const glm::vec3& v) {
  return glm::vec<3, T>(T(v.x), T(v.y), T(v.z));
}

// rgb = pri (+ sec with separate specular, one more addition), alpha = pri's.
template <class T>
std::array<T, 4> probeQuantity(const LitColor<T>& lit, bool separate) {
  std::array<T, 4> q;
  for (int c = 0; c < 3; ++c) q[c] = separate ? lit.primary[c] + lit.secondary[c] : lit.primary[c];
  q[3] = lit.primary[3];
  return q;
}
template <class T>
std::array<T, 4> feedbackQuantity(const LitColor<T>& lit) {
  return {lit.primary[0], lit.primary[1], lit.primary[2], lit.primary[3]};
}

// Every model on the same point: the truth, then the three bounds.
struct Models {
  Lighting<Quad> truth;
  Lighting<QB<GlSpecification>> gl;
  Lighting<QB<FloatArithmetic>> single;
  Lighting<QB<DoubleArithmetic>> twice;
};

template <class M>
void fill(std::array<QB<M>, 4> b, RgbaL& bound, bool* unstable, bool* unbounded,
          std::array<bool, 4>* channelUnbounded = nullptr) {
  for (int c = 0; c < 4; ++c) {
    bound[c] = b[c].error;
    if (unstable) *unstable = *unstable || b[c].unstable;
    if (unbounded) *unbounded = *unbounded || b[c].unbounded;
    if (channelUnbounded) (*channelUnbounded)[c] = b[c].unbounded;
  }
}

// One level's expectation at eye position `eye` (in each model's type, computed by `eyeOf`).
template <class EyeOf, class Quantity>
Expectation expect(const Models& m, EyeOf eyeOf, const glm::vec3& normal, bool normalize, bool back,
                   Quantity quantity) {
  Expectation e;
  const auto truth =
      quantity(m.truth.shade(eyeOf.template operator()<Quad>(),
                             reference::glNormal(widen3<Quad>(normal), normalize), back));
  for (int c = 0; c < 4; ++c) {
    e.truth[c] = static_cast<long double>(truth[c]);
    e.defined[c] = reference::isFinite(truth[c]);
  }
  fill(quantity(m.gl.shade(eyeOf.template operator()<QB<GlSpecification>>(),
                           reference::glNormal(widen3<QB<GlSpecification>>(normal), normalize),
                           back)),
       e.glBound, &e.unstable, &e.unbounded, &e.channelUnbounded);
  fill(quantity(m.single.shade(eyeOf.template operator()<QB<FloatArithmetic>>(),
                               reference::glNormal(widen3<QB<FloatArithmetic>>(normal), normalize),
                               back)),
       e.floatBound, nullptr, &e.floatUnbounded);
  fill(quantity(m.twice.shade(eyeOf.template operator()<QB<DoubleArithmetic>>(),
                              reference::glNormal(widen3<QB<DoubleArithmetic>>(normal), normalize),
                              back)),
       e.doubleBound, nullptr, nullptr);
  return e;
}

// The eye position in each model's type: given (the probe level), or M·v computed in that
// type (the feedback level: the vertex program's transform is part of what is judged).
struct GivenEye {
  glm::vec3 eye;
  template <class T>
  glm::vec<4, T> operator()() const {
    return glm::vec<4, T>(T(eye.x), T(eye.y), T(eye.z), T(1));
  }
};
struct ObjectEye {
  glm::mat4 m;
  glm::vec3 v;
  template <class T>
  glm::vec<4, T> operator()() const {
    return reference::eyeFromObjectPosition<T>(m, v);
  }
};

}  // namespace

CaseEvaluation evaluateCase(const Case& c) {
  CaseEvaluation out;
  scene::PreparedScene prepared;
  prepared.width = prepared.height = 1;
  prepared.clipFromEye = glm::mat4(1.0f);
  prepared.eyeFromWorld = glm::mat4(1.0f);
  prepared.objects.push_back({c.eyeFromObject, nullptr});
  try {
    const LightingSetup<float> f = reference::makeSetup<float>(c.scene, prepared, 0);
    const LightingSetup<double> d = reference::widenSetup<double>(f);
    const LightingSetup<Quad> q = reference::widenSetup<Quad>(f);
    const Models m{Lighting<Quad>(q),
                   Lighting<QB<GlSpecification>>(reference::boundSetup<GlSpecification>(q, q)),
                   Lighting<QB<FloatArithmetic>>(reference::boundSetup<FloatArithmetic>(q, f)),
                   Lighting<QB<DoubleArithmetic>>(reference::boundSetup<DoubleArithmetic>(q, d))};
    const Lighting<float> single(f);
    const Lighting<double> twice(d);
    const bool normalize = c.scene.render.normalize == scene::NormalMode::Normalize;
    const bool separate = c.scene.model.colorControl == scene::ColorControl::SeparateSpecular;
    const bool identity = c.eyeFromObject == glm::mat4(1.0f);
    for (const Probe& p : c.probes) {
      ProbeEvaluation pe;
      // The probe level gives GL the eye position the vertex program would compute (the
      // object position itself under the identity: x·1 + y·0 + z·0 + 0 is exact, §2.1.1).
      const glm::vec4 eye4 = reference::eyeFromObjectPosition<float>(c.eyeFromObject, p.position);
      pe.eyePosition = identity ? p.position : glm::vec3(eye4);
      const glm::vec3 eye = pe.eyePosition;
      pe.probe = expect(m, GivenEye{eye}, p.normal, normalize, p.back,
                        [separate](const auto& lit) { return probeQuantity(lit, separate); });
      pe.feedback = expect(m, ObjectEye{c.eyeFromObject, p.position}, p.normal, normalize, false,
                           [](const auto& lit) { return feedbackQuantity(lit); });
      const auto sf = probeQuantity(
          single.shade(glm::vec4(eye, 1.0f), reference::glNormal(p.normal, normalize), p.back),
          separate);
      const auto sd =
          probeQuantity(twice.shade(glm::dvec4(glm::dvec3(eye), 1.0),
                                    reference::glNormal(glm::dvec3(p.normal), normalize), p.back),
                        separate);
      for (int k = 0; k < 4; ++k) {
        pe.referenceFloat[k] = sf[k];
        pe.referenceDouble[k] = sd[k];
        pe.condition = std::max(pe.condition, double(pe.probe.floatBound[k] / kFloatUnit));
      }
      out.probes.push_back(pe);
    }
  } catch (const std::exception& e) {
    out.error = std::string("the reference refused the case: ") + e.what();
  }
  return out;
}

}  // namespace lightlab::verify::stability
