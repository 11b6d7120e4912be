// The state a learning module sees (include/embevo/features/feature_state.hpp): continuous and special states,
// the active-feature list I_s and the shared checks of the coders' configs.
#include <embevo/features/feature_state.hpp>

#include <catch2/catch.hpp>

#include <vector>

using embevo::ActiveFeatures;
using embevo::FeatureState;

TEST_CASE("FeatureState: continuous states carry x and a selector, special states only their index") {
  constexpr auto s = FeatureState<2>::continuous({0.25, 0.75}, 1);
  STATIC_REQUIRE_FALSE(s.is_special());
  CHECK(s.x[0] == 0.25);
  CHECK(s.x[1] == 0.75);
  CHECK(s.selector == 1);
  CHECK(s.special == -1);
  CHECK(FeatureState<2>::continuous({0.1, 0.2}).selector == 0);  // selector 0 by default
  constexpr auto lost = FeatureState<3>::special_state(2);        // e.g. the third not-visible state
  STATIC_REQUIRE(lost.is_special());
  CHECK(lost.special == 2);
  CHECK(lost.selector == 0);
  CHECK(FeatureState<3>::dimensions == 3);
  CHECK(FeatureState<2>{}.is_special() == false);  // a default state is the continuous origin
}

TEST_CASE("ActiveFeatures: the first count indices, iterable, indexable") {
  ActiveFeatures<4> f;
  CHECK(f.size() == 0);
  CHECK(f.begin() == f.end());
  f.index = {7, 3, 9, 1};
  f.count = 3;
  CHECK(f.size() == 3);
  CHECK(f[1] == 3);
  CHECK(std::vector<int>(f.begin(), f.end()) == std::vector<int>{7, 3, 9});  // index[3] is not active
}

TEST_CASE("the coders' shared checks name the component and the field") {
  CHECK_NOTHROW(embevo::detail::check_selectors_and_specials("X: ", 1, 0));
  CHECK_THROWS_WITH(embevo::detail::check_selectors_and_specials("X: ", 0, 0),
                    Catch::Contains("X: Config::selectors must be >= 1 (got 0)"));
  CHECK_THROWS_WITH(embevo::detail::check_selectors_and_specials("X: ", 2, -1),
                    Catch::Contains("X: Config::specials must be >= 0 (got -1)"));
}
