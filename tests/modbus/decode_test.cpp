#include "adapters/modbus/decode.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

namespace fovea::adapters::modbus {
namespace {

using Words = std::vector<std::uint16_t>;

PointConfig point(DataType type, Order words = Order::Big, Order bytes = Order::Big) {
    PointConfig p;
    p.signal = "x";
    p.type = type;
    p.word_order = words;
    p.byte_order = bytes;
    return p;
}

// The same float32 12.5 (0x41480000) in the four layouts devices use: ABCD, CDAB, BADC, DCBA.
TEST(ModbusDecode, Float32InAllFourWordAndByteOrders) {
    EXPECT_EQ(decode_raw(point(DataType::Float32), Words{0x4148, 0x0000}), 12.5);
    EXPECT_EQ(decode_raw(point(DataType::Float32, Order::Little), Words{0x0000, 0x4148}), 12.5);
    EXPECT_EQ(
        decode_raw(point(DataType::Float32, Order::Big, Order::Little), Words{0x4841, 0x0000}),
        12.5);
    EXPECT_EQ(
        decode_raw(point(DataType::Float32, Order::Little, Order::Little), Words{0x0000, 0x4841}),
        12.5);
}

TEST(ModbusDecode, SignedAndUnsignedIntegersOfEveryWidth) {
    EXPECT_EQ(decode_raw(point(DataType::Int16), Words{0xFFFE}), -2);
    EXPECT_EQ(decode_raw(point(DataType::UInt16), Words{0xFFFE}), 65534);
    EXPECT_EQ(decode_raw(point(DataType::Int32), Words{0xFFFF, 0xFFFE}), -2);
    EXPECT_EQ(decode_raw(point(DataType::UInt32), Words{0xFFFF, 0xFFFE}), 4294967294.0);
    EXPECT_EQ(decode_raw(point(DataType::Int32, Order::Little), Words{0x5678, 0x1234}), 0x12345678);
    EXPECT_EQ(decode_raw(point(DataType::Int64), Words{0xFFFF, 0xFFFF, 0xFFFF, 0xFF85}), -123);
    EXPECT_EQ(decode_raw(point(DataType::UInt64), Words{0x0000, 0x0001, 0x0000, 0x0000}),
              4294967296.0);
    EXPECT_EQ(
        decode_raw(point(DataType::Int64, Order::Little), Words{0x0003, 0x0002, 0x0001, 0x0000}),
        static_cast<double>(0x0000000100020003LL));
}

TEST(ModbusDecode, Float64BigEndianIsPi) {
    // 0x400921FB54442D18 is the double nearest pi.
    EXPECT_EQ(decode_raw(point(DataType::Float64), Words{0x4009, 0x21FB, 0x5444, 0x2D18}),
              3.141592653589793);
}

TEST(ModbusDecode, BitInRegisterCountsFromTheLeastSignificantBit) {
    PointConfig p = point(DataType::Bit);
    p.bit = 0;
    EXPECT_EQ(decode_raw(p, Words{0x8001}), 1);
    p.bit = 1;
    EXPECT_EQ(decode_raw(p, Words{0x8001}), 0);
    p.bit = 15;
    EXPECT_EQ(decode_raw(p, Words{0x8001}), 1);
}

TEST(ModbusDecode, ScaleAndOffsetGivePhysicalValues) {
    PointConfig p = point(DataType::Int16);
    p.scale = 0.1;
    p.offset = -40;
    EXPECT_DOUBLE_EQ(to_physical(p, decode_raw(p, Words{0x00FA})), -15.0);  // 250 * 0.1 - 40
}

TEST(ModbusDecode, DecimalScalesGiveTheNearestDouble) {
    PointConfig p = point(DataType::Int16);
    p.scale = 0.1;
    EXPECT_EQ(to_physical(p, -1234), -123.4);  // not -123.40000000000001
    p.scale = 0.01;
    EXPECT_EQ(to_physical(p, 2999), 29.99);
    p.scale = 2.5;
    EXPECT_EQ(to_physical(p, 3), 7.5);
}

TEST(ModbusDecode, EnumValuesOutsideTheirTableAreUncertain) {
    PointConfig p = point(DataType::UInt16);
    p.labels = {{0, "stopped"}, {1, "running"}};
    EXPECT_EQ(value_quality(p, 1), models::Quality::good());
    ASSERT_NE(label_of(p, 1), nullptr);
    EXPECT_EQ(*label_of(p, 1), "running");
    EXPECT_EQ(value_quality(p, 7),
              models::Quality::uncertain(models::QualityReason::EngineeringUnitsExceeded));
    EXPECT_EQ(label_of(p, 7), nullptr);

    // A UInt64 register beyond int64 and a fraction cannot be in the table (found by
    // modbus_fuzz: the first one's conversion to int64 was undefined).
    p.type = DataType::UInt64;
    const double beyond = decode_raw(p, Words{0xFFFF, 0xFFFF, 0xFFFF, 0xFFFF});
    EXPECT_EQ(value_quality(p, beyond),
              models::Quality::uncertain(models::QualityReason::EngineeringUnitsExceeded));
    EXPECT_EQ(value_quality(p, 0.5),
              models::Quality::uncertain(models::QualityReason::EngineeringUnitsExceeded));
}

TEST(ModbusDecode, NonFiniteFloatsAreSensorFailures) {
    const PointConfig p = point(DataType::Float32);
    const double nan = decode_raw(p, Words{0x7FC0, 0x0000});
    EXPECT_TRUE(std::isnan(nan));
    EXPECT_EQ(value_quality(p, nan), models::Quality::bad(models::QualityReason::SensorFailure));
    EXPECT_EQ(value_quality(p, decode_raw(p, Words{0x7F80, 0x0000})),
              models::Quality::bad(models::QualityReason::SensorFailure));  // +inf
}

TEST(ModbusDecode, EncodeIsTheInverseOfDecodeForEveryTypeAndOrder) {
    const struct {
        DataType type;
        double value;
    } cases[] = {{DataType::Int16, -1234},
                 {DataType::UInt16, 54321},
                 {DataType::Int32, -123456789},
                 {DataType::UInt32, 3e9},
                 {DataType::Int64, -9.0e15},
                 {DataType::UInt64, 1.8e19},
                 {DataType::Float32, 0.15625},
                 {DataType::Float64, -2.718281828459045},
                 {DataType::Bool, 1}};
    for (const auto& c : cases) {
        for (Order words : {Order::Big, Order::Little}) {
            for (Order bytes : {Order::Big, Order::Little}) {
                PointConfig p = point(c.type, words, bytes);
                const auto raw = encode(p, c.value);
                ASSERT_TRUE(raw) << to_string(c.type) << ": " << raw.error();
                ASSERT_EQ(static_cast<int>(raw->size()), width_of(c.type));
                EXPECT_EQ(decode_raw(p, *raw), c.value) << to_string(c.type);
            }
        }
    }
}

TEST(ModbusDecode, EncodeUndoesScaleAndRoundsToTheRegister) {
    PointConfig p = point(DataType::Int16);
    p.scale = 0.1;
    const auto raw = encode(p, 12.34);
    ASSERT_TRUE(raw);
    EXPECT_EQ((*raw)[0], 123);
}

TEST(ModbusDecode, EncodeRefusesValuesTheTypeCannotHold) {
    const auto int16 = encode(point(DataType::Int16), 40000);
    ASSERT_FALSE(int16);
    EXPECT_EQ(int16.error(), "40000 (raw 40000) does not fit int16 (-32768 .. 32767)");
    EXPECT_FALSE(encode(point(DataType::UInt16), -1));
    EXPECT_FALSE(encode(point(DataType::Bool), 2));
    EXPECT_FALSE(encode(point(DataType::Float32), 1e39));
    const auto nan = encode(point(DataType::Float64), std::numeric_limits<double>::quiet_NaN());
    ASSERT_FALSE(nan);
    EXPECT_EQ(nan.error(), "the value is not a finite number");
    EXPECT_FALSE(encode(point(DataType::UInt64), 18446744073709551616.0));  // 2^64
}

}  // namespace
}  // namespace fovea::adapters::modbus
