# cmake -DSOURCE_DIR=... -DVERSION=... -DTEMPLATE=... -DOUTPUT=... -P write_version.cmake
# Writes OUTPUT from TEMPLATE with VERSION and the git revision of SOURCE_DIR; the file is
# left untouched when neither changed (configure_file compares), so nothing recompiles.
set(VIVFARM_GIT_REVISION "unknown")
find_package(Git QUIET)
if(GIT_FOUND)
  # Only SOURCE_DIR's own repository: a source tree unpacked inside another checkout
  # must not take that checkout's revision.
  execute_process(COMMAND ${GIT_EXECUTABLE} -C ${SOURCE_DIR} rev-parse --show-toplevel
                  OUTPUT_VARIABLE top OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE rc)
  if(rc EQUAL 0)
    file(REAL_PATH "${top}" top)
    file(REAL_PATH "${SOURCE_DIR}" source)
    if(top STREQUAL source)
      execute_process(COMMAND ${GIT_EXECUTABLE} -C ${SOURCE_DIR} describe --always --dirty
                      OUTPUT_VARIABLE described OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET
                      RESULT_VARIABLE rc)
      if(rc EQUAL 0 AND described)
        set(VIVFARM_GIT_REVISION "${described}")
      endif()
    endif()
  endif()
endif()
set(VIVFARM_VERSION "${VERSION}")
configure_file(${TEMPLATE} ${OUTPUT} @ONLY)
