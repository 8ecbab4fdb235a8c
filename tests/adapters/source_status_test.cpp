// The counters every source publishes: what the source's thread adds is what status()
// readers see, from any thread.
#include "adapters/source_status.h"

#include <thread>

#include <gtest/gtest.h>

namespace fovea::adapters {
namespace {

TEST(SourceCounters, ASnapshotHoldsWhatWasCounted) {
    SourceCounters c;
    EXPECT_EQ(c.snapshot().state, LinkState::Stopped);
    c.set_state(LinkState::Degraded);
    c.add_frames();
    c.add_frames(4);
    c.add_samples(7);
    c.add_dropped(2);
    c.add_errors();
    c.set_last_error("bind to vcan9: No such device");
    const SourceStatus s = c.snapshot();
    EXPECT_EQ(s.state, LinkState::Degraded);
    EXPECT_EQ(s.frames, 5u);
    EXPECT_EQ(s.samples, 7u);
    EXPECT_EQ(s.dropped, 2u);
    EXPECT_EQ(s.errors, 1u);
    EXPECT_EQ(s.last_error, "bind to vcan9: No such device");
    EXPECT_EQ(to_string(s.state), "degraded");
}

TEST(SourceCounters, ReadersOnOtherThreadsSeeEveryCountOnceTheWriterIsDone) {
    SourceCounters c;
    std::thread writer([&] {
        for (int i = 0; i < 10000; ++i) {
            c.add_frames();
            c.add_samples(3);
            if (i % 1000 == 0) c.set_last_error("error " + std::to_string(i));
        }
        c.set_state(LinkState::Finished);
    });
    std::uint64_t seen = 0;
    while (c.snapshot().state != LinkState::Finished) {
        const SourceStatus s = c.snapshot();
        EXPECT_GE(s.frames, seen) << "counters never go back";
        seen = s.frames;
    }
    writer.join();
    const SourceStatus s = c.snapshot();
    EXPECT_EQ(s.frames, 10000u);
    EXPECT_EQ(s.samples, 30000u);
    EXPECT_EQ(s.last_error, "error 9000");
}

}  // namespace
}  // namespace fovea::adapters
