# The renderer's tests: rendering, cameras, strips, sequences, the golden images and the
# GL backends. Label `render`: the builds with one backend only run these (scripts/test.sh).
kinema_add_tests(kinema_render_tests
  SOURCES render_test.cpp camera_test.cpp bvh_render_test.cpp dialect_render_test.cpp
          golden_test.cpp strip_test.cpp label_test.cpp render_safety_test.cpp
          smoothing_test.cpp sequence_test.cpp transparency_test.cpp gl_backend_test.cpp
          render_job_test.cpp scene_test.cpp still_test.cpp trail_test.cpp
          translated_joints_test.cpp
  LIBRARIES kinema_render kinema_oiio LABELS render)
# smoothing_test.cpp tests a header private to src/render.
target_include_directories(kinema_render_tests PRIVATE "${PROJECT_SOURCE_DIR}/src/render")
# Those draw with auto: the first of KINEMA_GL_BACKENDS (egl when built). The tests that
# draw in-process run again on every other backend built, KINEMA_GL naming it
# (support/render_support.h): e.g. `ctest -R '^osmesa\.'`.
set(KINEMA_OTHER_GL_BACKENDS ${KINEMA_GL_BACKENDS})
list(POP_FRONT KINEMA_OTHER_GL_BACKENDS)
foreach(backend IN LISTS KINEMA_OTHER_GL_BACKENDS)
  gtest_discover_tests(kinema_render_tests DISCOVERY_TIMEOUT 60 TEST_PREFIX "${backend}."
    TEST_FILTER "Renderer.*:ClipView.*:SceneView.*:Still.*:Camera.*:*Golden.*:GoldenFailure.*:Perturbation.*:Strip.*:StripRender.*:Sequence.*:GlBackend.*"
    PROPERTIES ENVIRONMENT KINEMA_GL=${backend} LABELS render)
endforeach()
