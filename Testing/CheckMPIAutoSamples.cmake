# Automatic samples on 2 MPI ranks against one process: the pilot frames and the root's choice
# are collective (no hang, exit 0 on every rank), the choice is the one a single process makes
# of the same scene, and every rank samples the chosen depths: the 2-rank picture is the
# serial picture at the samples per ray the 2-rank run reports.
#  - both runs exit 0 and report the target error as their bound;
#  - the 2-rank choice S2 is within 2% of the serial one (measured 298 vs 299: the pilots'
#    errors agree to 0.3%, their partials being composited across the ranks);
#  - the 2-rank float image (--float-image, before 8-bit rounding) equals a serial render at
#    --samples S2 within 0.05/255 (measured 0.005/255; S2 +- 1 differ by 1.8-1.9/255, so a
#    rank sampling other depths fails);
#  - the second frame reused the choice, the summary line says "S2 samples per ray (auto:
#    target error)", and both ranks took samples.
# -DCLI=hybrid-render -DDIFF=HybridVolumeImageDiff -DMPIEXEC=mpiexec -DOUT=dir
set(ENV{OMPI_ALLOW_RUN_AS_ROOT} 1)
set(ENV{OMPI_ALLOW_RUN_AS_ROOT_CONFIRM} 1)
file(MAKE_DIRECTORY "${OUT}")
set(scene --dataset enzo --cells 20000 --size 128x128 --threads 1)

function(run tag)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE o ERROR_VARIABLE e
    TIMEOUT 240)
  if (NOT rc EQUAL 0)
    message(FATAL_ERROR "${tag}: exit ${rc}\n${o}\n${e}")
  endif ()
  set(out_${tag} "${o}" PARENT_SCOPE)
endfunction()

run(serial "${CLI}" ${scene} --samples auto --frames 2 --stats "${OUT}/auto-1.json"
  --float-image "${OUT}/auto-1.raw")
run(two "${MPIEXEC}" -n 2 "${CLI}" ${scene} --samples auto --frames 2
  --stats "${OUT}/auto-2.json" --float-image "${OUT}/auto-2.raw")
foreach (n 1 2)
  file(READ "${OUT}/auto-${n}.json" j${n})
  string(JSON s${n} GET "${j${n}}" samples_per_ray)
  string(JSON bound${n} GET "${j${n}}" samples_auto bound)
  string(JSON reused${n} GET "${j${n}}" samples_auto reused)
  string(JSON ranks${n} GET "${j${n}}" ranks)
  message(STATUS "${n} rank(s): ${s${n}} samples per ray (${bound${n}}), reused ${reused${n}}")
  if (NOT bound${n} STREQUAL "target error" OR NOT reused${n} OR NOT ranks${n} EQUAL n)
    message(SEND_ERROR "${n} rank(s): bound '${bound${n}}', reused ${reused${n}}, ranks ${ranks${n}}")
  endif ()
endforeach ()
math(EXPR gap "${s2} - ${s1}")
string(REPLACE "-" "" gap "${gap}")
math(EXPR allowed "(${s1} + 49) / 50") # 2%
if (gap GREATER allowed)
  message(SEND_ERROR "2 ranks chose ${s2} samples per ray, one process ${s1} (allowed +-${allowed})")
endif ()
if (NOT out_two MATCHES "${s2} samples per ray \\(auto: target error\\)")
  message(SEND_ERROR "the 2-rank summary does not say '${s2} samples per ray (auto: target error)':\n${out_two}")
endif ()
string(JSON nper LENGTH "${j2}" per_rank)
foreach (r RANGE 1)
  string(JSON rs ERROR_VARIABLE err GET "${j2}" per_rank ${r} samples)
  if (err OR nper LESS 2 OR NOT rs GREATER 0)
    message(SEND_ERROR "rank ${r} took ${rs} samples (${err})")
  endif ()
endforeach ()
run(fixed "${CLI}" ${scene} --samples ${s2} --float-image "${OUT}/fixed-${s2}.raw")
execute_process(COMMAND "${DIFF}" --float "${OUT}/auto-2.raw" "${OUT}/fixed-${s2}.raw" 0.05
  RESULT_VARIABLE rc OUTPUT_VARIABLE o ERROR_VARIABLE e)
message(STATUS "2 ranks (auto) vs one process at --samples ${s2}: ${o}${e}")
if (NOT rc EQUAL 0)
  message(SEND_ERROR "the 2-rank automatic picture is not the serial one at ${s2} samples: ${o}${e}")
endif ()
