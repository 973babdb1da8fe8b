// The GL tests' context: an OSMesa backend on the Gallium driver this process was started with
// (GALLIUM_DRIVER, llvmpipe when unset; tests/gl/CMakeLists.txt runs each test once per driver).
#pragma once

#include "gl/backend.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <memory>
#include <string>

namespace lightlab::gl::test_support {

inline std::string processDriver() {
  const char* name = std::getenv("GALLIUM_DRIVER");
  return name && *name ? name : "llvmpipe";
}

inline std::unique_ptr<Backend> makeBackend(int width, int height) {
  BackendOptions options;
  options.driver = processDriver();
  options.width = width;
  options.height = height;
  BackendResult made = createBackend(options);
  EXPECT_TRUE(made.backend) << made.error;
  return std::move(made.backend);
}

}  // namespace lightlab::gl::test_support
