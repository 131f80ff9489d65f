# CI runs exactly the README's test command (.ci/run): the README's command line that runs
# ctest and .ci/run's are the same words, and that ctest fails a run that finds no tests
# (a build whose test discovery found nothing would otherwise pass CI with zero tests).
file(STRINGS "${SOURCE}/README.md" readme REGEX "^    \\./scripts/install-deps\\.sh .* ctest ")
file(STRINGS "${SOURCE}/.ci/run" ci REGEX " ctest ")
list(LENGTH readme n_readme)
list(LENGTH ci n_ci)
if(NOT n_readme EQUAL 1 OR NOT n_ci EQUAL 1)
  message(FATAL_ERROR "expected one ctest command line in each; README.md: ${n_readme}, .ci/run: ${n_ci}")
endif()
string(STRIP "${readme}" readme)
string(STRIP "${ci}" ci)
if(NOT readme STREQUAL ci)
  message(FATAL_ERROR "README.md's test command:\n  ${readme}\n.ci/run's:\n  ${ci}")
endif()
if(NOT ci MATCHES " --no-tests=error ")
  message(FATAL_ERROR "the test command lacks --no-tests=error: ${ci}")
endif()
message(STATUS "CI runs the README's test command: ${ci}")
