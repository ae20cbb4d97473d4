# Consumers of an installed grft (tests/package/run.cmake configures this project twice):
# GRFT_CONSUMER=core links grft::core and grft::dem with CGAL, GMP, MPFR and Boost hidden from
# CMake (a machine without libcgal-dev), reading a table from grft_DATA_DIR; GRFT_CONSUMER=mesh
# asks for the mesh component and reads a mesh file through CGAL.
cmake_minimum_required(VERSION 3.20)
project(grft_consumer CXX)
set(GRFT_CONSUMER core CACHE STRING "core, mesh or mujoco")
if(GRFT_CONSUMER STREQUAL "mujoco")
  find_package(grft REQUIRED COMPONENTS mujoco)
  add_executable(consumer mujoco_main.cpp)
  target_link_libraries(consumer PRIVATE grft::mujoco)
elseif(GRFT_CONSUMER STREQUAL "mesh")
  find_package(grft REQUIRED COMPONENTS mesh)
  add_executable(consumer mesh_main.cpp)
  target_link_libraries(consumer PRIVATE grft::mesh)
else()
  find_package(grft REQUIRED)
  if(TARGET grft::mesh)
    message(FATAL_ERROR "find_package(grft) without components loaded grft::mesh (and so CGAL)")
  endif()
  add_executable(consumer main.cpp)
  target_link_libraries(consumer PRIVATE grft::core grft::dem)
endif()
target_compile_definitions(consumer PRIVATE GRFT_DATA_DIR="${grft_DATA_DIR}")
