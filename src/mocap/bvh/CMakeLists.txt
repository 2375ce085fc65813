# kinema_bvh: BVH files, read and written.
add_library(kinema_bvh STATIC bvh_read.cpp bvh_write.cpp)
target_link_libraries(kinema_bvh PUBLIC kinema_mocap)
