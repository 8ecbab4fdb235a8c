#include "adapters/can/frame_csv.h"

#include <cinttypes>
#include <cstdio>

namespace fovea::adapters::can {

void append_time(std::string& out, std::int64_t t_ns) {
    char buf[40];
    const bool negative = t_ns < 0;
    const std::uint64_t magnitude =
        negative ? 0 - static_cast<std::uint64_t>(t_ns) : static_cast<std::uint64_t>(t_ns);
    const std::uint64_t sec = magnitude / 1'000'000'000, ns = magnitude % 1'000'000'000;
    const int n = ns % 1000 == 0 ? std::snprintf(buf, sizeof buf, "%s%" PRIu64 ".%06" PRIu64,
                                                 negative ? "-" : "", sec, ns / 1000)
                                 : std::snprintf(buf, sizeof buf, "%s%" PRIu64 ".%09" PRIu64,
                                                 negative ? "-" : "", sec, ns);
    out.append(buf, static_cast<std::size_t>(n));
}

void append_id(std::string& out, const CanFrame& f) {
    char buf[12];
    const int n = f.extended() || f.error() ? std::snprintf(buf, sizeof buf, "%08" PRIX32, f.id)
                                            : std::snprintf(buf, sizeof buf, "%03" PRIX32, f.id);
    out.append(buf, static_cast<std::size_t>(n));
}

void append_frame_csv(std::string& out, const CanFrame& f, std::string_view bus) {
    static constexpr char kHex[] = "0123456789ABCDEF";
    append_time(out, f.t_ns);
    out += ',';
    out += bus;
    out += ',';
    append_id(out, f);
    for (auto flag : {CanFrame::kExtended, CanFrame::kFd, CanFrame::kBrs, CanFrame::kEsi,
                      CanFrame::kRemote, CanFrame::kError}) {
        out += ',';
        out += (f.flags & flag) ? '1' : '0';
    }
    out += ',';
    out += std::to_string(f.len);
    out += ',';
    if (!f.remote()) {
        const std::size_t len = f.len > 64 ? 64 : f.len;
        for (std::size_t i = 0; i < len; ++i) {
            out += kHex[f.data[i] >> 4];
            out += kHex[f.data[i] & 0xF];
        }
    }
    out += '\n';
}

}  // namespace fovea::adapters::can
