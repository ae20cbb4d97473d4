find_package(Catch2 2 REQUIRED)
include(Catch)

add_library(grft_test_main OBJECT test_main.cpp)
target_link_libraries(grft_test_main PUBLIC Catch2::Catch2)

# Unit tests mirror include/grft/.
add_executable(grft_tests
  test_io.cpp test_hard_cases.cpp
  media/test_plate_table.cpp media/test_wedge_model.cpp media/test_li2013.cpp media/test_generic_table.cpp
  media/test_interp.cpp media/test_medium3d.cpp media/test_table_stats.cpp
  plane/test_section.cpp plane/test_integrate2d.cpp plane/test_reference2d.cpp plane/test_adaptive2d.cpp
  plane/test_gradient2d.cpp plane/test_motion2d.cpp
  body/test_trimesh.cpp body/test_mesh_topology.cpp body/test_evaluator.cpp body/test_adaptive3d.cpp
  body/test_gradient3d.cpp body/test_pose_jacobian.cpp front/test_model.cpp)
target_link_libraries(grft_tests PRIVATE grft::core grft_test_main grft_warnings GSL::gsl nlohmann_json::nlohmann_json)
target_include_directories(grft_tests PRIVATE ${PROJECT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(grft_tests PRIVATE GRFT_SOURCE_DIR="${PROJECT_SOURCE_DIR}" GRFT_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}")
catch_discover_tests(grft_tests TEST_PREFIX "core: ")

# Its own binary: it replaces the global operator new to count allocations.
add_executable(grft_noalloc_tests test_noalloc.cpp)
target_link_libraries(grft_noalloc_tests PRIVATE grft::core grft::dem grft::c grft_test_main)
target_include_directories(grft_noalloc_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/dem)
catch_discover_tests(grft_noalloc_tests TEST_PREFIX "core: ")

if(TARGET grft_mesh)
  add_executable(grft_mesh_tests mesh/test_polygon_file.cpp mesh/test_mesh_io.cpp mesh/test_mesh_repair.cpp mesh/test_face_pairs.cpp mesh/test_triangulate.cpp)
  target_link_libraries(grft_mesh_tests PRIVATE grft::mesh grft_test_main grft_warnings)
  # (${PROJECT_SOURCE_DIR}/src: the broad-phase test reaches grft::mesh's insides, mesh/mesh_internal.hpp)
  target_include_directories(grft_mesh_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src)
  target_compile_definitions(grft_mesh_tests PRIVATE GRFT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    GRFT_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}")
  catch_discover_tests(grft_mesh_tests TEST_PREFIX "mesh: ")
endif()

if(TARGET grft_c_mesh)
  enable_language(C)
  add_executable(grft_c_api_test c/test_c_api.c)
  set_target_properties(grft_c_api_test PROPERTIES LINKER_LANGUAGE CXX C_STANDARD 11)
  target_link_libraries(grft_c_api_test PRIVATE grft::c_mesh m)
  target_compile_definitions(grft_c_api_test PRIVATE GRFT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_test(NAME "c api: a box dragged from C" COMMAND grft_c_api_test)
  add_executable(grft_c_refusal_tests c/test_c_refusals.cpp)
  target_link_libraries(grft_c_refusal_tests PRIVATE grft::c grft_test_main nlohmann_json::nlohmann_json grft_warnings)
  target_include_directories(grft_c_refusal_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(grft_c_refusal_tests PRIVATE GRFT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  catch_discover_tests(grft_c_refusal_tests TEST_PREFIX "c api: ")
endif()

if(TARGET grft)
  add_executable(grft_cli_tests cli/test_cli.cpp)
  target_link_libraries(grft_cli_tests PRIVATE grft::core grft::dem grft_test_main nlohmann_json::nlohmann_json grft_warnings)
  target_include_directories(grft_cli_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(grft_cli_tests PRIVATE GRFT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    GRFT_CLI="$<TARGET_FILE:grft>" GRFT_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}")
  add_dependencies(grft_cli_tests grft)
  catch_discover_tests(grft_cli_tests TEST_PREFIX "cli: " PROPERTIES COST 50)
endif()

# The 3D hot path's kernel loops are vectorised (a scalar loop is 7 times slower and otherwise
# silent): an optimised x86 build's evaluator object, read with objdump. For builds for this
# machine's CPU (GRFT_NATIVE; checked to pass with AVX-512 and AVX2 alike): a portable x86-64
# build has no gathers, and its kernels with a table lookup run scalar (docs/performance.md).
find_program(GRFT_OBJDUMP objdump)
if(GRFT_OBJDUMP AND GRFT_NATIVE AND CMAKE_BUILD_TYPE STREQUAL "Release" AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  add_test(NAME "core: the evaluator's kernel loops are vectorised (issue 36)"
    COMMAND ${CMAKE_COMMAND} -DOBJDUMP=${GRFT_OBJDUMP} "-DOBJECTS=$<JOIN:$<TARGET_OBJECTS:grft_core>,|>"
            -DOBJECT_NAME=evaluator.cpp.o "-DFUNCTIONS=sweep|classify" -DMIN_PACKED=20
            -P ${CMAKE_CURRENT_SOURCE_DIR}/body/vectorised.cmake)
  # The DEM's pair loop, likewise (its vectorised instantiations hold 92 or more; the lambdas
  # inside are its scalar per-pair helpers).
  add_test(NAME "dem: the pair loop's laws are vectorised"
    COMMAND ${CMAKE_COMMAND} -DOBJDUMP=${GRFT_OBJDUMP} "-DOBJECTS=$<JOIN:$<TARGET_OBJECTS:grft_dem>,|>"
            -DOBJECT_NAME=world_pairs.cpp.o "-DFUNCTIONS=pair_forces_law<[a-z, ]*>\\(int, bool\\)$" -DMIN_PACKED=20
            -P ${CMAKE_CURRENT_SOURCE_DIR}/body/vectorised.cmake)
endif()

# docs/architecture.md names only paths that exist (issue 40).
add_test(NAME "docs: every path docs/architecture.md names exists"
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DDOC=docs/architecture.md
          -P ${CMAKE_CURRENT_SOURCE_DIR}/docs/paths.cmake)

# Outside projects find the installed package: grft::core with CGAL hidden, and grft::mesh.
if(GRFT_TEST_PACKAGE)
add_test(NAME "package: find_package(grft) from an installed tree"
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/package
          -DHAVE_MESH=${GRFT_HAVE_MESH} -DHAVE_MUJOCO=${GRFT_HAVE_MUJOCO}
          -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/package -P ${CMAKE_CURRENT_SOURCE_DIR}/package/run.cmake)
set_tests_properties("package: find_package(grft) from an installed tree" PROPERTIES TIMEOUT 300)
endif()

# The DEM: small fast scenes (seconds), sharing one small settled bed per binary.
add_executable(grft_dem_tests dem/test_contact.cpp dem/test_intruder.cpp dem/test_world.cpp dem/test_world_sleep.cpp dem/test_rolling.cpp dem/test_body_friction.cpp dem/test_scene.cpp
  dem/test_intrusion.cpp dem/test_surface_elements.cpp dem/test_medium.cpp dem/test_mesh_intruder.cpp dem/test_generic_sweep.cpp dem/test_lammps.cpp dem/test_liggghts.cpp)
target_link_libraries(grft_dem_tests PRIVATE grft::dem grft_test_main grft_warnings)
target_include_directories(grft_dem_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/dem)
target_compile_definitions(grft_dem_tests PRIVATE GRFT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  GRFT_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}")
# COST: ctest starts the DEM's and the command's tests (the longest, under the sanitizers up to
# a minute each) before the short ones, so no long test is left running alone at the end of a
# clean run (CI), where ctest has no measured costs yet.
catch_discover_tests(grft_dem_tests TEST_PREFIX "dem: " PROPERTIES COST 100)
# The DEM's checks on beds too large for the default suite (`ctest --preset slow`).
add_test(NAME "dem: slow physics checks on wider beds (slow)" COMMAND grft_dem_tests "[slow]")
set_tests_properties("dem: slow physics checks on wider beds (slow)" PROPERTIES LABELS slow TIMEOUT 900)

# The other DEM engines themselves (Debian: lammps, liggghts, openmpi-bin): slow-labelled tests,
# out of the default presets (`ctest --preset slow` runs them); each registered only where its
# program and mpirun are found.
find_program(GRFT_MPIRUN mpirun)
function(grft_engine_run_test engine program target source)
  find_program(GRFT_${engine}_PROGRAM ${program})
  if(GRFT_${engine}_PROGRAM AND GRFT_MPIRUN)
    add_executable(${target} ${source})
    target_link_libraries(${target} PRIVATE grft::dem grft_test_main grft_warnings)
    target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/dem)
    target_compile_definitions(${target} PRIVATE GRFT_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}"
                                                 GRFT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    add_test(NAME "dem: ${engine} runs the exported scene (slow)" COMMAND ${target})
    set_tests_properties("dem: ${engine} runs the exported scene (slow)" PROPERTIES LABELS slow TIMEOUT 600)
  else()
    message(STATUS "${program} or mpirun not found: the slow ${engine} test is not registered")
  endif()
endfunction()
grft_engine_run_test(LAMMPS lmp grft_lammps_run_test dem/test_lammps_run.cpp)
grft_engine_run_test(LIGGGHTS liggghts grft_liggghts_run_test dem/test_liggghts_run.cpp)

# The Python module's tests (pytest, Debian's /usr/bin/python3 with python3-numpy).
if(GRFT_HAVE_PYTHON)
  add_test(NAME "python: pytest tests/python" COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider
           ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties("python: pytest tests/python" PROPERTIES
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;GRFT_CLI=$<TARGET_FILE:grft>;GRFT_BUILD_DIR=${PROJECT_BINARY_DIR};GRFT_PYTHON_INSTALL_DIR=${GRFT_PYTHON_INSTALL_DIR}"
    TIMEOUT 300)
  # The committed type stubs (python/grft.pyi) are the module's signatures as built.
  add_test(NAME "python: the type stubs python/grft.pyi are the module's signatures"
           COMMAND ${Python_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/python-stubs --check
                   --out ${PROJECT_SOURCE_DIR}/python/grft.pyi)
  set_tests_properties("python: the type stubs python/grft.pyi are the module's signatures" PROPERTIES
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python")
  # pip install . into a fresh venv, reusing this build; docs/python.md's examples run from it.
  add_test(NAME "python: pip installs the module into a fresh venv and runs docs/python.md's examples"
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/python/test_pip_install.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/pip)
  set_tests_properties("python: pip installs the module into a fresh venv and runs docs/python.md's examples"
                       PROPERTIES TIMEOUT 300)
endif()

# The long-run scripts (scripts/) refuse bad arguments before any bed or DEM run.
if(TARGET grft)
  add_test(NAME "scripts: the long-run scripts refuse bad arguments before any run"
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_arguments.sh)
  set_tests_properties("scripts: the long-run scripts refuse bad arguments before any run" PROPERTIES
    ENVIRONMENT "GRFT=$<TARGET_FILE:grft>;PYTHONDONTWRITEBYTECODE=1" TIMEOUT 120)
  # The README's headline: the model-error benchmark's committed CSV is what the engines give today.
  find_program(GRFT_PYTHON3 python3)
  if(GRFT_PYTHON3)
    add_test(NAME "scripts: the model-error benchmark's committed CSV is what the engines give today"
             COMMAND ${GRFT_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_model_error_csv.py)
    set_tests_properties("scripts: the model-error benchmark's committed CSV is what the engines give today" PROPERTIES
      ENVIRONMENT "GRFT=$<TARGET_FILE:grft>;PYTHONDONTWRITEBYTECODE=1" TIMEOUT 300)
  endif()
endif()

# The MuJoCo adapter against direct grft calls.
if(GRFT_HAVE_MUJOCO)
  add_executable(grft_mujoco_tests mujoco/test_adapter.cpp)
  target_link_libraries(grft_mujoco_tests PRIVATE grft::mujoco grft_test_main grft_warnings)
  target_compile_definitions(grft_mujoco_tests PRIVATE GRFT_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}"
                                                      GRFT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  catch_discover_tests(grft_mujoco_tests TEST_PREFIX "mujoco: ")
endif()
