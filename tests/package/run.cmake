# Installs the build tree into a private prefix, then configures, builds and runs the outside
# project of this folder twice: a core consumer (find_package(grft), grft::core and grft::dem)
# with CGAL, GMP, MPFR and Boost hidden from CMake, as on a machine without libcgal-dev, and a
# mesh consumer (find_package(grft COMPONENTS mesh)) when the build has grft::mesh.
file(REMOVE_RECURSE ${WORK_DIR})
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${WORK_DIR}/prefix
                RESULT_VARIABLE rc OUTPUT_QUIET)
if(rc)
  message(FATAL_ERROR "cmake --install failed (${rc})")
endif()
set(consumers core)
if(HAVE_MESH)
  list(APPEND consumers mesh)
endif()
if(HAVE_MUJOCO)
  list(APPEND consumers mujoco)
endif()
foreach(kind IN LISTS consumers)
  set(hide)
  if(kind STREQUAL "core")
    set(hide -DCMAKE_DISABLE_FIND_PACKAGE_CGAL=ON -DCMAKE_DISABLE_FIND_PACKAGE_GMP=ON
             -DCMAKE_DISABLE_FIND_PACKAGE_MPFR=ON -DCMAKE_DISABLE_FIND_PACKAGE_Boost=ON)
  endif()
  set(dir ${WORK_DIR}/build-${kind})
  execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE_DIR} -B ${dir} -DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix
                  -DCMAKE_BUILD_TYPE=Release -DGRFT_CONSUMER=${kind} ${hide}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(rc)
    message(FATAL_ERROR "configuring the ${kind} consumer failed:\n${out}\n${err}")
  endif()
  execute_process(COMMAND ${CMAKE_COMMAND} --build ${dir} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(rc)
    message(FATAL_ERROR "building the ${kind} consumer failed:\n${out}\n${err}")
  endif()
  execute_process(COMMAND ${dir}/consumer WORKING_DIRECTORY ${dir} RESULT_VARIABLE rc)
  if(rc)
    message(FATAL_ERROR "the ${kind} consumer ran but its check failed (exit ${rc})")
  endif()
  message(STATUS "find_package(grft) ${kind} consumer built and passed")
endforeach()

# A C program through pkg-config (grft-c), with no CGAL, GMP or MPFR on its link line.
find_program(PKG_CONFIG pkg-config)
find_program(CC_PROGRAM NAMES cc gcc)
if(PKG_CONFIG AND CC_PROGRAM)
  set(ENV{PKG_CONFIG_PATH} ${WORK_DIR}/prefix/lib/pkgconfig)
  execute_process(COMMAND ${PKG_CONFIG} --cflags --libs grft-c OUTPUT_VARIABLE flags RESULT_VARIABLE rc
                  OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(rc)
    message(FATAL_ERROR "pkg-config grft-c failed (${rc})")
  endif()
  if(flags MATCHES "gmp|mpfr|grft_mesh|CGAL|boost")
    message(FATAL_ERROR "pkg-config grft-c names a mesh library: ${flags}")
  endif()
  separate_arguments(flag_list UNIX_COMMAND "${flags}")
  execute_process(COMMAND ${CC_PROGRAM} -std=c11 ${SOURCE_DIR}/c_main.c ${flag_list} -o ${WORK_DIR}/c_consumer
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(rc)
    message(FATAL_ERROR "compiling the C consumer with `pkg-config grft-c` (${flags}) failed:\n${out}\n${err}")
  endif()
  execute_process(COMMAND ${WORK_DIR}/c_consumer RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(rc)
    message(FATAL_ERROR "the C consumer failed (exit ${rc}):\n${out}\n${err}")
  endif()
  message(STATUS "C consumer through pkg-config (${flags}): ${out}")
else()
  message(STATUS "no pkg-config or cc: the C consumer is not tried")
endif()

# A prefix moved after install: its command and its Python module find the shipped data in the
# moved share/grft, by name, relative to themselves. A table that only the moved prefix holds
# (copied in after the move) proves the copy came from there and not the source tree.
file(RENAME ${WORK_DIR}/prefix ${WORK_DIR}/moved)
file(COPY_FILE ${WORK_DIR}/moved/share/grft/tables/wedge_ding2011.csv
     ${WORK_DIR}/moved/share/grft/tables/only_in_the_moved_prefix.csv)
if(EXISTS ${WORK_DIR}/moved/bin/grft)
  execute_process(COMMAND ${WORK_DIR}/moved/bin/grft table show tables/only_in_the_moved_prefix.csv
                  WORKING_DIRECTORY ${WORK_DIR} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(rc)
    message(FATAL_ERROR "the moved prefix's grft did not find its shipped data by name:\n${out}\n${err}")
  endif()
  message(STATUS "moved prefix: grft table show found tables/only_in_the_moved_prefix.csv")
  # The README's first examples from the moved prefix, outside the source tree, the shipped
  # tables by their names.
  set(readme_examples
    "force --shape half-cylinder --diameter 0.0254 --length 0.1 --depth 0.04 --json"
    "sweep-depth --shape cylinder --diameter 0.0254 --from 0.0127 --to 0.08 --step 0.005"
    "table show tables/wedge_ding2011.csv"
    "force --body sphere --radius 0.02 --pose 0,0,-0.01 --velocity 0.1,0,0 --model rft3d --json"
    "force --shape cylinder --diameter 0.0254 --depth 0.04 --model tables/dem_glass_ding2011.csv"
    "dem collide --speed 0.4")
  foreach(example IN LISTS readme_examples)
    separate_arguments(args UNIX_COMMAND "${example}")
    execute_process(COMMAND ${WORK_DIR}/moved/bin/grft ${args} WORKING_DIRECTORY ${WORK_DIR}
                    RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
    if(rc)
      message(FATAL_ERROR "the moved prefix's grft ${example} failed (${rc}):\n${out}\n${err}")
    endif()
  endforeach()
  message(STATUS "moved prefix: the README's examples ran")
  # Started by its bare name from PATH, as users do (argv[0] is then "grft": /proc/self/exe
  # finds the program's folder).
  execute_process(COMMAND ${CMAKE_COMMAND} -E env "PATH=${WORK_DIR}/moved/bin:$ENV{PATH}"
                          grft table show tables/only_in_the_moved_prefix.csv
                  WORKING_DIRECTORY ${WORK_DIR} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(rc)
    message(FATAL_ERROR "the moved prefix's grft, started from PATH, did not find its data:\n${out}\n${err}")
  endif()
endif()
file(GLOB pydirs ${WORK_DIR}/moved/lib/python3*/dist-packages)
if(pydirs AND EXISTS /usr/bin/python3)
  list(GET pydirs 0 pydir)
  execute_process(COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${pydir} /usr/bin/python3 -c
                  "import grft; print(grft.data_path('tables/only_in_the_moved_prefix.csv'))"
                  WORKING_DIRECTORY ${WORK_DIR} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err
                  OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(rc OR NOT out MATCHES "^${WORK_DIR}/moved/share/grft/")
    message(FATAL_ERROR "the moved prefix's Python module did not find its data (${rc}): ${out}\n${err}")
  endif()
  message(STATUS "moved prefix: grft.data_path found ${out}")
endif()
