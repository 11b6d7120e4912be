// Named random streams: every component that derives engines from a seed does it within its own stream domain, so
// that two components given the same seed (a world and the scheduler, say) never derive the same engine seed.
//
// A domain is a 64-bit tag, the FNV-1a hash of a name ("embevo.evolution.robot"); the seed of stream `index` of a
// domain is derive_seed(derive_seed(seed, tag), index). derive_seed is one-to-one in each argument (an odd
// multiplier, a xor, an addition and SplitMix64's bijective finalizer), so for one seed and one index two domains
// with different tags always give different seeds; across different indices a coincidence is a 64-bit hash
// collision, as between any two seeds. The library's own domains are in the headers of the components that draw
// (evolution/streams.hpp for the scheduler); a program names its own (the survival example:
// examples/survival/arena/random_streams.hpp).
#pragma once

#include <embevo/random/xoshiro256.hpp>

#include <cstdint>
#include <string_view>

namespace embevo {

// A family of random streams, named by a 64-bit tag.
struct StreamDomain {
  std::uint64_t tag = 0;

  friend constexpr bool operator==(const StreamDomain&, const StreamDomain&) = default;
};

// The domain named `name`: its tag is the 64-bit FNV-1a hash of the name's bytes (offset basis
// 0xCBF29CE484222325, prime 0x100000001B3).
[[nodiscard]] constexpr StreamDomain stream_domain(std::string_view name) noexcept {
  std::uint64_t h = 0xCBF29CE484222325ULL;
  for (const char c : name) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001B3ULL;
  }
  return StreamDomain{h};
}

// The seed of stream `index` of `domain` under `seed`: derive_seed(derive_seed(seed, domain.tag), index).
[[nodiscard]] constexpr std::uint64_t stream_seed(std::uint64_t seed, StreamDomain domain,
                                                  std::uint64_t index = 0) noexcept {
  return derive_seed(derive_seed(seed, domain.tag), index);
}

}  // namespace embevo
