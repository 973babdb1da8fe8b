# The lightlab command: one file per subcommand. The gallery (scenes/*.toml) is compiled into
# the binary, so `lightlab gallery` and built-in scene names work from any directory.
file(GLOB gallery_scenes CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/scenes/*.toml)
set(embedded ${CMAKE_CURRENT_BINARY_DIR}/embedded_scenes.cpp)
add_custom_command(OUTPUT ${embedded}
  COMMAND ${CMAKE_COMMAND} -DOUT=${embedded} -DDIR=${CMAKE_CURRENT_SOURCE_DIR}/scenes
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_scenes.cmake
  DEPENDS ${gallery_scenes} ${CMAKE_CURRENT_SOURCE_DIR}/embed_scenes.cmake
  COMMENT "Embedding the gallery scenes")
set(deviation_lists ${PROJECT_SOURCE_DIR}/tests/expected_deviations.json
  ${PROJECT_SOURCE_DIR}/tests/expected_stability.json)
set(embedded_lists ${CMAKE_CURRENT_BINARY_DIR}/embedded_lists.cpp)
string(REPLACE ";" "|" deviation_lists_arg "${deviation_lists}")
add_custom_command(OUTPUT ${embedded_lists}
  COMMAND ${CMAKE_COMMAND} -DOUT=${embedded_lists} -DFILES=${deviation_lists_arg}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_lists.cmake
  DEPENDS ${deviation_lists} ${CMAKE_CURRENT_SOURCE_DIR}/embed_lists.cmake
  COMMENT "Embedding the lists of known deviations" VERBATIM)

file(GLOB command_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp)
add_executable(lightlab main.cpp common.cpp process.cpp builtin_scenes.cpp ${command_sources} ${embedded}
  ${embedded_lists})
target_include_directories(lightlab PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(lightlab PRIVATE LIGHTLAB_VERSION="${PROJECT_VERSION}"
  LIGHTLAB_COMMIT="${LIGHTLAB_COMMIT}")
target_link_libraries(lightlab PRIVATE $<TARGET_NAME_IF_EXISTS:lightlab_window> $<$<TARGET_EXISTS:lightlab_window>:PkgConfig::ImGui> $<$<TARGET_EXISTS:lightlab_window>:PkgConfig::GLlib> lightlab_scene lightlab_image lightlab_gl
  lightlab_reference lightlab_compare lightlab_verify CLI11::CLI11 nlohmann_json::nlohmann_json Threads::Threads)
target_compile_definitions(lightlab PRIVATE
  LIGHTLAB_OIIO_VERSION="${OpenImageIO_VERSION}" LIGHTLAB_TOML_VERSION="${tomlplusplus_VERSION}"
  LIGHTLAB_GLM_VERSION="${glm_VERSION}" LIGHTLAB_CLI11_VERSION="${CLI11_VERSION}"
  LIGHTLAB_JSON_VERSION="${nlohmann_json_VERSION}" LIGHTLAB_OSMESA_VERSION="${OSMesa_VERSION}")

# The window application (app/window): a library of its own, linked above when it is built.
if(LIGHTLAB_WINDOW)
  add_subdirectory(window)
endif()
