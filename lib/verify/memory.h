// What an operation over an image needs against what the process may still take: the checks
// that turn an allocation the machine cannot hold into an error message (docs/reliability.md,
// "Memory"), before the allocation is attempted.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace lightlab::verify {

// Bytes an operation over width × height pixels needs, at `bytesPerPixel` plus `fixedBytes`,
// against what the process may still take: the address-space limit (RLIMIT_AS, less what is
// mapped now) and the machine's available memory (MemAvailable + SwapFree). Empty when it
// fits; else "WHAT needs about X GiB of memory (…); LIMIT" for an error message (exit 2).
std::string checkMemory(const std::string& what, int width, int height, double bytesPerPixel,
                        std::uint64_t fixedBytes = 0);

// Bytes per pixel, measured or counted (docs/reliability.md, "Memory"):
// GL: llvmpipe's colour texture + OSMesa's buffer (its copy on glFinish) + depth/stencil, the
// read-back Image, the 8-bit copy, and the writer's conversion.
double glBytesPerPixel(bool floatBuffer);
// The reference: colour in T, depth, per-pixel object/triangle/facing, and the image written.
double referenceBytesPerPixel(std::size_t sizeofT, bool rgba8);

}  // namespace lightlab::verify
