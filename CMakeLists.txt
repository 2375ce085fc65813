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

# kinema_optional(NAME "DOC" PACKAGE...): the cache option KINEMA_WITH_<NAME>, AUTO (used if
# pkg-config finds every package), ON (required) or OFF; KINEMA_<NAME> says whether it is used,
# and PkgConfig::<NAME> is its imported target.
function(kinema_optional name doc)
  set(KINEMA_WITH_${name} AUTO CACHE STRING "${doc}: AUTO, ON or OFF")
  set_property(CACHE KINEMA_WITH_${name} PROPERTY STRINGS AUTO ON OFF)
  if(KINEMA_WITH_${name} STREQUAL "ON")
    pkg_check_modules(${name} REQUIRED IMPORTED_TARGET ${ARGN})
  elseif(KINEMA_WITH_${name} STREQUAL "AUTO")
    pkg_check_modules(${name} IMPORTED_TARGET ${ARGN})
  elseif(NOT KINEMA_WITH_${name} STREQUAL "OFF")
    message(FATAL_ERROR "KINEMA_WITH_${name} must be AUTO, ON or OFF, not ${KINEMA_WITH_${name}}")
  endif()
  if(NOT KINEMA_WITH_${name} STREQUAL "OFF" AND ${name}_FOUND)
    set(KINEMA_${name} ON PARENT_SCOPE)
  else()
    set(KINEMA_${name} OFF PARENT_SCOPE)
  endif()
endfunction()

# kinema_embed_files(TARGET HEADER NAMESPACE FUNCTION FILE...): FILE... compiled into TARGET as
# byte arrays (cmake/embed_files.cmake), read back by FUNCTION(file name), declared in HEADER.
function(kinema_embed_files target header namespace function)
  set(output "${PROJECT_BINARY_DIR}/generated/${function}.cpp")
  add_custom_command(
    OUTPUT "${output}"
    COMMAND "${CMAKE_COMMAND}" "-DOUTPUT=${output}" "-DFILES=${ARGN}" "-DHEADER=${header}"
            "-DNAMESPACE=${namespace}" "-DFUNCTION=${function}"
            -P "${PROJECT_SOURCE_DIR}/cmake/embed_files.cmake"
    DEPENDS ${ARGN} "${PROJECT_SOURCE_DIR}/cmake/embed_files.cmake"
    COMMENT "Embedding the files of ${function}"
    VERBATIM)
  target_sources(${target} PRIVATE "${output}")
endfunction()

# The OpenGL backends (src/render), at least one.
kinema_optional(EGL "The EGL backend (libegl-dev)" egl)
kinema_optional(OSMESA "The OSMesa backend (libosmesa6-dev)" osmesa)
set(KINEMA_GL_BACKENDS "")
foreach(backend IN ITEMS EGL OSMESA)
  if(KINEMA_${backend})
    string(TOLOWER "${backend}" module)
    list(APPEND KINEMA_GL_BACKENDS ${module})
  endif()
endforeach()
if(NOT KINEMA_GL_BACKENDS)
  message(FATAL_ERROR "No OpenGL backend: install libegl-dev (EGL) or libosmesa6-dev (OSMesa), "
                      "or do not turn both off")
endif()
message(STATUS "OpenGL backends: ${KINEMA_GL_BACKENDS}")

# The modules the program loads on demand (src/oiio: OpenImageIO; src/video: FFmpeg). A
# program built without one says so when it is needed ("cannot load kinema's ... module")
# and does the rest.
kinema_optional(OIIO "The OpenImageIO module (libopenimageio-dev)" OpenImageIO)
kinema_optional(VIDEO "The FFmpeg video module (libav*-dev)"
                libavformat libavcodec libavfilter libswscale libswresample libavutil)
message(STATUS "Modules: OpenImageIO ${KINEMA_OIIO}, video ${KINEMA_VIDEO}")

# The Python module (python/): pybind11 from Debian's pybind11-dev, for Debian's own
# interpreter (/usr/bin/python3, whose numpy and pytest the tests use), not whatever
# python3 comes first on PATH. AUTO builds it when both are found.
set(KINEMA_BUILD_PYTHON AUTO CACHE STRING "The Python module (pybind11-dev, python3-dev): AUTO, ON or OFF")
set_property(CACHE KINEMA_BUILD_PYTHON PROPERTY STRINGS AUTO ON OFF)
set(KINEMA_PYTHON OFF)
if(NOT KINEMA_BUILD_PYTHON MATCHES "^(AUTO|ON|OFF)$")
  message(FATAL_ERROR "KINEMA_BUILD_PYTHON must be AUTO, ON or OFF, not ${KINEMA_BUILD_PYTHON}")
elseif(KINEMA_SANITIZE AND KINEMA_BUILD_PYTHON STREQUAL "AUTO")
  # A sanitized extension does not load into Debian's interpreter (the sanitizer's runtime
  # must come first in the process).
  message(STATUS "Python module: not with KINEMA_SANITIZE")
elseif(NOT KINEMA_BUILD_PYTHON STREQUAL "OFF")
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The interpreter the Python module is for")
  set(PYBIND11_FINDPYTHON ON)
  if(KINEMA_BUILD_PYTHON STREQUAL "ON")
    find_package(Python 3.8 REQUIRED COMPONENTS Interpreter Development.Module)
    find_package(pybind11 2.10 CONFIG REQUIRED)
  else()
    find_package(Python 3.8 COMPONENTS Interpreter Development.Module)
    if(Python_FOUND)
      find_package(pybind11 2.10 CONFIG)
    endif()
  endif()
  if(Python_FOUND AND pybind11_FOUND)
    set(KINEMA_PYTHON ON)
    # The extension is a shared object holding the libraries: their code must be PIC.
    set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  endif()
endif()
message(STATUS "Python module: ${KINEMA_PYTHON}")

add_subdirectory(src)
if(KINEMA_PYTHON)
  add_subdirectory(python)
endif()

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
