# The application: engine dispatch, variants, sweeps on worker processes, results folders, resume,
# shards, MPI, the experiment commands (a library, so tests can drive it) and the selfright
# executable, whose main.cpp only parses the command line.
add_library(selfright_app STATIC engine_registry.cpp variants.cpp convergence.cpp sweep.cpp run_rows.cpp
  output_folder.cpp finish_run.cpp run_job.cpp merge_job.cpp
  analysis_commands.cpp experiments.cpp trial_view.cpp explain_stage.cpp validity.cpp)
selfright_include_root(selfright_app app "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(selfright_app
  PUBLIC selfright_experiment selfright_template selfright_bullet_anchor selfright_mujoco_anchor
    selfright_compare selfright_render selfright_model nlohmann_json::nlohmann_json
  PRIVATE CLI11::CLI11 Boost::headers selfright_generated selfright_warnings selfright_options)

# The cluster layer: MPI (Debian's OpenMPI) only with SELFRIGHT_MPI=ON; otherwise a world of one.
if(SELFRIGHT_MPI)
  target_sources(selfright_app PRIVATE cluster_mpi.cpp)
  target_link_libraries(selfright_app PRIVATE MPI::MPI_CXX)
else()
  target_sources(selfright_app PRIVATE cluster_serial.cpp)
endif()

add_executable(selfright main.cpp)
target_link_libraries(selfright PRIVATE selfright_app CLI11::CLI11 selfright_generated
  selfright_warnings selfright_options)
set_target_properties(selfright PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}")
