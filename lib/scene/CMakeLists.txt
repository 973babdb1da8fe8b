add_library(lightlab_scene
  scene.cpp
  mesh.cpp
  prepared.cpp
  load.cpp)
target_include_directories(lightlab_scene PUBLIC ${PROJECT_SOURCE_DIR}/lib)
target_link_libraries(lightlab_scene PUBLIC glm::glm PRIVATE tomlplusplus::tomlplusplus)
