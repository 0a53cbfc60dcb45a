# Redistribution of unbalanced pieces (the mapper's Redistribute, hybrid-render
# --redistribute) on N ranks through MPI. One file with every cell on rank 0 (--split none):
# - when-unbalanced (the default) redistributes in the first frame (imbalance N before; after
#   it every rank holds cells, the most on a rank <= 1.25 x the mean: the k-d tree balances
#   cell centres, measured 1.00 on 2 ranks and 1.03 on 3, where it cuts 64 regions), keeps the result in the second frame (this_frame
#   false, no time spent), and gives the serial picture within 1/255;
# - never leaves the cells on rank 0 (the other ranks render none), same picture;
# - a balanced spatial split is not redistributed by when-unbalanced, but is by always.
# -DCLI=hybrid-render -DDIFF=HybridVolumeImageDiff -DMPIEXEC=mpiexec -DN=ranks -DOUT=dir
#   -DMESH=mesh.vtu
set(ENV{OMPI_ALLOW_RUN_AS_ROOT} 1)
set(ENV{OMPI_ALLOW_RUN_AS_ROOT_CONFIRM} 1)
file(MAKE_DIRECTORY "${OUT}")
set(scene --input "${MESH}" --size 96x80 --samples 128 --camera mid-zoom)
execute_process(COMMAND "${CLI}" ${scene} --output "${OUT}/serial.png"
  RESULT_VARIABLE rc OUTPUT_VARIABLE o ERROR_VARIABLE e)
if (NOT rc EQUAL 0)
  message(FATAL_ERROR "serial: exit ${rc}\n${o}\n${e}")
endif ()

# run(name expect_redistributed expect_rank1_empty flags...)
function(run name redistributed rank1_empty)
  execute_process(COMMAND "${MPIEXEC}" -n ${N} --oversubscribe "${CLI}" ${scene} --threads 1
    --frames 2 ${ARGN} --output "${OUT}/${name}.png" --stats "${OUT}/${name}.json"
    RESULT_VARIABLE rc OUTPUT_VARIABLE o ERROR_VARIABLE e TIMEOUT 120)
  if (NOT rc EQUAL 0)
    message(SEND_ERROR "${name}: exit ${rc}\n${o}\n${e}")
    return()
  endif ()
  file(READ "${OUT}/${name}.json" j)
  string(JSON r GET "${j}" redistribution redistributed)
  string(JSON again GET "${j}" redistribution this_frame)
  string(JSON secs GET "${j}" redistribution seconds)
  string(JSON before GET "${j}" redistribution imbalance_before)
  string(JSON after GET "${j}" redistribution imbalance_after)
  message(STATUS "${name}: redistributed ${r}, imbalance ${before} -> ${after}")
  if ((r AND NOT redistributed) OR (NOT r AND redistributed))
    message(SEND_ERROR "${name}: redistributed is ${r}, expected ${redistributed}")
  endif ()
  # The second frame (the one reported) keeps what the first did.
  if (NOT again STREQUAL "OFF" OR NOT secs EQUAL 0)
    message(SEND_ERROR "${name}: the second frame redistributed again (this_frame ${again}, ${secs} s)")
  endif ()
  string(JSON ranks LENGTH "${j}" per_rank)
  math(EXPR last "${ranks} - 1")
  set(most 0)
  set(sum 0)
  foreach (k RANGE ${last})
    string(JSON c GET "${j}" per_rank ${k} cells total)
    math(EXPR sum "${sum} + ${c}")
    if (c GREATER most)
      set(most ${c})
    endif ()
    if (k EQUAL 1)
      set(c1 ${c})
    endif ()
  endforeach ()
  if (rank1_empty AND NOT c1 EQUAL 0)
    message(SEND_ERROR "${name}: rank 1 renders ${c1} cells, expected none")
  endif ()
  if (redistributed)
    # most <= 1.25 x mean, in integers: 4 * most * ranks <= 5 * sum
    math(EXPR lhs "4 * ${most} * ${ranks}")
    math(EXPR rhs "5 * ${sum}")
    if (lhs GREATER rhs OR c1 EQUAL 0)
      message(SEND_ERROR "${name}: unbalanced after redistribution: ${most} of ${sum} cells on one rank")
    endif ()
  endif ()
  execute_process(COMMAND "${DIFF}" "${OUT}/serial.png" "${OUT}/${name}.png" 1
    RESULT_VARIABLE drc OUTPUT_VARIABLE dout ERROR_VARIABLE derr)
  message(STATUS "${name} vs one process: ${dout}${derr}")
  if (NOT drc EQUAL 0)
    message(SEND_ERROR "${name}: the picture differs from one process")
  endif ()
endfunction()

run(unbalanced-default true false --split none)
run(unbalanced-never false true --split none --redistribute never)
run(balanced-default false false)
run(balanced-always true false --redistribute always)
