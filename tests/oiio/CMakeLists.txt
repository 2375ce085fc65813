# Comparisons and reports; some pairs are rendered first, so the renderer too.
kinema_add_tests(kinema_oiio_tests SOURCES compare_test.cpp LIBRARIES kinema_oiio kinema_render PkgConfig::LIBPNG)
