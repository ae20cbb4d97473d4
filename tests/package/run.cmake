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
