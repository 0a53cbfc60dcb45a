# The exact integration mode through MPI: `mpiexec -n N hybrid-render --integration exact`
# gives the picture of one process rendering exactly, and `--integration sampled` the one of
# one process sampling, within 1/255 (max channel difference), in object order and in hybrid
# mode (every cell large: the large cells sent to the tile owners; the automatic threshold
# is covered by CheckMPI.cmake and by the core test Distributed.ExactModeSamePictureAsOneRank). Small on purpose (CI time): one camera,
# 64x64, 12000 cells.
# -DCLI=hybrid-render -DDIFF=HybridVolumeImageDiff -DMPIEXEC=mpiexec -DN=ranks -DOUT=dir
set(ENV{OMPI_ALLOW_RUN_AS_ROOT} 1)
set(ENV{OMPI_ALLOW_RUN_AS_ROOT_CONFIRM} 1)
set(ENV{OMPI_MCA_rmaps_base_oversubscribe} 1)
file(MAKE_DIRECTORY "${OUT}")
set(common --dataset enzo --cells 12000 --size 64x64 --samples 200 --camera mid-zoom --tf medium)
function(run out)
  execute_process(COMMAND ${ARGN} --output "${OUT}/${out}.png"
    RESULT_VARIABLE rc OUTPUT_VARIABLE o ERROR_VARIABLE e TIMEOUT 120)
  if (NOT rc EQUAL 0)
    message(SEND_ERROR "${out}: exit ${rc}\n${o}\n${e}")
  endif ()
endfunction()
foreach (integration exact sampled)
  run(${integration}-serial "${CLI}" ${common} --integration ${integration})
  foreach (variant "oo|--mode;object-order" "t0|--mode;hybrid;--threshold;0")
    string(REPLACE "|" ";" parts "${variant}")
    list(GET parts 0 tag)
    list(REMOVE_AT parts 0)
    set(name ${integration}-${tag}-${N})
    run(${name} "${MPIEXEC}" -n ${N} --oversubscribe "${CLI}" ${common}
      --integration ${integration} --threads 1 ${parts})
    execute_process(COMMAND "${DIFF}" "${OUT}/${integration}-serial.png" "${OUT}/${name}.png" 1
      RESULT_VARIABLE rc OUTPUT_VARIABLE o ERROR_VARIABLE e)
    message(STATUS "${name} vs one process: ${o}${e}")
    if (NOT rc EQUAL 0)
      message(SEND_ERROR "${name}: ${N} ranks differ from one process by more than 1/255: ${o}${e}")
    endif ()
  endforeach ()
endforeach ()
# The two modes are different pictures of the same scene (200 samples per ray): close, but
# the comparison above would not notice if --integration were ignored.
execute_process(COMMAND "${DIFF}" "${OUT}/exact-serial.png" "${OUT}/sampled-serial.png" 0
  RESULT_VARIABLE rc OUTPUT_VARIABLE o)
if (rc EQUAL 0)
  message(SEND_ERROR "exact and sampled pictures are identical: is --integration honoured? ${o}")
endif ()
