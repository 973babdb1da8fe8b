// What the process does about signals and memory, whatever the command: the part of a run that
// belongs to the process, not to the libraries (lib/ neither catches signals nor exits).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace lightlab::app {

// Installed first thing in main. SIGINT, SIGTERM and SIGHUP (Ctrl-C, a cancelled or timed-out
// CI job, a closed terminal) remove the temporaries this process was writing — the
// ".NAME.tmpPID.EXT" files of image/atomic_file.h, found in the current directory, beside
// every path on the command line, and up to two levels below every directory on it — then end
// the process by the same signal at its default action (the exit status a shell reports,
// 128 + N). The previous file under the target name is never touched. SIGXFSZ is ignored: a
// write over `ulimit -f` then fails with EFBIG and is reported with the file's name.
void installSignalCleanup(int argc, char** argv);

// The child process this one is waiting for (`report`'s stages), 0 for none. A terminating
// signal caught by the handler above is passed on to it first, so that a SIGTERM sent to this
// process alone (a CI runner, `timeout`) does not leave the child running on its own.
void setChildProcess(int pid);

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

}  // namespace lightlab::app
