// The trace round trip: the calls the Driver issued, exported as a standalone C program,
// compiled with cc, run in its own process, reproduce the Driver's image exactly.
#include "gl/backend.h"
#include "gl/call_trace.h"
#include "gl/driver.h"
#include "image/image.h"
#include "scene/prepared.h"
#include "scene/scene.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace lightlab::gl {
namespace {

namespace fs = std::filesystem;

std::string processDriver() {
  const char* name = std::getenv("GALLIUM_DRIVER");
  return name && *name ? name : "llvmpipe";
}

std::unique_ptr<Backend> makeBackend(PixelFormat format, int width, int height) {
  BackendOptions options;
  options.driver = processDriver();
  options.width = width;
  options.height = height;
  options.format = format;
  BackendResult made = createBackend(options);
  EXPECT_TRUE(made.backend) << made.error;
  return std::move(made.backend);
}

// A scene that exercises every kind of call the Driver makes: several meshes (one shared by
// two objects), eye and world lights, a spot, attenuation, two-sided lighting with a back
// material, separate specular, local viewer, normalize, per-object light subsets, a
// non-square image, perspective.
scene::Scene busyScene() {
  scene::Scene s;
  s.image.width = 96;
  s.image.height = 64;
  s.image.background = {0.05f, 0.1f, 0.15f, 1.0f};
  s.camera.eye = {1.0f, 2.0f, 7.0f};
  s.camera.fovY = 40.0f;
  s.model.ambient = {0.1f, 0.1f, 0.12f, 1.0f};
  s.model.localViewer = true;
  s.model.twoSide = true;
  s.model.colorControl = scene::ColorControl::SeparateSpecular;
  s.render.normalize = scene::NormalMode::Normalize;

  scene::Light key = scene::defaultLight(0);
  key.position = {1.0f, 1.0f, 1.0f, 0.0f};
  scene::Light spot = scene::defaultLight(1);
  spot.position = {0.0f, 3.0f, 2.0f, 1.0f};
  spot.space = scene::LightSpace::World;
  spot.diffuse = {0.9f, 0.7f, 0.3f, 1.0f};
  spot.specular = {1.0f, 1.0f, 1.0f, 1.0f};
  spot.spotDirection = {0.0f, -1.0f, -0.6f};
  spot.spotCutoff = 35.0f;
  spot.spotExponent = 6.0f;
  spot.attenuation = {1.0f, 0.05f, 0.01f};
  scene::Light fill = scene::defaultLight(2);
  fill.position = {-3.0f, 0.5f, 1.0f, 1.0f};
  fill.diffuse = {0.2f, 0.3f, 0.6f, 1.0f};
  fill.ambient = {0.05f, 0.05f, 0.05f, 1.0f};
  s.lights = {key, spot, fill};

  scene::Object sphere;
  sphere.mesh.kind = scene::MeshKind::Sphere;
  sphere.mesh.slices = 24;
  sphere.mesh.stacks = 12;
  sphere.translate = {-1.4f, 0.0f, 0.0f};
  sphere.scale = {0.9f, 0.9f, 0.9f};
  sphere.front.diffuse = {0.8f, 0.2f, 0.2f, 1.0f};
  sphere.front.specular = {0.6f, 0.6f, 0.6f, 1.0f};
  sphere.front.shininess = 40.0f;
  scene::Object torus;
  torus.mesh.kind = scene::MeshKind::Torus;
  torus.translate = {1.3f, 0.2f, 0.0f};
  torus.rotate = scene::Rotation{60.0f, {1.0f, 0.0f, 0.0f}};
  torus.front.diffuse = {0.2f, 0.7f, 0.3f, 1.0f};
  torus.front.emission = {0.05f, 0.0f, 0.0f, 1.0f};
  torus.lights = std::vector<int>{0, 2};
  scene::Object floor;
  floor.mesh.kind = scene::MeshKind::Plane;
  floor.mesh.divisions = 4;
  floor.translate = {0.0f, -1.2f, 0.0f};
  floor.rotate = scene::Rotation{-80.0f, {1.0f, 0.0f, 0.0f}};
  floor.scale = {3.0f, 3.0f, 1.0f};
  floor.back = scene::Material{};
  floor.back->diffuse = {0.1f, 0.1f, 0.9f, 1.0f};
  scene::Object small = sphere;  // same mesh as the first sphere: one data block
  small.translate = {0.0f, 1.3f, -1.0f};
  small.scale = {0.4f, 0.4f, 0.4f};
  small.lights = std::vector<int>{1};
  s.objects = {sphere, torus, floor, small};
  return s;
}

bool haveCompiler() { return std::system("command -v cc >/dev/null 2>&1") == 0; }

std::string readFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// Netpbm header "P6\nW H\nMAX\n" or "PF\nW H\nSCALE\n": returns the offset of the data.
std::size_t parseHeader(const std::string& data, const std::string& magic, int& w, int& h,
                        double& third) {
  std::istringstream in(data);
  std::string m;
  in >> m >> w >> h >> third;
  if (m != magic || !in) return std::string::npos;
  in.get();  // the single whitespace after the header
  return static_cast<std::size_t>(in.tellg());
}

struct Program {
  std::string error;               // compile or run failure, with the output
  std::vector<unsigned char> rgb;  // the PPM's pixels, rows top first
  std::vector<float> pfm;          // the PFM's floats, rows as stored (bottom first)
  int width = 0, height = 0;
};

// Writes the program, compiles it with warnings as errors, runs it, reads what it wrote.
Program compileAndRun(const std::string& source, const std::string& name, bool floatBuffer) {
  Program result;
  const fs::path dir = fs::path(LIGHTLAB_BINARY_DIR) / "tests" / "gl" / "trace_round_trip";
  fs::create_directories(dir);
  const fs::path c = dir / (name + ".c"), exe = dir / name, log = dir / (name + ".log");
  const fs::path ppm = dir / (name + ".ppm"), pfm = dir / (name + ".pfm");
  fs::remove(ppm);
  fs::remove(pfm);
  std::ofstream(c) << source;
  const std::string compile = "cc -std=c99 -Wall -Wextra -Werror -O1 " + c.string() + " -o " +
                              exe.string() + " -lOSMesa -lm > " + log.string() + " 2>&1";
  if (std::system(compile.c_str()) != 0) {
    result.error = "compile failed: " + compile + "\n" + readFile(log);
    return result;
  }
  // appended piece by piece: GCC 12 warns falsely (-Wrestrict) on `" " + string` here
  std::string run = exe.string();
  run += ' ';
  run += ppm.string();
  if (floatBuffer) {
    run += ' ';
    run += pfm.string();
  }
  run += " > " + log.string() + " 2>&1";
  if (std::system(run.c_str()) != 0) {
    result.error = "run failed: " + run + "\n" + readFile(log);
    return result;
  }
  const std::string ppmData = readFile(ppm);
  double maxValue = 0;
  const std::size_t at = parseHeader(ppmData, "P6", result.width, result.height, maxValue);
  if (at == std::string::npos || maxValue != 255 ||
      ppmData.size() - at != std::size_t(result.width) * result.height * 3) {
    result.error = "bad PPM " + ppm.string();
    return result;
  }
  result.rgb.assign(ppmData.begin() + std::ptrdiff_t(at), ppmData.end());
  if (floatBuffer) {
    const std::string pfmData = readFile(pfm);
    int w = 0, h = 0;
    double scale = 0;
    const std::size_t p = parseHeader(pfmData, "PF", w, h, scale);
    const std::size_t n = std::size_t(w) * h * 3;
    if (p == std::string::npos || w != result.width || h != result.height || scale != -1.0 ||
        pfmData.size() - p != n * sizeof(float)) {
      result.error = "bad PFM " + pfm.string();
      return result;
    }
    result.pfm.resize(n);
    std::memcpy(result.pfm.data(), pfmData.data() + p, n * sizeof(float));
  }
  return result;
}

void roundTrip(PixelFormat format, const std::string& name) {
  if (!haveCompiler()) GTEST_SKIP() << "no cc on this machine";
  const scene::Scene s = busyScene();
  const int w = s.image.width, h = s.image.height;
  auto backend = makeBackend(format, w, h);
  ASSERT_TRUE(backend);
  DrawResult drawn = Driver(*backend).draw(s, scene::prepare(s));
  ASSERT_TRUE(drawn.ok()) << drawn.error;
  ASSERT_TRUE(drawn.trace.fromDefaultState);

  // The Driver's own 8-bit output: the buffer's bytes, or image::quantize of its floats.
  std::vector<unsigned char> rgba8(std::size_t(w) * h * 4);
  backend->readPixels8(rgba8.data());
  image::Image floats(w, h);
  backend->readPixels(floats.pixels.data());
  if (format == PixelFormat::RGBA32F) {
    EXPECT_EQ(image::quantize(floats).pixels, rgba8);
  }
  // The scene is not blank: the test compares pictures, not two black frames.
  int lit = 0;
  for (std::size_t i = 0; i < rgba8.size(); i += 4) lit += rgba8[i] + rgba8[i + 1] > 60 ? 1 : 0;
  EXPECT_GT(lit, w * h / 5);

  const Program program = compileAndRun(drawn.trace.toCProgram("busy scene: " + name), name,
                                        format == PixelFormat::RGBA32F);
  ASSERT_TRUE(program.error.empty()) << program.error;
  ASSERT_EQ(program.width, w);
  ASSERT_EQ(program.height, h);
  int differ = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 3; ++c) {
        const unsigned char want = rgba8[(std::size_t(y) * w + x) * 4 + c];
        const unsigned char got = program.rgb[(std::size_t(y) * w + x) * 3 + c];
        if (want != got && ++differ <= 10)
          ADD_FAILURE() << "pixel (" << x << ", " << y << ") channel " << c << ": driver "
                        << int(want) << ", program " << int(got);
      }
  EXPECT_EQ(differ, 0);
  if (format == PixelFormat::RGBA32F) {
    // The floats too, bit for bit: the program passed GL exactly the same values.
    int floatDiffer = 0;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        for (int c = 0; c < 3; ++c) {
          const float want = floats.at(x, y)[c];
          const float got = program.pfm[(std::size_t(h - 1 - y) * w + x) * 3 + c];
          if (std::memcmp(&want, &got, sizeof want) != 0) ++floatDiffer;
        }
    EXPECT_EQ(floatDiffer, 0);
  }
}

TEST(GlTrace, FloatRenderRoundTrip) { roundTrip(PixelFormat::RGBA32F, "busy_float"); }
TEST(GlTrace, ByteRenderRoundTrip) { roundTrip(PixelFormat::RGBA8, "busy_byte"); }

// The program states the context it needs and embeds each mesh once.
TEST(GlTrace, ProgramShape) {
  const scene::Scene s = busyScene();
  auto backend = makeBackend(PixelFormat::RGBA8, s.image.width, s.image.height);
  ASSERT_TRUE(backend);
  DrawResult drawn = Driver(*backend).draw(s, scene::prepare(s));
  ASSERT_TRUE(drawn.ok()) << drawn.error;
  const std::string program = drawn.trace.toCProgram("shape */ check");
  EXPECT_NE(program.find("OSMESA_DEPTH_BITS, 24"), std::string::npos);
  EXPECT_NE(program.find("GL_UNSIGNED_BYTE, kWidth, kHeight"), std::string::npos);
  EXPECT_NE(program.find("kWidth = 96, kHeight = 64"), std::string::npos);
  EXPECT_EQ(program.find("shape */ check"), std::string::npos);  // the title cannot end the comment
  // sphere (shared by two objects), torus, plane: three meshes, three blocks each
  EXPECT_EQ(drawn.trace.blocks.size(), 9u);
  EXPECT_EQ(drawn.trace.count("glDrawElements"), 4u);
  // sphere, torus, plane, then back to the sphere's arrays for the fourth object
  EXPECT_EQ(drawn.trace.count("glVertexPointer"), 4u);
  EXPECT_NE(program.find("static const GLfloat positions2["), std::string::npos);
  EXPECT_EQ(program.find("positions3"), std::string::npos);
  // every recorded call appears in the program, in order
  std::size_t at = 0;
  for (const Call& call : drawn.trace.calls) {
    at = program.find("  " + call.name + "(", at);
    ASSERT_NE(at, std::string::npos) << call.text();
    ++at;
  }
}

// The listing's format, and the literal that carries each float exactly.
TEST(GlTrace, ListingAndLiterals) {
  CallTrace trace;
  trace.calls.push_back({"glLightfv",
                         {EnumArg{0x4000, "GL_LIGHT0"}, EnumArg{0x1203, "GL_POSITION"},
                          std::vector<float>{1.0f, 1.0f, 1.0f, 0.0f}}});
  trace.calls.push_back(
      {"glLightf", {EnumArg{0x4001, "GL_LIGHT1"}, EnumArg{0x1206, "GL_SPOT_CUTOFF"}, 22.5}});
  trace.calls.push_back({"glDrawElements",
                         {EnumArg{4, "GL_TRIANGLES"}, std::int64_t(6),
                          EnumArg{0x1405, "GL_UNSIGNED_INT"}, DataRef{"indices0"}}});
  EXPECT_EQ(trace.listing(),
            "glLightfv(GL_LIGHT0, GL_POSITION, {1, 1, 1, 0});\n"
            "glLightf(GL_LIGHT1, GL_SPOT_CUTOFF, 22.5);\n"
            "glDrawElements(GL_TRIANGLES, 6, GL_UNSIGNED_INT, indices0);\n");
  EXPECT_EQ(trace.count("glLightf"), 1u);
  EXPECT_EQ(trace.calls[0].text(), "glLightfv(GL_LIGHT0, GL_POSITION, {1, 1, 1, 0})");

  EXPECT_EQ(cFloatLiteral(1.0f), "1.0f");
  EXPECT_EQ(cFloatLiteral(0.1f), "0.1f");
  EXPECT_EQ(cFloatLiteral(-0.0f), "-0.0f");
  EXPECT_EQ(cFloatLiteral(1e-30f), "1e-30f");
  // Every float comes back exactly through the C literal (strtof rounds correctly, as the
  // C compiler does for an 'f' literal): seeded random bit patterns, plus the extremes.
  std::mt19937 random(20240611);
  std::vector<float> values = {0.0f,     -0.0f,           1.0f,      3.14159274f, 1.17549435e-38f,
                               1.4e-45f, 3.40282347e+38f, 0.2002002f};
  for (int i = 0; i < 20000; ++i) {
    const std::uint32_t bits = random();
    float v;
    std::memcpy(&v, &bits, sizeof v);
    if (std::isfinite(v)) values.push_back(v);
  }
  for (float v : values) {
    std::string literal = cFloatLiteral(v);
    ASSERT_EQ(literal.back(), 'f');
    literal.pop_back();
    const float back = std::strtof(literal.c_str(), nullptr);
    ASSERT_EQ(std::memcmp(&back, &v, sizeof v), 0) << literal;
  }
}

}  // namespace
}  // namespace lightlab::gl
