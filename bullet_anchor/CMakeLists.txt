# bullet_anchor: the "2-D" robot in Bullet (issue 4), driven by the model's actuation profiles.
add_library(selfright_anchor STATIC precision.cpp anchor_trial.cpp)
target_include_directories(selfright_anchor PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(selfright_anchor PUBLIC selfright_model PRIVATE selfright_bullet selfright_warnings selfright_options)
