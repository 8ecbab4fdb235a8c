// libFuzzer harness of the mdf4 reader (see log_fuzz.h for what it checks).
#include "log_fuzz.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    return fuzz_log_reader(data, size, fovea::adapters::can::LogFormat::Mdf4);
}
