# Writes the code-version header at every build (not only at configure time), so the version
# each run records is that of the code it ran. Rewrites the file only when the text changes,
# so an unchanged version rebuilds nothing. Called by the furrow_version target:
#   cmake -DSOURCE_DIR=... -DOUT=... -DPROJECT_VERSION=... -P cmake/write_version.cmake
execute_process(COMMAND git describe --always --dirty --tags WORKING_DIRECTORY ${SOURCE_DIR}
                OUTPUT_VARIABLE FURROW_GIT_VERSION OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT FURROW_GIT_VERSION)
  set(FURROW_GIT_VERSION "unknown")
endif()
configure_file(${SOURCE_DIR}/app/version.h.in ${OUT}.tmp @ONLY)
file(COPY_FILE ${OUT}.tmp ${OUT} ONLY_IF_DIFFERENT)
file(REMOVE ${OUT}.tmp)
