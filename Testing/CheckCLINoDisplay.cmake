# hybrid-render with no X server: DISPLAY (and XAUTHORITY) unset, as on a cluster node. The
# hybrid mapper renders without a window (vtkHybridUnstructuredVolumeMapper::RenderImage), so
# the run must succeed and write the picture of the OpenGL path: the scene of
# TestRegressionImages' zoom-out baseline (the same source, transfer function, camera and
# background), within its tolerance of 2/255 (measured: 0/255; the CLI composes the image over
# the background with the bytes and the rounding of the OpenGL blend, HvrImageOutput.h).
# With MPIEXEC, also on N ranks.
# cmake -DCLI=hybrid-render -DDIFF=HybridVolumeImageDiff -DBASELINE=... -DOUT=dir [-DMPIEXEC=... -DN=2] -P
set(_scene --dataset enzo --cells 100000 --tf dense --size 240x200 --samples 400
  --unit-distance 0.02 --background 0.1,0.1,0.15 --camera zoom-out --threads 2)
set(_launch "${CLI}")
set(_png "${OUT}/no-display-1.png")
if (MPIEXEC)
  set(_launch "${MPIEXEC}" -n ${N} --oversubscribe "${CLI}")
  set(_png "${OUT}/no-display-${N}.png")
  list(APPEND _scene --threads 1)
endif ()
file(REMOVE "${_png}")
execute_process(COMMAND "${CMAKE_COMMAND}" -E env --unset=DISPLAY --unset=XAUTHORITY
    --unset=WAYLAND_DISPLAY ${_launch} ${_scene} --output "${_png}"
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if (NOT rc EQUAL 0)
  message(FATAL_ERROR "hybrid-render without DISPLAY: exit ${rc}\n${out}\n${err}")
endif ()
if (err MATCHES "X server|DISPLAY")
  message(FATAL_ERROR "hybrid-render without DISPLAY complained about X:\n${err}")
endif ()
if (NOT EXISTS "${_png}")
  message(FATAL_ERROR "hybrid-render without DISPLAY wrote no image\n${out}")
endif ()
execute_process(COMMAND "${DIFF}" "${_png}" "${BASELINE}" 2 RESULT_VARIABLE drc
  OUTPUT_VARIABLE dout ERROR_VARIABLE derr)
message(STATUS "${dout}${derr}")
if (NOT drc EQUAL 0)
  message(FATAL_ERROR "the picture rendered without DISPLAY differs from ${BASELINE}")
endif ()
