find_package(GTest REQUIRED)
include(GoogleTest)

# Tests that read ../shared (real CMU clips) find it here; they skip when it is absent
# and fail instead when the environment variable CI is set.
get_filename_component(KINEMA_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" ABSOLUTE)

add_executable(kinema_tests
  test_support.cpp
  acclaim_test.cpp
  acclaim_dialects_test.cpp
  skeleton_builder_test.cpp
  bvh_test.cpp
  file_test.cpp
  text_test.cpp
  kinematics_test.cpp
  cli_test.cpp
  dialects_cli_test.cpp
  rotation_test.cpp
  timewarp_test.cpp
  warp_cli_test.cpp
  shard_test.cpp
  frame_list_test.cpp
  frames_cli_test.cpp
  shard_cli_test.cpp
  csv_test.cpp
  batch_test.cpp
  signals_test.cpp
  lazy_modules_test.cpp
)
target_link_libraries(kinema_tests PRIVATE kinema_lib GTest::gtest_main)
target_compile_definitions(kinema_tests PRIVATE
  KINEMA_VERSION="${PROJECT_VERSION}"
  KINEMA_SHARED_DIR="${KINEMA_SHARED_DIR}"
  KINEMA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  KINEMA_BINARY="$<TARGET_FILE:kinema>")
add_dependencies(kinema_tests kinema)
gtest_discover_tests(kinema_tests DISCOVERY_TIMEOUT 60)

# The renderer's tests (issue 3): image comparison, rendering, the command line and the
# golden images. A program of their own, so that the parser's tests need no OpenGL.
add_executable(kinema_render_tests
  test_support.cpp
  image_test.cpp
  render_test.cpp
  camera_test.cpp
  bvh_render_test.cpp
  dialect_render_test.cpp
  golden_test.cpp
  strip_test.cpp
  label_test.cpp
  render_safety_test.cpp
  png_test.cpp
  smoothing_test.cpp
  sequence_test.cpp
  transparency_test.cpp
  compare_test.cpp
  gl_backend_test.cpp
  video_test.cpp
  text_drawing_test.cpp
)
# libpng directly: png_test.cpp checks that every PNG kinema encodes decodes in libpng too.
pkg_check_modules(LIBPNG REQUIRED IMPORTED_TARGET libpng)
target_link_libraries(kinema_render_tests PRIVATE kinema_render kinema_video kinema_image_oiio
                      PkgConfig::LIBPNG GTest::gtest_main)
# As the program does for the OpenImageIO module (oiio_module.h), which the renderer's tests
# load too (other formats) and which calls back into the process; test_support.cpp points
# KINEMA_OIIO_MODULE at it.
set_target_properties(kinema_render_tests PROPERTIES ENABLE_EXPORTS ON)
target_include_directories(kinema_render_tests PRIVATE "${PROJECT_SOURCE_DIR}/src/render")
target_compile_definitions(kinema_render_tests PRIVATE
  KINEMA_SHARED_DIR="${KINEMA_SHARED_DIR}"
  KINEMA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  KINEMA_BINARY="$<TARGET_FILE:kinema>"
  KINEMA_GOLDEN_DIR="${PROJECT_SOURCE_DIR}/golden"
  KINEMA_GOLDEN_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/golden-output"
  KINEMA_OIIO_MODULE_PATH="$<TARGET_FILE:kinema_oiio>")
add_dependencies(kinema_render_tests kinema)
gtest_discover_tests(kinema_render_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS render)
# Those draw with auto: the first of KINEMA_GL_BACKENDS (egl when built). The tests that
# draw in-process run again on every other backend built, KINEMA_GL naming it
# (tests/render_support.h): e.g. `ctest -R '^osmesa\.'`.
set(KINEMA_OTHER_GL_BACKENDS ${KINEMA_GL_BACKENDS})
list(POP_FRONT KINEMA_OTHER_GL_BACKENDS)
foreach(backend IN LISTS KINEMA_OTHER_GL_BACKENDS)
  gtest_discover_tests(kinema_render_tests DISCOVERY_TIMEOUT 60 TEST_PREFIX "${backend}."
    TEST_FILTER "Renderer.*:ClipView.*:Camera.*:*Golden.*:GoldenFailure.*:Perturbation.*:Strip.*:StripRender.*:Sequence.*:GlBackend.*"
    PROPERTIES ENVIRONMENT KINEMA_GL=${backend} LABELS render)
endforeach()

# A real Slurm cluster on this machine (scripts/slurm-test.sh: a job array renders the sample
# in shards). It installs slurm-wlm and munge and starts daemons, which a new user running
# scripts/test.sh has not asked for, so it runs only when CI or KINEMA_SLURM_TEST=1 is set and
# is reported as skipped otherwise. `ctest -L slurm` runs just it.
add_test(NAME slurm_job_array
         COMMAND "${PROJECT_SOURCE_DIR}/scripts/slurm-test.sh" --if-enabled
                 "$<TARGET_FILE:kinema>")
set_tests_properties(slurm_job_array PROPERTIES LABELS slurm SKIP_RETURN_CODE 77 TIMEOUT 900)

# Under sanitizers the tests' time limits are longer (test_support.h, time_limit_scale).
if(KINEMA_SANITIZE)
  target_compile_definitions(kinema_tests PRIVATE KINEMA_SANITIZED)
  target_compile_definitions(kinema_render_tests PRIVATE KINEMA_SANITIZED)
endif()
