# Skeletons, motions, forward kinematics, warps, and the ASF/AMC and BVH formats.
kinema_add_tests(kinema_mocap_tests
  SOURCES kinematics_test.cpp rotation_test.cpp timewarp_test.cpp skeleton_builder_test.cpp
          acclaim_test.cpp acclaim_dialects_test.cpp bvh_test.cpp bvh_dialects_test.cpp
          body_side_test.cpp
          joint_positions_test.cpp positions_io_test.cpp clip_jobs_test.cpp
  LIBRARIES kinema_mocap_io)
