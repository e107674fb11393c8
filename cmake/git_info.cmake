# Build-time step (cmake -P): writes OUT, a C++ source defining steerfeel::GitCommit() and
# steerfeel::GitDirty() from `git rev-parse --short HEAD` and `git status --porcelain` in
# SOURCE_DIR. OUT is rewritten only when its text changes, so an unchanged checkout rebuilds
# nothing. Without git, or when SOURCE_DIR is not the top of a git checkout (a tarball, or a
# tarball unpacked inside some other repository), the commit is "" (shown as "commit unknown").
#   cmake -DSOURCE_DIR=... -DOUT=... [-DGIT_EXECUTABLE=...] -P git_info.cmake
set(commit "")
set(dirty false)
if(GIT_EXECUTABLE)
  execute_process(COMMAND "${GIT_EXECUTABLE}" -C "${SOURCE_DIR}" rev-parse --show-toplevel
                  RESULT_VARIABLE rc OUTPUT_VARIABLE top
                  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(rc EQUAL 0)
    file(REAL_PATH "${top}" top)
    file(REAL_PATH "${SOURCE_DIR}" src)
    if(top STREQUAL src)
      execute_process(COMMAND "${GIT_EXECUTABLE}" -C "${SOURCE_DIR}" rev-parse --short HEAD
                      RESULT_VARIABLE rc OUTPUT_VARIABLE head
                      OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
      if(rc EQUAL 0 AND head MATCHES "^[0-9a-f]+$")
        set(commit "${head}")
        # --no-optional-locks: a build must not take the index lock from a concurrent git.
        execute_process(COMMAND "${GIT_EXECUTABLE}" --no-optional-locks -C "${SOURCE_DIR}"
                                status --porcelain
                        RESULT_VARIABLE rc OUTPUT_VARIABLE status ERROR_QUIET)
        if(NOT rc EQUAL 0 OR NOT status STREQUAL "")
          set(dirty true)  # a status we could not read counts as dirty, never as clean
        endif()
      endif()
    endif()
  endif()
endif()

set(text "// Generated at build time by cmake/git_info.cmake; do not edit.
#include \"steerfeel/version.h\"

namespace steerfeel {
const char* GitCommit() { return \"${commit}\"; }
bool GitDirty() { return ${dirty}; }
}  // namespace steerfeel
")
if(EXISTS "${OUT}")
  file(READ "${OUT}" old)
else()
  set(old "")
endif()
if(NOT old STREQUAL text)
  file(WRITE "${OUT}.tmp" "${text}")
  file(RENAME "${OUT}.tmp" "${OUT}")
endif()
