# kinema_image: the 8-bit image, colours, the PNG encoder (libdeflate) and decoder
# (libspng), text drawn with FreeType, and the program's side of the OpenImageIO module
# (oiio_module_loader.cpp; diff_checks.cpp, the diff job's checks): other formats are written
# through it when it is there.
pkg_check_modules(LIBDEFLATE REQUIRED IMPORTED_TARGET libdeflate)
pkg_check_modules(SPNG REQUIRED IMPORTED_TARGET spng)
find_package(Freetype REQUIRED)
add_library(kinema_image STATIC color.cpp png.cpp image.cpp text_drawing.cpp
                                oiio_module_loader.cpp diff_checks.cpp)
target_link_libraries(kinema_image PUBLIC kinema_base
                      PRIVATE PkgConfig::LIBDEFLATE PkgConfig::SPNG Freetype::Freetype)
