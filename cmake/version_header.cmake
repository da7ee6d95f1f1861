# Script mode (cmake -P), run by the selfright_version target on every build: writes
# version.h with the commit the sources are at now, so a build after a commit or an edit
# reports that commit (a configure-time value went stale at the next commit). configure_file
# leaves the header untouched when its text is unchanged, so nothing recompiles needlessly.
# Inputs: SRC_DIR, OUT, PROJECT_VERSION, SELFRIGHT_COMPILER, CMAKE_BUILD_TYPE, GIT_EXECUTABLE.
set(SELFRIGHT_GIT_COMMIT "unknown")
if(GIT_EXECUTABLE)
  execute_process(COMMAND "${GIT_EXECUTABLE}" rev-parse HEAD
    WORKING_DIRECTORY "${SRC_DIR}" OUTPUT_VARIABLE _sha
    OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE _rc)
  if(_rc EQUAL 0 AND _sha)
    set(SELFRIGHT_GIT_COMMIT "${_sha}")
    execute_process(COMMAND "${GIT_EXECUTABLE}" status --porcelain --untracked-files=no
      WORKING_DIRECTORY "${SRC_DIR}" OUTPUT_VARIABLE _dirty ERROR_QUIET)
    if(_dirty)
      string(APPEND SELFRIGHT_GIT_COMMIT "-dirty")
    endif()
  endif()
endif()
configure_file("${SRC_DIR}/cmake/version.h.in" "${OUT}" @ONLY)
