# libpng directly: png_test.cpp checks that every PNG kinema encodes decodes in libpng too,
# and reads its rows' filters with zlib.
find_package(ZLIB REQUIRED)
kinema_add_tests(kinema_image_tests
  SOURCES image_test.cpp png_test.cpp text_drawing_test.cpp
  LIBRARIES kinema_oiio PkgConfig::LIBPNG ZLIB::ZLIB)
if(KINEMA_PNG_WITH_ISAL)  # src/image/CMakeLists.txt
  target_compile_definitions(kinema_image_tests PRIVATE KINEMA_HAVE_ISAL)
endif()
