# template dynamics: hybrid modes, guards, resets, event-locating integrator, ledger, barrier.
add_library(selfright_template STATIC kinematics.cpp contact.cpp simulator.cpp barrier.cpp)
target_include_directories(selfright_template PUBLIC "${PROJECT_SOURCE_DIR}/template")
target_link_libraries(selfright_template PUBLIC selfright_model Eigen3::Eigen Boost::headers
  PRIVATE selfright_warnings selfright_options)
