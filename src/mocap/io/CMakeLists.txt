# kinema_mocap_io: a clip from the files a user names, whatever their format, and the jobs
# over one clip that write a file (clip_jobs.h: positions, warp, convert) or describe it (info).
add_library(kinema_mocap_io STATIC read_clip.cpp clip_jobs.cpp)
target_link_libraries(kinema_mocap_io PUBLIC kinema_acclaim kinema_bvh kinema_positions)
