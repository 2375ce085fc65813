# The program kinema: one <command>_command.cpp each, their options and one call into the
# library; usage, progress and interruption (Ctrl-C) handling.
add_executable(kinema
  main.cpp usage.cpp interrupt.cpp clip_loading.cpp render_options.cpp scene_options.cpp
  info_command.cpp positions_command.cpp warp_command.cpp convert_command.cpp
  render_command.cpp batch_command.cpp diff_command.cpp strip_command.cpp still_command.cpp
  align_command.cpp)
target_link_libraries(kinema PRIVATE kinema_render kinema_align CLI11::CLI11)
# Beside the modules in the build tree, and their host (kinema_host_modules).
set_target_properties(kinema PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}")
kinema_host_modules(kinema)
# `kinema --version`: the project's version, one place (project() in the top CMakeLists.txt).
target_compile_definitions(kinema PRIVATE KINEMA_VERSION="${PROJECT_VERSION}")
foreach(module IN ITEMS oiio video)
  if(TARGET kinema_${module}_module)
    add_dependencies(kinema kinema_${module}_module)
  endif()
endforeach()
