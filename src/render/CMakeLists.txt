# kinema_render: OpenGL 3.3 core through EGL (surfaceless) or OSMesa, both llvmpipe in
# software with no display (kinema/render/gl_backend.h); camera, figures and scenes, the
# frame renderer, frame sequences and strips; the program's side of the video module
# (formats and checks, video_options.cpp; the loader, video_module_loader.cpp). shaders/
# is embedded into the binary so that it runs from any directory.
file(GLOB KINEMA_SHADERS CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/shaders/*.glsl")
add_library(kinema_render STATIC
  gl.cpp gl_backend.cpp context.cpp shader.cpp framebuffer.cpp scene.cpp renderer.cpp camera.cpp figure.cpp
  clip_view.cpp trail.cpp scene_view.cpp scene_job.cpp still.cpp sequence.cpp strip.cpp render_job.cpp strip_job.cpp video_options.cpp video_module_loader.cpp)
kinema_embed_files(kinema_render shader_sources.h kinema::render embedded_shader ${KINEMA_SHADERS})
target_include_directories(kinema_render PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(kinema_render PUBLIC kinema_mocap_io kinema_align kinema_image)
foreach(module IN LISTS KINEMA_GL_BACKENDS)
  string(TOUPPER "${module}" backend)
  target_sources(kinema_render PRIVATE context_${module}.cpp)
  target_link_libraries(kinema_render PRIVATE PkgConfig::${backend})
  target_compile_definitions(kinema_render PRIVATE KINEMA_WITH_${backend})
endforeach()
