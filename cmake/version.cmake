# Writes the engine's version source with the current git commit (run at every build, so a cube
# never carries the commit of an older build; the file is rewritten only when it changes).
# Inputs: SOURCE_DIR, INPUT (version.cpp.in), OUTPUT, PROJECT_VERSION.
execute_process(COMMAND git rev-parse --short=12 HEAD
  WORKING_DIRECTORY ${SOURCE_DIR} OUTPUT_VARIABLE GUIDEWAY_GIT_COMMIT
  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE rev_result)
if(NOT rev_result EQUAL 0 OR NOT GUIDEWAY_GIT_COMMIT)
  set(GUIDEWAY_GIT_COMMIT "unknown")
else()
  execute_process(COMMAND git status --porcelain --untracked-files=no
    WORKING_DIRECTORY ${SOURCE_DIR} OUTPUT_VARIABLE dirty ERROR_QUIET)
  if(dirty)
    set(GUIDEWAY_GIT_COMMIT "${GUIDEWAY_GIT_COMMIT}-dirty")
  endif()
endif()
configure_file(${INPUT} ${OUTPUT} @ONLY)
