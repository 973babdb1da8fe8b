// The scene writer: a scene as a TOML file that the loader reads back to the same values
// (docs/scene-format.md), value by value. The window's "export TOML" and the stability suite's
// reproductions write scenes with it. Floats are written as the shortest decimal that reads
// back as the same float (bit for bit, -0 and the infinities included); grids come out
// expanded, one [[objects]] per cell. Scene::name and Scene::sourcePath are not written: they
// come from the file's name when it is loaded.
#pragma once

#include "scene/scene.h"

#include <string>

namespace lightlab::scene {

// `header`: comment lines put at the top, each prefixed with "# " (a file's provenance, what a
// reproduction shows); empty: none.
std::string writeScene(const Scene& scene, const std::string& header = {});

// A float as the writer writes it: the shortest decimal that reads back as the same float,
// always with a '.' or an exponent (TOML reads a float); "nan", "inf", "-inf" (TOML's).
std::string writeFloat(float v);
// "[x, y, z]", each as writeFloat writes it (comments about a scene use it too).
template <int N>
std::string writeVector(const glm::vec<N, float>& v) {
  std::string s = "[";
  for (int i = 0; i < N; ++i) s += (i ? ", " : "") + writeFloat(v[i]);
  return s + "]";
}

}  // namespace lightlab::scene
