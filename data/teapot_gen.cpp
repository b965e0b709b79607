// teapot_gen: tessellates the Utah teapot into Gz's seed triangle format.
//
// The geometry is Martin Newell's public-domain teapot: 32 bicubic Bezier patches over 306
// control points (rim, body, handle, spout, knob, lid, and the bottom that later versions of the
// data set added). The output, to stdout or to OUTPUT, is the triangle count followed by three
// lines per triangle, one per vertex: "x y z nx ny nz r g b a". The teapot is y-up, stands on
// y = 0, is exactly 2 units tall, keeps the data's axis of rotation at x = z = 0, and its
// triangles wind counter-clockwise seen from outside.
//
// Build: g++ -std=c++20 -O2 data/teapot_gen.cpp -o teapot_gen
// Usage: teapot_gen [--n K] [--color R G B A] [OUTPUT]

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <string>
#include <string_view>
#include <tuple>
#include <utility>
#include <vector>

namespace {

struct Vec3 {
    double x = 0, y = 0, z = 0;
};

Vec3 operator+(Vec3 a, Vec3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
Vec3 operator-(Vec3 a, Vec3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
Vec3 operator*(double s, Vec3 a) { return {s * a.x, s * a.y, s * a.z}; }
double dot(Vec3 a, Vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
Vec3 cross(Vec3 a, Vec3 b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
double length(Vec3 a) { return std::sqrt(dot(a, a)); }
Vec3 normalize(Vec3 a) { return (1 / length(a)) * a; }

// Newell's control points as published: z-up, base at z = 0, knob top at z = 3.15.
constexpr std::array<Vec3, 306> kPoints = {{
    // 1: rim
    {1.4, 0.0, 2.4},
    {1.4, -0.784, 2.4},
    {0.784, -1.4, 2.4},
    {0.0, -1.4, 2.4},
    {1.3375, 0.0, 2.53125},
    {1.3375, -0.749, 2.53125},
    {0.749, -1.3375, 2.53125},
    {0.0, -1.3375, 2.53125},
    {1.4375, 0.0, 2.53125},
    {1.4375, -0.805, 2.53125},
    {0.805, -1.4375, 2.53125},
    {0.0, -1.4375, 2.53125},
    {1.5, 0.0, 2.4},
    {1.5, -0.84, 2.4},
    {0.84, -1.5, 2.4},
    {0.0, -1.5, 2.4},
    {-0.784, -1.4, 2.4},
    {-1.4, -0.784, 2.4},
    {-1.4, 0.0, 2.4},
    {-0.749, -1.3375, 2.53125},
    {-1.3375, -0.749, 2.53125},
    {-1.3375, 0.0, 2.53125},
    {-0.805, -1.4375, 2.53125},
    {-1.4375, -0.805, 2.53125},
    {-1.4375, 0.0, 2.53125},
    {-0.84, -1.5, 2.4},
    {-1.5, -0.84, 2.4},
    {-1.5, 0.0, 2.4},
    {-1.4, 0.784, 2.4},
    {-0.784, 1.4, 2.4},
    {0.0, 1.4, 2.4},
    {-1.3375, 0.749, 2.53125},
    {-0.749, 1.3375, 2.53125},
    {0.0, 1.3375, 2.53125},
    {-1.4375, 0.805, 2.53125},
    {-0.805, 1.4375, 2.53125},
    {0.0, 1.4375, 2.53125},
    {-1.5, 0.84, 2.4},
    {-0.84, 1.5, 2.4},
    {0.0, 1.5, 2.4},
    {0.784, 1.4, 2.4},
    {1.4, 0.784, 2.4},
    {0.749, 1.3375, 2.53125},
    {1.3375, 0.749, 2.53125},
    {0.805, 1.4375, 2.53125},
    {1.4375, 0.805, 2.53125},
    {0.84, 1.5, 2.4},
    {1.5, 0.84, 2.4},
    // 49: body
    {1.75, 0.0, 1.875},
    {1.75, -0.98, 1.875},
    {0.98, -1.75, 1.875},
    {0.0, -1.75, 1.875},
    {2.0, 0.0, 1.35},
    {2.0, -1.12, 1.35},
    {1.12, -2.0, 1.35},
    {0.0, -2.0, 1.35},
    {2.0, 0.0, 0.9},
    {2.0, -1.12, 0.9},
    {1.12, -2.0, 0.9},
    {0.0, -2.0, 0.9},
    {-0.98, -1.75, 1.875},
    {-1.75, -0.98, 1.875},
    {-1.75, 0.0, 1.875},
    {-1.12, -2.0, 1.35},
    {-2.0, -1.12, 1.35},
    {-2.0, 0.0, 1.35},
    {-1.12, -2.0, 0.9},
    {-2.0, -1.12, 0.9},
    {-2.0, 0.0, 0.9},
    {-1.75, 0.98, 1.875},
    {-0.98, 1.75, 1.875},
    {0.0, 1.75, 1.875},
    {-2.0, 1.12, 1.35},
    {-1.12, 2.0, 1.35},
    {0.0, 2.0, 1.35},
    {-2.0, 1.12, 0.9},
    {-1.12, 2.0, 0.9},
    {0.0, 2.0, 0.9},
    {0.98, 1.75, 1.875},
    {1.75, 0.98, 1.875},
    {1.12, 2.0, 1.35},
    {2.0, 1.12, 1.35},
    {1.12, 2.0, 0.9},
    {2.0, 1.12, 0.9},
    {2.0, 0.0, 0.45},
    {2.0, -1.12, 0.45},
    {1.12, -2.0, 0.45},
    {0.0, -2.0, 0.45},
    {1.5, 0.0, 0.225},
    {1.5, -0.84, 0.225},
    {0.84, -1.5, 0.225},
    {0.0, -1.5, 0.225},
    {1.5, 0.0, 0.15},
    {1.5, -0.84, 0.15},
    {0.84, -1.5, 0.15},
    {0.0, -1.5, 0.15},
    {-1.12, -2.0, 0.45},
    {-2.0, -1.12, 0.45},
    {-2.0, 0.0, 0.45},
    {-0.84, -1.5, 0.225},
    {-1.5, -0.84, 0.225},
    {-1.5, 0.0, 0.225},
    {-0.84, -1.5, 0.15},
    {-1.5, -0.84, 0.15},
    {-1.5, 0.0, 0.15},
    {-2.0, 1.12, 0.45},
    {-1.12, 2.0, 0.45},
    {0.0, 2.0, 0.45},
    {-1.5, 0.84, 0.225},
    {-0.84, 1.5, 0.225},
    {0.0, 1.5, 0.225},
    {-1.5, 0.84, 0.15},
    {-0.84, 1.5, 0.15},
    {0.0, 1.5, 0.15},
    {1.12, 2.0, 0.45},
    {2.0, 1.12, 0.45},
    {0.84, 1.5, 0.225},
    {1.5, 0.84, 0.225},
    {0.84, 1.5, 0.15},
    {1.5, 0.84, 0.15},
    // 121: handle
    {-1.6, 0.0, 2.025},
    {-1.6, -0.3, 2.025},
    {-1.5, -0.3, 2.25},
    {-1.5, 0.0, 2.25},
    {-2.3, 0.0, 2.025},
    {-2.3, -0.3, 2.025},
    {-2.5, -0.3, 2.25},
    {-2.5, 0.0, 2.25},
    {-2.7, 0.0, 2.025},
    {-2.7, -0.3, 2.025},
    {-3.0, -0.3, 2.25},
    {-3.0, 0.0, 2.25},
    {-2.7, 0.0, 1.8},
    {-2.7, -0.3, 1.8},
    {-3.0, -0.3, 1.8},
    {-3.0, 0.0, 1.8},
    {-1.5, 0.3, 2.25},
    {-1.6, 0.3, 2.025},
    {-2.5, 0.3, 2.25},
    {-2.3, 0.3, 2.025},
    {-3.0, 0.3, 2.25},
    {-2.7, 0.3, 2.025},
    {-3.0, 0.3, 1.8},
    {-2.7, 0.3, 1.8},
    {-2.7, 0.0, 1.575},
    {-2.7, -0.3, 1.575},
    {-3.0, -0.3, 1.35},
    {-3.0, 0.0, 1.35},
    {-2.5, 0.0, 1.125},
    {-2.5, -0.3, 1.125},
    {-2.65, -0.3, 0.9375},
    {-2.65, 0.0, 0.9375},
    {-2.0, -0.3, 0.9},
    {-1.9, -0.3, 0.6},
    {-1.9, 0.0, 0.6},
    {-3.0, 0.3, 1.35},
    {-2.7, 0.3, 1.575},
    {-2.65, 0.3, 0.9375},
    {-2.5, 0.3, 1.125},
    {-1.9, 0.3, 0.6},
    {-2.0, 0.3, 0.9},
    // 162: spout
    {1.7, 0.0, 1.425},
    {1.7, -0.66, 1.425},
    {1.7, -0.66, 0.6},
    {1.7, 0.0, 0.6},
    {2.6, 0.0, 1.425},
    {2.6, -0.66, 1.425},
    {3.1, -0.66, 0.825},
    {3.1, 0.0, 0.825},
    {2.3, 0.0, 2.1},
    {2.3, -0.25, 2.1},
    {2.4, -0.25, 2.025},
    {2.4, 0.0, 2.025},
    {2.7, 0.0, 2.4},
    {2.7, -0.25, 2.4},
    {3.3, -0.25, 2.4},
    {3.3, 0.0, 2.4},
    {1.7, 0.66, 0.6},
    {1.7, 0.66, 1.425},
    {3.1, 0.66, 0.825},
    {2.6, 0.66, 1.425},
    {2.4, 0.25, 2.025},
    {2.3, 0.25, 2.1},
    {3.3, 0.25, 2.4},
    {2.7, 0.25, 2.4},
    {2.8, 0.0, 2.475},
    {2.8, -0.25, 2.475},
    {3.525, -0.25, 2.49375},
    {3.525, 0.0, 2.49375},
    {2.9, 0.0, 2.475},
    {2.9, -0.15, 2.475},
    {3.45, -0.15, 2.5125},
    {3.45, 0.0, 2.5125},
    {2.8, 0.0, 2.4},
    {2.8, -0.15, 2.4},
    {3.2, -0.15, 2.4},
    {3.2, 0.0, 2.4},
    {3.525, 0.25, 2.49375},
    {2.8, 0.25, 2.475},
    {3.45, 0.15, 2.5125},
    {2.9, 0.15, 2.475},
    {3.2, 0.15, 2.4},
    {2.8, 0.15, 2.4},
    // 204: lid and knob
    {0.0, 0.0, 3.15},
    {0.0, -0.002, 3.15},
    {0.002, 0.0, 3.15},
    {0.8, 0.0, 3.15},
    {0.8, -0.45, 3.15},
    {0.45, -0.8, 3.15},
    {0.0, -0.8, 3.15},
    {0.0, 0.0, 2.85},
    {0.2, 0.0, 2.7},
    {0.2, -0.112, 2.7},
    {0.112, -0.2, 2.7},
    {0.0, -0.2, 2.7},
    {-0.002, 0.0, 3.15},
    {-0.45, -0.8, 3.15},
    {-0.8, -0.45, 3.15},
    {-0.8, 0.0, 3.15},
    {-0.112, -0.2, 2.7},
    {-0.2, -0.112, 2.7},
    {-0.2, 0.0, 2.7},
    {0.0, 0.002, 3.15},
    {-0.8, 0.45, 3.15},
    {-0.45, 0.8, 3.15},
    {0.0, 0.8, 3.15},
    {-0.2, 0.112, 2.7},
    {-0.112, 0.2, 2.7},
    {0.0, 0.2, 2.7},
    {0.45, 0.8, 3.15},
    {0.8, 0.45, 3.15},
    {0.112, 0.2, 2.7},
    {0.2, 0.112, 2.7},
    {0.4, 0.0, 2.55},
    {0.4, -0.224, 2.55},
    {0.224, -0.4, 2.55},
    {0.0, -0.4, 2.55},
    {1.3, 0.0, 2.55},
    {1.3, -0.728, 2.55},
    {0.728, -1.3, 2.55},
    {0.0, -1.3, 2.55},
    {1.3, 0.0, 2.4},
    {1.3, -0.728, 2.4},
    {0.728, -1.3, 2.4},
    {0.0, -1.3, 2.4},
    {-0.224, -0.4, 2.55},
    {-0.4, -0.224, 2.55},
    {-0.4, 0.0, 2.55},
    {-0.728, -1.3, 2.55},
    {-1.3, -0.728, 2.55},
    {-1.3, 0.0, 2.55},
    {-0.728, -1.3, 2.4},
    {-1.3, -0.728, 2.4},
    {-1.3, 0.0, 2.4},
    {-0.4, 0.224, 2.55},
    {-0.224, 0.4, 2.55},
    {0.0, 0.4, 2.55},
    {-1.3, 0.728, 2.55},
    {-0.728, 1.3, 2.55},
    {0.0, 1.3, 2.55},
    {-1.3, 0.728, 2.4},
    {-0.728, 1.3, 2.4},
    {0.0, 1.3, 2.4},
    {0.224, 0.4, 2.55},
    {0.4, 0.224, 2.55},
    {0.728, 1.3, 2.55},
    {1.3, 0.728, 2.55},
    {0.728, 1.3, 2.4},
    {1.3, 0.728, 2.4},
    // 270: bottom
    {0.0, 0.0, 0.0},
    {1.5, 0.0, 0.15},
    {1.5, 0.84, 0.15},
    {0.84, 1.5, 0.15},
    {0.0, 1.5, 0.15},
    {1.5, 0.0, 0.075},
    {1.5, 0.84, 0.075},
    {0.84, 1.5, 0.075},
    {0.0, 1.5, 0.075},
    {1.425, 0.0, 0.0},
    {1.425, 0.798, 0.0},
    {0.798, 1.425, 0.0},
    {0.0, 1.425, 0.0},
    {-0.84, 1.5, 0.15},
    {-1.5, 0.84, 0.15},
    {-1.5, 0.0, 0.15},
    {-0.84, 1.5, 0.075},
    {-1.5, 0.84, 0.075},
    {-1.5, 0.0, 0.075},
    {-0.798, 1.425, 0.0},
    {-1.425, 0.798, 0.0},
    {-1.425, 0.0, 0.0},
    {-1.5, -0.84, 0.15},
    {-0.84, -1.5, 0.15},
    {0.0, -1.5, 0.15},
    {-1.5, -0.84, 0.075},
    {-0.84, -1.5, 0.075},
    {0.0, -1.5, 0.075},
    {-1.425, -0.798, 0.0},
    {-0.798, -1.425, 0.0},
    {0.0, -1.425, 0.0},
    {0.84, -1.5, 0.15},
    {1.5, -0.84, 0.15},
    {0.84, -1.5, 0.075},
    {1.5, -0.84, 0.075},
    {0.798, -1.425, 0.0},
    {1.425, -0.798, 0.0},
}};

// Each patch lists its 4x4 control points row by row, as 1-based indices into kPoints (the
// published convention, kept so the table can be checked against other copies). Rows step
// along the patch's u parameter, columns along v.
constexpr std::array<std::array<int, 16>, 32> kPatches = {{
    // rim
    {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16},
    {4, 17, 18, 19, 8, 20, 21, 22, 12, 23, 24, 25, 16, 26, 27, 28},
    {19, 29, 30, 31, 22, 32, 33, 34, 25, 35, 36, 37, 28, 38, 39, 40},
    {31, 41, 42, 1, 34, 43, 44, 5, 37, 45, 46, 9, 40, 47, 48, 13},
    // body
    {13, 14, 15, 16, 49, 50, 51, 52, 53, 54, 55, 56, 57, 58, 59, 60},
    {16, 26, 27, 28, 52, 61, 62, 63, 56, 64, 65, 66, 60, 67, 68, 69},
    {28, 38, 39, 40, 63, 70, 71, 72, 66, 73, 74, 75, 69, 76, 77, 78},
    {40, 47, 48, 13, 72, 79, 80, 49, 75, 81, 82, 53, 78, 83, 84, 57},
    {57, 58, 59, 60, 85, 86, 87, 88, 89, 90, 91, 92, 93, 94, 95, 96},
    {60, 67, 68, 69, 88, 97, 98, 99, 92, 100, 101, 102, 96, 103, 104, 105},
    {69, 76, 77, 78, 99, 106, 107, 108, 102, 109, 110, 111, 105, 112, 113, 114},
    {78, 83, 84, 57, 108, 115, 116, 85, 111, 117, 118, 89, 114, 119, 120, 93},
    // handle
    {121, 122, 123, 124, 125, 126, 127, 128, 129, 130, 131, 132, 133, 134, 135, 136},
    {124, 137, 138, 121, 128, 139, 140, 125, 132, 141, 142, 129, 136, 143, 144, 133},
    {133, 134, 135, 136, 145, 146, 147, 148, 149, 150, 151, 152, 69, 153, 154, 155},
    {136, 143, 144, 133, 148, 156, 157, 145, 152, 158, 159, 149, 155, 160, 161, 69},
    // spout
    {162, 163, 164, 165, 166, 167, 168, 169, 170, 171, 172, 173, 174, 175, 176, 177},
    {165, 178, 179, 162, 169, 180, 181, 166, 173, 182, 183, 170, 177, 184, 185, 174},
    {174, 175, 176, 177, 186, 187, 188, 189, 190, 191, 192, 193, 194, 195, 196, 197},
    {177, 184, 185, 174, 189, 198, 199, 186, 193, 200, 201, 190, 197, 202, 203, 194},
    // knob
    {204, 204, 204, 204, 207, 208, 209, 210, 211, 211, 211, 211, 212, 213, 214, 215},
    {204, 204, 204, 204, 210, 217, 218, 219, 211, 211, 211, 211, 215, 220, 221, 222},
    {204, 204, 204, 204, 219, 224, 225, 226, 211, 211, 211, 211, 222, 227, 228, 229},
    {204, 204, 204, 204, 226, 230, 231, 207, 211, 211, 211, 211, 229, 232, 233, 212},
    // lid
    {212, 213, 214, 215, 234, 235, 236, 237, 238, 239, 240, 241, 242, 243, 244, 245},
    {215, 220, 221, 222, 237, 246, 247, 248, 241, 249, 250, 251, 245, 252, 253, 254},
    {222, 227, 228, 229, 248, 255, 256, 257, 251, 258, 259, 260, 254, 261, 262, 263},
    {229, 232, 233, 212, 257, 264, 265, 234, 260, 266, 267, 238, 263, 268, 269, 242},
    // bottom
    {270, 270, 270, 270, 279, 280, 281, 282, 275, 276, 277, 278, 271, 272, 273, 274},
    {270, 270, 270, 270, 282, 289, 290, 291, 278, 286, 287, 288, 274, 283, 284, 285},
    {270, 270, 270, 270, 291, 298, 299, 300, 288, 295, 296, 297, 285, 292, 293, 294},
    {270, 270, 270, 270, 300, 305, 306, 279, 297, 303, 304, 275, 294, 301, 302, 271},
}};

// How a patch tells its outward side. Each patch takes a majority vote of its vertices on
// whether their normals agree with the rule's reference direction, and is reversed if they
// do not.
enum class Outward {
    // Body and knob: their profiles descend monotonically, so the outward normal never turns
    // toward the axis (the knob's underside faces down, but still away from the axis).
    AwayFromAxis,
    // Handle and spout tube: tubes split into two halves that meet in the symmetry plane. At
    // each u the tube's centre is halfway between the patch's two points in that plane.
    AwayFromTubeCentre,
    // Rim, bottom, spout tip, lid: the rim and the spout tip are lips that roll over, so part of
    // their outside faces the axis and a fixed reference votes unreliably (the spout tip splits
    // nearly evenly on AwayFromTubeCentre). Instead, where such a patch meets patches already
    // oriented, its normals must agree with theirs; the seams are smooth, so this is unanimous.
    MatchSeams,
};

// A run of patches forming one part of the pot. Normals are only welded within one surface:
// the handle's lower end lands exactly on a body control point, and averaging the handle's
// normal with the body's there would smear a crease that belongs to the model. Parts are
// listed so that each MatchSeams part comes after the parts it meets.
struct Part {
    int firstPatch, patchCount;
    Outward outward;
    int surface;
};

constexpr std::array<Part, 8> kParts = {{
    {4, 8, Outward::AwayFromAxis, 0},        // body
    {0, 4, Outward::MatchSeams, 0},          // rim
    {28, 4, Outward::MatchSeams, 0},         // bottom
    {12, 4, Outward::AwayFromTubeCentre, 1}, // handle
    {16, 2, Outward::AwayFromTubeCentre, 2}, // spout tube
    {18, 2, Outward::MatchSeams, 2},         // spout tip
    {20, 4, Outward::AwayFromAxis, 3},       // knob
    {24, 4, Outward::MatchSeams, 3},         // lid
}};

using ControlNet = std::array<std::array<Vec3, 4>, 4>; // [u row][v column]

// The data is z-up and Gz is y-up. (x, y, z) -> (x, z, -y) is a proper rotation, so it keeps
// handedness and therefore winding.
ControlNet controlNet(int patch) {
    ControlNet net;
    for (int k = 0; k < 16; ++k) {
        const Vec3 p = kPoints[kPatches[patch][k] - 1];
        net[k / 4][k % 4] = {p.x, p.z, -p.y};
    }
    return net;
}

struct Bernstein {
    std::array<double, 4> value, slope;
};

Bernstein bernstein(double t) {
    const double s = 1 - t;
    return {{s * s * s, 3 * s * s * t, 3 * s * t * t, t * t * t},
            {-3 * s * s, 3 * s * (s - 2 * t), 3 * t * (2 * s - t), 3 * t * t}};
}

struct SurfacePoint {
    Vec3 position, du, dv;
};

SurfacePoint evaluate(const ControlNet& net, double u, double v) {
    const Bernstein bu = bernstein(u), bv = bernstein(v);
    SurfacePoint s;
    for (int i = 0; i < 4; ++i) {
        for (int j = 0; j < 4; ++j) {
            s.position = s.position + (bu.value[i] * bv.value[j]) * net[i][j];
            s.du = s.du + (bu.slope[i] * bv.value[j]) * net[i][j];
            s.dv = s.dv + (bu.value[i] * bv.slope[j]) * net[i][j];
        }
    }
    return s;
}

// Unit normal along du x dv. Where a control row collapses to a point (the knob's top, the
// bottom's centre) that cross product vanishes, so take it a hair inside the patch instead; the
// weld later averages those slightly tilted normals around the pole back to the axis.
Vec3 unitNormal(const ControlNet& net, double u, double v) {
    constexpr double kDegenerate = 1e-10, kInset = 1e-4;
    SurfacePoint s = evaluate(net, u, v);
    if (length(cross(s.du, s.dv)) < kDegenerate)
        s = evaluate(net, std::clamp(u, kInset, 1 - kInset), std::clamp(v, kInset, 1 - kInset));
    return normalize(cross(s.du, s.dv));
}

struct Vertex {
    Vec3 position, normal;
};

// One patch sampled on a uniform (n+1) x (n+1) grid, vertex (i, j) at u = i/n, v = j/n.
struct Grid {
    int n;
    int surface;
    std::vector<Vertex> vertices;
    bool flipped = false; // normals were reversed, so the triangles must be too

    const Vertex& at(int i, int j) const { return vertices[i * (n + 1) + j]; }
};

Grid sample(int patch, int surface, int n) {
    const ControlNet net = controlNet(patch);
    Grid grid{n, surface, {}};
    for (int i = 0; i <= n; ++i) {
        for (int j = 0; j <= n; ++j) {
            const double u = double(i) / n, v = double(j) / n;
            grid.vertices.push_back({evaluate(net, u, v).position, unitNormal(net, u, v)});
        }
    }
    return grid;
}

// Unit normals summed per welded position: vertices of one surface that coincide to 1e-5 share
// a sum. It serves both as the reference for MatchSeams and as the final smoothing.
class NormalSums {
  public:
    void add(const Grid& grid) {
        for (const Vertex& vertex : grid.vertices) {
            Vec3& sum = sums_[key(grid.surface, vertex.position)];
            sum = sum + vertex.normal;
        }
    }

    // Zero where nothing has been added yet.
    Vec3 at(int surface, Vec3 position) const {
        const auto found = sums_.find(key(surface, position));
        return found == sums_.end() ? Vec3{} : found->second;
    }

  private:
    using Key = std::tuple<int, long long, long long, long long>;

    static Key key(int surface, Vec3 p) {
        constexpr double kQuantum = 1e-5;
        return {surface, std::llround(p.x / kQuantum), std::llround(p.y / kQuantum),
                std::llround(p.z / kQuantum)};
    }

    std::map<Key, Vec3> sums_;
};

Vec3 outwardReference(Outward rule, const Grid& grid, int i, int j, const NormalSums& oriented) {
    const Vec3 p = grid.at(i, j).position;
    switch (rule) {
    case Outward::AwayFromAxis:
        return {p.x, 0, p.z};
    case Outward::AwayFromTubeCentre:
        return p - 0.5 * (grid.at(i, 0).position + grid.at(i, grid.n).position);
    case Outward::MatchSeams:
        return oriented.at(grid.surface, p);
    }
    return {};
}

// Reverses the patch if more of its normals disagree with the reference than agree; vertices
// where the reference is perpendicular or zero abstain.
void orientOutward(Grid& grid, Outward rule, const NormalSums& oriented) {
    int agree = 0, disagree = 0;
    for (int i = 0; i <= grid.n; ++i) {
        for (int j = 0; j <= grid.n; ++j) {
            const double d =
                dot(grid.at(i, j).normal, outwardReference(rule, grid, i, j, oriented));
            agree += d > 0;
            disagree += d < 0;
        }
    }
    if (disagree > agree) {
        grid.flipped = true;
        for (Vertex& vertex : grid.vertices) vertex.normal = -1 * vertex.normal;
    }
}

// Places the teapot on y = 0 and scales it to exactly 2 units tall, measured over the
// tessellated vertices; x and z keep the data's origin, which lies on the axis of rotation.
void fitToHeight(std::vector<Grid>& grids) {
    double minY = std::numeric_limits<double>::infinity(), maxY = -minY;
    for (const Grid& grid : grids) {
        for (const Vertex& vertex : grid.vertices) {
            minY = std::min(minY, vertex.position.y);
            maxY = std::max(maxY, vertex.position.y);
        }
    }
    const double scale = 2 / (maxY - minY);
    for (Grid& grid : grids) {
        for (Vertex& vertex : grid.vertices) {
            const Vec3 p = vertex.position;
            vertex.position = {scale * p.x, scale * (p.y - minY), scale * p.z};
        }
    }
}

using Triangle = std::array<Vertex, 3>;

// Two triangles per grid cell, wound counter-clockwise about the outward normal. Cells on a
// collapsed row yield zero-area triangles, which are dropped.
void triangulate(const Grid& grid, std::vector<Triangle>& out) {
    constexpr double kMinArea = 1e-12;
    for (int i = 0; i < grid.n; ++i) {
        for (int j = 0; j < grid.n; ++j) {
            // a -> b steps along u and a -> d along v, so a b c and a c d wind about du x dv.
            const Vertex &a = grid.at(i, j), &b = grid.at(i + 1, j), &c = grid.at(i + 1, j + 1),
                         &d = grid.at(i, j + 1);
            for (Triangle t : {Triangle{a, b, c}, Triangle{a, c, d}}) {
                if (grid.flipped) std::swap(t[1], t[2]);
                const Vec3 e1 = t[1].position - t[0].position, e2 = t[2].position - t[0].position;
                if (0.5 * length(cross(e1, e2)) >= kMinArea) out.push_back(t);
            }
        }
    }
}

struct Options {
    int segments = 12;
    std::array<double, 4> color = {0.8, 0.75, 0.7, 1}; // pale porcelain
    std::string output;                                // empty: stdout
};

template <typename T> bool parseNumber(std::string_view text, T& value) {
    const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
    return error == std::errc() && end == text.data() + text.size();
}

bool parseOptions(int argc, char** argv, Options& options) {
    for (int i = 1; i < argc; ++i) {
        const std::string_view arg = argv[i];
        if (arg == "--n") {
            if (i + 1 >= argc || !parseNumber(argv[++i], options.segments) || options.segments < 1)
                return false;
        } else if (arg == "--color") {
            if (i + 4 >= argc) return false;
            for (double& channel : options.color) {
                if (!parseNumber(argv[++i], channel)) return false;
            }
        } else if (!arg.starts_with("-") && options.output.empty()) {
            options.output = arg;
        } else {
            return false;
        }
    }
    return true;
}

// %.6g keeps the file small and is still far finer than the tessellation error. Roundoff
// residue (and -0) on what should be exact zeros is printed as 0.
bool write(std::FILE* file, const std::vector<Triangle>& triangles,
           const std::array<double, 4>& color) {
    const auto clean = [](double x) { return std::abs(x) < 1e-12 ? 0.0 : x; };
    std::fprintf(file, "%zu\n", triangles.size());
    for (const Triangle& triangle : triangles) {
        for (const Vertex& v : triangle) {
            const Vec3 p = v.position, n = v.normal;
            std::fprintf(file, "%.6g %.6g %.6g %.6g %.6g %.6g %.6g %.6g %.6g %.6g\n", clean(p.x),
                         clean(p.y), clean(p.z), clean(n.x), clean(n.y), clean(n.z), color[0],
                         color[1], color[2], color[3]);
        }
    }
    return std::fflush(file) == 0 && std::ferror(file) == 0;
}

} // namespace

int main(int argc, char** argv) {
    Options options;
    if (!parseOptions(argc, argv, options)) {
        std::fprintf(stderr, "usage: %s [--n K] [--color R G B A] [OUTPUT]\n", argv[0]);
        return 2;
    }

    std::vector<Grid> grids;
    std::vector<Outward> outwardOf;
    for (const Part& part : kParts) {
        for (int patch = part.firstPatch; patch < part.firstPatch + part.patchCount; ++patch) {
            grids.push_back(sample(patch, part.surface, options.segments));
            outwardOf.push_back(part.outward);
        }
    }
    // Positions are final before welding, so the weld tolerance is in output units.
    fitToHeight(grids);

    NormalSums sums;
    int flipped = 0;
    for (std::size_t g = 0; g < grids.size(); ++g) {
        orientOutward(grids[g], outwardOf[g], sums);
        flipped += grids[g].flipped;
        sums.add(grids[g]);
    }
    // Smooth across seams: each vertex takes the renormalised mean of its welded position.
    for (Grid& grid : grids) {
        for (Vertex& vertex : grid.vertices)
            vertex.normal = normalize(sums.at(grid.surface, vertex.position));
    }

    std::vector<Triangle> triangles;
    for (const Grid& grid : grids) triangulate(grid, triangles);

    std::FILE* file = options.output.empty() ? stdout : std::fopen(options.output.c_str(), "w");
    if (!file) {
        std::perror(options.output.c_str());
        return 1;
    }
    const bool written = write(file, triangles, options.color);
    if ((file != stdout && std::fclose(file) != 0) || !written) {
        std::fprintf(stderr, "%s: write failed\n", argv[0]);
        return 1;
    }
    std::fprintf(stderr, "%zu triangles; %d of %zu patches reversed to face outward\n",
                 triangles.size(), flipped, grids.size());
    return 0;
}
