// Animation stages: timeline files, curves, baking, and the glTF spec evaluator behind `sample`.
// (Owned by the animation work; see docs/timeline.md.)
#pragma once

#include "morphkit/types.hpp"
