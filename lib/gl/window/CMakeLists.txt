# The interactive window (GLFW + Dear ImGui's GLFW/OpenGL2 backends), owned by the window work.
