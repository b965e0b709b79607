#include <gz/image.h>

namespace gz {

std::vector<uint8_t> Image::toRgba8() const {
    std::vector<uint8_t> out(rgba_.size());
    for (size_t i = 0; i < rgba_.size(); ++i) out[i] = toUnorm8(rgba_[i]);
    return out;
}

} // namespace gz
