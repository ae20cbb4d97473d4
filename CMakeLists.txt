cmake_minimum_required(VERSION 3.20)
project(grft VERSION 0.1.0
  DESCRIPTION "Granular resistive force theory: drag and lift on bodies in dry granular media"
  LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(GRFT_IS_TOP_LEVEL OFF)
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(GRFT_IS_TOP_LEVEL ON)
endif()
option(GRFT_BUILD_TESTS "Build the Catch2 test suite" ${GRFT_IS_TOP_LEVEL})
option(GRFT_FUZZ "Build libFuzzer targets (clang; see scripts/fuzz)" OFF)
option(GRFT_TEST_PACKAGE "Test that an installed grft is found by find_package (not with sanitizers)" ON)
option(GRFT_BUILD_CLI "Build the grft command (needs CLI11, nlohmann-json, CGAL)" ON)
option(GRFT_BUILD_EXAMPLES "Build the examples" ${GRFT_IS_TOP_LEVEL})
option(GRFT_BUILD_BENCH "Build the benchmarks in bench/" ${GRFT_IS_TOP_LEVEL})
option(GRFT_BUILD_PYTHON "Build the Python module (pybind11, Debian's /usr/bin/python3)" ${GRFT_IS_TOP_LEVEL})

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(GSL 2.5 REQUIRED)
find_package(TBB REQUIRED)
find_package(Threads REQUIRED)
option(GRFT_NATIVE "Compile for this machine's CPU (-march=native): faster kernels, non-portable binaries" OFF)

# Warnings for our own targets only.
add_library(grft_warnings INTERFACE)
target_compile_options(grft_warnings INTERFACE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion>)

# ---------------------------------------------------------------- grft::core
add_library(grft_core
  src/error.cpp
  src/io.cpp
  src/media/plate_table.cpp
  src/media/table_csv.cpp
  src/media/generic_table.cpp
  src/media/generic_fit.cpp
  src/media/table_stats.cpp
  src/media/wedge_model.cpp
  src/media/li2013.cpp
  src/plane/section.cpp
  src/plane/integrate2d.cpp
  src/plane/adaptive2d.cpp
  src/body/adaptive3d.cpp
  src/plane/gradient2d.cpp
  src/body/gradient3d.cpp
  src/plane/reference2d.cpp
  src/body/reference3d.cpp
  src/gsl_support.cpp
  src/media/interp.cpp
  src/media/medium.cpp
  src/body/trimesh.cpp
  src/body/mesh_topology.cpp
  src/body/surface.cpp
  src/media/medium3d.cpp
  src/body/evaluator.cpp
  src/body/pose_jacobian.cpp
  src/body/pose_jacobian_kernel.cpp
  src/body/vtk.cpp
  src/front/model.cpp)
add_library(grft::core ALIAS grft_core)
set_target_properties(grft_core PROPERTIES OUTPUT_NAME grft_core EXPORT_NAME core)
target_include_directories(grft_core PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(grft_core PUBLIC Eigen3::Eigen PRIVATE GSL::gsl TBB::tbb $<BUILD_INTERFACE:grft_warnings>)
target_compile_definitions(grft_core PRIVATE GRFT_VERSION="${PROJECT_VERSION}")
# Shipped data by name (grft/front/model.hpp find_data_file): after $GRFT_DATA_DIR and the
# share/grft found from the library's own location, the configured prefix and the source tree.
set_property(SOURCE src/front/model.cpp APPEND PROPERTY COMPILE_DEFINITIONS
  GRFT_INSTALL_DATA_DIR="${CMAKE_INSTALL_FULL_DATADIR}/grft" GRFT_SOURCE_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
# math-errno off lets sqrt vectorise; no -ffast-math (it changes results near discontinuities).
# -fopenmp-simd honours `omp simd reduction` in the evaluator without -ffast-math.
target_compile_options(grft_core PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-fno-math-errno -fopenmp-simd>)
# The sanitizer build compiles everything at -O0 (CGAL compiles fastest so), but the numerical
# libraries at -O1, which ASan's authors advise: the sanitizer suite runs the same DEM and
# quadrature tests several times faster, and nothing is detected less.
target_compile_options(grft_core PRIVATE $<$<CONFIG:Sanitize>:-O1>)
# The evaluator: -O3, and -fno-trapping-math so GCC may if-convert guarded divisions and
# square roots (it changes no result, only FP-exception semantics, which grft does not use).
set_source_files_properties(src/body/evaluator.cpp PROPERTIES COMPILE_OPTIONS "$<$<CONFIG:Release>:-O3>;-fno-trapping-math")
# Its Jacobian kernel likewise (plain arrays in and out: pose_jacobian.hpp); the wrapper that
# fills the Eigen blocks, pose_jacobian.cpp, stays portable.
set_source_files_properties(src/body/pose_jacobian_kernel.cpp PROPERTIES COMPILE_OPTIONS "$<$<CONFIG:Release>:-O3>;-fno-trapping-math")
if(GRFT_NATIVE)
  # Only the hot kernel: the rest of the library (tables, quadrature) stays bit-reproducible.
  # Not the 3D Jacobian (gradient3d.cpp), though its 21-wide autodiff vectors would gain: Eigen
  # aligns its fixed-size types to 64 bytes under AVX-512 and to 16 elsewhere, so the Jacobian's
  # Eigen-typed interface would disagree with its callers' (tried: a heap corruption).
  set_property(SOURCE src/body/evaluator.cpp src/body/pose_jacobian_kernel.cpp APPEND PROPERTY COMPILE_OPTIONS -march=native)
endif()

# ---------------------------------------------------------------- grft::dem
add_library(grft_dem src/dem/contact.cpp src/dem/intruder.cpp src/dem/mesh_intruder.cpp src/dem/world.cpp src/dem/world_neighbours.cpp
  src/dem/world_pairs.cpp src/dem/world_bodies.cpp src/dem/world_integrate.cpp src/dem/stats.cpp src/dem/scene.cpp
  src/dem/intrusion.cpp src/dem/surface_elements.cpp src/dem/medium.cpp src/dem/checkpoint.cpp src/dem/collision_reference.cpp src/dem/sweep.cpp src/dem/generic_sweep.cpp
  src/dem/wedge_fit.cpp src/dem/lammps.cpp src/dem/liggghts.cpp)
add_library(grft::dem ALIAS grft_dem)
set_target_properties(grft_dem PROPERTIES OUTPUT_NAME grft_dem EXPORT_NAME dem)
# nlohmann-json (header-only) reads the medium files.
find_package(nlohmann_json 3.9 REQUIRED)
target_link_libraries(grft_dem PUBLIC grft_core PRIVATE GSL::gsl Threads::Threads
  $<BUILD_INTERFACE:nlohmann_json::nlohmann_json> $<BUILD_INTERFACE:grft_warnings>)
# Provenance of DEM tables: the commit the library is built from, refreshed at every build
# (cmake/git_commit.cmake writes generated/grft_git_commit.h only when it changes).
add_custom_target(grft_git_commit
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${PROJECT_BINARY_DIR}/generated/grft_git_commit.h
          -P ${PROJECT_SOURCE_DIR}/cmake/git_commit.cmake
  BYPRODUCTS ${PROJECT_BINARY_DIR}/generated/grft_git_commit.h
  COMMENT "" VERBATIM)
add_dependencies(grft_dem grft_git_commit)
target_include_directories(grft_dem PRIVATE ${PROJECT_BINARY_DIR}/generated)
target_compile_definitions(grft_dem PRIVATE GRFT_VERSION="${PROJECT_VERSION}")
target_compile_options(grft_dem PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-fno-math-errno> $<$<CONFIG:Sanitize>:-O1>)
# The world (its files: src/dem/world_impl.hpp) and the pair loop: -O3, `omp simd` honoured,
# and guarded square roots and selects if-converted (-fno-trapping-math changes no result, only
# FP-exception semantics, which grft does not use). The intruder's contact geometry runs inside
# the step and is compiled the same way (its rounding is the step's: moving it out of world.cpp
# changed no bit of a run).
set(GRFT_DEM_STEP_SOURCES src/dem/world.cpp src/dem/world_neighbours.cpp src/dem/world_pairs.cpp
  src/dem/world_bodies.cpp src/dem/world_integrate.cpp src/dem/intruder.cpp src/dem/mesh_intruder.cpp)
set_source_files_properties(${GRFT_DEM_STEP_SOURCES} PROPERTIES COMPILE_OPTIONS
  "$<$<CONFIG:Release>:-O3>;-fopenmp-simd;-fno-trapping-math")
if(GRFT_NATIVE)
  set_property(SOURCE ${GRFT_DEM_STEP_SOURCES} APPEND PROPERTY COMPILE_OPTIONS -march=native)
endif()

# ---------------------------------------------------------------- grft::c (the C API, grft_c.h)
# For controllers that are not C++: primitives, arrays, evaluation and Jacobians on grft::core
# alone (no CGAL, GMP, MPFR or Boost); grft_evaluator_from_file is in grft::c_mesh.
add_library(grft_c src/c_api.cpp)
add_library(grft::c ALIAS grft_c)
set_target_properties(grft_c PROPERTIES OUTPUT_NAME grft_c EXPORT_NAME c)
target_link_libraries(grft_c PUBLIC grft_core PRIVATE $<BUILD_INTERFACE:grft_warnings>)

# ---------------------------------------------------------------- grft::mesh (the only CGAL user)
find_package(CGAL 5.0 QUIET)
if(CGAL_FOUND)
  add_library(grft_mesh src/mesh/polygon_file.cpp src/mesh/mesh_io.cpp src/mesh/mesh_readers.cpp src/mesh/mesh_report.cpp
              src/mesh/face_pairs.cpp src/mesh/mesh_cgal.cpp)
  # The sanitizer build checks the CGAL unit for addresses but not for undefined behaviour:
  # it is CGAL's template code behind a thin layer of plain types, and UBSan's checks took
  # its compile from 90 s to 133 s (the build's longest unit; CI time). AddressSanitizer must
  # stay on in every unit: Eigen chooses its aligned allocator by __SANITIZE_ADDRESS__, and a
  # unit without it frees Eigen's memory the other way (a heap-buffer-overflow report, seen).
  set_property(SOURCE src/mesh/mesh_cgal.cpp APPEND PROPERTY COMPILE_OPTIONS
               $<$<CONFIG:Sanitize>:-fno-sanitize=undefined>)
  add_library(grft::mesh ALIAS grft_mesh)
  set_target_properties(grft_mesh PROPERTIES OUTPUT_NAME grft_mesh EXPORT_NAME mesh)
  target_link_libraries(grft_mesh PUBLIC grft_core PRIVATE CGAL::CGAL TBB::tbb $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>
                        $<BUILD_INTERFACE:grft_warnings>)
  set(GRFT_HAVE_MESH ON)
  # The C API's mesh files (grft_evaluator_from_file), apart, so that libgrft_c needs no CGAL.
  add_library(grft_c_mesh src/c_api_mesh.cpp)
  add_library(grft::c_mesh ALIAS grft_c_mesh)
  set_target_properties(grft_c_mesh PROPERTIES OUTPUT_NAME grft_c_mesh EXPORT_NAME c_mesh)
  target_link_libraries(grft_c_mesh PUBLIC grft_c PRIVATE grft_mesh $<BUILD_INTERFACE:grft_warnings>)
else()
  message(WARNING "CGAL not found: grft::mesh and the grft command are not built")
  set(GRFT_HAVE_MESH OFF)
endif()

# ---------------------------------------------------------------- the grft command
if(GRFT_BUILD_CLI AND GRFT_HAVE_MESH)
  find_package(CLI11 REQUIRED)
  # The command's code, compiled once for the command and the fuzz harness's replay
  # (fuzz/CMakeLists.txt): both call grft_cli_main.
  add_library(grft_cli_objects OBJECT src/cli/main.cpp src/cli/dem_commands.cpp)
  target_link_libraries(grft_cli_objects PUBLIC grft_mesh grft_dem CLI11::CLI11 nlohmann_json::nlohmann_json
                        PRIVATE grft_warnings)
  target_compile_definitions(grft_cli_objects PRIVATE GRFT_VERSION="${PROJECT_VERSION}"
    GRFT_DATA_DIR="${CMAKE_INSTALL_FULL_DATADIR}/grft")
  add_executable(grft src/cli/entry.cpp)
  target_link_libraries(grft PRIVATE grft_cli_objects grft_warnings)
  install(TARGETS grft RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

# ---------------------------------------------------------------- grft::mujoco (MuJoCo 2.2 adapter)
# Found by header and library, not by Debian's mujocoConfig.cmake: that file names an include
# directory of libqhull-dev (/usr/include/libqhull_r) which MuJoCo's headers do not need.
find_path(GRFT_MUJOCO_INCLUDE mujoco/mujoco.h)
find_library(GRFT_MUJOCO_LIB mujoco)
if(GRFT_MUJOCO_INCLUDE AND GRFT_MUJOCO_LIB)
  add_library(grft_mujoco src/mujoco/adapter.cpp)
  add_library(grft::mujoco ALIAS grft_mujoco)
  set_target_properties(grft_mujoco PROPERTIES OUTPUT_NAME grft_mujoco EXPORT_NAME mujoco)
  # MuJoCo by an imported target's name, not by its paths: the installed package finds it
  # again on the consumer's machine (cmake/grftConfig.cmake.in), wherever it is there.
  add_library(grft_mujoco_sdk UNKNOWN IMPORTED)
  set_target_properties(grft_mujoco_sdk PROPERTIES IMPORTED_LOCATION ${GRFT_MUJOCO_LIB}
                        INTERFACE_INCLUDE_DIRECTORIES ${GRFT_MUJOCO_INCLUDE})
  target_link_libraries(grft_mujoco PUBLIC grft_core grft_mujoco_sdk PRIVATE $<BUILD_INTERFACE:grft_warnings>)
  set(GRFT_HAVE_MUJOCO ON)
else()
  message(STATUS "MuJoCo not found (Debian: libmujoco-dev): grft::mujoco is not built")
  set(GRFT_HAVE_MUJOCO OFF)
endif()

# ---------------------------------------------------------------- Python (pybind11)
# Built for Debian's interpreter (/usr/bin/python3: the one that sees python3-numpy), into
# build/<preset>/python/grft*.so; docs/python.md.
if(GRFT_BUILD_PYTHON AND GRFT_HAVE_MESH)
  if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 2.6 CONFIG QUIET)
  if(pybind11_FOUND)
    pybind11_add_module(grft_python NO_EXTRAS python/grft_module.cpp)
    set_target_properties(grft_python PROPERTIES OUTPUT_NAME grft LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python)
    target_link_libraries(grft_python PRIVATE grft_mesh grft_warnings)
    target_compile_definitions(grft_python PRIVATE GRFT_VERSION="${PROJECT_VERSION}"
      GRFT_SOURCE_DATA_DIR="${PROJECT_SOURCE_DIR}/data" GRFT_INSTALL_DATA_DIR="${CMAKE_INSTALL_FULL_DATADIR}/grft")
    set(GRFT_HAVE_PYTHON ON)
    # Installed where Debian's /usr/bin/python3 looks for it: with --prefix /usr/local (the
    # default), /usr/local/lib/python3.X/dist-packages (tests/python: "install layout").
    set(GRFT_PYTHON_INSTALL_DIR "lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages"
        CACHE STRING "where cmake --install puts the Python module, relative to the prefix")
    install(TARGETS grft_python LIBRARY DESTINATION ${GRFT_PYTHON_INSTALL_DIR})
    # Its type stubs beside it (PEP 561; scripts/python-stubs makes them from the module).
    install(FILES python/grft.pyi DESTINATION ${GRFT_PYTHON_INSTALL_DIR})
  else()
    message(STATUS "pybind11 not found (Debian: pybind11-dev): the Python module is not built")
  endif()
endif()

# ---------------------------------------------------------------- install + package config
# Components (cmake/grftConfig.cmake.in): core and dem always (Eigen, GSL, TBB only), mesh and c
# (CGAL) and mujoco (libmujoco) only when asked for, each in an export set of its own, so that
# find_package(grft) for grft::core never needs CGAL, GMP, MPFR or Boost.
set(_grft_lib_dirs ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS grft_core grft_dem grft_c EXPORT grftTargets ${_grft_lib_dirs})
install(EXPORT grftTargets NAMESPACE grft:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/grft)
if(GRFT_HAVE_MESH)
  install(TARGETS grft_mesh grft_c_mesh EXPORT grftMeshTargets ${_grft_lib_dirs})
  install(EXPORT grftMeshTargets NAMESPACE grft:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/grft)
endif()
if(GRFT_HAVE_MUJOCO)
  install(TARGETS grft_mujoco EXPORT grftMujocoTargets ${_grft_lib_dirs})
  install(EXPORT grftMujocoTargets NAMESPACE grft:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/grft)
endif()
set(GRFT_DATA_INSTALL_DIR ${CMAKE_INSTALL_DATADIR}/grft)
install(DIRECTORY include/grft DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY data/ DESTINATION ${GRFT_DATA_INSTALL_DIR})
configure_package_config_file(cmake/grftConfig.cmake.in
  ${PROJECT_BINARY_DIR}/grftConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/grft
  PATH_VARS GRFT_DATA_INSTALL_DIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/grftConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/grftConfig.cmake ${PROJECT_BINARY_DIR}/grftConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/grft)
# pkg-config files for the C API (docs/embedding.md): grft-c needs no CGAL; grft-c-mesh adds
# mesh files. Static libraries (the default) list every library a C program must link; shared
# ones only their own, the rest in Libs.private.
set(_grft_c_deps "-lgrft_core -lgsl -lgslcblas -ltbb -lstdc++ -lm -lpthread")
set(_grft_mesh_deps "-lgrft_mesh -lgmp -lmpfr")
if(BUILD_SHARED_LIBS)
  set(GRFT_PC_C_LIBS "-lgrft_c")
  set(GRFT_PC_C_PRIVATE "${_grft_c_deps}")
  set(GRFT_PC_MESH_LIBS "-lgrft_c_mesh")
  set(GRFT_PC_MESH_PRIVATE "${_grft_mesh_deps}")
else()
  set(GRFT_PC_C_LIBS "-lgrft_c ${_grft_c_deps}")
  set(GRFT_PC_C_PRIVATE "")
  set(GRFT_PC_MESH_LIBS "-lgrft_c_mesh ${_grft_mesh_deps}")
  set(GRFT_PC_MESH_PRIVATE "")
endif()
configure_file(cmake/grft-c.pc.in ${PROJECT_BINARY_DIR}/pkgconfig/grft-c.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/pkgconfig/grft-c.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
if(GRFT_HAVE_MESH)
  configure_file(cmake/grft-c-mesh.pc.in ${PROJECT_BINARY_DIR}/pkgconfig/grft-c-mesh.pc @ONLY)
  install(FILES ${PROJECT_BINARY_DIR}/pkgconfig/grft-c-mesh.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
endif()

if(GRFT_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(GRFT_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(GRFT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
  if(GRFT_HAVE_MESH)
    add_subdirectory(fuzz)
  endif()
endif()
