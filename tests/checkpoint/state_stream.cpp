// StateWriter / StateReader (include/embevo/checkpoint/state_stream.hpp): values come back in the order and with
// the bits they were written; every short, oversized or left-over state is refused with a StateError naming
// what was being read.
#include <embevo/checkpoint/state_stream.hpp>

#include <catch2/catch.hpp>

#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <vector>

using embevo::StateError;
using embevo::StateReader;
using embevo::StateWriter;

TEST_CASE("StateWriter: a value is its bytes, a span its count then its values") {
  StateWriter out;
  out.put<std::uint32_t>(0x01020304u);
  REQUIRE(out.bytes().size() == 4);
  // The host's byte order (x86-64 and AArch64 are little-endian): the lowest byte first.
  if constexpr (std::endian::native == std::endian::little) {
    CHECK(out.bytes() == std::string("\x04\x03\x02\x01", 4));
  }
  const std::array<std::int16_t, 2> values{7, -1};
  out.put_span(std::span<const std::int16_t>(values));
  CHECK(out.bytes().size() == 4 + 8 + 2 * 2);  // the count is 8 bytes
  out.put_string("ab");
  CHECK(out.bytes().size() == 16 + 8 + 2);
  CHECK(out.bytes().substr(out.bytes().size() - 2) == "ab");
}

TEST_CASE("StateReader: round trip of every kind, bit for bit (NaN, -0.0, the extremes)") {
  StateWriter out;
  out.put(-0.0);
  out.put(std::numeric_limits<double>::quiet_NaN());
  out.put(std::numeric_limits<std::int64_t>::min());
  out.put(true);
  const std::vector<double> v{1.5, -2.25, 1e-300};
  out.put_span(std::span<const double>(v));
  out.put_raw(std::span<const double>(v));
  out.put_string("state");
  StateReader in(out.bytes());
  const double zero = in.get<double>("zero");
  CHECK(std::bit_cast<std::uint64_t>(zero) == std::bit_cast<std::uint64_t>(-0.0));
  CHECK(std::isnan(in.get<double>("nan")));
  CHECK(in.get<std::int64_t>("min") == std::numeric_limits<std::int64_t>::min());
  CHECK(in.get<bool>("flag"));
  std::vector<double> back;
  in.get_vector(back, 3, "vector");
  CHECK(back == v);
  std::array<double, 3> raw{};
  in.get_raw(std::span<double>(raw), "raw");
  CHECK(std::vector<double>(raw.begin(), raw.end()) == v);
  CHECK(in.get_string(10, "text") == "state");
  CHECK(in.remaining() == 0);
  CHECK_NOTHROW(in.expect_end("all"));
}

TEST_CASE("StateReader: a short state, a count over the limit, a size other than expected, bytes left over") {
  StateWriter out;
  out.put<std::uint32_t>(5);
  {
    StateReader in(out.bytes());
    CHECK_THROWS_WITH(in.get<std::uint64_t>("the clock"),
                      "the clock: the saved state ends early (4 byte(s) left, 8 needed)");
  }
  StateWriter counted;
  const std::vector<int> four{1, 2, 3, 4};
  counted.put_span(std::span<const int>(four));
  {
    StateReader in(counted.bytes());
    std::vector<int> back;
    CHECK_THROWS_WITH(in.get_vector(back, 3, "list"), "list: the saved state holds 4 entries, at most 3 fit");
  }
  {
    StateReader in(counted.bytes());
    std::array<int, 5> five{};
    CHECK_THROWS_WITH(in.get_exact(std::span<int>(five), "row"),
                      "row: expected 5 entries (the configuration's), the saved state holds 4");
  }
  {
    StateReader in(counted.bytes());
    (void)in.get<std::uint64_t>("count");
    CHECK_THROWS_WITH(in.expect_end("list"),
                      "list: 16 byte(s) left over after the state was restored (a state of another configuration)");
  }
  CHECK_THROWS_AS(embevo::expect_saved(3, 4, "robots"), StateError);
  CHECK_NOTHROW(embevo::expect_saved(4, 4, "robots"));
}
