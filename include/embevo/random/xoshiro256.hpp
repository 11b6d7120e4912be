// xoshiro256** 1.0 (Blackman & Vigna, "Scrambled linear pseudorandom number generators", 2021), seeded by
// SplitMix64. The library's one engine: every component that draws takes it by reference, so a seed gives the
// same stream with any standard library, and no component hides a global or static generator.
#pragma once

#include <array>
#include <cstdint>
#include <limits>

namespace embevo {

// SplitMix64 (Steele, Lea & Flood 2014): advances `state` and returns the next output. Used to expand a
// 64-bit seed into an engine state and to derive independent seeds for streams.
constexpr std::uint64_t splitmix64(std::uint64_t& state) noexcept {
  state += 0x9E3779B97F4A7C15ULL;
  std::uint64_t z = state;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

// A seed for stream `index` of a master seed (one per run, per robot, ...). Chained calls build hierarchies:
// derive_seed(derive_seed(master, run), robot).
constexpr std::uint64_t derive_seed(std::uint64_t master, std::uint64_t index) noexcept {
  std::uint64_t s = master ^ (0xD1B54A32D192ED03ULL * (index + 1));
  splitmix64(s);
  return splitmix64(s);
}

class Xoshiro256StarStar {
 public:
  using result_type = std::uint64_t;
  using State = std::array<std::uint64_t, 4>;

  // The stream of `seed` (reseed()).
  explicit constexpr Xoshiro256StarStar(std::uint64_t seed = 0) noexcept { reseed(seed); }

  // The engine with the given state (a checkpoint from state()). The all-zero state is a fixed point: never pass it.
  static constexpr Xoshiro256StarStar from_state(const State& state) noexcept {
    Xoshiro256StarStar engine;
    engine.s_ = state;
    return engine;
  }

  // Restarts at the stream of `seed`: the state is the next four SplitMix64 outputs from `seed` (as the authors
  // recommend), never all zero.
  constexpr void reseed(std::uint64_t seed) noexcept {
    std::uint64_t sm = seed;
    for (auto& word : s_) word = splitmix64(sm);
  }

  // The UniformRandomBitGenerator range: every 64-bit value.
  static constexpr result_type min() noexcept { return 0; }
  static constexpr result_type max() noexcept { return std::numeric_limits<result_type>::max(); }

  // The next output, rotl(s1 * 5, 7) * 9, then the state's linear step.
  constexpr result_type operator()() noexcept {
    const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }

  // Advances the engine by 2^128 draws: 2^128 non-overlapping sub-streams of one seed.
  constexpr void jump() noexcept { apply_jump({0x180EC6D33CFD0ABAULL, 0xD5A61266F0C9392CULL,
                                               0xA9582618E03FC9AAULL, 0x39ABDC4529B1661CULL}); }

  // A new engine for an independent stream: a copy of this one, after which this one jumps 2^128 ahead.
  constexpr Xoshiro256StarStar split() noexcept {
    Xoshiro256StarStar child = *this;
    jump();
    return child;
  }

  // The full state, for checkpoints; from_state() restores it.
  [[nodiscard]] constexpr const State& state() const noexcept { return s_; }

  friend constexpr bool operator==(const Xoshiro256StarStar&, const Xoshiro256StarStar&) = default;

 private:
  static constexpr std::uint64_t rotl(std::uint64_t x, int k) noexcept { return (x << k) | (x >> (64 - k)); }

  constexpr void apply_jump(const State& polynomial) noexcept {
    State acc{};
    for (const std::uint64_t word : polynomial) {
      for (int bit = 0; bit < 64; ++bit) {
        if (word & (std::uint64_t{1} << bit)) {
          for (int i = 0; i < 4; ++i) acc[static_cast<std::size_t>(i)] ^= s_[static_cast<std::size_t>(i)];
        }
        (*this)();
      }
    }
    s_ = acc;
  }

  State s_{};
};

// The engine the library's own components use.
using Rng = Xoshiro256StarStar;

}  // namespace embevo
