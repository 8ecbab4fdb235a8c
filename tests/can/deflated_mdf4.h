#pragma once
// A test-only MDF4 transformation shared by the MDF4 reader and seek tests.

#include <gtest/gtest.h>

#include <cstdint>
#include <string>

#include <zlib.h>

#include "adapters/can/detail/le_bytes.h"

namespace fovea::adapters::can::test {

// An MDF4 file with every DT and SD block replaced by a DZ block (ASAM MDF 4.1 section
// 6.21: dz_org_block_type, dz_zip_type 0 = deflate, the org and zipped lengths, then the
// zlib stream), appended at the end with the links pointing to them: written here with
// zlib from a CANedge file, whose frames it must give again.
class DeflatedMdf4 {
  public:
    explicit DeflatedMdf4(std::string file) : file_(std::move(file)) {
        // HD at 64: link 0 is the first DG; DG links: next, first CG, data; CG: next, first
        // CN; CN: next, composition, name, source, conversion, data.
        for (std::uint64_t dg = link(64, 0); dg; dg = link(dg, 0)) {
            deflate_link(dg, 2);
            for (std::uint64_t cg = link(dg, 1); cg; cg = link(cg, 0))
                for (std::uint64_t cn = link(cg, 1); cn; cn = link(cn, 0)) deflate_link(cn, 5);
        }
    }
    const std::string& bytes() const { return file_; }
    int deflated() const { return deflated_; }

  private:
    std::uint64_t u64(std::uint64_t at) const {
        return detail::load_u64(reinterpret_cast<const std::uint8_t*>(file_.data() + at));
    }
    std::uint64_t link(std::uint64_t block, int i) const { return u64(block + 24 + 8 * i); }
    void put_u64(std::string& s, std::uint64_t v) {
        for (int i = 0; i < 8; ++i) s += static_cast<char>(v >> (8 * i));
    }
    void deflate_link(std::uint64_t block, int i) {
        const std::uint64_t target = link(block, i);
        if (!target) return;
        const std::string id = file_.substr(target, 4);
        if (id != "##DT" && id != "##SD") return;
        const std::uint64_t length = u64(target + 8) - 24;
        uLongf zipped = compressBound(length);
        std::string z(zipped, '\0');
        ASSERT_EQ(compress2(reinterpret_cast<Bytef*>(z.data()), &zipped,
                            reinterpret_cast<const Bytef*>(file_.data() + target + 24), length, 6),
                  Z_OK);
        z.resize(zipped);
        while (file_.size() % 8) file_ += '\0';
        const std::uint64_t at = file_.size();
        std::string dz = "##DZ";
        dz.append(4, '\0');
        put_u64(dz, 24 + 24 + z.size());
        put_u64(dz, 0);  // no links
        dz += id.substr(2);
        dz += '\0';  // deflate
        dz += '\0';
        dz.append(4, '\0');
        put_u64(dz, length);
        put_u64(dz, z.size());
        file_ += dz + z;
        for (int b = 0; b < 8; ++b)
            file_[block + 24 + 8 * i + b] = static_cast<char>(at >> (8 * b));
        ++deflated_;
    }

    std::string file_;
    int deflated_ = 0;
};

}  // namespace fovea::adapters::can::test
