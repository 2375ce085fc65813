kinema_add_tests(kinema_video_tests SOURCES video_test.cpp audio_test.cpp
                 LIBRARIES kinema_video kinema_oiio LABELS render)
