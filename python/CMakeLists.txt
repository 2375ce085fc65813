# kinema_python: the Python package `kinema` (kinema/__init__.py over the compiled extension
# kinema/_kinema, a thin caller of the library's jobs). In the build tree the package is
# build/python/kinema (PYTHONPATH=build/python), with the modules the program loads on
# demand linked beside the extension; `cmake --install` puts the same folder into the
# interpreter's site-packages (KINEMA_PYTHON_INSTALL_DIR, under the install prefix).
set(KINEMA_PYTHON_PACKAGE "${PROJECT_BINARY_DIR}/python/kinema")
pybind11_add_module(kinema_python MODULE NO_EXTRAS
  module.cpp gl_worker.cpp errors.cpp keywords.cpp clip_binding.cpp render_binding.cpp
  jobs_binding.cpp positions_binding.cpp align_binding.cpp)
target_link_libraries(kinema_python PRIVATE kinema_render ${CMAKE_DL_LIBS})
# The modules call back into their host for kinema's own functions, as into the program.
kinema_host_modules(kinema_python)
target_sources(kinema_python PRIVATE $<TARGET_OBJECTS:kinema_render>)
set_target_properties(kinema_python PROPERTIES
  OUTPUT_NAME _kinema
  CXX_VISIBILITY_PRESET hidden
  LIBRARY_OUTPUT_DIRECTORY "${KINEMA_PYTHON_PACKAGE}")

# The pure-Python part and the stub, copied at build time (edits show after a build).
set(KINEMA_PYTHON_FILES __init__.py __init__.pyi py.typed)
foreach(file IN LISTS KINEMA_PYTHON_FILES)
  add_custom_command(TARGET kinema_python POST_BUILD
    COMMAND "${CMAKE_COMMAND}" -E copy_if_different
            "${CMAKE_CURRENT_SOURCE_DIR}/kinema/${file}" "${KINEMA_PYTHON_PACKAGE}/${file}")
endforeach()
# The modules beside the extension, where it looks for them (module.cpp).
foreach(module IN ITEMS oiio video)
  if(TARGET kinema_${module}_module)
    add_dependencies(kinema_python kinema_${module}_module)
    add_custom_command(TARGET kinema_python POST_BUILD
      COMMAND "${CMAKE_COMMAND}" -E create_symlink "../../kinema_${module}.so"
              "${KINEMA_PYTHON_PACKAGE}/kinema_${module}.so")
  endif()
endforeach()

# Where the package goes under the prefix: the interpreter's own site-packages relative to
# the prefix it belongs to (Debian: lib/python3.11/dist-packages under /usr/local).
execute_process(
  COMMAND "${Python_EXECUTABLE}" -c
          "import os, sys, sysconfig; p = sysconfig.get_path('platlib'); base = next((b for b in ('/usr/local', sys.prefix) if p.startswith(b + '/')), sys.prefix); print(os.path.relpath(p, base))"
  OUTPUT_VARIABLE KINEMA_PYTHON_SITE OUTPUT_STRIP_TRAILING_WHITESPACE)
set(KINEMA_PYTHON_INSTALL_DIR "${KINEMA_PYTHON_SITE}" CACHE PATH
    "Where `cmake --install` puts the package kinema, relative to the install prefix")
install(TARGETS kinema_python LIBRARY DESTINATION "${KINEMA_PYTHON_INSTALL_DIR}/kinema"
        COMPONENT python)
foreach(file IN LISTS KINEMA_PYTHON_FILES)
  install(FILES "kinema/${file}" DESTINATION "${KINEMA_PYTHON_INSTALL_DIR}/kinema" COMPONENT python)
endforeach()
foreach(module IN ITEMS oiio video)
  if(TARGET kinema_${module}_module)
    install(TARGETS kinema_${module}_module LIBRARY
            DESTINATION "${KINEMA_PYTHON_INSTALL_DIR}/kinema" COMPONENT python)
  endif()
endforeach()
