#include "gl/call_trace.h"

#include <charconv>
#include <cmath>
#include <sstream>
#include <type_traits>

namespace lightlab::gl {
namespace {

// Shortest decimal that reads back as `value` (std::to_chars' guarantee).
std::string shortest(float value) {
  char text[64];
  auto [end, ec] = std::to_chars(text, text + sizeof text, value);
  (void)ec;  // 64 characters always hold a float
  return std::string(text, end);
}

std::string shortest(double value) {
  char text[64];
  auto [end, ec] = std::to_chars(text, text + sizeof text, value);
  (void)ec;
  return std::string(text, end);
}

bool isFloat(double value) {
  return std::isnan(value) || static_cast<double>(static_cast<float>(value)) == value;
}

// An argument as the listing shows it (floats without suffix), or as C source (`asC`).
std::string formatArg(const Arg& arg, bool asC) {
  return std::visit(
      [asC](const auto& a) -> std::string {
        using T = std::decay_t<decltype(a)>;
        if constexpr (std::is_same_v<T, EnumArg>) {
          return a.name;
        } else if constexpr (std::is_same_v<T, std::int64_t>) {
          return std::to_string(a);
        } else if constexpr (std::is_same_v<T, double>) {
          // Float parameters are stored as the exact float; a double parameter
          // (glClearDepth) that is not a float keeps its double digits.
          if (!isFloat(a)) return shortest(a);
          return asC ? cFloatLiteral(static_cast<float>(a)) : shortest(static_cast<float>(a));
        } else if constexpr (std::is_same_v<T, std::vector<float>>) {
          std::string text = asC ? "(const GLfloat[]){" : "{";
          for (std::size_t i = 0; i < a.size(); ++i) {
            text += i == 0 ? "" : ", ";
            text += asC ? cFloatLiteral(a[i]) : shortest(a[i]);
          }
          return text + "}";
        } else {
          return a.name;
        }
      },
      arg);
}

std::string formatCall(const Call& call, bool asC) {
  std::string text = call.name + "(";
  for (std::size_t i = 0; i < call.args.size(); ++i) {
    text += i == 0 ? "" : ", ";
    text += formatArg(call.args[i], asC);
  }
  return text + ");";
}

// A comment's text cannot close the comment.
std::string commentSafe(std::string text) {
  for (std::size_t at = text.find("*/"); at != std::string::npos; at = text.find("*/", at))
    text.replace(at, 2, "* /");
  for (char& c : text)
    if (c == '\n' || c == '\r') c = ' ';
  return text;
}

void writeBlock(std::ostringstream& out, const DataBlock& block) {
  const bool isIndex = block.floats.empty() && !block.uints.empty();
  const std::size_t n = isIndex ? block.uints.size() : block.floats.size();
  out << "static const " << (isIndex ? "GLuint " : "GLfloat ") << block.name << "[" << (n ? n : 1)
      << "] = {";
  for (std::size_t i = 0; i < n; ++i) {
    out << (i % 8 == 0 ? "\n    " : " ");
    if (isIndex)
      out << block.uints[i] << "u";
    else
      out << cFloatLiteral(block.floats[i]);
    out << (i + 1 < n ? "," : "");
  }
  if (n == 0) out << "0";
  out << "};\n";
}

}  // namespace

std::string cFloatLiteral(float value) {
  if (std::isnan(value)) return "NAN";
  if (std::isinf(value)) return value > 0 ? "INFINITY" : "-INFINITY";
  std::string text = shortest(value);
  if (text.find_first_of(".e") == std::string::npos) text += ".0";
  return text + "f";
}

std::string Call::text() const {
  std::string line = formatCall(*this, false);
  line.pop_back();  // the semicolon
  return line;
}

std::size_t CallTrace::count(const std::string& callName) const {
  std::size_t n = 0;
  for (const Call& call : calls) n += call.name == callName ? 1 : 0;
  return n;
}

std::string CallTrace::listing() const {
  std::string text;
  for (const Call& call : calls) text += formatCall(call, false) + "\n";
  return text;
}

std::string CallTrace::toCProgram(const std::string& title) const {
  std::ostringstream out;
  out << "/* " << commentSafe(title) << "\n"
      << " * The genuine GL calls lightlab issued, replayed on a fresh OSMesa context"
      << (renderer.empty() ? "" : " (recorded on " + commentSafe(renderer) + ")") << ".\n"
      << " * Build: cc prog.c -lOSMesa -lm    Run: ./a.out [out.ppm"
      << (floatBuffer ? " [out.pfm]" : "") << "]\n";
  if (!fromDefaultState)
    out << " * Warning: these calls did not start from GL's initial state (not the first draw\n"
        << " * in their context): the image may differ from the one recorded.\n";
  out << " */\n";
  if (!blocksKept)
    out << "#error \"recorded without its data blocks (DrawOptions::traceData = false)\"\n";
  out << "#define GL_GLEXT_PROTOTYPES /* glGenBuffers and the other GL 1.5 calls */\n"
      << "#include <GL/osmesa.h>\n"
      << "#include <math.h>\n"
      << "#include <stdio.h>\n"
      << "#include <stdlib.h>\n\n"
      << "enum { kWidth = " << width << ", kHeight = " << height << " };\n\n";
  for (const DataBlock& block : blocks) writeBlock(out, block);
  if (!blocks.empty()) out << "\n";
  for (const std::string& buffer : bufferObjects) out << "static GLuint " << buffer << ";\n";
  if (!bufferObjects.empty()) out << "\n";

  const char* type = floatBuffer ? "GLfloat" : "GLubyte";
  out << "static int writePpm(const char* path, const " << type << "* rgba) {\n"
      << "  FILE* file = fopen(path, \"wb\");\n"
      << "  if (!file) return 0;\n"
      << "  fprintf(file, \"P6\\n%d %d\\n255\\n\", kWidth, kHeight);\n"
      << "  for (long i = 0; i < (long)kWidth * kHeight; ++i) {\n"
      << "    unsigned char rgb[3];\n"
      << "    for (int c = 0; c < 3; ++c) {\n";
  if (floatBuffer)
    out << "      /* round half to even (the default rounding mode) of clamp(x, 0, 1)*255 */\n"
        << "      float x = rgba[i * 4 + c];\n"
        << "      x = x > 0.0f ? (x < 1.0f ? x : 1.0f) : 0.0f;\n"
        << "      rgb[c] = (unsigned char)lrintf(x * 255.0f);\n";
  else
    out << "      rgb[c] = rgba[i * 4 + c];\n";
  out << "    }\n"
      << "    fwrite(rgb, 1, 3, file);\n"
      << "  }\n"
      << "  return fclose(file) == 0;\n"
      << "}\n\n";
  if (floatBuffer)
    out << "static int writePfm(const char* path, const GLfloat* rgba) {\n"
        << "  const unsigned one = 1;\n"
        << "  const int little = *(const unsigned char*)&one == 1;\n"
        << "  FILE* file = fopen(path, \"wb\");\n"
        << "  if (!file) return 0;\n"
        << "  fprintf(file, \"PF\\n%d %d\\n%s\\n\", kWidth, kHeight, little ? \"-1.0\" : "
           "\"1.0\");\n"
        << "  for (long y = kHeight - 1; y >= 0; --y)\n"
        << "    for (long x = 0; x < kWidth; ++x) fwrite(&rgba[(y * kWidth + x) * 4], "
           "sizeof(GLfloat), 3, file);\n"
        << "  return fclose(file) == 0;\n"
        << "}\n\n";

  out << "int main(int argc, char** argv) {\n"
      << "  const char* path = argc > 1 ? argv[1] : \"out.ppm\";\n"
      << "  const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 24,\n"
      << "                         OSMESA_PROFILE, OSMESA_COMPAT_PROFILE, 0};\n"
      << "  OSMesaContext context = OSMesaCreateContextAttribs(attribs, NULL);\n"
      << "  " << type << "* buffer = malloc(sizeof(" << type << ") * 4 * kWidth * kHeight);\n"
      << "  GLenum error;\n"
      << "  if (!context || !buffer) {\n"
      << "    fprintf(stderr, \"no OSMesa context\\n\");\n"
      << "    return 1;\n"
      << "  }\n"
      << "  if (!OSMesaMakeCurrent(context, buffer, "
      << (floatBuffer ? "GL_FLOAT" : "GL_UNSIGNED_BYTE") << ", kWidth, kHeight)) {\n"
      << "    fprintf(stderr, \"OSMesaMakeCurrent failed\\n\");\n"
      << "    return 1;\n"
      << "  }\n"
      << "  OSMesaPixelStore(OSMESA_Y_UP, 0); /* row 0 of the buffer is the top row */\n"
      << "  fprintf(stderr, \"GL_RENDERER: %s\\n\", (const char*)glGetString(GL_RENDERER));\n\n";
  for (const Call& call : calls) out << "  " << formatCall(call, true) << "\n";
  out << "\n"
      << "  error = glGetError();\n"
      << "  if (error != GL_NO_ERROR) {\n"
      << "    fprintf(stderr, \"GL error 0x%04X\\n\", error);\n"
      << "    return 1;\n"
      << "  }\n"
      << "  if (!writePpm(path, buffer)) {\n"
      << "    fprintf(stderr, \"cannot write %s\\n\", path);\n"
      << "    return 1;\n"
      << "  }\n";
  if (floatBuffer)
    out << "  if (argc > 2 && !writePfm(argv[2], buffer)) {\n"
        << "    fprintf(stderr, \"cannot write %s\\n\", argv[2]);\n"
        << "    return 1;\n"
        << "  }\n";
  out << "  OSMesaDestroyContext(context);\n"
      << "  free(buffer);\n"
      << "  return 0;\n"
      << "}\n";
  return out.str();
}

}  // namespace lightlab::gl
