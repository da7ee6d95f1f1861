# experiment: TOML config files -> validated ExperimentSpec (schema, reader, formatter, cells).
add_library(selfright_experiment STATIC config_schema.cpp config_reader.cpp config_format.cpp
  config_cells.cpp)
selfright_include_root(selfright_experiment experiment "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(selfright_experiment PUBLIC selfright_model
  PRIVATE tomlplusplus::tomlplusplus selfright_generated selfright_warnings selfright_options)
