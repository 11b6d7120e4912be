// The one Catch2 main shared by every test executable. Randomized tests use fixed, printed seeds of their own;
// Catch2's --rng-seed is available for its own generators.
#define CATCH_CONFIG_MAIN
#include <catch2/catch.hpp>
