add_executable(grft_example_rods rods.cpp)
target_link_libraries(grft_example_rods PRIVATE grft::core)
