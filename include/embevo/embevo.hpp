// Umbrella header: every public component of embevo.
#pragma once

#include <embevo/random/distributions.hpp>
#include <embevo/random/xoshiro256.hpp>
#include <embevo/features/feature_state.hpp>
