// Named random streams: a component that derives engines from a seed can do it within a stream domain of its own,
// so that two components given the same seed (a world and the scheduler, say) never derive the same engine seed.
//
// A domain is a 64-bit tag, the FNV-1a hash of a name ("my_world.robot"); the seed of stream `index` of a domain
// is derive_seed(derive_seed(seed, tag), index). derive_seed is one-to-one in each argument (an odd multiplier, a
// xor, an addition and SplitMix64's bijective finalizer), so for one seed and one index two domains with different
// tags always give different seeds; across different indices a coincidence is a 64-bit hash collision, as between
// any two seeds.
//
// KNOWN COLLISION (docs/random.md#known-collision): the library's scheduler does not use a domain yet. Its streams
// are named in evolution/streams.hpp but keep their first derivation, robot r's engine derive_seed(seed, r), which
// is also what the survival arena gives its robots (examples/survival/arena/random_streams.hpp); a world that
// derives its robots' engines as derive_seed(seed, r) from the scheduler's own seed draws the scheduler's numbers.
// A world of your own avoids it with stream_seed and a domain of its own (never derive_seed(seed, r)). The
// scheduler and the survival example move to domains in the next change that regenerates the outputs (issue 14).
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
