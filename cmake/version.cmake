# Version and git commit, baked into a generated header for --version and manifests.
find_package(Git QUIET)
set(SELFRIGHT_GIT_COMMIT "unknown")
if(GIT_FOUND)
  execute_process(COMMAND "${GIT_EXECUTABLE}" rev-parse HEAD
    WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}" OUTPUT_VARIABLE _sha
    OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE _rc)
  if(_rc EQUAL 0 AND _sha)
    set(SELFRIGHT_GIT_COMMIT "${_sha}")
    execute_process(COMMAND "${GIT_EXECUTABLE}" status --porcelain --untracked-files=no
      WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}" OUTPUT_VARIABLE _dirty ERROR_QUIET)
    if(_dirty)
      string(APPEND SELFRIGHT_GIT_COMMIT "-dirty")
    endif()
  endif()
endif()
set(SELFRIGHT_COMPILER "${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}")
configure_file("${PROJECT_SOURCE_DIR}/cmake/version.h.in" "${PROJECT_BINARY_DIR}/generated/selfright/version.h" @ONLY)

# The paper's config, embedded verbatim as the default experiment.
file(READ "${PROJECT_SOURCE_DIR}/configs/paper.toml" SELFRIGHT_PAPER_TOML)
configure_file("${PROJECT_SOURCE_DIR}/cmake/paper_config.h.in" "${PROJECT_BINARY_DIR}/generated/selfright/paper_config.h" @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/configs/paper.toml")

add_library(selfright_generated INTERFACE)
target_include_directories(selfright_generated INTERFACE "${PROJECT_BINARY_DIR}/generated")
