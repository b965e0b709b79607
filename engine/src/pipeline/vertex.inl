// vertex.inl — the vertex stage (included by kernels_<isa>.cpp, inside gz::GZ_ISA).
//
// Consumes: object-space positions, normals and colors (SoA, padded to a multiple of 8).
// Produces: clip-space positions, and the varyings: colors (Gouraud-lit when asked), unit
// eye-space normals, eye-space positions. L::size vertices per step, no tail. Inputs may be
// unaligned (they are the caller's arrays); outputs are aligned.

// m * (x, y, z, 1) for a column-major 4x4 m: row `row` of the product.
template <class L>
inline typename L::F transformRow(const float* m, int row, typename L::F x, typename L::F y,
                                  typename L::F z) {
    using F = typename L::F;
    return L::madd(F(m[8 + row]), z,
                   L::madd(F(m[4 + row]), y, L::madd(F(m[row]), x, F(m[12 + row]))));
}

// m * (x, y, z) for a column-major 3x3 m: row `row` of the product.
template <class L>
inline typename L::F transformRow3(const float* m, int row, typename L::F x, typename L::F y,
                                   typename L::F z) {
    using F = typename L::F;
    return L::madd(F(m[6 + row]), z, L::madd(F(m[3 + row]), y, F(m[row]) * x));
}

template <class L, bool Light, bool Perspective> void vertexLoop(const VertexJob& j) {
    using F = typename L::F;
    for (size_t i = 0; i < j.count; i += L::size) {
        F x = L::loadu(j.in[kInX] + i), y = L::loadu(j.in[kInY] + i), z = L::loadu(j.in[kInZ] + i);
        for (int row = 0; row < 4; ++row)
            L::store(j.out[kOutCx + row] + i, transformRow<L>(j.mvp, row, x, y, z));
        F ex = transformRow<L>(j.mv, 0, x, y, z);
        F ey = transformRow<L>(j.mv, 1, x, y, z);
        F ez = transformRow<L>(j.mv, 2, x, y, z);

        F inX = L::loadu(j.in[kInNx] + i), inY = L::loadu(j.in[kInNy] + i),
          inZ = L::loadu(j.in[kInNz] + i);
        F nx = transformRow3<L>(j.nrm, 0, inX, inY, inZ);
        F ny = transformRow3<L>(j.nrm, 1, inX, inY, inZ);
        F nz = transformRow3<L>(j.nrm, 2, inX, inY, inZ);
        normalize3<L>(nx, ny, nz);

        F r = L::loadu(j.in[kInR] + i), g = L::loadu(j.in[kInG] + i), b = L::loadu(j.in[kInB] + i);
        if constexpr (Light) {
            F vx, vy, vz;
            viewDirection<L, Perspective>(ex, ey, ez, vx, vy, vz);
            lightPhong<L, Perspective>(*j.gouraud, nx, ny, nz, vx, vy, vz, r, g, b);
        }
        float* const* out = j.out + kOutVaryings;
        L::store(out[kR] + i, r);
        L::store(out[kG] + i, g);
        L::store(out[kB] + i, b);
        L::store(out[kA] + i, L::loadu(j.in[kInA] + i));
        L::store(out[kNx] + i, nx);
        L::store(out[kNy] + i, ny);
        L::store(out[kNz] + i, nz);
        L::store(out[kEx] + i, ex);
        L::store(out[kEy] + i, ey);
        L::store(out[kEz] + i, ez);
    }
}

template <class L> void vertexKernel(const VertexJob& j) {
    if (!j.gouraud)
        vertexLoop<L, false, false>(j);
    else if (j.perspective)
        vertexLoop<L, true, true>(j);
    else
        vertexLoop<L, true, false>(j);
}
