# Google Benchmark (-DLIGHTLAB_BENCH=ON): the reference's fast path against llvmpipe, the
# lighting kernels, scaling, and whole processes (memory, end-to-end times). Run by the
# commands in README.md ("Performance"), never by CTest: timings are measurements, not tests.
find_package(benchmark REQUIRED)

foreach(name render_bench lighting_bench process_bench)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${name}.cpp)
    add_executable(lightlab_${name} ${name}.cpp)
    target_link_libraries(lightlab_${name} PRIVATE lightlab_gl lightlab_scene lightlab_image
      lightlab_reference benchmark::benchmark Threads::Threads)
    target_compile_definitions(lightlab_${name} PRIVATE
      LIGHTLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}" LIGHTLAB_BINARY_DIR="${PROJECT_BINARY_DIR}")
  endif()
endforeach()
