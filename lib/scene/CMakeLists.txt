# lightlab_scene: the scene's values, meshes, the loader and the one writer.
add_library(lightlab_scene
  scene.cpp
  mesh.cpp
  prepared.cpp
  load.cpp
  write.cpp)
target_include_directories(lightlab_scene PUBLIC ${PROJECT_SOURCE_DIR}/lib)
target_link_libraries(lightlab_scene PUBLIC glm::glm PRIVATE tomlplusplus::tomlplusplus)

# lightlab_scene_edit: editing a scene (every edit clamped to GL's ranges, undo/redo, camera
# moves) and the named material presets; what the window edits, with no GL, GLFW or UI.
add_library(lightlab_scene_edit
  edit.cpp
  presets.cpp)
target_include_directories(lightlab_scene_edit PUBLIC ${PROJECT_SOURCE_DIR}/lib)
target_link_libraries(lightlab_scene_edit PUBLIC lightlab_scene)
