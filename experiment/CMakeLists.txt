# experiment spec: the whole experiment a config describes (headers): the template's parameters
# and each engine's settings from its own folder.
add_library(selfright_experiment_spec INTERFACE)
selfright_include_root(selfright_experiment_spec experiment "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(selfright_experiment_spec INTERFACE selfright_model selfright_anchor_settings
  selfright_bullet_settings selfright_mujoco_settings)
# experiment: TOML config files -> validated ExperimentSpec (schema, reader, formatter, cells).
add_library(selfright_experiment STATIC config_schema.cpp config_reader.cpp config_format.cpp
  config_cells.cpp engine_rules.cpp measured.cpp)
selfright_include_root(selfright_experiment experiment "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(selfright_experiment PUBLIC selfright_model selfright_experiment_spec
  PRIVATE tomlplusplus::tomlplusplus selfright_generated selfright_warnings selfright_options)
