#pragma once
// The data of an MDF 4 data group or signal data as one stream of bytes (ASAM MDF 4.1
// sections 5.19-5.26): a DT or SD block, or a DL list of them (DT/SD blocks and DZ
// blocks, which hold a DT or SD block deflated with zlib, optionally transposed), or an
// HL block over such a list. Read in order with a window of at most 1 MiB (a DZ block
// is inflated whole), or from any position (seek). A block cut off by the end of the
// file, or deflate data that breaks off, ends the stream where the data ends, and the
// stream says so once (take_problem()). A block whose bytes are there but cannot be
// trusted (a member of a DL list that is no DT/DZ block, a DZ block that fails its
// Adler-32 check) is a gap: its bytes keep their stream positions, read() stops at it,
// and pass_gap() says why and moves past it, so the blocks after it are read.
// Thread contract: one thread at a time.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "adapters/can/detail/byte_source.h"
#include "models/diagnostic.h"
#include "models/expected.h"

namespace fovea::adapters::can::detail::mdf4 {

class DataStream {
  public:
    // The data at `link` (0: empty), whose blocks are DT (`kind` "DT") or SD ("SD").
    // With `to_end_of_file`, the block at the highest offset is taken to run to the end
    // of the file (the last DT block of an unfinalized file, whose length was never
    // written: id_unfin_flags bit 2).
    static models::Expected<DataStream> open(ByteSource& bytes, const std::string& file,
                                             std::uint64_t link, std::string_view kind,
                                             bool to_end_of_file = false);

    // Copies up to `n` bytes to `out` and advances; fewer at the end of the data.
    std::size_t read(std::uint8_t* out, std::size_t n);
    // Moves to `position` (bytes from the start of the data); false beyond the end.
    bool seek(std::uint64_t position);
    std::uint64_t position() const { return position_; }
    std::uint64_t size() const { return size_; }
    // The file offset of the byte at position() (inside a DZ block: the block's offset).
    std::uint64_t file_offset() const;
    // The block at the highest file offset (the one an unfinalized file grows).
    std::uint64_t last_block() const;
    // A cut or corrupt block met so far, once.
    std::optional<models::Diagnostic> take_problem();

    // Data that is lost: the block it was in and why (error_at() of the block's offset).
    struct Gap {
        models::Diagnostic problem;
        std::uint64_t end = 0;  // the stream position after the lost bytes
    };
    // When position() is inside a gap: moves to its end and says what was lost there.
    std::optional<Gap> pass_gap();

  private:
    struct Fragment {
        std::uint64_t block = 0;   // file offset of the DT/SD/DZ block
        std::uint64_t data = 0;    // file offset of its data (DZ: the deflated bytes)
        std::uint64_t stored = 0;  // bytes of data in the file
        std::uint64_t begin = 0;   // position of its first byte in the stream
        std::uint64_t size = 0;    // its bytes in the stream (DZ: dz_org_data_length)
        bool deflated = false;
        std::uint32_t columns = 0;  // transposed DZ: dz_zip_parameter; 0 when not
        std::string lost;           // why its bytes cannot be read (a gap); empty when they can
    };
    DataStream(ByteSource& bytes, std::string file) : bytes_(&bytes), file_(std::move(file)) {}
    models::Expected<void> add(std::uint64_t link, std::string_view kind, int depth);
    models::Expected<void> add_data_block(std::uint64_t link, std::string_view kind);
    models::Expected<void> add_list_member(std::uint64_t link, std::string_view kind);
    const Fragment* fragment_at(std::uint64_t position) const;
    bool load_window();
    void end_at(std::uint64_t position, std::uint64_t offset, std::string message);

    ByteSource* bytes_;
    std::string file_;
    std::vector<Fragment> fragments_;
    std::uint64_t size_ = 0;
    std::uint64_t position_ = 0;
    std::vector<std::uint8_t> window_;
    std::uint64_t window_begin_ = 0;
    std::size_t window_fragment_ = 0;
    std::optional<models::Diagnostic> problem_;
    bool problem_taken_ = false;
};

}  // namespace fovea::adapters::can::detail::mdf4
