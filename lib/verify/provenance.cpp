#include "verify/provenance.h"

#include <cstdlib>

namespace lightlab::verify {

std::string cpuFeatures() {
  std::string f;
  __builtin_cpu_init();
  if (__builtin_cpu_supports("fma")) f += "fma ";
  if (__builtin_cpu_supports("avx2")) f += "avx2 ";
  if (__builtin_cpu_supports("avx512f")) f += "avx512f ";
  if (!f.empty()) f.pop_back();
  return f.empty() ? "none" : f;
}

const char* commit() { return LIGHTLAB_COMMIT; }
const char* version() { return LIGHTLAB_VERSION; }
std::string versionLine() {
  return std::string("lightlab ") + LIGHTLAB_VERSION + " (commit " + LIGHTLAB_COMMIT + ")";
}

compare::Provenance provenanceOf(const gl::ContextInfo& context) {
  const char* threads = std::getenv("LP_NUM_THREADS");
  compare::Provenance p;
  p.fields = {{"GL_RENDERER", context.renderer},
              {"GL_VERSION", context.version},
              {"GL_VENDOR", context.vendor},
              {"backend", context.backend},
              {"lightlab commit", commit()},
              {"lightlab version", version()},
              {"CPU features", cpuFeatures()},
              {"LP_NUM_THREADS", threads ? threads : "unset (llvmpipe uses every core)"}};
  return p;
}

}  // namespace lightlab::verify
