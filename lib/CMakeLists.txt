# One target per folder; lib/ includes are rooted here: #include "scene/scene.h"
add_subdirectory(scene)
add_subdirectory(image)
add_subdirectory(gl)
add_subdirectory(compare)
add_subdirectory(verify)
