# Writes lib/core/Version.hpp.in to OUT with the project VERSION and the git revision of SOURCE_DIR ("+changes"
# when tracked files differ from that commit); configure_file leaves OUT untouched when its text is the same.
#   cmake -DSOURCE_DIR=... -DVERSION=... -DIN=... -DOUT=... -P writeVersion.cmake
execute_process(COMMAND git rev-parse --short HEAD WORKING_DIRECTORY ${SOURCE_DIR}
                OUTPUT_VARIABLE MMPS_GIT_REVISION OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT MMPS_GIT_REVISION)
  set(MMPS_GIT_REVISION "unknown")
else()
  execute_process(COMMAND git status --porcelain --untracked-files=no WORKING_DIRECTORY ${SOURCE_DIR}
                  OUTPUT_VARIABLE changes OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(changes)
    set(MMPS_GIT_REVISION "${MMPS_GIT_REVISION}+changes")
  endif()
endif()
set(PROJECT_VERSION ${VERSION})
configure_file(${IN} ${OUT} @ONLY)
