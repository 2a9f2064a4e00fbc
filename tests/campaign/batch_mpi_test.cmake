# MPI scale-out of `interceptsim batch` (issue 6, acceptance 2): the same runs.csv, summary.json
# and traces without mpirun, on one rank and on two; --resume on two ranks; input errors on two
# ranks exit 2 with one message.
#
#   cmake -DCLI=<interceptsim> -DMPIEXEC=<mpiexec> -DNP_FLAG=-n -DSCENARIO=<yaml> -DBAD=<yaml>
#         -DWORK=<dir> -DMODE=ranks|resume|errors -P batch_mpi_test.cmake
cmake_minimum_required(VERSION 3.20)

foreach(v CLI MPIEXEC NP_FLAG SCENARIO WORK MODE)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "batch_mpi_test: -D${v}=... missing")
  endif()
endforeach()

# Open MPI refuses root without these, and two ranks need two slots on a one-core runner.
set(ENV{OMPI_ALLOW_RUN_AS_ROOT} 1)
set(ENV{OMPI_ALLOW_RUN_AS_ROOT_CONFIRM} 1)
set(ENV{OMPI_MCA_rmaps_base_oversubscribe} 1)

set(RUNS 7)  # odd: the two ranks get 4 and 3 runs
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})

# Runs `interceptsim batch` (under `mpiexec -n NP` when NP > 0); sets <out>_rc and <out>_log.
function(batch out np)
  set(cmd ${CLI} batch ${ARGN})
  if(np GREATER 0)
    set(cmd ${MPIEXEC} ${NP_FLAG} ${np} ${cmd})
  endif()
  execute_process(COMMAND ${cmd} RESULT_VARIABLE rc OUTPUT_VARIABLE o ERROR_VARIABLE e TIMEOUT 120)
  set(${out}_rc "${rc}" PARENT_SCOPE)
  set(${out}_log "${o}${e}" PARENT_SCOPE)
endfunction()

function(expect_ok name)
  if(NOT "${${name}_rc}" STREQUAL "0")
    message(FATAL_ERROR "${name}: exit ${${name}_rc}\n${${name}_log}")
  endif()
endfunction()

# Byte-for-byte equality of two files.
function(expect_same_file a b)
  if(NOT EXISTS ${a} OR NOT EXISTS ${b})
    message(FATAL_ERROR "missing: ${a} or ${b}")
  endif()
  execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${a} ${b} RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "differ: ${a} and ${b}")
  endif()
endfunction()

# The same runs.csv, summary.json and traces/ (same names, same bytes).
function(expect_same_results a b)
  expect_same_file(${a}/runs.csv ${b}/runs.csv)
  expect_same_file(${a}/summary.json ${b}/summary.json)
  file(GLOB ta RELATIVE ${a}/traces ${a}/traces/*)
  file(GLOB tb RELATIVE ${b}/traces ${b}/traces/*)
  list(SORT ta)
  list(SORT tb)
  list(LENGTH ta n)
  if(NOT n EQUAL RUNS OR NOT "${ta}" STREQUAL "${tb}")
    message(FATAL_ERROR "traces differ: ${a}: ${ta}; ${b}: ${tb}")
  endif()
  foreach(t ${ta})
    expect_same_file(${a}/traces/${t} ${b}/traces/${t})
  endforeach()
endfunction()

# The number of error lines the ranks printed (messages may hold ';', so no list of matches).
function(count_errors out log)
  set(n 0)
  string(FIND "${log}" "interceptsim: error: " i)
  while(i GREATER -1)
    math(EXPR n "${n} + 1")
    math(EXPR i "${i} + 1")
    string(SUBSTRING "${log}" ${i} -1 log)
    string(FIND "${log}" "interceptsim: error: " i)
  endwhile()
  set(${out} ${n} PARENT_SCOPE)
endfunction()

set(common ${SCENARIO} --runs ${RUNS} --jobs 1 --no-progress)
# The reference: one process, no MPI.
batch(ref 0 ${common} --out ${WORK}/ref)
expect_ok(ref)
file(READ ${WORK}/ref/runs.csv csv)
string(REGEX MATCHALL "\n" newlines "${csv}")
list(LENGTH newlines n)
math(EXPR want "${RUNS} + 1")
if(NOT n EQUAL want)
  message(FATAL_ERROR "ref/runs.csv: ${n} lines, expected ${want}")
endif()

if(MODE STREQUAL "ranks")
  batch(np1 1 ${common} --out ${WORK}/np1)
  expect_ok(np1)
  batch(np2 2 ${common} --out ${WORK}/np2)
  expect_ok(np2)
  expect_same_results(${WORK}/ref ${WORK}/np1)
  expect_same_results(${WORK}/ref ${WORK}/np2)
  # Rank 0 alone prints the summary line.
  string(REGEX MATCHALL "batch: ${RUNS} runs" lines "${np2_log}")
  list(LENGTH lines n)
  if(NOT n EQUAL 1)
    message(FATAL_ERROR "np2: ${n} summary lines, expected 1:\n${np2_log}")
  endif()

elseif(MODE STREQUAL "resume")
  # An interrupted campaign: the header, three finished rows and half of the fourth.
  file(READ ${WORK}/ref/runs.csv csv)
  set(pos 0)
  foreach(i RANGE 3)
    string(SUBSTRING "${csv}" ${pos} -1 rest)
    string(FIND "${rest}" "\n" nl)
    math(EXPR pos "${pos} + ${nl} + 1")
  endforeach()
  string(SUBSTRING "${csv}" 0 ${pos} kept)
  string(SUBSTRING "${csv}" ${pos} 20 cut_row)
  file(MAKE_DIRECTORY ${WORK}/cut/traces)
  file(WRITE ${WORK}/cut/runs.csv "${kept}${cut_row}")
  file(COPY ${WORK}/ref/scenario.resolved.yaml DESTINATION ${WORK}/cut)  # written before runs.csv
  foreach(i 0 1 2)
    file(COPY ${WORK}/ref/traces/run_0000${i}.csv DESTINATION ${WORK}/cut/traces)
  endforeach()
  batch(resume 2 ${common} --resume --out ${WORK}/cut)
  expect_ok(resume)
  expect_same_results(${WORK}/ref ${WORK}/cut)

elseif(MODE STREQUAL "errors")
  # The output folder holds a campaign and --resume is not given: exit 2, one message, the
  # folder untouched.
  file(READ ${WORK}/ref/runs.csv before)
  batch(exists 2 ${common} --out ${WORK}/ref)
  if(NOT "${exists_rc}" STREQUAL "2")
    message(FATAL_ERROR "existing --out on 2 ranks: exit ${exists_rc}, expected 2\n${exists_log}")
  endif()
  count_errors(n "${exists_log}")
  # The ranks' and mpiexec's output share the log and may interleave mid-line (mpiexec's notice
  # of the non-zero exit has been seen between "interceptsim: error:" and the reason), so the
  # reason is looked for anywhere, the count of messages is what says "once".
  if(NOT n EQUAL 1 OR NOT exists_log MATCHES "runs.csv: exists;[ \n]*pass --resume")
    message(FATAL_ERROR "existing --out on 2 ranks: ${n} error messages, expected 1:\n${exists_log}")
  endif()
  file(READ ${WORK}/ref/runs.csv after)
  if(NOT before STREQUAL after)
    message(FATAL_ERROR "existing --out on 2 ranks: runs.csv was changed")
  endif()
  # A bad distribution: exit 2 naming the key, once, and nothing written.
  if(DEFINED BAD)
    batch(bad 2 ${BAD} --no-progress --out ${WORK}/bad)
    if(NOT "${bad_rc}" STREQUAL "2")
      message(FATAL_ERROR "bad distribution on 2 ranks: exit ${bad_rc}, expected 2\n${bad_log}")
    endif()
    count_errors(n "${bad_log}")
    if(NOT n EQUAL 1 OR NOT bad_log MATCHES "uniform low 8 is above high -8"
       OR EXISTS ${WORK}/bad)
      message(FATAL_ERROR "bad distribution on 2 ranks: ${n} messages (expected 1), or output written:\n${bad_log}")
    endif()
  endif()

else()
  message(FATAL_ERROR "batch_mpi_test: unknown MODE ${MODE}")
endif()
message(STATUS "batch_mpi_test ${MODE}: ok")
