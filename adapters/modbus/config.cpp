#include "adapters/modbus/config.h"

#include <array>
#include <utility>

namespace fovea::adapters::modbus {

namespace {

constexpr std::array<std::pair<Table, std::string_view>, 4> kTables{{
    {Table::Coil, "coil"},
    {Table::DiscreteInput, "discrete"},
    {Table::Holding, "holding"},
    {Table::Input, "input"},
}};

constexpr std::array<std::pair<DataType, std::string_view>, 10> kTypes{{
    {DataType::Bool, "bool"},
    {DataType::Bit, "bit"},
    {DataType::Int16, "int16"},
    {DataType::UInt16, "uint16"},
    {DataType::Int32, "int32"},
    {DataType::UInt32, "uint32"},
    {DataType::Int64, "int64"},
    {DataType::UInt64, "uint64"},
    {DataType::Float32, "float32"},
    {DataType::Float64, "float64"},
}};

}  // namespace

std::string_view to_string(Table t) {
    for (const auto& [table, name] : kTables)
        if (table == t) return name;
    return "invalid";
}

std::string_view to_string(DataType t) {
    for (const auto& [type, name] : kTypes)
        if (type == t) return name;
    return "invalid";
}

std::optional<Table> parse_table(std::string_view s) {
    for (const auto& [table, name] : kTables)
        if (name == s) return table;
    return std::nullopt;
}

std::optional<DataType> parse_data_type(std::string_view s) {
    for (const auto& [type, name] : kTypes)
        if (name == s) return type;
    return std::nullopt;
}

int width_of(DataType t) {
    switch (t) {
        case DataType::Bool:
        case DataType::Bit:
        case DataType::Int16:
        case DataType::UInt16:
            return 1;
        case DataType::Int32:
        case DataType::UInt32:
        case DataType::Float32:
            return 2;
        case DataType::Int64:
        case DataType::UInt64:
        case DataType::Float64:
            return 4;
    }
    return 1;
}

bool is_bit_table(Table t) {
    return t == Table::Coil || t == Table::DiscreteInput;
}

}  // namespace fovea::adapters::modbus
