// Mesh import (assimp) and image files (OpenImageIO).
#include <gtest/gtest.h>
