#pragma once
// The block structure of an ASAM MDF 4.1 file as far as CAN bus logging needs it (ASAM
// MDF 4.1.1 section 5 for the blocks, and the "ASAM MDF Bus Logging" associated
// standard for the CAN_DataFrame, CAN_RemoteFrame and CAN_ErrorFrame channel groups):
// the ID block, the HD block's start time, every data group (DG) with its channel
// groups (CG) and, for CAN groups, where each frame field sits in a record (CN blocks
// with their conversions, CC). Problems are located by the byte offset of the block.

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "adapters/can/detail/byte_source.h"
#include "models/diagnostic.h"
#include "models/expected.h"

namespace fovea::adapters::can::detail::mdf4 {

// A CC block (section 5.17): raw value to physical value.
struct Conversion {
    enum class Kind { Identity, Linear, Rational, Table, TableInterpolated };
    Kind kind = Kind::Identity;
    double a0 = 0, a1 = 1;                         // linear: a0 + a1 * raw (cc_val[0], cc_val[1])
    double rational[6] = {};                       // (P1 x^2 + P2 x + P3) / (P4 x^2 + P5 x + P6)
    std::vector<std::pair<double, double>> table;  // value to value: raw key, physical value
    double apply(double raw) const;
};

// One field of a record (a CN block, section 5.16): its bits in the record, or for a
// virtual data channel (cn_type 6) the record's index through its conversion.
struct Field {
    bool present = false;
    bool is_virtual = false;
    std::uint8_t data_type = 0;  // 0 uint LE, 2 int LE, 4 float LE, 10 byte array
    std::uint32_t byte_offset = 0;
    std::uint32_t bit_offset = 0;
    std::uint32_t bit_count = 0;
    Conversion conversion;
    // The physical value in `record` (the record without its ID), or of record `index`.
    double value(const std::uint8_t* record, std::uint64_t index) const;
    std::uint64_t raw_bits(const std::uint8_t* record) const;
};

enum class GroupKind { CanData, CanRemote, CanError, VariableLength, Other };

// Where the data bytes of a variable-length (VLSD, cn_type 1) DataBytes channel are:
// in signal data blocks (SD, or DZ/DL/HL of them) or in a VLSD channel group of the same
// data group (section 5.14.3), by its record ID.
struct VariableData {
    enum class Where { None, SignalData, ChannelGroup };
    Where where = Where::None;
    std::uint64_t link = 0;       // SignalData: the SD/DZ/DL/HL block
    std::uint64_t record_id = 0;  // ChannelGroup: the VLSD CG's record ID
};

// Where the fields of a CAN frame sit in one CG's records.
struct FrameLayout {
    Field time, id, ide, dlc, data_length, data_bytes, bus, edl, brs, esi;
    VariableData variable;  // when data_bytes holds an offset into variable-length data
};

struct ChannelGroup {
    std::uint64_t offset = 0;  // of the CG block
    std::uint64_t record_id = 0;
    std::uint32_t record_size = 0;  // data bytes + invalidation bytes (0 for VLSD)
    GroupKind kind = GroupKind::Other;
    std::string name;   // the acquisition name, or the bus event's name
    FrameLayout frame;  // CAN groups
    std::string error;  // why a CAN group cannot be read (its records are malformed)
};

struct DataGroup {
    std::uint64_t offset = 0;  // of the DG block
    std::uint8_t record_id_size = 0;
    std::uint64_t data = 0;  // link to DT, DZ, DL or HL
    std::vector<ChannelGroup> groups;
};

struct File {
    std::uint16_t version = 0;  // 410, 411, ...
    bool finalized = true;
    std::uint16_t unfinalized_flags = 0;  // id_unfin_flags (section 5.3)
    std::int64_t start_ns = 0;            // hd_start_time_ns
    std::vector<DataGroup> data_groups;
    models::Diagnostics warnings;  // CAN groups that are left out, and why
};

// id_unfin_flags bits (ASAM MDF 4.1 section 5.3, table 9).
inline constexpr std::uint16_t kUnfinishedLastDtLength = 1 << 2;

// Reads the structure; an error when the file is no MDF 4 file or its header or data
// group chain cannot be followed.
models::Expected<File> read_structure(ByteSource& bytes, const std::string& file);

}  // namespace fovea::adapters::can::detail::mdf4
