// gz/gz.h — the Gz facade: an OpenGL-like immediate API over a tiled SIMD shading engine.
//
// Conventions (every one is tested):
// - Transforms are OpenGL's, computed with GLM in double precision: lookAt = gluLookAt (and it
//   resets the model matrix to identity), orthographic = glOrtho, perspective = gluPerspective
//   (fovy in degrees). translate / rotate (degrees about an axis) / scale post-multiply the model
//   matrix; pushMatrix / popMatrix / loadIdentity act on it.
// - Normals go to eye space by the inverse transpose of the upper 3x3 of view*model and are then
//   normalized; a zero normal stays zero and gets ambient light only.
// - Lights are directional: addLight(direction, color) takes the world-space direction the light
//   travels; at each draw it is turned into eye space by the view matrix, L = -normalize(dir).
// - Lighting, per light with color I: kA*c + sum[clamp(kD*I*max(N.L,0), 0, 1)
//   + (N.L > 0 ? clamp(kS*I*max(R.V,0)^s, 0, 1) : 0)], R = 2(N.L)N - L, V the unit direction to
//   the eye: (0,0,1) under orthographic projection, -normalize(P_eye) under perspective. RGB is
//   lit; alpha is interpolated and carried. GZ_GOURAUD lights vertices and interpolates the
//   unclamped results; GZ_PHONG interpolates normals and lights each fragment. x^s is computed
//   by repeated squaring when s is a whole number up to 65536 (relative error below
//   (s - 1) 2^-24), else as 2^(s log2 x) with polynomials (relative error below
//   3e-7 + 1.4e-7 s + 1.7e-7 |s log2 x|); values of it below 2^-25 count as 0.
// - Raster: pixel (x, y) is sampled at its center (x+0.5, y+0.5) with y down from the top row;
//   vertices snap to 1/256 pixel; the top-left fill rule makes triangles that share an edge cover
//   each pixel exactly once. Interpolation is perspective-correct; depth is linear in screen
//   space. Triangles are clipped to the near and far planes; there is no back-face culling.
// - Depth as this API sees it is NDC z negated: larger is nearer, the view volume spans [-1, 1].
//   clearDepth(d) fills the buffer with d in those units (default -1), so clearDepth(-100) lies
//   behind everything. The depth test keeps a fragment when it is strictly nearer than the stored
//   one (OpenGL's GL_LESS); with the test disabled fragments always land and depth is not written.
//   Inside, depth is stored as that same float.
// - Saved images have row 0 at the top; 8-bit files hold clamp(c, 0, 1) rounded to 0..255,
//   which is what an RGBA8 frame (the default) holds.
//
// Drawing is deferred: end() and drawMesh() run the vertex stage and triangle setup and bin the
// triangles into 64x64 screen tiles; the tiles are shaded (in parallel, in submission order per
// tile) when the frame is read (toImage), cleared, or by a draw once 2^17 set-up triangles are
// pending (checked after each 2^17 triangles of the draw).
#pragma once

#include <gz/backend.h>
#include <gz/image.h>
#include <gz/mesh.h>

#include <cstdint>
#include <memory>
#include <string>

#include <glm/glm.hpp>

namespace gz {

enum GzBuffer : unsigned { GZ_COLOR_BUFFER = 1u, GZ_DEPTH_BUFFER = 2u };
enum GzCapability : unsigned { GZ_DEPTH_TEST = 1u, GZ_LIGHTING = 2u };
enum GzShadeModel : unsigned { GZ_GOURAUD = 0u, GZ_PHONG = 1u };
enum GzPrimitive : unsigned { GZ_TRIANGLES = 0u, GZ_POINTS = 1u };

struct Options {
    Backend backend = Backend::Simd;
    Isa isa = Isa::Auto;
    int threads = 0; // 0 = all hardware threads; more than the hardware has are not started
    // Start `threads` even beyond the hardware's (for tests of the thread count's independence).
    // Raises oneTBB's process-wide max_allowed_parallelism to `threads` while this Gz lives.
    bool oversubscribe = false;
};

struct FrameStats {
    uint64_t triangles = 0; // triangles submitted (before clipping) since resetStats()
    uint64_t points = 0;    // points submitted (before clipping) since resetStats()
    uint64_t fragments = 0; // fragments written (covered, in the frame, passing the depth test)
    // Fragments lit one by one (Phong shading). Lighting waits until a fragment can no longer be
    // overwritten, so the fragments that later ones hide are written but never lit: at most one
    // per pixel and rendering of the pending triangles (finish(), and what finishes first; a
    // draw also renders once 2^17 triangles are pending).
    uint64_t lit = 0;
};

class Gz {
  public:
    explicit Gz(const Options& options = {});
    ~Gz();
    Gz(const Gz&) = delete;
    Gz& operator=(const Gz&) = delete;

    Isa isa() const; // the resolved ISA level
    Backend backend() const;
    int threads() const; // the rendering threads in use

    // Frame: 1 <= width, height <= 8192, and the format of its colors (gz/image.h): RGBA8, the
    // default, holds what 8-bit files hold (each value clamped to [0, 1] and rounded to 0..255,
    // exactly as Image::toRgba8() quantizes the RGBA32F frame's image of the same rendering);
    // RGBA32F keeps unclamped floats (for EXR and HDR files, or to read the shading's values).
    // Depth is a float in either. Resets the buffers to the clear values.
    void initFrameSize(int width, int height, PixelFormat format = PixelFormat::Rgba8);
    void clearColor(const glm::vec4& rgba);
    void clearDepth(float depth);
    void clear(unsigned buffers = GZ_COLOR_BUFFER | GZ_DEPTH_BUFFER);

    void enable(unsigned capabilities);
    void disable(unsigned capabilities);
    void shadeModel(GzShadeModel model);

    void addLight(const glm::vec3& direction, const glm::vec3& color);
    void clearLights();
    void material(float kA, float kD, float kS, float s); // all >= 0 and finite

    void lookAt(const glm::vec3& eye, const glm::vec3& center, const glm::vec3& up);
    void orthographic(float l, float r, float b, float t, float n, float f);
    void perspective(float fovyDegrees, float aspect, float n, float f);
    void loadIdentity();
    void pushMatrix();
    void popMatrix(); // throws gz::Error on an empty stack
    void translate(const glm::vec3& t);
    void rotate(float degrees, const glm::vec3& axis);
    void scale(const glm::vec3& s);

    // Immediate mode, as the seed's library keeps it: between begin() and end(), addVertex,
    // addNormal and addColor each append to a queue of their own (vertices, normals, colors), in
    // any order. At end() vertex i takes normal i and color i. A queue holding exactly one entry
    // applies to every vertex of the batch; an empty one gives the default, normal (0,0,1) and
    // color (1,1,1,1). Any other count is an error naming both counts, as is a GZ_TRIANGLES
    // batch that is not whole triangles; then nothing of the batch is drawn. Calls outside
    // begin/end, begin inside begin/end and end without begin are errors (gz::Error).
    //
    // GZ_TRIANGLES draws each three vertices as a triangle. GZ_POINTS draws each vertex as a
    // point covering the one pixel whose square [x, x+1) x [y, y+1) contains its window
    // position: discarded when outside the view volume (-w <= x, y, z <= w) or the frame,
    // depth-tested and written like a fragment, and lit as a vertex (under GZ_LIGHTING, the
    // Gouraud lighting of that vertex in either shade model; else its color).
    void begin(GzPrimitive primitive);
    void addVertex(const glm::vec3& position);
    void addNormal(const glm::vec3& normal);
    void addColor(const glm::vec4& rgba);
    void end();

    // Draws a whole mesh with the current state (no per-vertex calls).
    void drawMesh(const Mesh& mesh);

    // Finishes pending work and resolves the frame into an Image of the frame's format:
    // RGBA8 unless initFrameSize asked for RGBA32F. (Before pixel formats, toImage() always
    // returned floats; Image::pixel() and data() now throw gz::Error on an RGBA8 image: read it
    // with pixel8(), bytes(), value() or toRgba8(), or initialize an RGBA32F frame.)
    Image toImage();
    // Depth buffer in API units (row 0 at the top), after finishing pending work.
    std::vector<float> depthImage();
    FrameStats stats(); // finishes pending work first
    void resetStats();
    // Finishes all pending triangles (toImage and clear do it too).
    void finish();

    // Matrices as set (for tests and tools): view, model (top of stack), projection.
    const glm::dmat4& viewMatrix() const;
    const glm::dmat4& modelMatrix() const;
    const glm::dmat4& projectionMatrix() const;

    // A copy of the whole context (state, matrices, lights and the frame) to return to later;
    // `gzrender --repeat` re-renders a frame from one. Finishes pending work first.
    struct Snapshot;
    std::shared_ptr<const Snapshot> snapshot();
    void restore(const Snapshot& s);

  private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

} // namespace gz
