# model: units, frames, params, the engine list, actuation profiles, result records (Eigen only).
add_library(selfright_model STATIC errors.cpp number_format.cpp engines.cpp
  actuation.cpp repeated.cpp)
selfright_include_root(selfright_model model "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(selfright_model PUBLIC Eigen3::Eigen PRIVATE selfright_warnings selfright_options)
