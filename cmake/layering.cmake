# Include roots that keep the layering one-way. Each library is seen by its dependents through a
# folder of its own in the build tree, holding one link to its sources: selfright_model's root
# holds model -> template/model, so `#include "model/experiment.h"` resolves only in targets that
# link selfright_model. A header of a library a target does not link is not found at all, so a
# stray arrow fails to compile instead of linking by accident (docs/architecture.md).
function(selfright_include_root target name source_dir)
  set(root "${PROJECT_BINARY_DIR}/include/${target}")
  file(MAKE_DIRECTORY "${root}")
  if(NOT EXISTS "${root}/${name}")
    file(CREATE_LINK "${source_dir}" "${root}/${name}" SYMBOLIC)
  endif()
  get_target_property(type ${target} TYPE)
  if(type STREQUAL "INTERFACE_LIBRARY")
    target_include_directories(${target} INTERFACE "${root}")
  else()
    target_include_directories(${target} PUBLIC "${root}")
  endif()
endfunction()
