# Verification: GL against the reference. The three-level comparison, the stability suite (its
# cases, their truth, the GL runs, the verdicts, the report's data), the per-scene stability
# checks and the study's measurements. No printing, no exit, no child processes: app/ passes in
# what starts another process (the probe level on softpipe, the study's softpipe run).
add_library(lightlab_verify
  comparison.cpp
  front_page.cpp
  gl_render.cpp
  memory.cpp
  outcome.cpp
  provenance.cpp
  scene_stability.cpp
  stability/cases.cpp
  stability/evaluate.cpp
  stability/gl_run.cpp
  stability/report.cpp
  stability/verdict.cpp
  study.cpp
  study_report.cpp)
target_include_directories(lightlab_verify PUBLIC ${PROJECT_SOURCE_DIR}/lib)
target_link_libraries(lightlab_verify PUBLIC lightlab_gl lightlab_reference lightlab_compare
  lightlab_scene lightlab_image nlohmann_json::nlohmann_json)
target_compile_definitions(lightlab_verify PRIVATE LIGHTLAB_VERSION="${PROJECT_VERSION}"
  LIGHTLAB_COMMIT="${LIGHTLAB_COMMIT}")
