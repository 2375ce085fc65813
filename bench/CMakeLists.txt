find_package(benchmark REQUIRED)
add_executable(kinema_bench acclaim_bench.cpp)
target_link_libraries(kinema_bench PRIVATE kinema_acclaim benchmark::benchmark)
target_compile_definitions(kinema_bench PRIVATE KINEMA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# One frame's PNG encode, on a frame the renderer draws first.
add_executable(kinema_encode_bench encode_bench.cpp)
target_link_libraries(kinema_encode_bench PRIVATE kinema_render kinema_oiio benchmark::benchmark)
target_compile_definitions(kinema_encode_bench PRIVATE KINEMA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The measurement that chose the PNG encoder (bench/RESULTS.md, "Encoding one frame"):
# zlib, libdeflate, ISA-L, libspng and OpenImageIO side by side. Built when ISA-L and
# libspng are installed (scripts/bootstrap.sh installs them).
pkg_check_modules(ISAL QUIET IMPORTED_TARGET libisal)
pkg_check_modules(LIBDEFLATE QUIET IMPORTED_TARGET libdeflate)
pkg_check_modules(SPNG QUIET IMPORTED_TARGET spng)
find_package(ZLIB)
if(ISAL_FOUND AND SPNG_FOUND AND LIBDEFLATE_FOUND AND ZLIB_FOUND)
  add_executable(png_candidates png_candidates.cpp)
  target_link_libraries(png_candidates PRIVATE PkgConfig::OIIO PkgConfig::LIBDEFLATE
                        PkgConfig::ISAL PkgConfig::SPNG ZLIB::ZLIB)
endif()

# One frame's render, without encoding: a program of its own, as it needs OpenGL.
add_executable(kinema_render_bench render_bench.cpp)
target_link_libraries(kinema_render_bench PRIVATE kinema_render benchmark::benchmark)
target_compile_definitions(kinema_render_bench PRIVATE KINEMA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The encode floor that scripts/bench.sh compares end-to-end rendering with.
add_executable(kinema_encode_floor encode_floor.cpp)
target_link_libraries(kinema_encode_floor PRIVATE kinema_image PkgConfig::OIIO)

# The measurement behind directory comparisons (bench/RESULTS.md, "Comparing directories"):
# reading, decoding (OpenImageIO, libspng) and comparing a pair of frames.
add_executable(decode_compare_bench decode_compare_bench.cpp)
target_link_libraries(decode_compare_bench PRIVATE kinema_oiio)

# kinema align on two 10,000-frame motions, and the banded DTW alone at three lengths.
add_executable(kinema_align_bench align_bench.cpp)
target_link_libraries(kinema_align_bench PRIVATE kinema_align benchmark::benchmark)
target_compile_definitions(kinema_align_bench PRIVATE KINEMA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
