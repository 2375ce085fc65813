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

# The OpenGL backends (src/render): each AUTO (if pkg-config finds it), ON (required) or
# OFF; at least one.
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

# The modules the program loads on demand (src/oiio: OpenImageIO; src/video: FFmpeg), each
# AUTO (if pkg-config finds its libraries), ON (required) or OFF. A program built without
# one says so when it is needed ("cannot load kinema's ... module") and does the rest.
set(KINEMA_WITH_OIIO AUTO CACHE STRING "The OpenImageIO module (libopenimageio-dev): AUTO, ON or OFF")
set(KINEMA_WITH_VIDEO AUTO CACHE STRING "The FFmpeg video module (libav*-dev): AUTO, ON or OFF")
foreach(module IN ITEMS OIIO VIDEO)
  set_property(CACHE KINEMA_WITH_${module} PROPERTY STRINGS AUTO ON OFF)
  if(module STREQUAL "OIIO")
    set(packages OpenImageIO)
  else()
    set(packages libavformat libavcodec libavfilter libswscale libavutil)
  endif()
  if(KINEMA_WITH_${module} STREQUAL "ON")
    pkg_check_modules(${module} REQUIRED IMPORTED_TARGET ${packages})
  elseif(KINEMA_WITH_${module} STREQUAL "AUTO")
    pkg_check_modules(${module} IMPORTED_TARGET ${packages})
  elseif(NOT KINEMA_WITH_${module} STREQUAL "OFF")
    message(FATAL_ERROR "KINEMA_WITH_${module} must be AUTO, ON or OFF, not ${KINEMA_WITH_${module}}")
  endif()
  set(KINEMA_${module} OFF)
  if(NOT KINEMA_WITH_${module} STREQUAL "OFF" AND ${module}_FOUND)
    set(KINEMA_${module} ON)
  endif()
  message(STATUS "Module ${module}: ${KINEMA_${module}}")
endforeach()

add_subdirectory(src)

enable_testing()
if(KINEMA_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(KINEMA_BUILD_TESTS OR KINEMA_BUILD_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
# The benchmarks compare with and read images through OpenImageIO.
if(KINEMA_BUILD_BENCH AND KINEMA_OIIO)
  add_subdirectory(bench)
endif()
