#include "runtime/sample_csv.h"

#include <gtest/gtest.h>

namespace fovea::runtime {
namespace {

std::string seconds(std::int64_t ns) {
    fmt::memory_buffer b;
    append_seconds(b, ns);
    return fmt::to_string(b);
}

TEST(SampleCsv, TimesAreSecondsWithMicroseconds) {
    EXPECT_EQ(seconds(0), "0.000000");
    EXPECT_EQ(seconds(1'234'567'890), "1.234568");
    EXPECT_EQ(seconds(1'765'000'000'123'456'000), "1765000000.123456");
    EXPECT_EQ(seconds(-1'000), "-0.000001");
    EXPECT_EQ(seconds(-1'500'000'000), "-1.500000");
}

TEST(SampleCsv, WritesRowsWithShortestRoundTripValues) {
    models::SignalRegistry reg;
    (void)reg.add({.name = "v", .unit = "km/h"});
    (void)reg.add({.name = "odd,name", .unit = "\"q\""});
    char* text = nullptr;
    std::size_t size = 0;
    std::FILE* f = open_memstream(&text, &size);
    {
        SampleCsvWriter w(reg, f);
        const std::vector<models::Sample> s{
            {1'000'000, 0.1, 0, {}},
            {2'000'000, 1e300, 1, models::Quality::bad(models::QualityReason::SensorFailure)}};
        w.on_samples(s);
        EXPECT_TRUE(w.flush());
        EXPECT_EQ(w.rows(), 2u);
    }
    std::fclose(f);
    EXPECT_EQ(std::string(text, size),
              "time,signal,value,unit,quality\n"
              "0.001000,v,0.1,km/h,good\n"
              "0.002000,\"odd,name\",1e+300,\"\"\"q\"\"\",bad/sensor_failure\n");
    std::free(text);
}

}  // namespace
}  // namespace fovea::runtime
