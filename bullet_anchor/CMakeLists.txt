# bullet settings: [bullet] and what its scenes cannot build (a header the config layer reads).
add_library(selfright_bullet_settings INTERFACE)
selfright_include_root(selfright_bullet_settings bullet_anchor "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(selfright_bullet_settings INTERFACE selfright_anchor_settings)
# bullet_anchor: the "2-D" robot in Bullet: its scenes and step behind the anchor protocol.
add_library(selfright_bullet_anchor STATIC precision.cpp serialized_dantzig.cpp coulomb_bounds.cpp
  scene_parts.cpp bullet_engine.cpp multibody_engine.cpp)
selfright_include_root(selfright_bullet_anchor bullet_anchor "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(selfright_bullet_anchor PUBLIC selfright_anchor
  PRIVATE selfright_bullet selfright_warnings selfright_options)
