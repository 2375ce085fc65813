# libpng directly: png_test.cpp checks that every PNG kinema encodes decodes in libpng too.
kinema_add_tests(kinema_image_tests
  SOURCES image_test.cpp png_test.cpp text_drawing_test.cpp
  LIBRARIES kinema_oiio PkgConfig::LIBPNG)
