find_package(GTest REQUIRED)
include(GoogleTest)

# Tests that read ../shared (real CMU clips) find it here; they skip when it is absent
# and fail instead when the environment variable CI is set.
get_filename_component(KINEMA_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" ABSOLUTE)

# kinema_add_tests(NAME SOURCES... LIBRARIES ... [LABELS ...]): one GoogleTest program for a
# folder's tests, with the shared helpers (support/) and what they need to know of the build.
function(kinema_add_tests name)
  cmake_parse_arguments(arg "" "" "SOURCES;LIBRARIES;LABELS" ${ARGN})
  add_executable(${name} "${PROJECT_SOURCE_DIR}/tests/support/test_support.cpp" ${arg_SOURCES})
  target_include_directories(${name} PRIVATE "${PROJECT_SOURCE_DIR}/tests")
  target_link_libraries(${name} PRIVATE ${arg_LIBRARIES} GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    KINEMA_VERSION="${PROJECT_VERSION}"
    KINEMA_SHARED_DIR="${KINEMA_SHARED_DIR}"
    KINEMA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    KINEMA_BINARY="$<TARGET_FILE:kinema>"
    KINEMA_GOLDEN_DIR="${PROJECT_SOURCE_DIR}/golden"
    KINEMA_GOLDEN_OUTPUT_DIR="${PROJECT_BINARY_DIR}/tests/golden-output")
  if(TARGET kinema_oiio_module)
    # The OpenImageIO module of this build, for the tests that write other formats
    # (support/test_support.cpp points KINEMA_OIIO_MODULE at it). It calls back into the
    # process, as into the program.
    target_compile_definitions(${name} PRIVATE
      KINEMA_OIIO_MODULE_PATH="$<TARGET_FILE:kinema_oiio_module>")
    set_target_properties(${name} PROPERTIES ENABLE_EXPORTS ON)
    kinema_host_modules(${name})
  endif()
  # Under sanitizers the tests' time limits are longer (support/test_support.h).
  if(KINEMA_SANITIZE)
    target_compile_definitions(${name} PRIVATE KINEMA_SANITIZED)
  endif()
  add_dependencies(${name} kinema)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${arg_LABELS}")
endfunction()

add_subdirectory(base)
add_subdirectory(mocap)
add_subdirectory(align)
add_subdirectory(cli)
# libpng: the image tests decode kinema's PNGs with it, the comparison tests write PNGs that
# kinema does not (16-bit, grey, palette, hostile headers).
pkg_check_modules(LIBPNG REQUIRED IMPORTED_TARGET libpng)
# The tests of images, rendering and video read images through OpenImageIO.
if(KINEMA_OIIO)
  add_subdirectory(image)
  add_subdirectory(oiio)
  add_subdirectory(render)
  if(KINEMA_VIDEO)
    add_subdirectory(video)
  endif()
else()
  message(STATUS "Without the OpenImageIO module: the image, render and video tests are not built")
endif()

# A real Slurm cluster on this machine (scripts/slurm-test.sh: a job array renders the sample
# in shards). It installs slurm-wlm and munge and starts daemons, which a new user running
# scripts/test.sh has not asked for, so it runs only when CI or KINEMA_SLURM_TEST=1 is set and
# is reported as skipped otherwise. `ctest -L slurm` runs just it.
add_test(NAME slurm_job_array
         COMMAND "${PROJECT_SOURCE_DIR}/scripts/slurm-test.sh" --if-enabled
                 "$<TARGET_FILE:kinema>")
set_tests_properties(slurm_job_array PROPERTIES LABELS slurm SKIP_RETURN_CODE 77 TIMEOUT 900)

# The Python module's tests (tests/python: pytest under the interpreter the module is built
# for), one ctest test per file so that they run side by side. A build without the module
# skips them, but on CI it fails instead: CI must run them. Sanitized builds have no module
# (a sanitized extension does not load into an interpreter built without the sanitizer).
file(GLOB KINEMA_PYTHON_TESTS CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/tests/python/test_*.py")
if(KINEMA_PYTHON)
  foreach(file IN LISTS KINEMA_PYTHON_TESTS)
    get_filename_component(name "${file}" NAME_WE)
    add_test(NAME python_${name}
             COMMAND "${Python_EXECUTABLE}" -m pytest -q -p no:cacheprovider "${file}")
    set_tests_properties(python_${name} PROPERTIES
      LABELS python TIMEOUT 900
      ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;KINEMA_BINARY=$<TARGET_FILE:kinema>;KINEMA_BUILD_DIR=${PROJECT_BINARY_DIR};KINEMA_SHARED_DIR=${KINEMA_SHARED_DIR}")
  endforeach()
elseif(NOT KINEMA_SANITIZE)
  add_test(NAME python_module_built
           COMMAND sh -c "if [ -n \"$CI\" ]; then echo 'kinema: the Python module was not built (KINEMA_BUILD_PYTHON; scripts/bootstrap.sh installs pybind11-dev python3-dev)' >&2; exit 1; fi; exit 77")
  set_tests_properties(python_module_built PROPERTIES LABELS python SKIP_RETURN_CODE 77)
endif()
