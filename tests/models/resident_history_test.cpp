// HistoryPolicy::resident: a live session's histories hold all their memory from the
// start, so filling them costs none (the vcan flood's memory grew 59 MB in 4.5 minutes
// while lazily allocated rings filled and the kernel's khugepaged rounded their partly
// used 2 MiB regions up). The lazy default is measured too, so the test can tell them
// apart on this machine.

#include <gtest/gtest.h>

#include "models/process_model.h"
#include "tests/support/resident_memory.h"

namespace fovea::models {
namespace {

using fovea::testing::resident_bytes;

constexpr std::size_t kSignals = 16;
constexpr std::size_t kCapacity = std::size_t{1} << 16;  // 1.5 MiB of samples each
constexpr long long kHistoryBytes = kSignals * kCapacity * sizeof(Sample);

struct Histories {
    explicit Histories(bool resident) {
        for (std::size_t i = 0; i < kSignals; ++i)
            (void)registry.add({.name = "s" + std::to_string(i), .expected_period_ns = 1'000'000});
        HistoryPolicy policy;
        policy.duration_ns = static_cast<std::int64_t>(kCapacity - 1) * 1'000'000;
        policy.resident = resident;
        model = std::make_unique<ProcessModel>(registry, policy);
    }
    // Every ring once round: each slot written.
    void fill() {
        for (std::size_t k = 0; k < kCapacity; ++k)
            for (SignalId id = 0; id < kSignals; ++id)
                ASSERT_EQ(model->append({static_cast<std::int64_t>(k), 1.0, id, {}}),
                          ProcessModel::Append::Ok);
    }
    SignalRegistry registry;
    std::unique_ptr<ProcessModel> model;
};

TEST(ResidentHistory, AResidentModelHoldsItsMemoryFromTheStartAndFillingItCostsNone) {
    const long long before = resident_bytes();
    Histories h(/*resident=*/true);
    const long long built = resident_bytes();
    ASSERT_EQ(h.model->history(0).capacity(), kCapacity);
    EXPECT_GE(built - before, kHistoryBytes * 9 / 10);
    h.fill();
    EXPECT_LT(resident_bytes() - built, kHistoryBytes / 100) << "filling the rings grew RSS";
}

TEST(ResidentHistory, ALazyModelGrowsAsItFills) {
    const long long before = resident_bytes();
    Histories h(/*resident=*/false);
    const long long built = resident_bytes();
    EXPECT_LT(built - before, kHistoryBytes / 10);
    h.fill();
    EXPECT_GE(resident_bytes() - built, kHistoryBytes * 9 / 10);
}

}  // namespace
}  // namespace fovea::models
