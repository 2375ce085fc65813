# kinema_image: the 8-bit image, colours, the PNG encoder (ISA-L's igzip at level 1 when
# present, libdeflate otherwise and at every other level) and decoder
# (libspng), text drawn with FreeType, and the program's side of the OpenImageIO module
# (oiio_module_loader.cpp; diff_checks.cpp, the diff job's checks): other formats are written
# through it when it is there.
pkg_check_modules(LIBDEFLATE REQUIRED IMPORTED_TARGET libdeflate)
pkg_check_modules(SPNG REQUIRED IMPORTED_TARGET spng)
pkg_check_modules(ISAL QUIET IMPORTED_TARGET libisal)  # optional: png.h, level 1
find_package(Freetype REQUIRED)
add_library(kinema_image STATIC color.cpp png.cpp image.cpp text_drawing.cpp
                                oiio_module_loader.cpp diff_checks.cpp)
target_link_libraries(kinema_image PUBLIC kinema_base
                      PRIVATE PkgConfig::LIBDEFLATE PkgConfig::SPNG Freetype::Freetype)
# For tests/image, which checks each level's filter.
set(KINEMA_PNG_WITH_ISAL ${ISAL_FOUND} CACHE INTERNAL "png.cpp's level 1 is igzip's")
if(ISAL_FOUND)
  target_link_libraries(kinema_image PRIVATE PkgConfig::ISAL)
  target_compile_definitions(kinema_image PRIVATE KINEMA_HAVE_ISAL)
else()
  message(STATUS "libisal not found: PNG level 1 by libdeflate (slower; scripts/bootstrap.sh)")
endif()
