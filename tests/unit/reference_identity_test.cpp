// The reference's images do not change by accident: every gallery scene (app/scenes/*.toml),
// rendered by the reference in float, double and
// long double, at the scene's own size, is hashed (FNV-1a, 64 bits) over the float image, the
// colour in T before rounding (the value bytes of each element: long double's 6 padding bytes
// are left out) and the RGBA8 bytes of an rgba8 render, and compared with the hashes checked
// in beside this file (reference_identity.txt).
//
// A refactoring of the reference (the one lighting equation, the set-up, the kernels) must leave
// every hash as it is: the evaluation order is Mesa's and float results depend on every
// rounding, so "the same operations in the same order" is checkable bit for bit. The fast and
// scalar paths give the same bits (reference_fast_test), so the fast path (the default) stands
// for both here.
//
// A change that is meant to change pixels (a bug fixed in the reference) regenerates the file:
//   LIGHTLAB_IDENTITY_UPDATE=1 build/tests/unit/reference_identity_test
// and says in its commit message which scenes changed and why.
#include "reference/models.h"
#include "reference/renderer.h"
#include "scene/load.h"
#include "scene/prepared.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cinttypes>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace lightlab::reference {
namespace {

namespace fs = std::filesystem;

constexpr const char* kHashFile = LIGHTLAB_SOURCE_DIR "/tests/unit/reference_identity.txt";

struct Fnv {
  std::uint64_t h = 1469598103934665603ull;
  void bytes(const void* p, std::size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) {
      h ^= b[i];
      h *= 1099511628211ull;
    }
  }
};

template <class T>
constexpr std::size_t kValueBytes = sizeof(T) > 10 ? 10 : sizeof(T);

template <class T>
const char* precisionName() {
  if constexpr (std::is_same_v<T, float>) return "float";
  if constexpr (std::is_same_v<T, double>) return "double";
  return "long-double";
}

std::vector<fs::path> scenePaths() {
  std::vector<fs::path> paths;
  for (const auto& e : fs::directory_iterator(std::string(LIGHTLAB_SOURCE_DIR) + "/app/scenes"))
    if (e.is_regular_file() && e.path().extension() == ".toml") paths.push_back(e.path());
  std::sort(paths.begin(), paths.end());
  return paths;
}

std::string sceneId(const fs::path& p) { return p.stem().string(); }

// One hash per (scene, precision): the float render's image and colour in T, then the rgba8
// render's bytes.
template <class T>
std::string hashOf(const scene::Scene& s, std::string* error) {
  const scene::PreparedScene prepared = scene::prepare(s);
  Fnv f;
  RenderOptions options;
  const RenderOutput<T> out = renderScene<T>(s, prepared, options);
  if (!out.error.empty()) {
    *error = out.error;
    return {};
  }
  f.bytes(&out.width, sizeof out.width);
  f.bytes(&out.height, sizeof out.height);
  f.bytes(out.color.pixels.data(), out.color.pixels.size() * sizeof(float));
  for (const auto& c : out.colorT)
    for (int i = 0; i < 4; ++i) f.bytes(&c[i], kValueBytes<T>);
  options.rgba8 = true;
  options.buffers = RenderBuffers::imageAndCoverage();
  const RenderOutput<T> out8 = renderScene<T>(s, prepared, options);
  if (!out8.error.empty()) {
    *error = out8.error;
    return {};
  }
  f.bytes(out8.color8.pixels.data(), out8.color8.pixels.size());
  char text[17];
  std::snprintf(text, sizeof text, "%016" PRIx64, f.h);
  return text;
}

std::map<std::string, std::string> readHashes() {
  std::map<std::string, std::string> m;
  std::ifstream in(kHashFile);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream words(line);
    std::string key, precision, hash;
    words >> key >> precision >> hash;
    m[key + " " + precision] = hash;
  }
  return m;
}

TEST(ReferenceIdentity, EveryGallerySceneHashesAsCheckedIn) {
  const std::vector<fs::path> paths = scenePaths();
  ASSERT_GE(paths.size(), 28u) << "the gallery alone has 28 scenes";
  std::map<std::string, std::string> computed;
  for (const fs::path& p : paths) {
    const scene::LoadResult r = scene::loadScene(p.string());
    ASSERT_TRUE(r.scene) << p << " does not load";
    const scene::Scene& s = *r.scene;
    std::string error;
    const std::string id = sceneId(p);
    computed[id + " float"] = hashOf<float>(s, &error);
    computed[id + " double"] = hashOf<double>(s, &error);
    computed[id + " long-double"] = hashOf<long double>(s, &error);
    ASSERT_TRUE(error.empty()) << p << ": " << error;
  }

  if (std::getenv("LIGHTLAB_IDENTITY_UPDATE")) {
    std::ofstream out(kHashFile);
    out << "# scene precision FNV-1a-64 (tests/unit/reference_identity_test.cpp)\n";
    for (const auto& [key, hash] : computed) out << key << " " << hash << "\n";
    GTEST_SKIP() << "wrote " << computed.size() << " hashes to " << kHashFile;
  }

  const std::map<std::string, std::string> expected = readHashes();
  ASSERT_FALSE(expected.empty()) << "no hashes in " << kHashFile;
  std::size_t same = 0;
  for (const auto& [key, hash] : computed) {
    const auto it = expected.find(key);
    if (it == expected.end()) {
      ADD_FAILURE() << key << ": no hash checked in (a new scene: regenerate, see the header)";
      continue;
    }
    EXPECT_EQ(hash, it->second) << key << ": the reference's image changed";
    same += hash == it->second;
  }
  for (const auto& [key, hash] : expected)
    EXPECT_TRUE(computed.count(key)) << key << ": checked in, but the scene is gone";
  EXPECT_EQ(same, computed.size());
}

// The check can fail: one ulp more of one material's diffuse red, or a spot exponent one ulp
// larger (of the spots whose exponent is not 0), changes the hash of the scene that uses it.
TEST(ReferenceIdentity, OneUlpInOneParameterChangesTheHash) {
  const scene::LoadResult r =
      scene::loadScene(std::string(LIGHTLAB_SOURCE_DIR) + "/app/scenes/spot.toml");
  ASSERT_TRUE(r.scene);
  std::string error;
  const std::string before = hashOf<float>(*r.scene, &error);
  ASSERT_TRUE(error.empty()) << error;

  scene::Scene diffuse = *r.scene;
  float& red = diffuse.objects.at(0).front.diffuse.x;
  red = std::nextafter(red, 2.0f);
  EXPECT_NE(hashOf<float>(diffuse, &error), before);

  scene::Scene exponent = *r.scene;
  bool changed = false;
  for (scene::Light& l : exponent.lights)
    if (l.spotCutoff != 180.0f && l.spotExponent > 0.0f) {
      l.spotExponent = std::nextafter(l.spotExponent, 200.0f);
      changed = true;
    }
  ASSERT_TRUE(changed) << "spot.toml has a spot light";
  EXPECT_NE(hashOf<float>(exponent, &error), before);
  EXPECT_TRUE(error.empty()) << error;
}

}  // namespace
}  // namespace lightlab::reference
