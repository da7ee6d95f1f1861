# anchor settings: the [anchor] settings and what the engines build of the template's relaxed
# approximations (body inertia, contact spring, wing springs), one place the engines and the
# config's rules share.
add_library(selfright_anchor_settings STATIC relaxations.cpp)
selfright_include_root(selfright_anchor_settings anchor "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(selfright_anchor_settings PUBLIC selfright_model
  PRIVATE selfright_warnings selfright_options)
# anchor: the engine-neutral protocol every anchor engine runs (drive, step, observe, judge).
add_library(selfright_anchor STATIC anchor_protocol.cpp anchor_probes.cpp physical_validity.cpp)
selfright_include_root(selfright_anchor anchor "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(selfright_anchor PUBLIC selfright_model selfright_anchor_settings
  selfright_experiment_spec PRIVATE selfright_warnings selfright_options)
