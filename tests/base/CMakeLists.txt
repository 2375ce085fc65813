kinema_add_tests(kinema_base_tests
  SOURCES file_test.cpp text_test.cpp line_reader_test.cpp shard_test.cpp frame_list_test.cpp csv_test.cpp
          module_test.cpp
  LIBRARIES kinema_base)
