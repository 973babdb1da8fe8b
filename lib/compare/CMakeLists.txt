# Pixel classification, metrics, tolerance policy, heatmaps and reports.
add_library(lightlab_compare compare.cpp expected.cpp format.cpp heatmap.cpp html.cpp policy.cpp
  report.cpp svg.cpp)
target_include_directories(lightlab_compare PUBLIC ${PROJECT_SOURCE_DIR}/lib)
target_link_libraries(lightlab_compare PUBLIC lightlab_image lightlab_scene
  nlohmann_json::nlohmann_json)
