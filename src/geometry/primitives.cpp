// Primitive meshes with texture coordinates (see primitives.hpp for the layout).
#include "geometry/primitives.hpp"

#include <cmath>

namespace proclod::geometry {

namespace {

constexpr double kTwoPi = 6.283185307179586476925286766559;
constexpr double kPi = 3.1415926535897932384626433832795;

Face face_with_uvs(std::vector<vec3> outer, std::vector<vec2> uv) {
    Face f;
    f.outer = std::move(outer);
    f.uvs.resize(1);
    f.uvs[0] = std::move(uv);
    return f;
}

/// The point at angle `theta` (0 at +z, towards +x) on the circle of radius
/// `r` about the box's vertical axis, at height `y`.
vec3 around(double theta, double r, double y) {
    // sin/cos of exact quarter turns are exact, so 16 sides reach the box.
    return vec3(0.5 + r * std::sin(theta), y, 0.5 + r * std::cos(theta));
}

/// The top (facing +y) and bottom (facing -y) caps of a round primitive.
Face cap(int sides, double y, bool top) {
    std::vector<vec3> loop;
    std::vector<vec2> uv;
    for (int k = 0; k < sides; ++k) {
        // Walk counter-clockwise seen from the side the cap faces.
        const int j = top ? k : (sides - k) % sides;
        const vec3 p = around(kTwoPi * j / sides, 0.5, y);
        loop.push_back(p);
        uv.emplace_back(p.x, top ? 1.0 - p.z : p.z);
    }
    return face_with_uvs(std::move(loop), std::move(uv));
}

}  // namespace

PolyMesh box_mesh() {
    PolyMesh m;
    const vec3 normals[6] = {{0, 0, 1}, {0, 0, -1}, {1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}};
    for (const vec3& z : normals) {
        // Right and up of the face seen from outside: up is +y on the sides,
        // -z on the top and +z on the bottom.
        const vec3 x = std::abs(z.y) > 0.5 ? vec3(1, 0, 0) : glm::cross(vec3(0, 1, 0), z);
        const vec3 y = glm::cross(z, x);
        const vec3 c = vec3(0.5) + 0.5 * z;
        std::vector<vec3> loop;
        std::vector<vec2> uv;
        for (const vec2 k : {vec2(-1, -1), vec2(1, -1), vec2(1, 1), vec2(-1, 1)}) {
            loop.push_back(c + 0.5 * (k.x * x + k.y * y));
            uv.push_back(0.5 * (k + 1.0));
        }
        m.faces.push_back(face_with_uvs(std::move(loop), std::move(uv)));
    }
    return m;
}

PolyMesh cylinder_mesh(int sides) {
    PolyMesh m;
    m.faces.push_back(cap(sides, 0.0, false));
    m.faces.push_back(cap(sides, 1.0, true));
    for (int k = 0; k < sides; ++k) {
        const double u0 = double(k) / sides, u1 = double(k + 1) / sides;
        // Positions by index modulo sides: the seam's two edges are one edge.
        const vec3 a = around(kTwoPi * k / sides, 0.5, 0.0), b = around(kTwoPi * ((k + 1) % sides) / sides, 0.5, 0.0);
        m.faces.push_back(face_with_uvs({a, b, vec3(b.x, 1.0, b.z), vec3(a.x, 1.0, a.z)},
                                        {vec2(u0, 0), vec2(u1, 0), vec2(u1, 1), vec2(u0, 1)}));
    }
    return m;
}

PolyMesh cone_mesh(int sides) {
    PolyMesh m;
    m.faces.push_back(cap(sides, 0.0, false));
    const vec3 apex(0.5, 1.0, 0.5);
    for (int k = 0; k < sides; ++k) {
        const double u0 = double(k) / sides, u1 = double(k + 1) / sides;
        m.faces.push_back(face_with_uvs({around(kTwoPi * k / sides, 0.5, 0.0),
                                         around(kTwoPi * ((k + 1) % sides) / sides, 0.5, 0.0), apex},
                                        {vec2(u0, 0), vec2(u1, 0), vec2(0.5 * (u0 + u1), 1)}));
    }
    return m;
}

PolyMesh sphere_mesh(int sides, int rings) {
    PolyMesh m;
    const auto point = [&](int k, int i) {
        if (i == 0) return vec3(0.5, 0.0, 0.5);
        if (i == rings) return vec3(0.5, 1.0, 0.5);
        const double phi = kPi * i / rings;
        return around(kTwoPi * (k % sides) / sides, 0.5 * std::sin(phi), 0.5 - 0.5 * std::cos(phi));
    };
    for (int i = 0; i < rings; ++i) {
        const double v0 = double(i) / rings, v1 = double(i + 1) / rings;
        for (int k = 0; k < sides; ++k) {
            const double u0 = double(k) / sides, u1 = double(k + 1) / sides, um = 0.5 * (u0 + u1);
            if (i == 0)
                m.faces.push_back(face_with_uvs({point(k, 0), point(k + 1, 1), point(k, 1)},
                                                {vec2(um, v0), vec2(u1, v1), vec2(u0, v1)}));
            else if (i == rings - 1)
                m.faces.push_back(face_with_uvs({point(k, i), point(k + 1, i), point(k, rings)},
                                                {vec2(u0, v0), vec2(u1, v0), vec2(um, v1)}));
            else
                m.faces.push_back(face_with_uvs({point(k, i), point(k + 1, i), point(k + 1, i + 1), point(k, i + 1)},
                                                {vec2(u0, v0), vec2(u1, v0), vec2(u1, v1), vec2(u0, v1)}));
        }
    }
    return m;
}

PolyMesh disk_mesh(int sides) {
    PolyMesh m;
    m.faces.push_back(cap(sides, 0.0, true));
    return m;
}

PolyMesh quad_mesh() {
    PolyMesh m;
    m.faces.push_back(face_with_uvs({vec3(0, 0, 1), vec3(1, 0, 1), vec3(1, 0, 0), vec3(0, 0, 0)},
                                    {vec2(0, 0), vec2(1, 0), vec2(1, 1), vec2(0, 1)}));
    return m;
}

}  // namespace proclod::geometry
