# template dynamics: hybrid modes, guards, resets, event-locating integrator, ledger, barrier.
add_library(selfright_template STATIC kinematics.cpp contact.cpp guards.cpp isolation.cpp resets.cpp
  budget.cpp simulator.cpp barrier.cpp repeated.cpp)
selfright_include_root(selfright_template dynamics "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(selfright_template PUBLIC selfright_model Eigen3::Eigen Boost::headers
  PRIVATE selfright_warnings selfright_options)
