add_library(lightlab_image image.cpp atomic_file.cpp)
target_include_directories(lightlab_image PUBLIC ${PROJECT_SOURCE_DIR}/lib)
target_link_libraries(lightlab_image PRIVATE PkgConfig::OpenImageIO)
