find_package(benchmark REQUIRED)
add_executable(kinema_bench acclaim_bench.cpp)
target_link_libraries(kinema_bench PRIVATE kinema_lib benchmark::benchmark)
target_compile_definitions(kinema_bench PRIVATE KINEMA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# One frame's render (issue 7), without encoding: a program of its own, as it needs OpenGL.
add_executable(kinema_render_bench render_bench.cpp)
target_link_libraries(kinema_render_bench PRIVATE kinema_render benchmark::benchmark)
target_compile_definitions(kinema_render_bench PRIVATE KINEMA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
