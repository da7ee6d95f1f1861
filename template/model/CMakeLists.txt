# model: units, frames, params, actuation profiles, experiment configs, result records.
add_library(selfright_model STATIC errors.cpp actuation.cpp anchor_protocol.cpp config_schema.cpp config_reader.cpp
  config_format.cpp config_cells.cpp trial_result.cpp)
target_include_directories(selfright_model PUBLIC "${PROJECT_SOURCE_DIR}/template")
target_link_libraries(selfright_model
  PUBLIC Eigen3::Eigen
  PRIVATE tomlplusplus::tomlplusplus selfright_generated selfright_warnings selfright_options)
