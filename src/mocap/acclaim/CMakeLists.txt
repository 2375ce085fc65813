# kinema_acclaim: ASF skeletons and AMC motions, read and written.
add_library(kinema_acclaim STATIC acclaim_read.cpp acclaim_write.cpp amc_frame_rate.cpp)
target_link_libraries(kinema_acclaim PUBLIC kinema_mocap)
