# The program, run as a user runs it: every command, batch manifests, shards, the modules
# loaded on demand.
kinema_add_tests(kinema_cli_tests
  SOURCES cli_test.cpp dialects_cli_test.cpp warp_cli_test.cpp frames_cli_test.cpp
          shard_cli_test.cpp batch_test.cpp signals_test.cpp lazy_modules_test.cpp
          bvh_translation_cli_test.cpp
          positions_cli_test.cpp scene_cli_test.cpp align_cli_test.cpp
          jobs_cli_test.cpp audio_cli_test.cpp
  LIBRARIES kinema_mocap_io)
