# An abort on one rank of N (hybrid-render --test-abort-rank R: an AbortCheckEvent observer on
# rank R's render window aborts the first frame once the mapper has reported progress):
#   - nobody hangs (each mpiexec has a timeout, and so has the test);
#   - every rank's first frame ends aborted, the aborting rank took far fewer samples than in
#     the whole frame, and every other rank fewer too (told at once, it stopped sampling
#     rather than finishing its step);
#   - the second frame is complete on every rank, with every rank's samples exactly those of
#     a run without the abort, and its picture is that run's (max channel difference 2/255, as
#     CheckMPI.cmake).
# Object order: all the sampling is in the step that the abort interrupts.
# -DCLI=hybrid-render -DDIFF=HybridVolumeImageDiff -DMPIEXEC=mpiexec -DN=ranks -DR=rank
#   -DOUT=dir
set(ENV{OMPI_ALLOW_RUN_AS_ROOT} 1)
set(ENV{OMPI_ALLOW_RUN_AS_ROOT_CONFIRM} 1)
set(ENV{OMPI_MCA_rmaps_base_oversubscribe} 1)
file(MAKE_DIRECTORY "${OUT}")
set(common --dataset enzo --cells 24000 --size 128x128 --samples 16000 --threads 1
  --camera mid-zoom --mode object-order)
execute_process(COMMAND "${MPIEXEC}" -n ${N} --oversubscribe "${CLI}" ${common}
  --output "${OUT}/plain.png" --stats "${OUT}/plain.json"
  RESULT_VARIABLE rc OUTPUT_VARIABLE plain ERROR_VARIABLE e TIMEOUT 120)
if (NOT rc EQUAL 0)
  message(FATAL_ERROR "plain run: exit ${rc}\n${plain}\n${e}")
endif ()
execute_process(COMMAND "${MPIEXEC}" -n ${N} --oversubscribe "${CLI}" ${common} --frames 2
  --test-abort-rank ${R} --output "${OUT}/aborted-then-whole.png"
  RESULT_VARIABLE rc OUTPUT_VARIABLE o ERROR_VARIABLE e TIMEOUT 120)
message(STATUS "${o}")
if (NOT rc EQUAL 0)
  message(FATAL_ERROR "run with an abort on rank ${R}: exit ${rc} (a hang ends in a timeout)\n${o}\n${e}")
endif ()
math(EXPR last "${N} - 1")
foreach (r RANGE ${last})
  foreach (frame_state "1|aborted" "2|complete")
    string(REPLACE "|" ";" fs "${frame_state}")
    list(GET fs 0 frame)
    list(GET fs 1 state)
    if (NOT o MATCHES "frame ${frame}, rank ${r} of ${N}: ${state}, ([0-9]+) samples")
      message(SEND_ERROR "rank ${r}: frame ${frame} is not ${state}")
    endif ()
    set(samples_${frame}_${r} "${CMAKE_MATCH_1}")
  endforeach ()
endforeach ()
file(READ "${OUT}/plain.json" plain_json)
foreach (r RANGE ${last})
  string(JSON plain_samples GET "${plain_json}" per_rank ${r} samples)
  if (NOT samples_2_${r} EQUAL plain_samples)
    message(SEND_ERROR "rank ${r}: the frame after the abort took ${samples_2_${r}} samples, a "
      "run without it ${plain_samples}")
  endif ()
endforeach ()
foreach (r RANGE ${last})
  if (samples_2_${r} GREATER 0 AND NOT samples_1_${r} LESS samples_2_${r})
    message(SEND_ERROR "rank ${r} took all its ${samples_2_${r}} samples in the aborted frame: "
      "it did not stop")
  endif ()
endforeach ()
math(EXPR most "${samples_2_${R}} / 2")
if (NOT samples_1_${R} LESS most)
  message(SEND_ERROR "the aborting rank ${R} took ${samples_1_${R}} samples, the whole frame "
    "${samples_2_${R}}: not far fewer")
endif ()
execute_process(COMMAND "${DIFF}" "${OUT}/plain.png" "${OUT}/aborted-then-whole.png" 2
  RESULT_VARIABLE rc OUTPUT_VARIABLE d ERROR_VARIABLE e)
message(STATUS "the frame after the abort vs a run without: ${d}${e}")
if (NOT rc EQUAL 0)
  message(SEND_ERROR "the frame after the abort is not the picture of a run without it: ${d}${e}")
endif ()
