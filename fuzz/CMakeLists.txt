# Fuzz targets. Always: a replay executable per target whose ctest runs the seed corpus and
# every saved crash (fuzz/corpus/<target>/). With GRFT_FUZZ=ON and clang: libFuzzer binaries
# (scripts/fuzz builds and runs them).
set(_grft_fuzz_targets table_csv polygon mesh evaluator checkpoint)
if(TARGET grft)
  list(APPEND _grft_fuzz_targets cli)
endif()
foreach(t IN LISTS _grft_fuzz_targets)
  set(_extra)
  if(t STREQUAL "cli")  # the libFuzzer binary compiles the command's sources with its coverage flags
    set(_extra ${PROJECT_SOURCE_DIR}/src/cli/main.cpp ${PROJECT_SOURCE_DIR}/src/cli/dem_commands.cpp)
  endif()
  add_executable(grft_replay_${t} fuzz_${t}.cpp replay_main.cpp)
  target_link_libraries(grft_replay_${t} PRIVATE grft::mesh grft::dem)
  if(t STREQUAL "cli")  # the command's own objects (CMakeLists.txt: grft_cli_objects)
    target_link_libraries(grft_replay_${t} PRIVATE grft_cli_objects)
  endif()
  set(_dirs ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t})
  if(t STREQUAL "mesh")
    set(_dirs ${CMAKE_CURRENT_SOURCE_DIR}/corpus/mesh_off ${CMAKE_CURRENT_SOURCE_DIR}/corpus/mesh_stl
              ${CMAKE_CURRENT_SOURCE_DIR}/corpus/mesh_obj)
  endif()
  add_test(NAME "fuzz replay: ${t}" COMMAND grft_replay_${t} ${_dirs})
  if(GRFT_FUZZ)
    add_executable(grft_fuzz_${t} fuzz_${t}.cpp ${_extra})
    target_compile_options(grft_fuzz_${t} PRIVATE -fsanitize=fuzzer)
    target_link_libraries(grft_fuzz_${t} PRIVATE grft::mesh grft::dem -fsanitize=fuzzer)
    if(t STREQUAL "cli")
      target_link_libraries(grft_fuzz_${t} PRIVATE CLI11::CLI11 nlohmann_json::nlohmann_json)
      target_compile_definitions(grft_fuzz_${t} PRIVATE GRFT_VERSION="${PROJECT_VERSION}"
        GRFT_DATA_DIR="${CMAKE_INSTALL_FULL_DATADIR}/grft")
    endif()
  endif()
endforeach()
