# Runs one libFuzzer binary for a bounded time on a copy of its seed corpus and prints
# the number of executions it reached. Time: $ENV{IMC_FUZZ_SECONDS}, default 10.
#   cmake -DFUZZER=path -DSEEDS=dir -DWORK=dir -P run_fuzzer.cmake
set(seconds 10)
if(DEFINED ENV{IMC_FUZZ_SECONDS} AND NOT "$ENV{IMC_FUZZ_SECONDS}" STREQUAL "")
  set(seconds $ENV{IMC_FUZZ_SECONDS})
endif()
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK}/corpus ${WORK}/artifacts)
file(COPY ${SEEDS}/ DESTINATION ${WORK}/corpus)
execute_process(
  COMMAND ${FUZZER} -max_total_time=${seconds} -rss_limit_mb=2048 -print_final_stats=1
          -artifact_prefix=${WORK}/artifacts/ ${WORK}/corpus
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
string(REGEX MATCH "stat::number_of_executed_units: *[0-9]+" execs "${err}")
string(REGEX MATCH "[0-9]+$" execs "${execs}")
get_filename_component(name ${FUZZER} NAME)
message(STATUS "${name}: ${execs} executions in ${seconds} s")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${name} failed (exit ${rc}); crash input under ${WORK}/artifacts\n${err}")
endif()
