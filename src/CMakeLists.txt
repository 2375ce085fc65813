# One folder, one library, in the order they depend on each other (no arrow runs up):
#   base -> mocap -> mocap/acclaim, mocap/bvh -> mocap/io -> align
#   base -> image -> render -> cli (the program); render also uses align
# and the two modules the program loads on demand, oiio (OpenImageIO) and video (FFmpeg).
# kinema_host_modules(TARGET): a program that loads the modules. They call back into it for
# kinema's own functions (so that the process has one atomic writer and one input limit),
# so it exports them and holds every object of the libraries below the modules, not only
# those it calls itself: a function only a module uses is still there to bind.
function(kinema_host_modules target)
  set_target_properties(${target} PROPERTIES ENABLE_EXPORTS ON)
  target_sources(${target} PRIVATE $<TARGET_OBJECTS:kinema_base> $<TARGET_OBJECTS:kinema_image>)
  target_link_libraries(${target} PRIVATE kinema_image)  # and what those objects link
endfunction()

add_subdirectory(base)
add_subdirectory(mocap)
add_subdirectory(mocap/acclaim)
add_subdirectory(mocap/bvh)
add_subdirectory(mocap/positions)
add_subdirectory(mocap/io)
add_subdirectory(align)
add_subdirectory(image)
if(KINEMA_OIIO)
  add_subdirectory(oiio)
endif()
add_subdirectory(render)
if(KINEMA_VIDEO)
  add_subdirectory(video)
endif()
add_subdirectory(cli)
