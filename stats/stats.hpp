#pragma once
// preylab::stats: everything the study's conclusions rest on (docs/method.md §7), on plain
// Eigen matrices of n blocks x k treatments. Methods, tolerances and JSON fields are described
// in docs/statistics.md.
#include "stats/adjust.hpp"
#include "stats/agreement.hpp"
#include "stats/common.hpp"
#include "stats/effect_size.hpp"
#include "stats/floors.hpp"
#include "stats/friedman.hpp"
#include "stats/permutation.hpp"
#include "stats/posthoc.hpp"
#include "stats/rng.hpp"
