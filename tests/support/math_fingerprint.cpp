// Prints a 64-bit fingerprint of embevo::math's results (exp, log, sincos, atan2 and the batch forms) over about a
// million fixed arguments, and the results' bits at a few of them. tests/CMakeLists.txt builds it twice, once for
// the baseline target and once with -march=haswell (FMA available, so GCC would contract a*b + c without the
// -ffp-contract=off of the embevo target), and checks that both print the same: the results do not depend on the
// instruction set.
#include <embevo/math/batch.hpp>
#include <embevo/math/elementary.hpp>
#include <embevo/random/distributions.hpp>
#include <embevo/random/xoshiro256.hpp>

#include <bit>
#include <cstdint>
#include <cstdio>
#include <vector>

namespace {

struct Fingerprint {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  void add(double v) {
    h ^= std::bit_cast<std::uint64_t>(v);
    h *= 0x100000001b3ULL;
    h ^= h >> 29;
  }
};

// A double with uniformly random sign, exponent in [emin, emax] and mantissa.
double random_double(embevo::Rng& rng, int emin, int emax) {
  const auto e = static_cast<std::uint64_t>(
      emin + 1023 + static_cast<int>(embevo::uniform_below(rng, static_cast<std::uint64_t>(emax - emin + 1))));
  return std::bit_cast<double>((rng() & 0x800FFFFFFFFFFFFFULL) | (e << 52));
}

// Uniform on (-half_width, half_width): (u - 1/2) is exact, then one rounded product, so no a*b + c that a compiler
// could contract in this program (the arguments must not depend on the flags either).
double symmetric(embevo::Rng& rng, double half_width) { return (embevo::uniform01(rng) - 0.5) * (2.0 * half_width); }

}  // namespace

int main() {
  embevo::Rng rng(20240601);
  Fingerprint exp_f, log_f, sin_f, cos_f, atan2_f, batch_f;
  std::vector<double> xs;
  std::vector<double> ys;
  for (int i = 0; i < 250000; ++i) {
    const double a = i % 2 == 0 ? symmetric(rng, 746.0) : symmetric(rng, 1.0);
    exp_f.add(embevo::math::exp(a));
    const double b = random_double(rng, -1022, 1023);
    log_f.add(embevo::math::log(b < 0 ? -b : b));
    const double c = i % 3 == 0 ? random_double(rng, -30, 1023) : symmetric(rng, 1e6);
    const auto sc = embevo::math::sincos(c);
    sin_f.add(sc.sin);
    cos_f.add(sc.cos);
    const double y = i % 2 == 0 ? random_double(rng, -1022, 1023) : symmetric(rng, 1.0);
    const double x = i % 2 == 0 ? random_double(rng, -1022, 1023) : symmetric(rng, 1.0);
    atan2_f.add(embevo::math::atan2(y, x));
    xs.push_back(a);
    ys.push_back(y);
  }
  std::vector<double> out(xs.size());
  embevo::math::exp(xs, out);
  for (const double v : out) batch_f.add(v);
  embevo::math::atan2(ys, xs, out);
  for (const double v : out) batch_f.add(v);
  std::printf("exp %016llx\nlog %016llx\nsin %016llx\ncos %016llx\natan2 %016llx\nbatch %016llx\n",
              static_cast<unsigned long long>(exp_f.h), static_cast<unsigned long long>(log_f.h),
              static_cast<unsigned long long>(sin_f.h), static_cast<unsigned long long>(cos_f.h),
              static_cast<unsigned long long>(atan2_f.h), static_cast<unsigned long long>(batch_f.h));
  std::printf("exp(1) %a  log(10) %a  sin(1e22) %a  atan2(1, -2) %a\n", embevo::math::exp(1.0),
              embevo::math::log(10.0), embevo::math::sin(1e22), embevo::math::atan2(1.0, -2.0));
  return 0;
}
