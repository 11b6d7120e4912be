// Placeholder demo: replaced by the RL-core demo once the learner lands.
#include <embevo/embevo.hpp>

#include <cstdio>

int main() {
  embevo::Rng rng(1);
  std::printf("%f\n", embevo::uniform01(rng));
  return 0;
}
