# The selfright Python package: _selfright (pybind11) over the same libraries the command line
# links, and the pure-Python layer (selfright/__init__.py) that types its tables for pandas.
# Built into build/<preset>/python/selfright, importable with PYTHONPATH=build/<preset>/python;
# `cmake --install` puts it in PREFIX/lib/python3.X/dist-packages (on Debian python3's path for
# PREFIX /usr/local).
pybind11_add_module(_selfright MODULE module.cpp)
target_link_libraries(_selfright PRIVATE selfright_app selfright_warnings selfright_options)
set(SELFRIGHT_PYTHON_PACKAGE "${PROJECT_BINARY_DIR}/python/selfright")
set_target_properties(_selfright PROPERTIES LIBRARY_OUTPUT_DIRECTORY "${SELFRIGHT_PYTHON_PACKAGE}")
configure_file(selfright/__init__.py "${SELFRIGHT_PYTHON_PACKAGE}/__init__.py" COPYONLY)

set(SELFRIGHT_PYTHON_INSTALL_DIR
  "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages/selfright"
  CACHE STRING "where cmake --install puts the selfright package, under the prefix")
install(TARGETS _selfright LIBRARY DESTINATION "${SELFRIGHT_PYTHON_INSTALL_DIR}")
install(FILES selfright/__init__.py DESTINATION "${SELFRIGHT_PYTHON_INSTALL_DIR}")
