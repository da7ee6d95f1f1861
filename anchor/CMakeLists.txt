# anchor: the engine-neutral protocol every anchor engine runs (drive, step, observe, judge).
add_library(selfright_anchor STATIC anchor_protocol.cpp anchor_probes.cpp)
selfright_include_root(selfright_anchor anchor "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(selfright_anchor PUBLIC selfright_model PRIVATE selfright_warnings selfright_options)
