#include "adapters/source.h"

namespace fovea::adapters {

std::string_view to_string(LinkState s) {
    switch (s) {
        case LinkState::Stopped:
            return "stopped";
        case LinkState::Connecting:
            return "connecting";
        case LinkState::Up:
            return "up";
        case LinkState::Degraded:
            return "degraded";
        case LinkState::Down:
            return "down";
        case LinkState::Finished:
            return "finished";
    }
    return "invalid";
}

}  // namespace fovea::adapters
