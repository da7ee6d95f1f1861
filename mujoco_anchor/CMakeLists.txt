# mujoco settings: [mujoco] and what its scene cannot build (a header the config layer reads).
add_library(selfright_mujoco_settings INTERFACE)
selfright_include_root(selfright_mujoco_settings mujoco_anchor "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(selfright_mujoco_settings INTERFACE selfright_anchor_settings)
# mujoco_anchor: the "2-D" robot in MuJoCo: its scene (an MJCF made from the config) and step
# behind the anchor protocol.
add_library(selfright_mujoco_anchor STATIC mujoco_engine.cpp)
selfright_include_root(selfright_mujoco_anchor mujoco_anchor "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(selfright_mujoco_anchor PUBLIC selfright_anchor
  PRIVATE selfright_mujoco selfright_warnings selfright_options)
