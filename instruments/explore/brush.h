#pragma once
// Brushes of the explore panel (thesis chapter 5.2; the definitions of issue #22 item 3
// are normative), as expressions that are also the headless syntax:
//   range(S, LO, HI)      DOI 1 when LO <= S <= HI, else 0
//   range(S, LO, HI, F)   smooth (5.2.2): 1 inside [LO, HI], falling linearly to 0 at
//                         LO - F and HI + F
//   angle(A, B, LO, HI)   angular (5.2.1): A and B normalised to [0, 1] by their minimum
//                         and maximum over all items, one unit apart; an item's angle is
//                         atan(b - a) in degrees (-45 to 45); DOI 1 when LO <= angle <= HI
//   and(X, Y)             max(0, x + y - 1)   (Lukasiewicz, 5.2.2: a large norm, which
//   or(X, Y)              min(1, x + y)        keeps smooth DOI gradients when combined)
//   not(X)                1 - x
// S, A and B are signal names: letters, digits, '_', '.', '-' (starting with a letter
// or '_'), or any text in double quotes ("..." with \" and \\). Numbers are decimal, as
// in C ("-3", "1.5e3"). A missing or NaN value gives DOI 0 in range and angle.
// Plain values: any thread.

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "models/expected.h"

namespace fovea::instruments::explore {

// Where and why an expression is wrong: "expr:COL: error: MESSAGE" (1-based column).
struct ExprError {
    int column = 0;
    std::string message;
    std::string str() const;
};

struct BrushNode {
    enum class Kind { Range, Angle, And, Or, Not };
    Kind kind = Kind::Range;
    // Range: signal_names[0]; Angle: signal_names[0] (A) and signal_names[1] (B).
    std::vector<std::string> signal_names;
    std::vector<int> signal_columns;  // where each name starts in the text (1-based)
    double lo = 0.0, hi = 0.0;        // Range: values; Angle: degrees
    double falloff = 0.0;             // Range: F (0: a sharp brush)
    std::vector<BrushNode> operands;  // And, Or: two; Not: one

    bool operator==(const BrushNode&) const = default;
};

// Parses a whole expression. Errors are located by column.
models::Expected<BrushNode, ExprError> parse_brush(std::string_view text);

// The canonical text of a brush (numbers in their shortest exact form), which
// parse_brush() reads back to the same node. The panel writes its brushes this way.
std::string format_brush(const BrushNode& node);

// Every signal a brush names, in order of first appearance, each once.
std::vector<std::string> brush_signals(const BrushNode& node);

// A name for a brush made of parts (5.2.3: "new brushes derive their names from the
// brushes involved"): "not hot", "hot and slow", "(hot or cold) and slow".
std::string composite_name(BrushNode::Kind kind, const std::vector<std::string>& parts);

}  // namespace fovea::instruments::explore
