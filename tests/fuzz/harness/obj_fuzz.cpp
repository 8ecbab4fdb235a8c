// libFuzzer harness for the OBJ reader: any text is either refused with located errors
// (at most kMaxObjErrors of them, plus the line that counts the rest) or gives a mesh
// whose edges are canonical (lower index first, sorted, no duplicates, no self-loops)
// and index existing vertices.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "models/scene/obj_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace fovea::models::scene;
    const auto model =
        parse_obj(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.obj");
    if (!model) {
        const auto& errors = model.error().items();
        if (errors.empty() || errors.size() > kMaxObjErrors + 1) std::abort();
        // Every listed error has its line; only the count of the unlisted ones has none.
        for (std::size_t i = 0; i < errors.size() && i < kMaxObjErrors; ++i)
            if (errors[i].line <= 0) std::abort();
        return 0;
    }
    const auto& mesh = model->mesh;
    for (std::size_t i = 0; i < mesh.edges.size(); ++i) {
        const auto [a, b] = mesh.edges[i];
        if (a >= b || b >= mesh.vertices.size()) std::abort();
        if (i > 0 && !(mesh.edges[i - 1] < mesh.edges[i])) std::abort();
    }
    return 0;
}
