find_package(benchmark REQUIRED)
add_executable(kinema_bench acclaim_bench.cpp)
target_link_libraries(kinema_bench PRIVATE kinema_lib benchmark::benchmark)
target_compile_definitions(kinema_bench PRIVATE KINEMA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# One frame's PNG encode (issue 7), on a frame the renderer draws first.
add_executable(kinema_encode_bench encode_bench.cpp)
target_link_libraries(kinema_encode_bench PRIVATE kinema_render benchmark::benchmark)
target_compile_definitions(kinema_encode_bench PRIVATE KINEMA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
