#include "runtime/authoring/bookkeeping.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <string>
#include <vector>

namespace fovea::runtime::authoring {

namespace {

// "WHL_SPD_AliveCounter_MSB" -> whl, spd, alive, counter (lower case; numbers, msb, lsb
// dropped at the end).
std::vector<std::string> words_of(std::string_view name) {
    std::vector<std::string> words;
    std::string word;
    auto flush = [&] {
        if (!word.empty()) words.push_back(std::move(word));
        word.clear();
    };
    for (std::size_t i = 0; i < name.size(); ++i) {
        const auto c = static_cast<unsigned char>(name[i]);
        if (!std::isalnum(c)) {
            flush();
            continue;
        }
        const bool upper_after_lower =
            std::isupper(c) && i > 0 && std::islower(static_cast<unsigned char>(name[i - 1]));
        if (upper_after_lower) flush();
        word += static_cast<char>(std::tolower(c));
    }
    flush();
    while (!words.empty()) {
        const std::string& last = words.back();
        const bool number = std::all_of(last.begin(), last.end(), [](char c) {
            return std::isdigit(static_cast<unsigned char>(c));
        });
        if (!number && last != "msb" && last != "lsb") break;
        words.pop_back();
    }
    return words;
}

bool one_of(const std::string& word, std::initializer_list<std::string_view> list) {
    return std::find(list.begin(), list.end(), word) != list.end();
}

}  // namespace

bool bookkeeping_name(std::string_view name) {
    const std::vector<std::string> words = words_of(name);
    if (words.empty()) return false;
    const std::string& last = words.back();
    if (one_of(last, {"counter", "cnt", "checksum", "chksum", "crc", "alive", "bz", "reserved"}))
        return true;
    // NMEA 2000's sequence ID, which only ties the PGNs of one measurement together.
    if (words.size() == 1 && last == "sid") return true;
    if (one_of(words.front(), {"counter", "checksum", "crc", "zaehler"})) return true;
    return last.size() > 8 && last.ends_with("checksum");
}

bool is_bookkeeping(const adapters::can::DbcSignal& signal) {
    if (bookkeeping_name(signal.name)) return true;
    if (auto it = signal.attributes.find("SigType"); it != signal.attributes.end())
        if (it->second.text == "MessageCounter" || it->second.text == "MessageChecksum")
            return true;
    if (auto it = signal.attributes.find("GenSigFuncType"); it != signal.attributes.end()) {
        std::string text = it->second.text;
        std::transform(text.begin(), text.end(), text.begin(),
                       [](unsigned char c) { return static_cast<char>(std::toupper(c)); });
        for (std::string_view word : {"CHK", "CNTR", "COUNTER", "CHECKSUM", "CRC"})
            if (text.find(word) != std::string::npos) return true;
    }
    return false;
}

}  // namespace fovea::runtime::authoring
