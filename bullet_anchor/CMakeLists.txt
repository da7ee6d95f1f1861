# bullet_anchor: the "2-D" robot in Bullet (issues 4, 13): its scene and step behind the model's anchor protocol.
add_library(selfright_bullet_anchor STATIC precision.cpp serialized_dantzig.cpp coulomb_bounds.cpp scene_parts.cpp bullet_engine.cpp multibody_engine.cpp)
target_include_directories(selfright_bullet_anchor PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(selfright_bullet_anchor PUBLIC selfright_model PRIVATE selfright_bullet selfright_warnings selfright_options)
