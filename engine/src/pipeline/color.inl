// color.inl — the frame's color formats as the kernels store them (included by
// kernels_<isa>.cpp, inside gz::GZ_ISA, before raster.inl).

// The 8-bit value of each lane as gz/image.h toUnorm8 gives it: clamp to [0, 1] (NaN to 0:
// max keeps its second operand when unordered), then v * 255 + 1/2 truncated, multiply and add
// rounded apart as toUnorm8 rounds them.
template <class L> inline typename L::I unorm8(typename L::F v) {
    using F = typename L::F;
    return L::truncToInt(clamp01<L>(v) * F(255.f) + F(0.5f));
}

// An RGBA8 pixel's word in each lane: R in the low byte, A in the high one (the bytes' order in
// memory on x86, as 8-bit RGBA files hold them).
template <class L>
inline typename L::I rgba8Word(typename L::F r, typename L::F g, typename L::F b, typename L::F a) {
    return unorm8<L>(r) | L::shiftLeft(unorm8<L>(g), 8) | L::shiftLeft(unorm8<L>(b), 16) |
           L::shiftLeft(unorm8<L>(a), 24);
}

// Stores RGBA8 words (rgba8Word) in lanes `mask` of an RGBA8 pair's step at `lane`.
template <class L>
inline void storeRgba8(float* pairColor, int lane, typename L::M mask, typename L::I word) {
    float* p = pairColor + lane;
    L::store(p, L::select(mask, L::asFloat(word), L::load(p)));
}

// Stores the colors of lanes `mask` of a pair's step at `lane` in the frame's format (raster.h).
template <class L, ColorFormat Format>
inline void storeColor(float* pairColor, int lane, typename L::M mask, typename L::F r,
                       typename L::F g, typename L::F b, typename L::F a) {
    if constexpr (Format == ColorFormat::Rgba32F) {
        float* p = pairColor + lane;
        constexpr int n = limits::kPairSize;
        L::store(p, L::select(mask, r, L::load(p)));
        L::store(p + n, L::select(mask, g, L::load(p + n)));
        L::store(p + 2 * n, L::select(mask, b, L::load(p + 2 * n)));
        L::store(p + 3 * n, L::select(mask, a, L::load(p + 3 * n)));
    } else {
        storeRgba8<L>(pairColor, lane, mask, rgba8Word<L>(r, g, b, a));
    }
}
