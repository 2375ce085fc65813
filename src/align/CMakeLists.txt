# kinema_align: which frame of one motion matches each frame of another (dynamic time
# warping in a band) and the warp curve made of it; the align job.
add_library(kinema_align STATIC align.cpp align_job.cpp dtw.cpp)
target_link_libraries(kinema_align PUBLIC kinema_mocap_io)
