# Writes OUT (a header defining SPA_GIT_REVISION and SPA_BUILD_IDENTITY) from git in SRC,
# rewriting it only when a value changed, so an unchanged tree does not rebuild what
# includes it.
#
# SPA_GIT_REVISION: `git describe --always --dirty`, for a person.
# SPA_BUILD_IDENTITY: what a run's results depend on: the commit, and when the sources that
# shape results (solver/, analysis/, studies/ with the scenario and preset files) differ
# from it, "+" and a hash of that difference (tracked changes and untracked files). Runs
# and cached beds of another identity are not reused.
execute_process(COMMAND git describe --always --dirty --abbrev=10 WORKING_DIRECTORY ${SRC}
                OUTPUT_VARIABLE rev OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT rev)
  set(rev unknown)
endif()
execute_process(COMMAND git rev-parse --short=10 HEAD WORKING_DIRECTORY ${SRC}
                OUTPUT_VARIABLE identity OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT identity)
  set(identity unknown)
endif()
set(shaping solver analysis studies)
execute_process(COMMAND git diff HEAD -- ${shaping} WORKING_DIRECTORY ${SRC} OUTPUT_VARIABLE diff ERROR_QUIET)
execute_process(COMMAND git ls-files --others --exclude-standard -- ${shaping} WORKING_DIRECTORY ${SRC}
                OUTPUT_VARIABLE untracked OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
string(REPLACE "\n" ";" untracked "${untracked}")
foreach(f IN LISTS untracked)
  file(READ ${SRC}/${f} content)
  string(APPEND diff "${f}\n${content}")
endforeach()
if(diff)
  string(SHA256 digest "${diff}")
  string(SUBSTRING ${digest} 0 12 digest)
  set(identity "${identity}+${digest}")
endif()
set(text "#pragma once\n#define SPA_GIT_REVISION \"${rev}\"\n#define SPA_BUILD_IDENTITY \"${identity}\"\n")
if(EXISTS ${OUT})
  file(READ ${OUT} old)
endif()
if(NOT "${old}" STREQUAL "${text}")
  file(WRITE ${OUT} "${text}")
endif()
