# mujoco_anchor: the "2-D" robot in MuJoCo (issue 14): its scene (an MJCF made from the config)
# and step behind the model's anchor protocol.
add_library(selfright_mujoco_anchor STATIC mujoco_engine.cpp)
target_include_directories(selfright_mujoco_anchor PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(selfright_mujoco_anchor PUBLIC selfright_model PRIVATE selfright_mujoco selfright_warnings selfright_options)
