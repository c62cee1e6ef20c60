# Writes OUT (a header with the source checkout's commit, "-dirty" when the tree has changes,
# "" outside a git checkout), only when it changed: run at every build, so a summary never
# names a stale commit, and only the file that includes it recompiles.
#   cmake -DSRC=<source dir> -DOUT=<header> -P git_commit.cmake
set(commit "")
find_program(GIT git)
if(GIT AND EXISTS "${SRC}/.git")
  execute_process(COMMAND ${GIT} -C "${SRC}" rev-parse HEAD OUTPUT_VARIABLE commit
                  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    set(commit "")
  else()
    execute_process(COMMAND ${GIT} -C "${SRC}" status --porcelain --untracked-files=no
                    OUTPUT_VARIABLE changes OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
    if(changes)
      string(APPEND commit "-dirty")
    endif()
  endif()
endif()
set(text "#pragma once\n// generated at build time by cmake/git_commit.cmake: do not edit\nnamespace gearilc {\ninline constexpr const char* kGitCommit = \"${commit}\";\n}\n")
if(EXISTS "${OUT}")
  file(READ "${OUT}" old)
endif()
if(NOT old STREQUAL text)
  file(WRITE "${OUT}" "${text}")
endif()
