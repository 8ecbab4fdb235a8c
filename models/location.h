#pragma once
// Where a value was written in a user's file (a project, a register map), so that a
// message about it can point back there: "demo.toml:12:3: ...".

#include <string>

namespace fovea::models {

struct Location {
    std::string file;
    int line = 0;    // 1-based; 0 when unknown
    int column = 0;  // 1-based; 0 when unknown

    // Where a setting was written is not part of what it says: two settings compare
    // equal wherever they stand, so a project written out and read back compares equal
    // to the one it was written from.
    friend bool operator==(const Location&, const Location&) { return true; }
};

}  // namespace fovea::models
