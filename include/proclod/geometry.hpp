// Geometry types shared by the interpreter, the geometry kernel and the writers.
//
// Units are metres and y is up, as in CGA. Shape geometry is kept in double
// precision in the shape's scope frame; meshes handed to writers are single
// precision triangle lists.
#pragma once

#include <glm/glm.hpp>

#include <cstdint>
#include <vector>

namespace proclod {

using vec2 = glm::dvec2;
using vec3 = glm::dvec3;
using mat3 = glm::dmat3;
using mat4 = glm::dmat4;

/// A planar polygon: an outer loop, counter-clockwise seen from the side its
/// normal points to, and zero or more holes, clockwise seen from the same side.
/// Loops are open (the last vertex is not a copy of the first).
struct Face {
    std::vector<vec3> outer;
    std::vector<std::vector<vec3>> holes;
    /// Texture coordinates, by UV set (CGA's sets 0 to kUVSets - 1, with v
    /// up: v = 0 at the bottom of the image, as CGA and OBJ have it): uvs[k]
    /// is empty when the face has no coordinates in set k, else it holds one
    /// per vertex, the outer loop's first, then each hole's in order. uvs
    /// itself is empty when the face has no set at all (most faces: it costs
    /// nothing then).
    std::vector<std::vector<vec2>> uvs{};
};

/// The number of texture coordinate sets a face can carry: CGA's ten, one
/// per texture layer (0 colormap, 1 bumpmap, 2 dirtmap, 3 specularmap,
/// 4 opacitymap, 5 normalmap, 6 emissivemap, 7 occlusionmap, 8 roughnessmap,
/// 9 metallicmap).
constexpr int kUVSets = 10;

/// Polygonal shape geometry: a list of faces (a polygon soup; closed when it
/// bounds a volume, as after extrude).
struct PolyMesh {
    std::vector<Face> faces;
};

/// An indexed triangle mesh, single precision, as stored in assets and output.
struct TriMesh {
    std::vector<glm::vec3> positions;
    std::vector<glm::vec3> normals;  ///< per vertex; empty or positions.size()
    /// Texture coordinates per vertex (empty or positions.size()), in glTF's
    /// convention: (0, 0) is the image's top-left corner, v grows downwards
    /// (readers of OBJ turn its v-up coordinates into this, and writers of
    /// OBJ back).
    std::vector<glm::vec2> uvs;
    std::vector<std::uint32_t> indices;  ///< three per triangle
    /// The polygons the triangles were made from (the faces of the shape as
    /// generated); 0 when not known: every triangle is a face.
    std::uint32_t polygons = 0;

    std::size_t triangle_count() const { return indices.size() / 3; }
};

/// Axis-aligned bounding box; empty when min > max.
struct Box3 {
    vec3 min{1e300, 1e300, 1e300};
    vec3 max{-1e300, -1e300, -1e300};

    bool empty() const { return min.x > max.x; }
    void extend(const vec3& p) {
        min = glm::min(min, p);
        max = glm::max(max, p);
    }
    void extend(const Box3& b) {
        if (!b.empty()) { extend(b.min); extend(b.max); }
    }
    vec3 size() const { return empty() ? vec3(0.0) : max - min; }
};

}  // namespace proclod
