cmake_minimum_required(VERSION 3.25)
project(kinema VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()
add_compile_options(-Wall -Wextra)

option(KINEMA_BUILD_TESTS "Build the tests (GoogleTest)" ON)
option(KINEMA_BUILD_BENCH "Build the benchmarks (Google Benchmark)" ON)
option(KINEMA_BUILD_FUZZ "Build the fuzz targets as libFuzzer programs (clang; scripts/fuzz.sh)" OFF)
# Sanitizers for the whole build, e.g. address,undefined (scripts/test.sh with
# KINEMA_SANITIZE set; CI runs the suite so). Any report stops the program.
set(KINEMA_SANITIZE "" CACHE STRING "Comma-separated -fsanitize= list for every target")
if(KINEMA_SANITIZE)
  add_compile_options(-fsanitize=${KINEMA_SANITIZE} -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${KINEMA_SANITIZE})
endif()
if(KINEMA_BUILD_FUZZ)
  # Coverage for the fuzzer in every library; the targets add -fsanitize=fuzzer to link.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)

# The library: everything but the command line.
add_library(kinema_lib STATIC
  src/error.cpp
  src/text.cpp
  src/file.cpp
  src/skeleton.cpp
  src/skeleton_builder.cpp
  src/rotation.cpp
  src/acclaim_read.cpp
  src/acclaim_write.cpp
  src/bvh_read.cpp
  src/bvh_write.cpp
  src/number_format.cpp
  src/mocap.cpp
  src/kinematics.cpp
  src/timewarp.cpp
  src/shard.cpp
)
target_include_directories(kinema_lib PUBLIC include)
target_link_libraries(kinema_lib PUBLIC Eigen3::Eigen)

# The command-line tool: one file per command, thin over the library.
add_executable(kinema
  src/cli/main.cpp
  src/cli/interrupt.cpp
  src/cli/info.cpp
  src/cli/positions.cpp
  src/cli/warp.cpp
  src/cli/convert.cpp
)
target_link_libraries(kinema PRIVATE kinema_lib CLI11::CLI11)

# PNG encoding: a small PNG writer over libdeflate, with no OpenGL and no
# OpenImageIO, chosen by measurement (include/kinema/png.h, bench/RESULTS.md).
pkg_check_modules(LIBDEFLATE REQUIRED IMPORTED_TARGET libdeflate)
add_library(kinema_png STATIC src/png.cpp)
target_include_directories(kinema_png PUBLIC include)
target_link_libraries(kinema_png PRIVATE PkgConfig::LIBDEFLATE)

# The renderer: OpenGL 3.3 core through OSMesa (software, no display), images
# through OpenImageIO, shaders/ embedded into the binary so it runs from any directory.
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
# pkg-config rather than OpenImageIOConfig.cmake: Debian's config names /usr/include/opencv4,
# which only exists with OpenCV installed.
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
file(GLOB KINEMA_SHADERS CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/shaders/*.glsl")
set(KINEMA_SHADER_CPP "${PROJECT_BINARY_DIR}/generated/shader_sources.cpp")
add_custom_command(
  OUTPUT "${KINEMA_SHADER_CPP}"
  COMMAND "${CMAKE_COMMAND}" "-DOUTPUT=${KINEMA_SHADER_CPP}" "-DSHADERS=${KINEMA_SHADERS}"
          -P "${PROJECT_SOURCE_DIR}/cmake/embed_shaders.cmake"
  DEPENDS ${KINEMA_SHADERS} "${PROJECT_SOURCE_DIR}/cmake/embed_shaders.cmake"
  COMMENT "Embedding shaders/*.glsl"
  VERBATIM)
add_library(kinema_render STATIC
  src/image.cpp
  src/render/gl.cpp
  src/render/context.cpp
  src/render/shader.cpp
  src/render/framebuffer.cpp
  src/render/scene.cpp
  src/render/renderer.cpp
  src/render/camera.cpp
  src/render/figure.cpp
  src/render/clip.cpp
  src/render/sequence.cpp
  src/strip.cpp
  "${KINEMA_SHADER_CPP}"
)
target_include_directories(kinema_render PRIVATE src/render)
target_link_libraries(kinema_render PUBLIC kinema_lib kinema_png PkgConfig::OIIO
                      PRIVATE PkgConfig::OSMESA)
target_sources(kinema PRIVATE src/cli/render.cpp src/cli/diff.cpp src/cli/strip.cpp)
target_link_libraries(kinema PRIVATE kinema_render)

enable_testing()
if(KINEMA_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(KINEMA_BUILD_TESTS OR KINEMA_BUILD_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(KINEMA_BUILD_BENCH)
  add_subdirectory(bench)
endif()
