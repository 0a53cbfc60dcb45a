# hybrid-render --component: a multi-component array's magnitude (resp. component 1), point
# and cell data, must give the picture of the same mesh with that value precomputed as a
# 1-component array (WriteCLIInputs.py's vectors.vtu). Tolerance 1/255 (max channel
# difference): the mapper sees bit-identical float scalars (magnitudes in double in both) and
# the transfer function spans the same range, so the pictures are expected equal (measured
# 0); 1/255 is the slack for rounding in the blend. The magnitude and component 1 pictures
# must differ by more than 20/255 (the choice reaches the mapper).
# cmake -DCLI=hybrid-render -DDIFF=HybridVolumeImageDiff -DIN=vectors.vtu -DOUT=dir -P CheckCLIComponent.cmake
file(MAKE_DIRECTORY "${OUT}")
set(common --input "${IN}" --size 64x64 --samples 64 --threads 2)
function(render name)
  execute_process(COMMAND "${CLI}" ${common} ${ARGN} --output "${OUT}/${name}.png"
    RESULT_VARIABLE rc OUTPUT_VARIABLE o ERROR_VARIABLE e TIMEOUT 300)
  if (NOT rc EQUAL 0 OR "${e}" MATCHES "ERR|rror")
    message(SEND_ERROR "${name}: exit ${rc}\n${o}\n${e}")
  endif ()
endfunction()
# diff(A B TOLERANCE SAME): SAME=1: within the tolerance; SAME=0: above it.
function(diff a b tol same)
  execute_process(COMMAND "${DIFF}" "${OUT}/${a}.png" "${OUT}/${b}.png" ${tol}
    RESULT_VARIABLE rc OUTPUT_VARIABLE o ERROR_VARIABLE e)
  string(STRIP "${o}${e}" msg)
  message(STATUS "${a} vs ${b}: ${msg}")
  if (same AND NOT rc EQUAL 0)
    message(SEND_ERROR "${a} and ${b} differ by more than ${tol}/255: ${msg}")
  elseif (NOT same AND rc EQUAL 0)
    message(SEND_ERROR "${a} and ${b} differ by no more than ${tol}/255: ${msg}")
  endif ()
endfunction()
render(magnitude --array vel --component magnitude)
render(magnitude-ref --array velmag)
render(component1 --array vel --component 1)
render(component1-ref --array vel1)
render(cell-magnitude --array cvel --cell-data --component magnitude)
render(cell-magnitude-ref --array cvelmag --cell-data)
diff(magnitude magnitude-ref 1 1)
diff(component1 component1-ref 1 1)
diff(cell-magnitude cell-magnitude-ref 1 1)
diff(magnitude component1 20 0)
