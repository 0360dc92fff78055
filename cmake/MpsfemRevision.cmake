# Writes OUT (a header defining MPSFEM_REVISION) from `git describe --always --dirty` in SOURCE_DIR,
# at every build, rewriting it only when the revision changed (so a build after a commit, or after
# an edit that makes the tree dirty, names the code it was built from; checkpoints and finished
# runs are matched against it on --restart).
set(revision "unknown")
find_package(Git QUIET)
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} -C ${SOURCE_DIR} describe --always --dirty
                  OUTPUT_VARIABLE revision OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(NOT revision)
    set(revision "unknown")
  endif()
endif()
set(text "#pragma once\n#define MPSFEM_REVISION \"${revision}\"\n")
if(EXISTS ${OUT})
  file(READ ${OUT} old)
endif()
if(NOT "${old}" STREQUAL "${text}")
  file(WRITE ${OUT} "${text}")
endif()
