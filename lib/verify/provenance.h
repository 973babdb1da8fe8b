// Where a result was made: the GL context, lightlab's commit and version, the CPU's features,
// LP_NUM_THREADS. Every report carries them: a result is about one GL on one machine.
#pragma once

#include "compare/report.h"
#include "gl/backend.h"

#include <string>

namespace lightlab::verify {

std::string cpuFeatures();  // "fma avx2" as this CPU has them, "none" without either
const char* commit();       // the commit lightlab was built from (configure time), or "unknown"
const char* version();      // the project's version
std::string versionLine();  // "lightlab 0.1.0 (commit 0123456789ab)"

// GL_RENDERER, GL_VERSION, GL_VENDOR, backend, commit, version, CPU features, LP_NUM_THREADS.
compare::Provenance provenanceOf(const gl::ContextInfo& context);

}  // namespace lightlab::verify
