// Uses a few components through the umbrella header; exits non-zero if anything is off.
#include <embevo/embevo.hpp>

int main() {
  embevo::Rng rng(42);
  const double u = embevo::uniform01(rng);
  return (u >= 0.0 && u < 1.0) ? 0 : 1;
}
