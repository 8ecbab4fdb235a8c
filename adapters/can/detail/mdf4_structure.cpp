#include "adapters/can/detail/mdf4_structure.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <unordered_set>

#include <fmt/format.h>

#include "adapters/can/detail/le_bytes.h"
#include "adapters/can/detail/mdf4_block.h"

namespace fovea::adapters::can::detail::mdf4 {

namespace {

// More of any block than a bus logging file has, so that a link loop or a corrupt count
// ends the walk instead of running away.
constexpr std::size_t kMaxChain = 100'000;

// cn_type (section 5.16, table 42) and cn_sync_type.
constexpr std::uint8_t kFixedLength = 0, kVariableLength = 1, kMaster = 2, kVirtualMaster = 3,
                       kVirtualData = 6;
constexpr std::uint8_t kSyncTime = 1;
// cn_data_type.
constexpr std::uint8_t kUintLe = 0, kIntLe = 2, kFloatLe = 4, kByteArray = 10;
// cg_flags.
constexpr std::uint16_t kVlsdGroup = 1 << 0;

}  // namespace

double Conversion::apply(double raw) const {
    switch (kind) {
        case Kind::Identity:
            return raw;
        case Kind::Linear:
            return a0 + a1 * raw;
        case Kind::Rational: {
            const double* p = rational;
            const double den = p[3] * raw * raw + p[4] * raw + p[5];
            return den == 0 ? raw : (p[0] * raw * raw + p[1] * raw + p[2]) / den;
        }
        case Kind::Table:
        case Kind::TableInterpolated: {
            // Keys ascend (section 5.17.4); outside the table the first or last value holds.
            if (table.empty()) return raw;
            if (raw <= table.front().first) return table.front().second;
            if (raw >= table.back().first) return table.back().second;
            const auto it = std::lower_bound(table.begin(), table.end(), raw,
                                             [](const auto& e, double v) { return e.first < v; });
            if (it->first == raw) return it->second;
            const auto& lo = *(it - 1);
            const auto& hi = *it;
            if (kind == Kind::TableInterpolated)
                return lo.second +
                       (hi.second - lo.second) * (raw - lo.first) / (hi.first - lo.first);
            return raw - lo.first <= hi.first - raw ? lo.second : hi.second;  // the nearest key
        }
    }
    return raw;
}

std::uint64_t Field::raw_bits(const std::uint8_t* record) const {
    // bit_offset <= 7 and bit_count <= 64: at most 9 bytes hold the value.
    const std::uint8_t* p = record + byte_offset;
    const std::uint32_t bytes = (bit_offset + bit_count + 7) / 8;
    std::uint64_t low = 0;
    std::memcpy(&low, p, std::min<std::uint32_t>(bytes, 8));
    std::uint64_t v = low >> bit_offset;
    if (bytes == 9) v |= static_cast<std::uint64_t>(p[8]) << (64 - bit_offset);
    return bit_count >= 64 ? v : v & ((std::uint64_t{1} << bit_count) - 1);
}

double Field::value(const std::uint8_t* record, std::uint64_t index) const {
    if (is_virtual) return conversion.apply(static_cast<double>(index));
    const std::uint64_t bits = raw_bits(record);
    double raw = 0;
    if (data_type == kFloatLe) {
        if (bit_count == 32) {
            float f;
            const auto b32 = static_cast<std::uint32_t>(bits);
            std::memcpy(&f, &b32, 4);
            raw = f;
        } else {
            std::memcpy(&raw, &bits, 8);
        }
    } else if (data_type == kIntLe && bit_count < 64 && (bits >> (bit_count - 1)) & 1) {
        raw = static_cast<double>(static_cast<std::int64_t>(bits | ~std::uint64_t{0} << bit_count));
    } else if (data_type == kIntLe) {
        raw = static_cast<double>(static_cast<std::int64_t>(bits));
    } else {
        raw = static_cast<double>(bits);
    }
    return conversion.apply(raw);
}

namespace {

class StructureReader {
  public:
    StructureReader(ByteSource& bytes, const std::string& file) : bytes_(bytes), file_(file) {}
    models::Expected<File> read();

  private:
    // A block of a chain; `seen` holds the chain's blocks so far, so a loop is an error.
    models::Expected<Block> block(std::uint64_t offset, std::string_view id,
                                  std::unordered_set<std::uint64_t>& seen) {
        if (!seen.insert(offset).second)
            return models::unexpected(error_at(file_, offset,
                                               "a link loop: this block is "
                                               "reached twice"));
        return read_block(bytes_, file_, offset, id);
    }
    models::Expected<void> read_data_group(const Block& dg, DataGroup& out);
    void read_channel_group(const Block& cg, std::uint8_t record_id_size, ChannelGroup& out);
    std::string read_fields(const Block& cg, ChannelGroup& out);
    std::string field_of(const Block& cn, const std::string& name, std::uint32_t record_bytes,
                         Field& out);
    std::string conversion_of(std::uint64_t link, const std::string& name, Conversion& out);

    ByteSource& bytes_;
    const std::string& file_;
};

models::Expected<File> StructureReader::read() {
    std::uint8_t id[64] = {};
    if (bytes_.read_at(0, id) != sizeof id)
        return models::unexpected(error_at(file_, 0,
                                           "the MDF file is shorter than its 64-byte "
                                           "ID block"));
    File file;
    file.finalized = std::memcmp(id, "MDF     ", 8) == 0;
    if (!file.finalized && std::memcmp(id, "UnFinMF ", 8) != 0)
        return models::unexpected(
            error_at(file_, 0, "not an MDF file: it does not start with 'MDF     ' or 'UnFinMF '"));
    file.version = load_u16(id + 28);
    file.unfinalized_flags = file.finalized ? 0 : load_u16(id + 60);
    if (file.version < 400 || file.version >= 500)
        return models::unexpected(
            error_at(file_, 28,
                     fmt::format("MDF version {}.{:02}: only MDF 4 files are read",
                                 file.version / 100, file.version % 100)));
    auto hd = read_block(bytes_, file_, 64, "HD");
    if (!hd) return models::unexpected(std::move(hd.error()));
    file.start_ns = static_cast<std::int64_t>(hd->get<std::uint64_t>(0));
    std::uint64_t next = hd->link(0);
    std::unordered_set<std::uint64_t> seen;
    while (next != 0) {
        if (file.data_groups.size() >= kMaxChain)
            return models::unexpected(error_at(file_, next, "too many data groups"));
        auto dg = block(next, "DG", seen);
        if (!dg) return models::unexpected(std::move(dg.error()));
        DataGroup group;
        if (auto ok = read_data_group(*dg, group); !ok)
            return models::unexpected(std::move(ok.error()));
        for (const auto& cg : group.groups)
            if (!cg.error.empty())
                file.warnings.warning_at_offset(file_, static_cast<std::int64_t>(cg.offset),
                                                cg.error);
        file.data_groups.push_back(std::move(group));
        next = dg->link(0);
    }
    return file;
}

models::Expected<void> StructureReader::read_data_group(const Block& dg, DataGroup& out) {
    out.offset = dg.offset;
    out.record_id_size = dg.get<std::uint8_t>(0);
    out.data = dg.link(2);
    if (out.record_id_size != 0 && out.record_id_size != 1 && out.record_id_size != 2 &&
        out.record_id_size != 4 && out.record_id_size != 8)
        return models::unexpected(
            error_at(file_, dg.offset,
                     fmt::format("record IDs of {} bytes (0, 1, 2, 4 or 8)", out.record_id_size)));
    std::uint64_t next = dg.link(1);
    std::unordered_set<std::uint64_t> seen;
    while (next != 0) {
        if (out.groups.size() >= kMaxChain)
            return models::unexpected(error_at(file_, next, "too many channel groups"));
        auto cg = block(next, "CG", seen);
        if (!cg) return models::unexpected(std::move(cg.error()));
        ChannelGroup group;
        read_channel_group(*cg, out.record_id_size, group);
        out.groups.push_back(std::move(group));
        next = cg->link(0);
    }
    return {};
}

void StructureReader::read_channel_group(const Block& cg, std::uint8_t record_id_size,
                                         ChannelGroup& out) {
    out.offset = cg.offset;
    out.record_id = cg.get<std::uint64_t>(0);
    const std::uint16_t flags = cg.get<std::uint16_t>(16);
    out.name = read_text(bytes_, file_, cg.link(2));
    if (flags & kVlsdGroup) {
        out.kind = GroupKind::VariableLength;
        if (record_id_size == 0)
            out.error = "a VLSD channel group in a data group without record IDs";
        return;
    }
    // Summed in 64 bits and held at the 32-bit maximum (found by mdf4_fuzz: a sum that
    // wrapped to 12 bytes left fields checked against cg_data_bytes reading past the
    // record); a record that long is then more than any data and ends the group as cut.
    out.record_size = static_cast<std::uint32_t>(std::min<std::uint64_t>(
        std::uint64_t{cg.get<std::uint32_t>(24)} + cg.get<std::uint32_t>(28),
        std::numeric_limits<std::uint32_t>::max()));
    const std::string error = read_fields(cg, out);
    // A group that is not CAN is skipped whatever its channels are.
    if (!error.empty() && out.kind != GroupKind::Other)
        out.error = fmt::format(
            "CAN channel group '{}' cannot be read (its records count as "
            "malformed): {}",
            out.name, error);
}

// The CAN frame structure of a CG (ASAM MDF Bus Logging: a time master channel and a
// structure channel CAN_DataFrame, CAN_RemoteFrame or CAN_ErrorFrame whose members
// are named <structure>.ID, .IDE, .DLC, .DataLength, .DataBytes, .BusChannel, .EDL,
// .BRS, .ESI, ...). Other groups (LIN, signals) are left as GroupKind::Other.
std::string StructureReader::read_fields(const Block& cg, ChannelGroup& out) {
    const std::uint32_t record_bytes = cg.get<std::uint32_t>(24);
    Field time;
    std::uint64_t structure = 0;
    std::string structure_name;
    std::size_t count = 0;
    std::unordered_set<std::uint64_t> seen;
    for (std::uint64_t next = cg.link(1); next != 0 && count < kMaxChain; ++count) {
        auto cn = block(next, "CN", seen);
        if (!cn) return cn.error().message;
        const std::string name = read_text(bytes_, file_, cn->link(2));
        const std::uint8_t type = cn->get<std::uint8_t>(0);
        if ((type == kMaster || type == kVirtualMaster) && cn->get<std::uint8_t>(1) == kSyncTime) {
            if (auto e = field_of(*cn, name, record_bytes, time); !e.empty()) return e;
        } else if (cn->link(1) != 0 && (name == "CAN_DataFrame" || name == "CAN_RemoteFrame" ||
                                        name == "CAN_ErrorFrame")) {
            structure = cn->link(1);
            structure_name = name;
        }
        next = cn->link(0);
    }
    if (structure == 0) return {};  // not a CAN group
    out.kind = structure_name == "CAN_DataFrame"     ? GroupKind::CanData
               : structure_name == "CAN_RemoteFrame" ? GroupKind::CanRemote
                                                     : GroupKind::CanError;
    if (out.name.empty()) out.name = structure_name;
    FrameLayout& f = out.frame;
    if (!time.present) return "it has no time master channel";
    f.time = time;
    count = 0;
    seen.clear();
    for (std::uint64_t next = structure; next != 0 && count < kMaxChain; ++count) {
        auto cn = block(next, "CN", seen);
        if (!cn) return cn.error().message;
        const std::string name = read_text(bytes_, file_, cn->link(2));
        const std::string member =
            name.substr(name.rfind('.') == std::string::npos ? 0 : name.rfind('.') + 1);
        Field* field = member == "ID"           ? &f.id
                       : member == "IDE"        ? &f.ide
                       : member == "DLC"        ? &f.dlc
                       : member == "DataLength" ? &f.data_length
                       : member == "DataBytes"  ? &f.data_bytes
                       : member == "BusChannel" ? &f.bus
                       : member == "EDL"        ? &f.edl
                       : member == "BRS"        ? &f.brs
                       : member == "ESI"        ? &f.esi
                                                : nullptr;
        if (field) {
            if (auto e = field_of(*cn, name, record_bytes, *field); !e.empty()) return e;
            if (field == &f.data_bytes && cn->get<std::uint8_t>(0) == kVariableLength) {
                const std::uint64_t link = cn->link(5);
                const std::string target = block_id(bytes_, link);
                if (target == "CG") {
                    auto vlsd = read_block(bytes_, file_, link, "CG");
                    if (!vlsd) return vlsd.error().message;
                    f.variable = {VariableData::Where::ChannelGroup, 0,
                                  vlsd->get<std::uint64_t>(0)};
                } else if (target == "SD" || target == "DZ" || target == "DL" || target == "HL") {
                    f.variable = {VariableData::Where::SignalData, link, 0};
                } else {
                    return fmt::format("{} is variable length but links to no signal data", name);
                }
            }
        }
        next = cn->link(0);
    }
    if (out.kind != GroupKind::CanError && !f.id.present) return "it has no ID channel";
    if (out.kind == GroupKind::CanData && !f.data_bytes.present)
        return "it has no DataBytes channel";
    if (f.data_bytes.present && f.variable.where == VariableData::Where::None &&
        (f.data_bytes.data_type != kByteArray || f.data_bytes.bit_offset != 0 ||
         f.data_bytes.bit_count % 8 != 0))
        return "its DataBytes channel is not a byte array";
    return {};
}

std::string StructureReader::field_of(const Block& cn, const std::string& name,
                                      std::uint32_t record_bytes, Field& out) {
    const std::uint8_t type = cn.get<std::uint8_t>(0);
    out.present = true;
    out.data_type = cn.get<std::uint8_t>(2);
    out.bit_offset = cn.get<std::uint8_t>(3);
    out.byte_offset = cn.get<std::uint32_t>(4);
    out.bit_count = cn.get<std::uint32_t>(8);
    if (auto e = conversion_of(cn.link(4), name, out.conversion); !e.empty()) return e;
    if (type == kVirtualData || type == kVirtualMaster) {
        out.is_virtual = true;
        return {};
    }
    if (type != kFixedLength && type != kVariableLength && type != kMaster)
        return fmt::format("channel {} has type {}, which bus logging does not use", name, type);
    const bool bytes = out.data_type == kByteArray && type == kFixedLength;
    // A VLSD channel's record bits are an offset into its data, whatever its data type.
    if (type == kVariableLength) out.data_type = kUintLe;
    if (!bytes && out.data_type != kUintLe && out.data_type != kIntLe && out.data_type != kFloatLe)
        return fmt::format(
            "channel {} has data type {} (little-endian integers, floats and byte "
            "arrays are read)",
            name, out.data_type);
    if (out.bit_offset > 7)
        return fmt::format("channel {} has bit offset {} (0..7)", name, out.bit_offset);
    if (!bytes && (out.bit_count == 0 || out.bit_count > 64 ||
                   (out.data_type == kFloatLe && out.bit_count != 32 && out.bit_count != 64)))
        return fmt::format("channel {} has {} bits", name, out.bit_count);
    const std::uint64_t end =
        out.byte_offset + (std::uint64_t{out.bit_offset} + out.bit_count + 7) / 8;
    if (end > record_bytes)
        return fmt::format("channel {} ends at byte {}, after the {}-byte record", name, end,
                           record_bytes);
    return {};
}

std::string StructureReader::conversion_of(std::uint64_t link, const std::string& name,
                                           Conversion& out) {
    out = Conversion{};
    if (link == 0) return {};
    auto cc = read_block(bytes_, file_, link, "CC");
    if (!cc) return cc.error().message;
    const std::uint8_t type = cc->get<std::uint8_t>(0);
    const std::uint16_t values = cc->get<std::uint16_t>(6);
    auto value = [&](std::size_t i) { return cc->get<double>(24 + 8 * i); };
    if (24 + 8 * std::size_t{values} > cc->data.size())
        return fmt::format("the conversion of {} is shorter than its {} values", name, values);
    switch (type) {
        case 0:
            return {};
        case 1:
            if (values < 2)
                return fmt::format("the linear conversion of {} has {} values", name, values);
            out.kind = Conversion::Kind::Linear;
            out.a0 = value(0);
            out.a1 = value(1);
            return {};
        case 2:
            if (values < 6)
                return fmt::format("the rational conversion of {} has {} values", name, values);
            out.kind = Conversion::Kind::Rational;
            for (int i = 0; i < 6; ++i) out.rational[i] = value(static_cast<std::size_t>(i));
            return {};
        case 4:
        case 5:
            out.kind = type == 4 ? Conversion::Kind::TableInterpolated : Conversion::Kind::Table;
            for (std::size_t i = 0; i + 1 < values; i += 2)
                out.table.emplace_back(value(i), value(i + 1));
            if (!std::is_sorted(out.table.begin(), out.table.end(),
                                [](const auto& a, const auto& b) { return a.first < b.first; }))
                return fmt::format("the value table of {} is not in ascending order", name);
            return {};
        default:
            return fmt::format(
                "channel {} has a conversion of type {} (identity, linear, rational "
                "and value tables are read)",
                name, type);
    }
}

}  // namespace

models::Expected<File> read_structure(ByteSource& bytes, const std::string& file) {
    return StructureReader(bytes, file).read();
}

}  // namespace fovea::adapters::can::detail::mdf4
