#pragma once
// Wavefront OBJ as a wireframe: geometric vertices (`v`), polylines (`l`) and polygon
// faces (`f`) become edges, each undirected edge kept once. The faces are also kept as
// triangles for the occlusion of anchors (models/scene/triangle_bvh.h): the wireframe
// draws edges, but only faces hide. Everything an OBJ can say that a wireframe does not
// use (texture and normal vertices, groups, materials, smoothing, free-form geometry)
// is counted, never silently dropped; anything malformed or unknown is an error with
// its line and column.
// Reference: the Wavefront "Object Files (.obj)" appendix, sections "Vertex data",
// "Elements" (polygonal geometry) and "General statement" (`\` continues a line;
// negative indices count back from the latest vertex).
// Thread contract: pure functions, any thread.

#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "models/diagnostic.h"
#include "models/expected.h"
#include "models/scene/mesh.h"

namespace fovea::models::scene {

struct ObjStats {
    std::size_t faces = 0;               // `f` statements
    std::size_t polylines = 0;           // `l` statements
    std::size_t points = 0;              // `p` statements (no edges: a wireframe has no dots)
    std::size_t duplicate_edges = 0;     // edges shared by faces, merged
    std::size_t degenerate_edges = 0;    // a vertex joined to itself, dropped
    std::size_t ignored_statements = 0;  // vt, vn, vp, g, o, s, usemtl, mtllib, free-form ...
};

struct ObjModel {
    Mesh mesh;
    // Indices into mesh.vertices; a polygon of n vertices gives n - 2 triangles (fanned
    // from its first vertex: exact for convex polygons, a concave one is approximated).
    std::vector<std::array<std::uint32_t, 3>> triangles;
    ObjStats stats;
};

// At most this many errors are listed; one more line says how many were left out.
inline constexpr std::size_t kMaxObjErrors = 50;

// `file` only names the input in messages.
Expected<ObjModel, Diagnostics> parse_obj(std::string_view text, const std::string& file);

// Reads the whole file (errors: no such file, cannot read) and parses it.
Expected<ObjModel, Diagnostics> load_obj(const std::filesystem::path& path);

}  // namespace fovea::models::scene
