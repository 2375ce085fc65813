// libFuzzer target for the ASF/AMC reader: any input either parses or throws InputError;
// nothing else (no crash, no other exception, no sanitizer report). The first half of the
// input is the ASF, the rest the AMC read against it.
//
//   clang++ -std=c++20 -g -O1 -fsanitize=fuzzer,address,undefined -Iinclude \
//     -I/usr/include/eigen3 tests/fuzz/acclaim_fuzz.cpp src/{acclaim_read,skeleton,rotation,error,file}.cpp \
//     -o /tmp/acclaim_fuzz && /tmp/acclaim_fuzz -max_total_time=60 data/
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "kinema/acclaim.h"
#include "kinema/error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const std::size_t split = text.find("\n:FULLY-SPECIFIED");
  const std::string_view asf = text.substr(0, split);
  const std::string_view amc = split == std::string_view::npos ? "" : text.substr(split + 1);
  try {
    const kinema::Skeleton skeleton = kinema::parse_asf(asf, "fuzz.asf");
    kinema::parse_amc(amc, "fuzz.amc", skeleton);
  } catch (const kinema::InputError&) {
  }
  return 0;
}
