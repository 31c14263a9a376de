articulate_add_stage(sim DEPS articulate::core articulate::io nlohmann_json::nlohmann_json
                     PRIVATE_DEPS ${urdfdom_LIBRARIES} tinyobjloader::tinyobjloader mujoco::mujoco
                     OpenGL::EGL OpenGL::OpenGL opencv_imgcodecs opencv_imgproc)
target_include_directories(articulate_sim SYSTEM PRIVATE ${urdfdom_INCLUDE_DIRS})
# Built-in scenes that use the shared PartNet-Mobility models look for them beside the source tree
# when neither the options nor ARTICULATE_DATA name the data folder.
target_compile_definitions(articulate_sim PRIVATE ARTICULATE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
