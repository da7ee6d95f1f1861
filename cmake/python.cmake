# The Python module (python/): built when Debian's python3-dev and pybind11-dev are installed, in
# every build but the fuzz and MPI ones (a libFuzzer main or an MPI world has no place inside a
# Python process). Its static libraries must then be position-independent, to link into a shared
# module.
set(SELFRIGHT_BUILD_PYTHON OFF)
if(SELFRIGHT_PYTHON AND NOT SELFRIGHT_FUZZ AND NOT SELFRIGHT_MPI)
  # Debian's interpreter, whose python3-numpy and python3-pandas the package uses, before any
  # other python3 on the PATH (pyenv, a virtualenv); -DPython3_EXECUTABLE=... chooses another.
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python3 COMPONENTS Interpreter Development.Module)
  find_package(pybind11 CONFIG QUIET)
  if(Python3_FOUND AND pybind11_FOUND)
    set(SELFRIGHT_BUILD_PYTHON ON)
    set(CMAKE_POSITION_INDEPENDENT_CODE ON)
    message(STATUS "selfright: Python module for ${Python3_EXECUTABLE} (pybind11 ${pybind11_VERSION})")
  else()
    message(STATUS "selfright: no Python module (needs python3-dev and pybind11-dev)")
  endif()
endif()
