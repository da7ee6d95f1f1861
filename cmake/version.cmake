# Version and git commit, baked into a generated header for --version and manifests.
find_package(Git QUIET)
set(SELFRIGHT_COMPILER "${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}")
set(_version_h "${PROJECT_BINARY_DIR}/generated/selfright/version.h")
set(_version_args -DSRC_DIR=${PROJECT_SOURCE_DIR} -DOUT=${_version_h} -DPROJECT_VERSION=${PROJECT_VERSION}
  "-DSELFRIGHT_COMPILER=${SELFRIGHT_COMPILER}" -DCMAKE_BUILD_TYPE=${CMAKE_BUILD_TYPE} -DGIT_EXECUTABLE=${GIT_EXECUTABLE})
# Once at configure (so the header exists), then on every build (the commit changes without a
# reconfigure).
execute_process(COMMAND "${CMAKE_COMMAND}" ${_version_args} -P "${PROJECT_SOURCE_DIR}/cmake/version_header.cmake")
add_custom_target(selfright_version
  COMMAND "${CMAKE_COMMAND}" ${_version_args} -P "${PROJECT_SOURCE_DIR}/cmake/version_header.cmake"
  BYPRODUCTS "${_version_h}"
  COMMENT "Recording the git commit in version.h" VERBATIM)

# The paper's config, embedded verbatim as the default experiment.
file(READ "${PROJECT_SOURCE_DIR}/configs/paper.toml" SELFRIGHT_PAPER_TOML)
configure_file("${PROJECT_SOURCE_DIR}/cmake/paper_config.h.in" "${PROJECT_BINARY_DIR}/generated/selfright/paper_config.h" @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/configs/paper.toml")

add_library(selfright_generated INTERFACE)
target_include_directories(selfright_generated INTERFACE "${PROJECT_BINARY_DIR}/generated")
add_dependencies(selfright_generated selfright_version)
