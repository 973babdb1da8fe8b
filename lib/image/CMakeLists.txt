# OpenImageIO lives in a module loaded on first use (image_module.h): linked into lightlab_image
# itself, its ~250 libraries would be loaded and relocated at the start of every process.
add_library(lightlab_image_oiio MODULE oiio_module.cpp)
target_include_directories(lightlab_image_oiio PRIVATE ${PROJECT_SOURCE_DIR}/lib)
target_link_libraries(lightlab_image_oiio PRIVATE PkgConfig::OpenImageIO)
set_target_properties(lightlab_image_oiio PROPERTIES CXX_VISIBILITY_PRESET hidden
                      VISIBILITY_INLINES_HIDDEN ON)

add_library(lightlab_image image.cpp png.cpp image_module.cpp atomic_file.cpp label.cpp)
target_include_directories(lightlab_image PUBLIC ${PROJECT_SOURCE_DIR}/lib)
# PNGs are encoded in process with stb_image_write (png.h); label text is rasterized with
# stb_truetype (label.h). Both are compiled into libstb.
target_link_libraries(lightlab_image PRIVATE PkgConfig::Stb ${CMAKE_DL_LIBS})
target_compile_definitions(lightlab_image PRIVATE
  LIGHTLAB_IMAGE_MODULE_PATH="$<TARGET_FILE:lightlab_image_oiio>")
# Whatever links lightlab_image needs the module built beside it.
add_dependencies(lightlab_image lightlab_image_oiio)
