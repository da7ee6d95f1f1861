# compare: results folders, maps, boundaries, agreement, certainty, figures and the report (a pure
# library: no runner, no engine).
add_library(selfright_compare STATIC results.cpp agreement.cpp maps.cpp certainty.cpp svg.cpp png.cpp
  report.cpp interned.cpp explain.cpp validity.cpp
  analysis.cpp view.cpp report_html.cpp probabilities.cpp report_repeated.cpp)
selfright_include_root(selfright_compare compare "${CMAKE_CURRENT_SOURCE_DIR}")
# ZLIB::ZLIB (cmake/dependencies.cmake): the deflate and CRC of the PNG a fine map is drawn as.
target_link_libraries(selfright_compare PUBLIC selfright_model selfright_experiment_spec
  nlohmann_json::nlohmann_json
  PRIVATE selfright_experiment selfright_warnings selfright_options ZLIB::ZLIB)
# PNG and PDF copies of the figures (librsvg + cairo), apart from the pure library.
add_library(selfright_render STATIC render.cpp)
selfright_include_root(selfright_render compare "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(selfright_render PRIVATE PkgConfig::SELFRIGHT_RSVG selfright_warnings selfright_options)
