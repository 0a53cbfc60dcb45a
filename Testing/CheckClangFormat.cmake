# Every C and C++ source of the tree (*.cxx, *.h, *.cpp, *.c) is formatted as .clang-format
# says: `clang-format --dry-run --Werror` on each, failing with the list of files to format
# (`clang-format -i FILE` fixes one). Build trees inside the source tree are left out: the
# binary directory, and every top-level directory named build* or holding a CMakeCache.txt.
# The style's output depends on clang-format's version: CI uses Debian 12's (14), which
# scripts/install-deps.sh installs.
# -DCLANG_FORMAT=clang-format -DSRC=source dir -DBIN=binary dir
if (NOT CLANG_FORMAT OR NOT EXISTS "${CLANG_FORMAT}")
  message(FATAL_ERROR "clang-format not found (Debian package clang-format; "
    "scripts/install-deps.sh installs it)")
endif ()
if (NOT EXISTS "${SRC}/.clang-format")
  message(FATAL_ERROR "no ${SRC}/.clang-format")
endif ()

set(excluded "${SRC}/.git")
get_filename_component(bin "${BIN}" ABSOLUTE)
list(APPEND excluded "${bin}")
file(GLOB top LIST_DIRECTORIES true "${SRC}/*")
foreach (d IN LISTS top)
  get_filename_component(name "${d}" NAME)
  if (IS_DIRECTORY "${d}" AND (name MATCHES "^build" OR EXISTS "${d}/CMakeCache.txt"))
    list(APPEND excluded "${d}")
  endif ()
endforeach ()

file(GLOB_RECURSE sources "${SRC}/*.cxx" "${SRC}/*.h" "${SRC}/*.cpp" "${SRC}/*.c")
set(checked 0)
set(unformatted)
foreach (f IN LISTS sources)
  set(skip FALSE)
  foreach (x IN LISTS excluded)
    string(FIND "${f}" "${x}/" at)
    if (at EQUAL 0)
      set(skip TRUE)
      break ()
    endif ()
  endforeach ()
  if (skip)
    continue ()
  endif ()
  math(EXPR checked "${checked} + 1")
  execute_process(COMMAND "${CLANG_FORMAT}" --dry-run --Werror --style=file "${f}"
    WORKING_DIRECTORY "${SRC}" RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
  if (NOT rc EQUAL 0)
    file(RELATIVE_PATH rel "${SRC}" "${f}")
    list(APPEND unformatted "${rel}")
  endif ()
endforeach ()

if (checked EQUAL 0)
  message(FATAL_ERROR "no source file found under ${SRC}")
endif ()
list(LENGTH unformatted n)
if (n GREATER 0)
  list(JOIN unformatted "\n  " files)
  message(FATAL_ERROR "${n} of ${checked} files need clang-format (clang-format -i FILE):\n  ${files}")
endif ()
message(STATUS "clang-format: all ${checked} files are formatted")
