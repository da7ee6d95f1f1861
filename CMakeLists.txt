# selfright: template-vs-anchor validation harness for Xuan & Li's self-righting template.
cmake_minimum_required(VERSION 3.21)
project(selfright VERSION 0.1.0 LANGUAGES CXX)

if(PROJECT_SOURCE_DIR STREQUAL PROJECT_BINARY_DIR)
  message(FATAL_ERROR "In-source builds are blocked: use a preset (cmake --preset release).")
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(SELFRIGHT_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
option(SELFRIGHT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SELFRIGHT_MPI "Build selfright run with MPI (mpirun -np P selfright run CONFIG)" OFF)
option(SELFRIGHT_FUZZ "Build the libFuzzer targets under tests/fuzz (clang; preset fuzz)" OFF)
option(SELFRIGHT_PYTHON "Build the selfright Python module where Python's headers and pybind11 are" ON)

include(cmake/warnings.cmake)
include(cmake/sanitizers.cmake)
include(cmake/dependencies.cmake)
include(cmake/version.cmake)
include(cmake/layering.cmake)
include(cmake/python.cmake)

add_subdirectory(template)
add_subdirectory(experiment)
add_subdirectory(anchor)
add_subdirectory(bullet_anchor)
add_subdirectory(mujoco_anchor)
add_subdirectory(compare)
add_subdirectory(app)
if(SELFRIGHT_BUILD_PYTHON)
  add_subdirectory(python)
endif()

if(PROJECT_IS_TOP_LEVEL)
  include(CTest)
  if(BUILD_TESTING)
    add_subdirectory(tests)
  endif()
  add_subdirectory(bench)
endif()

# The arrows docs/architecture.md promises: the analysis links no engine and no runner.
foreach(pure selfright_compare selfright_render)
  selfright_forbid_links(${pure} selfright_template selfright_anchor selfright_bullet_anchor
    selfright_mujoco_anchor selfright_bullet selfright_mujoco selfright_app)
endforeach()
