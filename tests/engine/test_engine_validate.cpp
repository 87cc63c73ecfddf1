// Long physics validations (ctest -L validate).
#include <gtest/gtest.h>

#include "engine/simulation.h"
#include "engine/standard_scenes.h"

using namespace hopperflow;
using namespace hopperflow::engine;

TEST(Validate, Placeholder) { SUCCEED(); }
