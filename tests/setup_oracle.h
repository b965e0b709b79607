// setup_oracle.h — an independent setup for the tests to hold the kernels' records to.
#pragma once

#include "pipeline/setup.h"

namespace gz::oracle {

// The records gz::setupTriangles appends (setup.h), as the scalar int64 code that preceded the
// double lanes computed them: the same bits, the same order.
void setupTriangles(const float* const* vertexOut, const uint32_t* indices, size_t first,
                    size_t count, const SetupTarget& target, TriList& out);

} // namespace gz::oracle
