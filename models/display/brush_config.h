#pragma once
// [[brush]]: a named brush of the explore panel (issue #22 item 3), its expression in
// the headless syntax of instruments/explore/brush.h ("range(coolant, 95, 120, 5)").
// The loader checks the expression's syntax; whether its signals exist is checked when
// the brush is bound to the explored items. Plain data: any thread.

#include <string>

#include "models/location.h"

namespace fovea::models::display {

struct BrushConfig {
    models::Location where;
    std::string name;  // any text: composite names ("hot and slow") have spaces
    std::string expr;

    bool operator==(const BrushConfig&) const = default;
};

}  // namespace fovea::models::display
