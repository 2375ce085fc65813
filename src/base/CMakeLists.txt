# kinema_base: errors, text and file reading, the atomic writer, frame lists and paths,
# shards, CSV, the CPU count, the loader of the modules (module.h).
add_library(kinema_base STATIC
  error.cpp cpu.cpp text.cpp line_reader.cpp file_kind.cpp file.cpp frame_path.cpp number_format.cpp
  shard.cpp frame_list.cpp csv.cpp module.cpp workers.cpp)
target_include_directories(kinema_base PUBLIC "${PROJECT_SOURCE_DIR}/include")
# RFC 4180 CSV (kinema batch's manifests): Debian's libcsv, which has no pkg-config file.
find_path(LIBCSV_INCLUDE_DIR csv.h REQUIRED)
find_library(LIBCSV_LIBRARY csv REQUIRED)
target_include_directories(kinema_base PRIVATE "${LIBCSV_INCLUDE_DIR}")
target_link_libraries(kinema_base PRIVATE "${LIBCSV_LIBRARY}" ${CMAKE_DL_LIBS})
