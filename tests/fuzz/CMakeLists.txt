# The fuzz targets. With KINEMA_BUILD_FUZZ (clang, scripts/fuzz.sh) each is a libFuzzer
# program; otherwise each is built with a small main() that replays the seed corpus and
# every regression input from past findings, as a ctest test with any compiler.
set(fuzz_targets asf amc bvh options csv png positions map_file)
foreach(target IN LISTS fuzz_targets)
  if(KINEMA_BUILD_FUZZ)
    add_executable(${target}_fuzz ${target}_fuzz.cpp)
    target_link_options(${target}_fuzz PRIVATE -fsanitize=fuzzer)
    set(program ${target}_fuzz)
  else()
    add_executable(${target}_fuzz_replay ${target}_fuzz.cpp replay_main.cpp)
    set(program ${target}_fuzz_replay)
    add_test(NAME fuzz_inputs_${target}
             COMMAND ${program} "${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target}"
                     "${CMAKE_CURRENT_SOURCE_DIR}/regressions/${target}")
  endif()
  target_compile_definitions(${program} PRIVATE KINEMA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # The option parsers include the renderer's size limit and image paths.
  if(target STREQUAL "options")
    target_link_libraries(${program} PRIVATE kinema_render)
  elseif(target STREQUAL "png")
    # The PNG decoder path of kinema diff (image_oiio.h): OpenImageIO's image types.
    target_link_libraries(${program} PRIVATE kinema_oiio)
  else()
    target_link_libraries(${program} PRIVATE kinema_mocap_io)
  endif()
endforeach()
