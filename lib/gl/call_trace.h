// The genuine GL calls a scene issued, with their arguments, in order.
#pragma once

#include <cstdint>
#include <string>
#include <variant>
#include <vector>

namespace lightlab::gl {

// One argument: an enum (printed by name), an integer, a float, a float array, or a
// reference to a named data block (vertex, normal and index arrays).
struct EnumArg {
  std::uint32_t value;
  std::string name;
};
struct DataRef {
  std::string name;
};
using Arg = std::variant<EnumArg, std::int64_t, double, std::vector<float>, DataRef>;

struct Call {
  std::string name;  // e.g. "glLightfv"
  std::vector<Arg> args;

  // As the listing shows it, without the semicolon: glLightfv(GL_LIGHT0, GL_POSITION, {1, 1, 1, 0})
  std::string text() const;
};

// A block of data a call points to (positions, normals, indices), kept so that the trace
// can be exported as a standalone program.
struct DataBlock {
  std::string name;
  std::vector<float> floats;         // when the block is float data
  std::vector<std::uint32_t> uints;  // when the block is index data
};

struct CallTrace {
  std::vector<Call> calls;
  std::vector<DataBlock> blocks;
  // The buffer objects the calls name (GLuint variables of the exported program).
  std::vector<std::string> bufferObjects;
  int width = 0, height = 0;
  bool floatBuffer = true;
  std::string renderer;  // GL_RENDERER of the context the calls were recorded on
  // True when the calls start from GL's initial state (the first draw in a context): only then
  // does toCProgram, which starts from a fresh context, reproduce the image.
  bool fromDefaultState = true;
  // False when the arrays were named but not copied (DrawOptions::traceData false): the listing
  // is complete, toCProgram cannot reproduce the image (it says so with an #error).
  bool blocksKept = true;

  std::size_t count(const std::string& callName) const;
  // Human-readable listing, one call a line: glLightfv(GL_LIGHT0, GL_POSITION, {1, 1, 1, 0});
  std::string listing() const;
  // A standalone C program (OSMesa, `cc prog.c -lOSMesa -lm`) that issues the same calls and
  // writes the image as a binary PPM (argv[1], default out.ppm; P6, 8-bit, rows top first; a
  // float buffer is quantized as round-half-even of clamp(x, 0, 1)·255, like image::quantize).
  // With a float buffer, argv[2] (optional) receives the exact floats as a PFM (RGB, rows
  // bottom first as that format specifies). It exits 1 on any GL or OSMesa failure.
  std::string toCProgram(const std::string& title) const;
};

// A C float literal that reads back as exactly `value` (the shortest decimal that round-trips,
// with an 'f' suffix): 1.0f, 0.1f, -2.5e-08f.
std::string cFloatLiteral(float value);

}  // namespace lightlab::gl
