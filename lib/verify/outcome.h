// The outcome a verification result carries (compare::SceneResult::exitCode, GlRender::exitCode):
// the exit status the lightlab command returns for it. lib/ only reports it; app/ exits.
#pragma once

#include <string>

namespace lightlab::verify {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailed = 1;       // comparison failed / deviation found
inline constexpr int kExitBadInput = 2;     // bad usage, scene, option or output path
inline constexpr int kExitEnvironment = 3;  // no GL context, no EGL display, no window display

// The outcome for an image that could not be written: 3 when the OpenImageIO module is
// missing (image::isModuleError), else 2 (the output path).
int imageWriteExit(const std::string& error);

}  // namespace lightlab::verify
