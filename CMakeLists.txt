cmake_minimum_required(VERSION 3.25)
project(lightlab VERSION 0.1.0 LANGUAGES C CXX)

# Options
option(LIGHTLAB_TESTS "Build the tests (GoogleTest, CTest)" ON)
option(LIGHTLAB_BENCH "Build the benchmarks (Google Benchmark)" OFF)
option(LIGHTLAB_FUZZ "Build the libFuzzer targets (clang)" OFF)
option(LIGHTLAB_SANITIZE "Build with -fsanitize=address,undefined" OFF)
option(LIGHTLAB_WINDOW "Build the GLFW window" ON)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# No -ffast-math anywhere; no contraction of a·b+c into FMA, so float results do not change
# with the compiler's choices (the reference's float path relies on it; GL sources too).
add_compile_options(-Wall -Wextra -Wpedantic -ffp-contract=off)

if(LIGHTLAB_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# Dependencies: Debian 12 packages (setup.sh installs the missing ones)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMesa REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(EGL REQUIRED IMPORTED_TARGET egl)
pkg_check_modules(GLlib REQUIRED IMPORTED_TARGET gl)
find_package(glm REQUIRED)
# OpenImageIO through pkg-config: Debian 12's OpenImageIOConfig.cmake lists /usr/include/opencv4
# as an include directory, and CMake refuses the target unless libopencv-dev (≈1 GB) is there.
pkg_check_modules(OpenImageIO REQUIRED IMPORTED_TARGET OpenImageIO)
# stb_image_write encodes PNGs (lib/image/png.h); libstb-dev also serves Dear ImGui.
pkg_check_modules(Stb REQUIRED IMPORTED_TARGET stb)
find_package(CLI11 CONFIG REQUIRED)
find_package(tomlplusplus CONFIG REQUIRED)
find_package(nlohmann_json CONFIG REQUIRED)
find_package(Threads REQUIRED)
if(LIGHTLAB_WINDOW)
  find_package(glfw3 CONFIG REQUIRED)
  pkg_check_modules(ImGui REQUIRED IMPORTED_TARGET imgui)
endif()

# Commit for provenance
execute_process(COMMAND git rev-parse --short=12 HEAD WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
  OUTPUT_VARIABLE LIGHTLAB_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT LIGHTLAB_COMMIT)
  set(LIGHTLAB_COMMIT "unknown")
endif()

add_subdirectory(lib)
add_subdirectory(reference)
add_subdirectory(app)

if(LIGHTLAB_TESTS OR LIGHTLAB_BENCH OR LIGHTLAB_FUZZ)
  enable_testing()
  add_subdirectory(tests)
endif()
