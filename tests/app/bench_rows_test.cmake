# `bench --rows`: the families asked for and no other (bubbles alone needs no bed), and an
# unknown family refused with exit 2 and the list of known ones.
execute_process(COMMAND ${BENCH} --rows bubbles --bed-cache ${WORK}/bench_rows_test
                RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT status EQUAL 0 OR NOT out MATCHES "^bench=bubbles snapshots=50 [^\n]*\n$")
  message(FATAL_ERROR "--rows bubbles: exit ${status}, expected one bench=bubbles row and nothing else:\n${out}${err}")
endif()
if(EXISTS ${WORK}/bench_rows_test)
  message(FATAL_ERROR "--rows bubbles poured a bed into ${WORK}/bench_rows_test")
endif()
execute_process(COMMAND ${BENCH} --rows bubbles,nope RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT status EQUAL 2 OR NOT err MATCHES "no family 'nope' \\(known: dem, bubbles, spa, cfd, nightly\\)" OR out MATCHES "bench=")
  message(FATAL_ERROR "--rows bubbles,nope: exit ${status}, expected 2, no rows, and the known families:\n${out}${err}")
endif()
