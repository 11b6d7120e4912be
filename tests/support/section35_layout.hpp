// Section 3.5's 51-gene layout written out with the generic GenotypeLayout, for the library's tests: G1:5 w,
// G6:20 v^1, G21:47 v^2 from N(0, 0.1^2), unbounded; G48 alpha from U[0, 1/3], G49-G51 gamma, lambda, tau from
// U[0, 1]; "limited to their initial ranges, except for tau, for which only the lower initial limit, 0, was
// enforced". The survival example builds the same layout from its config (examples/survival/task/genotype_layout.hpp);
// tests/survival/task/genotype_layout.cpp checks that the two agree.
#pragma once

#include <embevo/evolution/genotype.hpp>

namespace support {

inline embevo::GenotypeLayout section35_layout() {
  using embevo::Bounds;
  using embevo::GaussianInit;
  using embevo::UniformInit;
  embevo::GenotypeLayout layout;
  layout.add("w", 5, GaussianInit{0.0, 0.1})
      .add("v_foraging", 15, GaussianInit{0.0, 0.1})
      .add("v_mating", 27, GaussianInit{0.0, 0.1})
      .add("alpha", 1, UniformInit{0.0, 1.0 / 3.0}, Bounds::both(0.0, 1.0 / 3.0))
      .add("gamma", 1, UniformInit{0.0, 1.0}, Bounds::both(0.0, 1.0))
      .add("lambda", 1, UniformInit{0.0, 1.0}, Bounds::both(0.0, 1.0))
      .add("tau", 1, UniformInit{0.0, 1.0}, Bounds::lower_only(0.0));
  return layout;
}

}  // namespace support
