// The configuration enums of the features module, apart from the coders: what a program's configuration reads and
// writes without including the tile coder (tile_coder.hpp has the formulas and docs/tile_coder.md the layout).
#pragma once

namespace embevo {

// How the tilings are displaced relative to one another (tile_coder.hpp): uniform, o_{k,d} = k / N_t (the paper's
// Section 3.3, "offset by a constant amount in each state dimension"), or asymmetric, o_{k,d} = ((k (2d + 1)) mod
// N_t) / N_t (Sutton's displacement vector 1, 3, 5, ...).
enum class TilingOffsets { uniform, asymmetric };

// How many features a special (discrete) state activates: one (the paper's Section 3.3, "three tiles
// representing the three states"), or one in each tiling (every state then activates N_t features).
enum class SpecialTiles { single, per_tiling };

}  // namespace embevo
