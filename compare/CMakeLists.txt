# compare: results folders, tables and summaries (a pure library: no runner, no engine).
add_library(selfright_compare STATIC results.cpp agreement.cpp svg.cpp report.cpp analysis.cpp view.cpp report_html.cpp)
target_include_directories(selfright_compare PUBLIC "${PROJECT_SOURCE_DIR}/compare/..")
target_link_libraries(selfright_compare PUBLIC selfright_model nlohmann_json::nlohmann_json
  PRIVATE selfright_warnings selfright_options)
# PNG and PDF copies of the figures (librsvg + cairo), apart from the pure library.
add_library(selfright_render STATIC render.cpp)
target_include_directories(selfright_render PUBLIC "${PROJECT_SOURCE_DIR}/compare/..")
target_link_libraries(selfright_render PRIVATE PkgConfig::SELFRIGHT_RSVG selfright_warnings selfright_options)
add_subdirectory(cli)
