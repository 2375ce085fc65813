cmake_minimum_required(VERSION 3.25)
project(kinema VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()
add_compile_options(-Wall -Wextra -Wpedantic)
# scripts/test.sh turns this on under CI, so that a warning fails the build there and
# nowhere else (a newer compiler's new warnings must not stop a user's build).
option(KINEMA_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
# GCC 12 reports impossible overlaps (exabytes at negative offsets) in libstdc++'s own
# std::string concatenation, GCC bug 105329; the warning is wrong there and nowhere useful.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  add_compile_options(-Wno-restrict)
endif()
if(KINEMA_WARNINGS_AS_ERRORS)
  add_compile_options(-Werror)
endif()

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
  src/cpu.cpp
  src/text.cpp
  src/file_kind.cpp
  src/color.cpp
  src/file.cpp
  src/frame_path.cpp
  src/skeleton.cpp
  src/skeleton_builder.cpp
  src/rotation.cpp
  src/acclaim_read.cpp
  src/acclaim_write.cpp
  src/amc_frame_rate.cpp
  src/bvh_read.cpp
  src/bvh_write.cpp
  src/number_format.cpp
  src/mocap.cpp
  src/kinematics.cpp
  src/timewarp.cpp
  src/shard.cpp
  src/frame_list.cpp
  src/csv.cpp
)
target_include_directories(kinema_lib PUBLIC include)
# RFC 4180 CSV (kinema batch's manifests): Debian's libcsv, which has no pkg-config file.
find_path(LIBCSV_INCLUDE_DIR csv.h REQUIRED)
find_library(LIBCSV_LIBRARY csv REQUIRED)
target_include_directories(kinema_lib PRIVATE "${LIBCSV_INCLUDE_DIR}")
target_link_libraries(kinema_lib PUBLIC Eigen3::Eigen PRIVATE "${LIBCSV_LIBRARY}")

# The command-line tool: one file per command, thin over the library.
add_executable(kinema
  src/cli/main.cpp
  src/cli/usage.cpp
  src/cli/interrupt.cpp
  src/cli/clip_loading.cpp
  src/cli/info.cpp
  src/cli/positions.cpp
  src/cli/warp.cpp
  src/cli/convert.cpp
)
target_link_libraries(kinema PRIVATE kinema_lib CLI11::CLI11)
# kinema's own functions exported, for the OpenImageIO module that calls back into them
# (include/kinema/oiio_module.h).
set_target_properties(kinema PROPERTIES ENABLE_EXPORTS ON)
# `kinema --version`: the project's version, one place (project() above).
target_compile_definitions(kinema PRIVATE KINEMA_VERSION="${PROJECT_VERSION}")

# PNG encoding: a small PNG writer over libdeflate, with no OpenGL and no
# OpenImageIO, chosen by measurement (include/kinema/png.h, bench/RESULTS.md).
pkg_check_modules(LIBDEFLATE REQUIRED IMPORTED_TARGET libdeflate)
# PNG decoding for comparisons: libspng (png.h, decode_png; bench/RESULTS.md, "Comparing
# directories").
pkg_check_modules(SPNG REQUIRED IMPORTED_TARGET spng)
add_library(kinema_png STATIC src/png.cpp)
target_include_directories(kinema_png PUBLIC include)
target_link_libraries(kinema_png PRIVATE PkgConfig::LIBDEFLATE PkgConfig::SPNG)

# The renderer: OpenGL 3.3 core through EGL (surfaceless) or OSMesa, both llvmpipe in
# software with no display (include/kinema/render/gl_backend.h); images in image.h (no
# OpenImageIO); shaders/ embedded into the binary so it runs from any directory.
# Each backend: AUTO (if pkg-config finds it), ON (required) or OFF; at least one.
set(KINEMA_WITH_EGL AUTO CACHE STRING "The EGL backend (libegl-dev): AUTO, ON or OFF")
set(KINEMA_WITH_OSMESA AUTO CACHE STRING "The OSMesa backend (libosmesa6-dev): AUTO, ON or OFF")
set_property(CACHE KINEMA_WITH_EGL PROPERTY STRINGS AUTO ON OFF)
set_property(CACHE KINEMA_WITH_OSMESA PROPERTY STRINGS AUTO ON OFF)
set(KINEMA_GL_BACKENDS "")
foreach(backend IN ITEMS EGL OSMESA)
  string(TOLOWER "${backend}" module)
  if(KINEMA_WITH_${backend} STREQUAL "ON")
    pkg_check_modules(${backend} REQUIRED IMPORTED_TARGET ${module})
  elseif(KINEMA_WITH_${backend} STREQUAL "AUTO")
    pkg_check_modules(${backend} IMPORTED_TARGET ${module})
  elseif(NOT KINEMA_WITH_${backend} STREQUAL "OFF")
    message(FATAL_ERROR "KINEMA_WITH_${backend} must be AUTO, ON or OFF, not ${KINEMA_WITH_${backend}}")
  endif()
  if(NOT KINEMA_WITH_${backend} STREQUAL "OFF" AND ${backend}_FOUND)
    list(APPEND KINEMA_GL_BACKENDS ${module})
  endif()
endforeach()
if(NOT KINEMA_GL_BACKENDS)
  message(FATAL_ERROR "No OpenGL backend: install libegl-dev (EGL) or libosmesa6-dev (OSMesa), "
                      "or do not turn both off")
endif()
message(STATUS "OpenGL backends: ${KINEMA_GL_BACKENDS}")
# Images without OpenGL and without OpenImageIO (include/kinema/image.h): the 8-bit image,
# text drawn with FreeType, PNG written, and the loader of the modules (module.h).
find_package(Freetype REQUIRED)
add_library(kinema_image STATIC src/image.cpp src/text_drawing.cpp src/module.cpp
                         src/oiio_module_loader.cpp)
target_link_libraries(kinema_image PUBLIC kinema_lib kinema_png
                      PRIVATE Freetype::Freetype ${CMAKE_DL_LIBS})
# pkg-config rather than OpenImageIOConfig.cmake: Debian's config names /usr/include/opencv4,
# which only exists with OpenCV installed.
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
# Images through OpenImageIO (include/kinema/image_oiio.h): other formats, reading,
# comparing single images and whole directories, the comparison reports (JUnit, HTML). Its
# objects go into the module kinema_oiio.so, which the kinema program loads on first use
# (oiio_module.h: loading OpenImageIO costs 0.6 s), and into kinema_image_oiio for tests.
add_library(kinema_image_oiio_objects OBJECT src/image_oiio.cpp src/compare.cpp
                                             src/compare_report.cpp)
set_target_properties(kinema_image_oiio_objects PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(kinema_image_oiio_objects PUBLIC include)
target_link_libraries(kinema_image_oiio_objects PUBLIC PkgConfig::OIIO)
add_library(kinema_image_oiio STATIC $<TARGET_OBJECTS:kinema_image_oiio_objects>)
target_link_libraries(kinema_image_oiio PUBLIC kinema_image PkgConfig::OIIO)
# The module: those objects and kinema diff's run, linked with OpenImageIO and nothing of
# kinema's own, whose functions it finds in the program that loads it (ENABLE_EXPORTS), so
# that the process has one atomic writer and one input limit. Beside the program.
add_library(kinema_oiio MODULE src/oiio_module.cpp src/cli/diff_run.cpp
                               $<TARGET_OBJECTS:kinema_image_oiio_objects>)
set_target_properties(kinema_oiio PROPERTIES PREFIX "" CXX_VISIBILITY_PRESET default)
target_include_directories(kinema_oiio PRIVATE include src)
target_link_libraries(kinema_oiio PRIVATE PkgConfig::OIIO)
add_dependencies(kinema kinema_oiio)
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
  src/render/strip.cpp
  src/render/video_options.cpp
  src/render/video_module_loader.cpp
  "${KINEMA_SHADER_CPP}"
)
target_include_directories(kinema_render PRIVATE src/render)
target_link_libraries(kinema_render PUBLIC kinema_lib kinema_image kinema_png)
foreach(module IN LISTS KINEMA_GL_BACKENDS)
  string(TOUPPER "${module}" backend)
  target_sources(kinema_render PRIVATE src/render/context_${module}.cpp)
  target_link_libraries(kinema_render PRIVATE PkgConfig::${backend})
  target_compile_definitions(kinema_render PRIVATE KINEMA_WITH_${backend})
endforeach()
target_sources(kinema PRIVATE src/cli/render.cpp src/cli/render_job.cpp src/cli/batch.cpp
                              src/cli/diff.cpp src/cli/strip.cpp)
target_link_libraries(kinema PRIVATE kinema_render)

# Video and animated GIF output through FFmpeg's libraries (include/kinema/render/video.h),
# a library of its own so that the rest of kinema does not depend on FFmpeg. Its objects go
# into the module kinema_video.so, which the kinema program loads when it writes a video
# (video_module.h: loading FFmpeg costs 0.13 s of every start), and into kinema_video for
# tests.
pkg_check_modules(FFMPEG REQUIRED IMPORTED_TARGET
                  libavformat libavcodec libavfilter libswscale libavutil)
add_library(kinema_video_objects OBJECT src/render/video.cpp)
set_target_properties(kinema_video_objects PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(kinema_video_objects PRIVATE include src/render)
target_link_libraries(kinema_video_objects PUBLIC PkgConfig::FFMPEG Eigen3::Eigen)
add_library(kinema_video STATIC $<TARGET_OBJECTS:kinema_video_objects>)
target_link_libraries(kinema_video PUBLIC kinema_render PRIVATE PkgConfig::FFMPEG)
add_library(kinema_video_module MODULE src/render/video_module.cpp
                                       $<TARGET_OBJECTS:kinema_video_objects>)
set_target_properties(kinema_video_module PROPERTIES PREFIX "" OUTPUT_NAME kinema_video
                                                     CXX_VISIBILITY_PRESET default)
target_include_directories(kinema_video_module PRIVATE include)
target_link_libraries(kinema_video_module PRIVATE PkgConfig::FFMPEG Eigen3::Eigen)
add_dependencies(kinema kinema_video_module)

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
