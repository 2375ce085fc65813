# kinema_video: the video writers through FFmpeg's libraries (kinema/video/video.h). The
# program does not link FFmpeg (loading it is slow, kinema/video/video_module.h): these
# objects go into the module kinema_video.so beside the program, loaded when a video is
# written (src/render/video_module_loader.cpp). Tests link the static library kinema_video.
add_library(kinema_video_objects OBJECT video.cpp audio_track.cpp)
set_target_properties(kinema_video_objects PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(kinema_video_objects PUBLIC "${PROJECT_SOURCE_DIR}/include")
target_link_libraries(kinema_video_objects PUBLIC PkgConfig::VIDEO Eigen3::Eigen)
add_library(kinema_video STATIC $<TARGET_OBJECTS:kinema_video_objects>)
target_link_libraries(kinema_video PUBLIC kinema_render PRIVATE PkgConfig::VIDEO)
add_library(kinema_video_module MODULE video_module.cpp $<TARGET_OBJECTS:kinema_video_objects>)
set_target_properties(kinema_video_module PROPERTIES PREFIX "" OUTPUT_NAME kinema_video
                                                     CXX_VISIBILITY_PRESET default
                                                     LIBRARY_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}")
target_include_directories(kinema_video_module PRIVATE "${PROJECT_SOURCE_DIR}/include")
target_link_libraries(kinema_video_module PRIVATE PkgConfig::VIDEO Eigen3::Eigen)
