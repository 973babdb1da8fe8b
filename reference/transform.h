// Vertex transformation with the float matrices GL received (glLoadMatrixf), as Mesa 22.3.6's
// fixed-function vertex program on llvmpipe computes it. The clip position is always float
// (coverage depends on it); the eye position and normal feed the lighting and are computed in T.
//
// Established by tests (docs/rasterization.md):
// - clip = MVP·v where MVP = P·MV is the product Mesa forms on the CPU in float
//   (m_matrix.c matmul4: each entry ((a0·b0 + a1·b1) + a2·b2) + a3·b3), and MVP·v is evaluated
//   column by column with separate multiplies and adds: ((x·c0 + y·c1) + z·c2) + w·c3.
// - the eye position is MV·v in the same column order; the normal is transformed by the
//   inverse transpose of MV's upper 3×3 (Mesa's float inverse for T = float), each component a
//   dot product summed ((z·z' + y·y') + x·x').
#pragma once

#include "scene/scene.h"

#include <glm/glm.hpp>
#include <glm/gtc/type_ptr.hpp>

#include <cmath>
#include <type_traits>

namespace lightlab::reference {

// a·b as Mesa's matmul4 forms it in float (left-to-right sums, no fused multiply-add; Debian
// builds Mesa for baseline x86-64, without FMA). For 3D matrices Mesa uses matmul34, which
// skips terms that are exact zeros and ones, so the result is the same.
inline glm::mat4 mesaMultiply(const glm::mat4& a, const glm::mat4& b) {
  glm::mat4 p(0.0f);
  for (int row = 0; row < 4; ++row) {
    for (int col = 0; col < 4; ++col) {
      float s = a[0][row] * b[col][0];
      s = s + a[1][row] * b[col][1];
      s = s + a[2][row] * b[col][2];
      s = s + a[3][row] * b[col][3];
      p[col][row] = s;
    }
  }
  return p;
}

// m·(x, y, z, 1) as the vertex program's MUL/MAD chain over m's columns, in T: separate
// multiplies and adds (llvmpipe lowers ffma), w·c3 = c3 exactly for w = 1.
template <class T>
glm::vec<4, T> transformColumns(const glm::mat4& m, const glm::vec3& v) {
  glm::vec<4, T> r;
  for (int i = 0; i < 4; ++i) {
    T s = T(v.x) * T(m[0][i]);
    s = s + T(v.y) * T(m[1][i]);
    s = s + T(v.z) * T(m[2][i]);
    s = s + T(m[3][i]);
    r[i] = s;
  }
  return r;
}

// The clip position llvmpipe computes (always float).
inline glm::vec4 clipPosition(const glm::mat4& clipFromObject, const glm::vec3& objectPosition) {
  return transformColumns<float>(clipFromObject, objectPosition);
}

template <class T>
glm::vec<4, T> eyePosition(const glm::mat4& eyeFromObject, const glm::vec3& objectPosition) {
  return transformColumns<T>(eyeFromObject, objectPosition);
}

// dot3 summed as NIR's scalar lowering emits it: ((z·z' + y·y') + x·x').
template <class T>
T dot3(const glm::vec<3, T>& a, const glm::vec<3, T>& b) {
  T s = a.z * b.z;
  s = s + a.y * b.y;
  s = s + a.x * b.x;
  return s;
}

namespace detail {

// Mesa's matrix classification (m_matrix.c analyse_from_scratch) and the inverse it picks
// (inv_mat_tab), for the upper 3×3 that normals use. `lengthPreserving`: the flags hold only
// rotation and translation (_math_matrix_is_length_preserving).
struct MesaInverse {
  glm::mat3 inverse{1.0f};
  bool lengthPreserving = true;
};

inline MesaInverse mesaInverse(const glm::mat4& matrix) {
  enum : unsigned {
    kGeneral = 0x1,
    kRotation = 0x2,
    kTranslation = 0x4,
    kUniformScale = 0x8,
    kGeneralScale = 0x10,
    kGeneral3D = 0x20,
    kPerspective = 0x40,
  };
  const float* m = glm::value_ptr(matrix);
  auto at = [m](int r, int c) { return m[c * 4 + r]; };
  auto zero = [](int i) { return 1u << i; };
  auto one = [](int i) { return 1u << (i + 16); };
  unsigned mask = 0;
  for (int i = 0; i < 16; ++i) {
    if (m[i] == 0.0f) mask |= zero(i);
  }
  if (m[0] == 1.0f) mask |= one(0);
  if (m[5] == 1.0f) mask |= one(5);
  if (m[10] == 1.0f) mask |= one(10);
  if (m[15] == 1.0f) mask |= one(15);
  const unsigned noTranslation = zero(12) | zero(13) | zero(14);
  const unsigned identity = one(0) | zero(4) | zero(8) | zero(12) | zero(1) | one(5) | zero(9) |
                            zero(13) | zero(2) | zero(6) | one(10) | zero(14) | zero(3) | zero(7) |
                            zero(11) | one(15);
  const unsigned twoDNoRot = zero(4) | zero(8) | zero(1) | zero(9) | zero(2) | zero(6) | one(10) |
                             zero(14) | zero(3) | zero(7) | zero(11) | one(15);
  const unsigned twoD = zero(8) | zero(9) | zero(2) | zero(6) | one(10) | zero(14) | zero(3) |
                        zero(7) | zero(11) | one(15);
  const unsigned threeDNoRot = zero(4) | zero(8) | zero(1) | zero(9) | zero(2) | zero(6) | zero(3) |
                               zero(7) | zero(11) | one(15);
  const unsigned threeD = zero(3) | zero(7) | zero(11) | one(15);
  auto sq = [](float x) { return x * x; };
  auto dot2 = [](const float* a, const float* b) { return a[0] * b[0] + a[1] * b[1]; };
  auto dot3f = [](const float* a, const float* b) {
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  };
  const float tolerance = sq(1e-6f);

  enum class Kind { General, Identity, NoRot3D, Perspective, TwoD, NoRot2D, ThreeD };
  Kind kind;
  unsigned flags = 0;
  if ((mask & noTranslation) != noTranslation) flags |= kTranslation;
  if (mask == identity) {
    kind = Kind::Identity;
  } else if ((mask & twoDNoRot) == twoDNoRot) {
    kind = Kind::NoRot2D;
    if ((mask & (one(0) | one(5))) != (one(0) | one(5))) flags |= kGeneralScale;
  } else if ((mask & twoD) == twoD) {
    kind = Kind::TwoD;
    const float mm = dot2(m, m), m4m4 = dot2(m + 4, m + 4), mm4 = dot2(m, m + 4);
    if (sq(mm - 1.0f) > tolerance || sq(m4m4 - 1.0f) > tolerance) flags |= kGeneralScale;
    flags |= sq(mm4) > tolerance ? kGeneral3D : kRotation;
  } else if ((mask & threeDNoRot) == threeDNoRot) {
    kind = Kind::NoRot3D;
    if (sq(m[0] - m[5]) < tolerance && sq(m[0] - m[10]) < tolerance) {
      if (sq(m[0] - 1.0f) > tolerance) flags |= kUniformScale;
    } else {
      flags |= kGeneralScale;
    }
  } else if ((mask & threeD) == threeD) {
    kind = Kind::ThreeD;
    const float c1 = dot3f(m, m), c2 = dot3f(m + 4, m + 4), c3 = dot3f(m + 8, m + 8);
    const float d1 = dot3f(m, m + 4);
    if (sq(c1 - c2) < tolerance && sq(c1 - c3) < tolerance) {
      if (sq(c1 - 1.0f) > tolerance) flags |= kUniformScale;
    } else {
      flags |= kGeneralScale;
    }
    if (sq(d1) < tolerance) {
      float cp[3] = {m[1] * m[6] - m[2] * m[5], m[2] * m[4] - m[0] * m[6],
                     m[0] * m[5] - m[1] * m[4]};
      cp[0] = cp[0] - m[8];
      cp[1] = cp[1] - m[9];
      cp[2] = cp[2] - m[10];
      flags |= dot3f(cp, cp) < tolerance ? kRotation : kGeneral3D;
    } else {
      flags |= kGeneral3D;
    }
  } else if ((mask & (zero(4) | zero(12) | zero(1) | zero(13) | zero(2) | zero(6) | zero(3) |
                      zero(7) | zero(15))) == (zero(4) | zero(12) | zero(1) | zero(13) | zero(2) |
                                               zero(6) | zero(3) | zero(7) | zero(15)) &&
             m[11] == -1.0f) {
    kind = Kind::Perspective;
    flags |= kGeneral;
  } else {
    kind = Kind::General;
    flags |= kGeneral;
  }

  MesaInverse result;
  const unsigned geometry = kGeneral | kRotation | kTranslation | kUniformScale | kGeneralScale |
                            kGeneral3D | kPerspective;
  auto only = [&](unsigned allowed) { return (geometry & ~allowed & flags) == 0; };
  result.lengthPreserving = only(kRotation | kTranslation);

  glm::mat3 out(1.0f);  // out[c][r]
  auto set = [&out](int r, int c, float v) { out[c][r] = v; };
  auto general3D = [&]() {  // invert_matrix_3d_general (cofactors over the determinant)
    float pos = 0.0f, neg = 0.0f, t;
    t = at(0, 0) * at(1, 1) * at(2, 2);
    if (t >= 0.0f)
      pos += t;
    else
      neg += t;
    t = at(1, 0) * at(2, 1) * at(0, 2);
    if (t >= 0.0f)
      pos += t;
    else
      neg += t;
    t = at(2, 0) * at(0, 1) * at(1, 2);
    if (t >= 0.0f)
      pos += t;
    else
      neg += t;
    t = -at(2, 0) * at(1, 1) * at(0, 2);
    if (t >= 0.0f)
      pos += t;
    else
      neg += t;
    t = -at(1, 0) * at(0, 1) * at(2, 2);
    if (t >= 0.0f)
      pos += t;
    else
      neg += t;
    t = -at(0, 0) * at(2, 1) * at(1, 2);
    if (t >= 0.0f)
      pos += t;
    else
      neg += t;
    float det = pos + neg;
    if (std::fabs(det) < 1e-25f) return;  // singular: Mesa keeps the identity
    det = 1.0f / det;
    set(0, 0, ((at(1, 1) * at(2, 2) - at(2, 1) * at(1, 2)) * det));
    set(0, 1, (-(at(0, 1) * at(2, 2) - at(2, 1) * at(0, 2)) * det));
    set(0, 2, ((at(0, 1) * at(1, 2) - at(1, 1) * at(0, 2)) * det));
    set(1, 0, (-(at(1, 0) * at(2, 2) - at(2, 0) * at(1, 2)) * det));
    set(1, 1, ((at(0, 0) * at(2, 2) - at(2, 0) * at(0, 2)) * det));
    set(1, 2, (-(at(0, 0) * at(1, 2) - at(1, 0) * at(0, 2)) * det));
    set(2, 0, ((at(1, 0) * at(2, 1) - at(2, 0) * at(1, 1)) * det));
    set(2, 1, (-(at(0, 0) * at(2, 1) - at(2, 0) * at(0, 1)) * det));
    set(2, 2, ((at(0, 0) * at(1, 1) - at(1, 0) * at(0, 1)) * det));
  };
  auto invert3D = [&]() {  // invert_matrix_3d
    if (!only(kRotation | kTranslation | kUniformScale)) {
      general3D();
      return;
    }
    if (flags & kUniformScale) {
      float scale = at(0, 0) * at(0, 0) + at(0, 1) * at(0, 1) + at(0, 2) * at(0, 2);
      if (scale == 0.0f) return;
      scale = 1.0f / scale;
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) set(r, c, scale * at(c, r));
    } else if (flags & kRotation) {
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) set(r, c, at(c, r));
    }
    // else a pure translation: the 3×3 inverse is the identity
  };
  switch (kind) {
    case Kind::Identity:
      break;
    case Kind::NoRot3D:
      if (at(0, 0) == 0.0f || at(1, 1) == 0.0f || at(2, 2) == 0.0f) break;
      set(0, 0, 1.0f / at(0, 0));
      set(1, 1, 1.0f / at(1, 1));
      set(2, 2, 1.0f / at(2, 2));
      break;
    case Kind::NoRot2D:
      if (at(0, 0) == 0.0f || at(1, 1) == 0.0f) break;
      set(0, 0, 1.0f / at(0, 0));
      set(1, 1, 1.0f / at(1, 1));
      break;
    case Kind::TwoD:
    case Kind::ThreeD:
      invert3D();
      break;
    case Kind::General:
    case Kind::Perspective:
      // invert_matrix_general (Gaussian elimination on 4×4); lightlab's modelviews are affine
      // (lookAt · translate · rotate · scale), so this is not reached; the cofactor inverse of
      // the 3×3 stands in for it.
      general3D();
      break;
  }
  result.inverse = out;
  return result;
}

// The exact inverse of the upper 3×3 in T (cofactors over the determinant).
template <class T>
glm::mat<3, 3, T> exactInverse3(const glm::mat4& matrix) {
  glm::mat<3, 3, T> a;
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) a[c][r] = T(matrix[c][r]);
  return glm::inverse(a);
}

}  // namespace detail

// How normals reach the lighting equation in eye space: the inverse transpose of MV's upper
// 3×3, then GL_RESCALE_NORMAL's factor or GL_NORMALIZE (§2.11.3).
template <class T>
struct NormalTransform {
  glm::mat<3, 3, T> inverse{T(1)};  // of the upper 3×3 of MV; normal' = inverseᵀ·normal
  T rescale = T(1);                 // GL_RESCALE_NORMAL's f
  scene::NormalMode mode = scene::NormalMode::None;
};

// T = float: Mesa's own float inverse (its classification included: a matrix it deems a
// rotation is inverted by transposition) and its rescale factor (1 for a length-preserving
// modelview, else 1/sqrt of the squared third row of the inverse). Wider T: the exact inverse
// of the float matrix and the specification's factor, evaluated in T.
template <class T>
NormalTransform<T> makeNormalTransform(const glm::mat4& eyeFromObject, scene::NormalMode mode) {
  NormalTransform<T> n;
  n.mode = mode;
  if constexpr (std::is_same_v<T, float>) {
    const detail::MesaInverse mesa = detail::mesaInverse(eyeFromObject);
    n.inverse = mesa.inverse;
    if (!mesa.lengthPreserving) {
      // update_modelview_scale: m[2]² + m[6]² + m[10]² of the column-major inverse.
      const glm::mat3& m = mesa.inverse;
      float f = m[0][2] * m[0][2] + m[1][2] * m[1][2] + m[2][2] * m[2][2];
      if (f < 1e-12f) f = 1.0f;
      n.rescale = 1.0f / std::sqrt(f);
    }
  } else {
    n.inverse = detail::exactInverse3<T>(eyeFromObject);
    const auto& m = n.inverse;
    n.rescale = T(1) / std::sqrt(m[0][2] * m[0][2] + m[1][2] * m[1][2] + m[2][2] * m[2][2]);
  }
  return n;
}

// normalize as the vertex program does: v · (1 / sqrt(v·v)).
template <class T>
glm::vec<3, T> normalizeVector(const glm::vec<3, T>& v) {
  const T inverseLength = T(1) / std::sqrt(dot3(v, v));
  return v * inverseLength;
}

// The eye-space normal GL's lighting sees: component i = dot3(normal, column i of the inverse)
// (a row of the inverse transpose), then rescaled or normalized as the scene asks.
template <class T>
glm::vec<3, T> eyeNormal(const NormalTransform<T>& t, const glm::vec3& objectNormal) {
  const glm::vec<3, T> n(T(objectNormal.x), T(objectNormal.y), T(objectNormal.z));
  glm::vec<3, T> e(dot3(n, t.inverse[0]), dot3(n, t.inverse[1]), dot3(n, t.inverse[2]));
  if (t.mode == scene::NormalMode::Normalize) {
    e = normalizeVector(e);
  } else if (t.mode == scene::NormalMode::Rescale) {
    e = e * t.rescale;
  }
  return e;
}

}  // namespace lightlab::reference
