// immediate_test.cpp — the facade's immediate mode: the seed's three attribute queues (vertex i
// takes normal i and color i, whatever the call order), one entry for all, the defaults, count
// mismatches and incomplete triangles as errors that draw nothing, and misuse of begin/end.
#include "scenes.h"

#include <gtest/gtest.h>

#include <string>

namespace {

using namespace gztest;

// A lit scene whose normals and colors differ per vertex, so pairing them with the wrong
// vertex changes the image.
SceneSpec litScene(bool phong) {
    SceneSpec s;
    s.width = 96;
    s.height = 64;
    s.clearColor = {0.1f, 0.2f, 0.3f, 1};
    DrawSpec d;
    d.mesh = randomMesh(phong ? 7 : 8, 60, 1.5f);
    d.phong = phong;
    d.lights = {{{0.3f, -1, -0.4f}, {1, 0.8f, 0.6f}}, {{-1, 0.2f, -0.5f}, {0.3f, 0.5f, 1}}};
    d.kA = 0.2f, d.kD = 0.6f, d.kS = 0.5f, d.s = 8;
    d.transforms = {lookAt({1, 2, 5}, {0, 0, 0}, {0, 1, 0}),
                    orthographic(-2.5f, 2.5f, -1.7f, 1.7f, 1, 9)};
    s.draws.push_back(std::move(d));
    return s;
}

// A Gz with the scene's frame and its one draw's state, ready for begin().
void prepare(gz::Gz& gz, const SceneSpec& s) {
    const DrawSpec& d = s.draws.at(0);
    gz.initFrameSize(s.width, s.height, s.format);
    gz.clearColor(s.clearColor);
    gz.clearDepth(s.clearDepth);
    gz.clear();
    for (const Transform& t : d.transforms) apply(gz, t);
    for (const LightSpec& l : d.lights) gz.addLight(l.direction, l.color);
    gz.material(d.kA, d.kD, d.kS, d.s);
    gz.shadeModel(d.phong ? gz::GZ_PHONG : gz::GZ_GOURAUD);
    gz.enable(gz::GZ_LIGHTING | gz::GZ_DEPTH_TEST);
}

glm::vec3 position(const gz::Mesh& m, size_t i) { return {m.x[i], m.y[i], m.z[i]}; }
glm::vec3 normal(const gz::Mesh& m, size_t i) { return {m.nx[i], m.ny[i], m.nz[i]}; }
glm::vec4 color(const gz::Mesh& m, size_t i) { return {m.r[i], m.g[i], m.b[i], m.a[i]}; }

enum class Order { SeedPerVertex, AttributesFirst, VerticesThenNormalsThenColors, ColorsFirst };

gz::Image drawInOrder(const SceneSpec& s, Order order) {
    const gz::Mesh& m = s.draws[0].mesh;
    gz::Gz gz;
    prepare(gz, s);
    gz.begin(gz::GZ_TRIANGLES);
    const size_t n = m.vertexCount();
    switch (order) {
    case Order::SeedPerVertex: // the seed's application: vertex, normal, color
        for (size_t i = 0; i < n; ++i) {
            gz.addVertex(position(m, i));
            gz.addNormal(normal(m, i));
            gz.addColor(color(m, i));
        }
        break;
    case Order::AttributesFirst: // OpenGL's habit
        for (size_t i = 0; i < n; ++i) {
            gz.addNormal(normal(m, i));
            gz.addColor(color(m, i));
            gz.addVertex(position(m, i));
        }
        break;
    case Order::VerticesThenNormalsThenColors:
        for (size_t i = 0; i < n; ++i) gz.addVertex(position(m, i));
        for (size_t i = 0; i < n; ++i) gz.addNormal(normal(m, i));
        for (size_t i = 0; i < n; ++i) gz.addColor(color(m, i));
        break;
    case Order::ColorsFirst:
        for (size_t i = 0; i < n; ++i) gz.addColor(color(m, i));
        for (size_t i = 0; i < n; ++i) {
            gz.addNormal(normal(m, i));
            gz.addVertex(position(m, i));
        }
        break;
    }
    gz.end();
    return gz.toImage();
}

TEST(ImmediateQueues, EveryCallOrderPairsVertexIWithNormalIAndColorI) {
    for (bool phong : {false, true}) {
        const SceneSpec s = litScene(phong);
        const gz::Image expected = renderGz(s, {});
        for (Order o : {Order::SeedPerVertex, Order::AttributesFirst,
                        Order::VerticesThenNormalsThenColors, Order::ColorsFirst})
            EXPECT_TRUE(sameBits(expected, drawInOrder(s, o)))
                << (phong ? "phong" : "gouraud") << " order " << int(o);

        // The oracle can tell: the old rule (each vertex takes the attributes given before it)
        // on the seed's order shifts every normal and color one vertex on.
        SceneSpec shifted = s;
        gz::Mesh& m = shifted.draws[0].mesh;
        for (auto* plane : {&m.nx, &m.ny, &m.nz, &m.r, &m.g, &m.b, &m.a}) {
            std::vector<float> p = *plane;
            for (size_t i = 1; i < p.size(); ++i) (*plane)[i] = p[i - 1];
            (*plane)[0] = plane == &m.nz ? 1.f : plane == &m.nx || plane == &m.ny ? 0.f : 1.f;
        }
        EXPECT_FALSE(sameBits(expected, renderGz(shifted, {})));
    }
}

TEST(ImmediateQueues, OneEntryAppliesToEveryVertexWhereverItIsGiven) {
    const SceneSpec s = litScene(true);
    const gz::Mesh& m = s.draws[0].mesh;
    const glm::vec3 n{0.3f, 0.5f, 0.8f};
    const glm::vec4 c{0.9f, 0.4f, 0.2f, 0.7f};
    SceneSpec uniform = s;
    gz::Mesh& u = uniform.draws[0].mesh;
    std::fill(u.nx.begin(), u.nx.end(), n.x);
    std::fill(u.ny.begin(), u.ny.end(), n.y);
    std::fill(u.nz.begin(), u.nz.end(), n.z);
    std::fill(u.r.begin(), u.r.end(), c.r);
    std::fill(u.g.begin(), u.g.end(), c.g);
    std::fill(u.b.begin(), u.b.end(), c.b);
    std::fill(u.a.begin(), u.a.end(), c.a);
    const gz::Image expected = renderGz(uniform, {});
    // Before the vertices, in the middle, after them.
    for (size_t at : {size_t(0), m.vertexCount() / 2, m.vertexCount()}) {
        gz::Gz gz;
        prepare(gz, s);
        gz.begin(gz::GZ_TRIANGLES);
        for (size_t i = 0; i <= m.vertexCount(); ++i) {
            if (i == at) {
                gz.addColor(c);
                gz.addNormal(n);
            }
            if (i < m.vertexCount()) gz.addVertex(position(m, i));
        }
        gz.end();
        EXPECT_TRUE(sameBits(expected, gz.toImage())) << "one entry given at vertex " << at;
    }
    // One normal with a color per vertex (and the other way round).
    SceneSpec mixed = s;
    gz::Mesh& x = mixed.draws[0].mesh;
    std::fill(x.nx.begin(), x.nx.end(), n.x);
    std::fill(x.ny.begin(), x.ny.end(), n.y);
    std::fill(x.nz.begin(), x.nz.end(), n.z);
    gz::Gz gz;
    prepare(gz, s);
    gz.begin(gz::GZ_TRIANGLES);
    gz.addNormal(n);
    for (size_t i = 0; i < m.vertexCount(); ++i) {
        gz.addVertex(position(m, i));
        gz.addColor(color(m, i));
    }
    gz.end();
    EXPECT_TRUE(sameBits(renderGz(mixed, {}), gz.toImage()));
}

TEST(ImmediateQueues, EmptyQueuesGiveTheDefaultNormalAndColor) {
    const SceneSpec s = litScene(true);
    const gz::Mesh& m = s.draws[0].mesh;
    SceneSpec defaults = s;
    gz::Mesh& d = defaults.draws[0].mesh;
    std::fill(d.nx.begin(), d.nx.end(), 0.f);
    std::fill(d.ny.begin(), d.ny.end(), 0.f);
    std::fill(d.nz.begin(), d.nz.end(), 1.f);
    for (auto* plane : {&d.r, &d.g, &d.b, &d.a}) std::fill(plane->begin(), plane->end(), 1.f);
    gz::Gz gz;
    prepare(gz, s);
    gz.begin(gz::GZ_TRIANGLES);
    for (size_t i = 0; i < m.vertexCount(); ++i) gz.addVertex(position(m, i));
    gz.end();
    const gz::Image image = gz.toImage();
    EXPECT_TRUE(sameBits(renderGz(defaults, {}), image));
    // Not just any normal: (0,1,0) lights differently.
    std::fill(d.ny.begin(), d.ny.end(), 1.f);
    std::fill(d.nz.begin(), d.nz.end(), 0.f);
    EXPECT_FALSE(sameBits(renderGz(defaults, {}), image));
}

// What an error inside a batch must leave: an error message with both counts, an untouched
// frame, and a Gz that is out of begin/end and draws the next batch.
void expectBatchRejected(const std::function<void(gz::Gz&)>& batch, const std::string& message) {
    const SceneSpec s = litScene(false);
    gz::Gz gz;
    prepare(gz, s);
    const gz::Image before = gz.toImage();
    gz.begin(gz::GZ_TRIANGLES);
    batch(gz);
    try {
        gz.end();
        ADD_FAILURE() << "end() accepted a bad batch (" << message << ")";
    } catch (const gz::Error& e) {
        EXPECT_EQ(std::string(e.what()), message);
    }
    EXPECT_TRUE(sameBits(before, gz.toImage())) << "a rejected batch drew something";
    EXPECT_EQ(gz.stats().triangles, 0u);
    // Out of begin/end: a new batch draws.
    gz.begin(gz::GZ_TRIANGLES);
    gz.addVertex({-1, -1, 0});
    gz.addVertex({1, -1, 0});
    gz.addVertex({0, 1, 0});
    gz.end();
    EXPECT_FALSE(sameBits(before, gz.toImage()));
}

TEST(ImmediateQueues, CountMismatchesAreErrorsNamingBothCounts) {
    const auto vertices = [](gz::Gz& gz, int n) {
        for (int i = 0; i < n; ++i) gz.addVertex({float(i % 3) - 1, float(i % 2), 0});
    };
    expectBatchRejected(
        [&](gz::Gz& gz) {
            vertices(gz, 6);
            gz.addNormal({0, 0, 1});
            gz.addNormal({0, 1, 0});
        },
        "end: 6 vertices but 2 normals (expected 6, 1 or none)");
    expectBatchRejected(
        [&](gz::Gz& gz) {
            vertices(gz, 3);
            for (int i = 0; i < 4; ++i) gz.addColor({1, 0, 0, 1});
        },
        "end: 3 vertices but 4 colors (expected 3, 1 or none)");
    expectBatchRejected(
        [&](gz::Gz& gz) {
            gz.addNormal({0, 0, 1}), gz.addNormal({0, 0, 1});
        },
        "end: 0 vertices but 2 normals (expected 0, 1 or none)");
}

TEST(ImmediateQueues, AnIncompleteLastTriangleIsAnErrorAndDrawsNothing) {
    expectBatchRejected(
        [](gz::Gz& gz) {
            for (int i = 0; i < 7; ++i) gz.addVertex({float(i % 3) - 1, float(i % 2), 0});
        },
        "end: 7 vertices are not whole triangles (1 left over)");
    expectBatchRejected(
        [](gz::Gz& gz) {
            for (int i = 0; i < 5; ++i) gz.addVertex({float(i % 3) - 1, float(i % 2), 0});
        },
        "end: 5 vertices are not whole triangles (2 left over)");
    expectBatchRejected(
        [](gz::Gz& gz) {
            gz.addVertex({0, 0, 0});
        },
        "end: 1 vertex is not a whole triangle (1 left over)");
}

TEST(ImmediateMisuse, CallsOutsideBeginEndAndNestedBeginAreErrors) {
    gz::Gz gz;
    gz.initFrameSize(8, 8);
    const auto expectError = [](const std::function<void()>& f, const std::string& message) {
        try {
            f();
            ADD_FAILURE() << "no error: " << message;
        } catch (const gz::Error& e) {
            EXPECT_EQ(std::string(e.what()), message);
        }
    };
    expectError([&] { gz.addVertex({0, 0, 0}); }, "addVertex outside begin/end");
    expectError([&] { gz.addNormal({0, 0, 1}); }, "addNormal outside begin/end");
    expectError([&] { gz.addColor({1, 1, 1, 1}); }, "addColor outside begin/end");
    expectError([&] { gz.end(); }, "end without begin");
    expectError([&] { gz.begin(gz::GzPrimitive(7)); },
                "begin: expected GZ_TRIANGLES or GZ_POINTS, got 7");
    gz.begin(gz::GZ_TRIANGLES);
    expectError([&] { gz.begin(gz::GZ_POINTS); }, "begin inside begin/end");
    gz.end(); // the first begin is still open and ends cleanly
    expectError([&] { gz.end(); }, "end without begin");
}

TEST(ImmediateMisuse, ABatchBeforeInitFrameSizeIsAnError) {
    gz::Gz gz;
    gz.begin(gz::GZ_TRIANGLES);
    gz.addVertex({-1, -1, 0});
    gz.addVertex({1, -1, 0});
    gz.addVertex({0, 1, 0});
    EXPECT_THROW(gz.end(), gz::Error);
}

} // namespace
