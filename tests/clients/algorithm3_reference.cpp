// A downstream client: an independent, deliberately naive Algorithm 3 (Elfwing, Uchibe, Doya & Christensen 2011,
// Appendix C: Sarsa(lambda) with tile coding, replacing traces with the optional clearing, and potential-based
// shaping rewards; Eqs. 3-10) on plain std::vector<double> tables, run beside embevo's SarsaLambda through the
// same random episodes. Written from the paper and docs/sarsa_lambda.md, docs/tile_coder.md,
// docs/rbf_potential.md and docs/action_selection.md.
//
// Both learners see the same active features I_s (embevo's tile coder with the paper's foraging configuration:
// 3 tilings of 11 x 4 tiles and 3 not-visible states, Section 3.3), the same potentials Phi(s) (Eqs. 9-10,
// written out literally below from the 15 shaping parameters v^1) and the same actions: a scripted policy (any
// type with select(q, rng) is a policy, docs/action_selection.md) replays a fixed random action sequence in
// embevo's learner, and the reference takes the same sequence.
//
// Checks (exit code 1 with one line if any fails), after every call (restart, continue_step, end_step,
// end_episode), for both trace kinds that Algorithm 3 allows (with the optional clearing of lines 11-13, Eq. 5,
// and without) and four settings of the rates:
//  - every Theta(i, a) of embevo's weights() equals the reference's to 1e-12 relative (|x - y| <= 1e-12 max(|x|,
//    |y|, max |Theta|): see close() for why the table's scale);
//  - every trace e(i, a) too, as docs/sarsa_lambda.md says trace() shows it at each point;
//  - the action values Q_s handed to the policy on lines 7 and 19 equal the reference's Q_s (pre-update Theta);
//  - embevo's RbfPotential gives the literal Eq. 9-10 potential to 1e-12 relative.
#include <embevo/embevo.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <span>
#include <string>
#include <vector>

namespace {

constexpr int kActions = 5;  // the foraging module's five actions (Section 3.3)
constexpr int kTilings = 3;  // N_t
constexpr int kSpecials = 3;
constexpr int kStepsPerSetting = 4000;
constexpr double kTolerance = 1e-12;

// The largest relative differences seen, for the report line: Theta, e, Q_s, Phi.
enum Quantity { kTheta, kTrace, kQ, kPhi };
double worst_relative[4] = {0.0, 0.0, 0.0, 0.0};

[[noreturn]] void fail(const std::string& what) {
  std::printf("algorithm3_reference: FAIL: %s\n", what.c_str());
  std::exit(1);
}

std::string number(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", x);
  return buffer;
}

// Whether x and y agree to kTolerance relative to the larger of |x|, |y| and `floor`, the scale of the quantity
// they are entries of (the largest |Theta| of the table for Theta and Q_s, 1 for traces, the largest |v| for Phi).
// The floor is needed for a value near 0: a Theta near 0 is a sum of increments of the table's size that cancel
// (a Phi near 0, a weighted mean of v of both signs), and its rounding error is relative to them, not to itself
// (embevo evaluates line 23 as Theta += (alpha delta / N_t) e, the reference as printed, alpha delta e / N_t: the
// two round differently in the last bit; without the floor a Theta of 8e-7 differed by 1.1e-12 of itself). The
// largest relative difference is kept for the report line.
bool close(Quantity what, double x, double y, double floor) {
  const double scale = std::max({std::fabs(x), std::fabs(y), floor});
  const double diff = std::fabs(x - y);
  if (scale > 0.0) worst_relative[what] = std::max(worst_relative[what], diff / scale);
  return diff <= kTolerance * scale;
}

void expect_close(Quantity quantity, double embevo_value, double reference_value, double floor,
                  const std::string& what) {
  if (!close(quantity, embevo_value, reference_value, floor)) {
    fail(what + ": embevo " + number(embevo_value) + ", reference " + number(reference_value));
  }
}

// The state the driver observes: a point of the normalized (angle, distance) box, or not-visible state k.
struct Observation {
  bool visible = true;
  double angle = 0.5;
  double distance = 0.5;
  int special = 0;
};

// Eq. 9-10 literally: Phi(s) = sum_i v_i phi_i(s), phi_i the normalized Gaussian of centre c_i and width
// sigma = sqrt(2)/4 (Section 3.3), 4 x 3 centres at j / (n - 1) of each normalized dimension (docs/rbf_potential.md,
// v[4 * j_distance + j_angle]); a not-visible state k has the potential v[12 + k].
double literal_potential(const Observation& s, const std::vector<double>& v) {
  if (!s.visible) return v[12 + s.special];
  const double sigma = std::numbers::sqrt2 / 4.0;
  double numerator = 0.0;
  double denominator = 0.0;
  for (int jd = 0; jd < 3; ++jd) {
    for (int ja = 0; ja < 4; ++ja) {
      const double ca = ja / 3.0;
      const double cd = jd / 2.0;
      const double squared = (s.angle - ca) * (s.angle - ca) + (s.distance - cd) * (s.distance - cd);
      const double g = std::exp(-squared / (2.0 * sigma * sigma));
      numerator += v[4 * jd + ja] * g;
      denominator += g;
    }
  }
  return numerator / denominator;
}

// A policy that replays a fixed action sequence and logs the Q_s it is shown.
struct ScriptedPolicy {
  const std::vector<int>* actions = nullptr;
  std::size_t next = 0;
  std::vector<double>* shown_q = nullptr;  // the last Q_s it was shown

  template <int N, class G>
  int select(const embevo::ActionValues<N>& q, G& /*rng*/) {
    shown_q->assign(q.data(), q.data() + N);
    return (*actions)[next++];
  }
};

// Algorithm 3, naively: dense Theta and e (n_t x |A|, row-major in std::vector), every line as printed.
class ReferenceSarsa {
 public:
  ReferenceSarsa(int num_features, double alpha, double gamma, double lambda, bool clearing,
                 const std::vector<int>& actions)
      : n_(num_features),
        alpha_(alpha),
        gamma_(gamma),
        lambda_(lambda),
        clearing_(clearing),
        actions_(actions),
        theta_(static_cast<std::size_t>(n_ * kActions), 0.0),
        e_(theta_.size(), 0.0) {}

  // Lines 2-7 (the module was not running) and then lines 8-13.
  int restart(const std::vector<int>& features, double phi) {
    std::fill(e_.begin(), e_.end(), 0.0);  // line 3
    s_ = features;                         // lines 4-5
    phi_s_ = phi;
    q_s_ = q_values(s_);  // line 6
    a_ = select();        // line 7
    update_traces();      // lines 8-13
    return a_;
  }

  // Lines 8-13 alone (the module ran in the previous step: s, I_s and a are those of its lines 16-19).
  int continue_step() {
    update_traces();
    return a_;
  }

  // Lines 15-23, after the caller executed a (line 14) and observed r and s'.
  void end_step(double r, const std::vector<int>& next_features, double phi_next) {
    double delta = r - sum_theta(s_, a_) - phi_s_;  // line 15
    s_ = next_features;                             // lines 16-17
    phi_s_ = phi_next;
    q_s_ = q_values(s_);                                    // line 18
    a_ = select();                                          // line 19
    delta = delta + gamma_ * (sum_theta(s_, a_) + phi_s_);  // line 20
    for (int i = 0; i < n_; ++i) {                          // lines 21-23
      for (int b = 0; b < kActions; ++b) theta_at(i, b) = theta(i, b) + alpha_ * delta * trace(i, b) / kTilings;
    }
  }

  // A terminal transition: Q(terminal, .) = 0 and Phi(terminal) = 0 on line 20.
  void end_episode(double r) {
    const double delta = r - sum_theta(s_, a_) - phi_s_;
    for (int i = 0; i < n_; ++i) {
      for (int b = 0; b < kActions; ++b) theta_at(i, b) = theta(i, b) + alpha_ * delta * trace(i, b) / kTilings;
    }
  }

  double theta(int i, int b) const { return theta_[static_cast<std::size_t>(i * kActions + b)]; }
  double trace(int i, int b) const { return e_[static_cast<std::size_t>(i * kActions + b)]; }
  const std::vector<double>& q_s() const { return q_s_; }
  double max_abs_theta() const {
    double m = 0.0;
    for (double x : theta_) m = std::max(m, std::fabs(x));
    return m;
  }

 private:
  double& theta_at(int i, int b) { return theta_[static_cast<std::size_t>(i * kActions + b)]; }
  double& trace_at(int i, int b) { return e_[static_cast<std::size_t>(i * kActions + b)]; }

  double sum_theta(const std::vector<int>& features, int b) const {
    double sum = 0.0;
    for (int i : features) sum += theta(i, b);
    return sum;
  }
  std::vector<double> q_values(const std::vector<int>& features) const {
    std::vector<double> q(kActions);
    for (int b = 0; b < kActions; ++b) q[static_cast<std::size_t>(b)] = sum_theta(features, b);
    return q;
  }
  int select() { return actions_[next_action_++]; }

  void update_traces() {
    for (double& x : e_) x = gamma_ * lambda_ * x;  // line 8
    for (int i : s_) {                              // lines 9-13
      trace_at(i, a_) = 1.0;
      if (clearing_) {
        for (int b = 0; b < kActions; ++b) {
          if (b != a_) trace_at(i, b) = 0.0;
        }
      }
    }
  }

  int n_;
  double alpha_, gamma_, lambda_;
  bool clearing_;
  const std::vector<int>& actions_;
  std::size_t next_action_ = 0;
  std::vector<double> theta_, e_;
  std::vector<int> s_;
  double phi_s_ = 0.0;
  std::vector<double> q_s_;
  int a_ = 0;
};

using Coder = embevo::TileCoder<2, kTilings>;
using Learner = embevo::SarsaLambda<kActions, kTilings, ScriptedPolicy>;

embevo::ActiveFeatures<kTilings> active(const Coder& coder, const Observation& s) {
  return coder.active(s.visible ? embevo::FeatureState<2>::continuous({s.angle, s.distance})
                                : embevo::FeatureState<2>::special_state(s.special));
}

std::vector<int> as_vector(const embevo::ActiveFeatures<kTilings>& f) { return std::vector<int>(f.begin(), f.end()); }

struct Setting {
  embevo::LearningRates rates;
  embevo::TraceKind kind;
};

void run_setting(const Coder& coder, const embevo::RbfPotential<2>& potential, const Setting& setting,
                 std::uint64_t seed) {
  embevo::Rng rng(seed);
  const bool clearing = setting.kind == embevo::TraceKind::replacing_with_clearing;
  const std::string name = std::string(clearing ? "with clearing" : "without clearing") + ", alpha " +
                           std::to_string(setting.rates.alpha) + ", gamma " + std::to_string(setting.rates.gamma) +
                           ", lambda " + std::to_string(setting.rates.lambda);

  // The shaping parameters v^1 (the genotype's 15 genes of Section 3.5) and the fixed action sequence.
  std::vector<double> v(15);
  for (double& x : v) x = embevo::uniform_real(rng, -1.0, 1.0);
  double v_scale = 0.0;  // Phi is a weighted mean of the v (Eq. 10's weights sum to 1)
  for (double x : v) v_scale = std::max(v_scale, std::fabs(x));
  std::vector<int> actions(2 * kStepsPerSetting + 10);
  for (int& a : actions) a = static_cast<int>(embevo::uniform_below(rng, kActions));

  std::vector<double> shown_q;
  Learner learner(coder.num_features(), setting.kind, ScriptedPolicy{&actions, 0, &shown_q});
  learner.set_rates(setting.rates);
  ReferenceSarsa reference(coder.num_features(), setting.rates.alpha, setting.rates.gamma, setting.rates.lambda,
                           clearing, actions);

  const auto compare = [&](int step, const char* call) {
    const auto where = [&] { return name + ", step " + std::to_string(step) + " after " + call; };
    if (learner.action() != actions[learner.policy().next - 1]) fail(where() + ": embevo's action is not the script's");
    const auto& theta = learner.weights();
    const double theta_scale = reference.max_abs_theta();
    for (int i = 0; i < coder.num_features(); ++i) {
      for (int b = 0; b < kActions; ++b) {
        const auto entry = [&] {
          char buffer[32];
          std::snprintf(buffer, sizeof buffer, "(%d, %d)", i, b);
          return std::string(buffer);
        };
        if (!close(kTheta, theta(i, b), reference.theta(i, b), theta_scale)) {
          expect_close(kTheta, theta(i, b), reference.theta(i, b), theta_scale, where() + ": Theta" + entry());
        }
        if (!close(kTrace, learner.trace(i, b), reference.trace(i, b), 1.0)) {
          expect_close(kTrace, learner.trace(i, b), reference.trace(i, b), 1.0, where() + ": e" + entry());
        }
      }
    }
    for (int b = 0; b < kActions; ++b) {
      const double x = shown_q[static_cast<std::size_t>(b)];
      const double y = reference.q_s()[static_cast<std::size_t>(b)];
      if (!close(kQ, x, y, theta_scale)) {
        expect_close(kQ, x, y, theta_scale, where() + ": Q_s(" + std::to_string(b) + ")");
      }
    }
  };
  const auto phi = [&](const Observation& s) {
    const double literal = literal_potential(s, v);
    const embevo::FeatureState<2> state = s.visible ? embevo::FeatureState<2>::continuous({s.angle, s.distance})
                                                    : embevo::FeatureState<2>::special_state(s.special);
    if (!close(kPhi, potential.value(state, v), literal, v_scale)) {
      expect_close(kPhi, potential.value(state, v), literal, v_scale, name + ": Phi (Eq. 9-10)");
    }
    return literal;
  };
  const auto random_state = [&](const Observation& from) {
    Observation s = from;
    if (s.visible && embevo::bernoulli(rng, 0.1)) {
      s.visible = false;
      s.special = static_cast<int>(embevo::uniform_below(rng, kSpecials));
    } else if (!s.visible && embevo::bernoulli(rng, 0.5)) {
      s.visible = true;
    } else if (s.visible) {
      s.angle = std::clamp(s.angle + embevo::normal(rng, 0.0, 0.1), 0.0, 1.0);
      s.distance = std::clamp(s.distance + embevo::normal(rng, 0.0, 0.1), 0.0, 1.0);
    }
    return s;
  };

  Observation s{true, embevo::uniform01(rng), embevo::uniform01(rng), 0};
  bool running = false;  // false: the next step re-initializes (first step, after a module switch or an episode)
  for (int t = 0; t < kStepsPerSetting; ++t) {
    if (running && embevo::bernoulli(rng, 0.05)) running = false;  // another module ran in between: m != m_old
    if (!running) {
      const double phi_s = phi(s);
      const auto features = active(coder, s);
      learner.restart(features, phi_s, rng);
      reference.restart(as_vector(features), phi_s);
      compare(t, "restart");
      running = true;
    } else {
      learner.continue_step();
      reference.continue_step();
      compare(t, "continue_step");
    }
    // Line 14: the driver "executes" a and observes r and s'.
    const double r = embevo::bernoulli(rng, 0.1) ? 1.0 : 0.0;
    if (embevo::bernoulli(rng, 0.02)) {
      learner.end_episode(r);
      reference.end_episode(r);
      compare(t, "end_episode");
      running = false;
      s = Observation{true, embevo::uniform01(rng), embevo::uniform01(rng), 0};
      continue;
    }
    s = random_state(s);
    const double phi_next = phi(s);
    const auto features = active(coder, s);
    learner.end_step(r, features, phi_next, rng);
    reference.end_step(r, as_vector(features), phi_next);
    compare(t, "end_step");
  }
}

}  // namespace

int main() {
  const Coder coder({{11, 4}, 1, kSpecials});  // the paper's foraging module: 183 features
  const embevo::RbfPotential<2> potential({{4, 3}, std::numbers::sqrt2 / 4.0, 1, kSpecials});
  const Setting settings[] = {
      {{.alpha = 0.2, .gamma = 0.95, .lambda = 0.8}, embevo::TraceKind::replacing_with_clearing},
      {{.alpha = 1.0 / 3.0, .gamma = 1.0, .lambda = 1.0}, embevo::TraceKind::replacing_with_clearing},
      {{.alpha = 0.1, .gamma = 0.9, .lambda = 0.0}, embevo::TraceKind::replacing_with_clearing},
      {{.alpha = 0.05, .gamma = 0.99, .lambda = 0.95}, embevo::TraceKind::replacing_with_clearing},
      {{.alpha = 0.2, .gamma = 0.95, .lambda = 0.8}, embevo::TraceKind::replacing},
      {{.alpha = 1.0 / 3.0, .gamma = 1.0, .lambda = 1.0}, embevo::TraceKind::replacing},
      {{.alpha = 0.1, .gamma = 0.9, .lambda = 0.0}, embevo::TraceKind::replacing},
      {{.alpha = 0.05, .gamma = 0.99, .lambda = 0.95}, embevo::TraceKind::replacing},
  };
  std::uint64_t seed = 3;
  for (const Setting& setting : settings) run_setting(coder, potential, setting, seed++);
  std::printf(
      "algorithm3_reference: %d settings x %d steps, agreement after every call; largest relative differences: "
      "Theta %.2g, e %.2g, Q_s %.2g, Phi %.2g (tolerance %.0e)\n",
      static_cast<int>(std::size(settings)), kStepsPerSetting, worst_relative[kTheta], worst_relative[kTrace],
      worst_relative[kQ], worst_relative[kPhi], kTolerance);
  return 0;
}
