// The test binary links against the engine library; real tests live beside this file.
#include <gtest/gtest.h>

#include "guideway/version.h"

TEST(Version, IsStamped) { EXPECT_STRNE(guideway::engine_version(), ""); }
