# Fuzz targets. Always: a replay executable per target whose ctest runs the seed corpus and
# every saved crash (fuzz/corpus/<target>/). With GRFT_FUZZ=ON and clang: libFuzzer binaries
# (scripts/fuzz builds and runs them).
set(_grft_fuzz_targets table_csv polygon mesh evaluator)
foreach(t IN LISTS _grft_fuzz_targets)
  add_executable(grft_replay_${t} fuzz_${t}.cpp replay_main.cpp)
  target_link_libraries(grft_replay_${t} PRIVATE grft::mesh)
  set(_dirs ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t})
  if(t STREQUAL "mesh")
    set(_dirs ${CMAKE_CURRENT_SOURCE_DIR}/corpus/mesh_off ${CMAKE_CURRENT_SOURCE_DIR}/corpus/mesh_stl)
  endif()
  add_test(NAME "fuzz replay: ${t}" COMMAND grft_replay_${t} ${_dirs})
  if(GRFT_FUZZ)
    add_executable(grft_fuzz_${t} fuzz_${t}.cpp)
    target_compile_options(grft_fuzz_${t} PRIVATE -fsanitize=fuzzer)
    target_link_libraries(grft_fuzz_${t} PRIVATE grft::mesh -fsanitize=fuzzer)
  endif()
endforeach()
