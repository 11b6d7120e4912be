// Sarsa(λ) with tile coding, replacing traces with the optional clearing and potential-based shaping rewards:
// Algorithm 3 of Elfwing et al. 2011 (Appendix C), with Eqs. 4, 5 and 8 (Sections 2.3.1 and 2.3.2).
//
// Algorithm 3 runs once per time step, executing the action in its middle (line 14). Here that call is split at
// line 14 so the caller can run the environment in between, and its first half by the test of line 2:
//   restart(s, Φ(s), rng)  lines 2-7 (m ≠ m_old: e ← 0, observe s, select a) then 8-13; returns a;
//   continue_step()        lines 8-13 (m = m_old: trace decay and replacement for the pending a); returns a;
//   (caller)               line 14:    execute a, observe r and s';
//   end_step()             lines 15-23: TD error with shaping, next action, Θ update.
// (begin_step(reinitialize, s, Φ(s), rng) is the former single entry point, kept as a wrapper of the two.)
// Φ(s) is passed in by the caller (the potential of the module's shaping reward function, Eq. 9) and stored,
// so the Φ(s') given to end_step is the Φ(s) of the next step's line 15.
//
// The traces are kept sparse: only the rows (features) whose trace is non-zero are decayed (line 8) and
// updated (lines 21-23). A row leaves the list only when all its traces are exactly zero, so the result is
// exactly what the dense algorithm computes (rows with e = 0 would receive Θ += αδ·0/N_t = Θ). With the
// paper's replacing traces with clearing a row has at most one non-zero trace, so the list stores
// (feature, action, e) triples and no trace matrix exists; the other kinds keep a dense e and list rows.
//
// Fused loops (replacing traces with clearing): lines 21-23 of one step and line 8 of the next run in one pass over
// the list in end_step, Θ(i,a) += (αδ/N_t) e and e' = γλ e, with e' written to a second value array, so that e itself
// stays readable (trace() is e as Algorithm 3 has it after line 23) until the next step makes e' current. Θ and e
// are bit for bit those of the two separate passes. A restart clears e' with e (line 3), so nothing is lost.
//
// Trace cutoff (opt-in, off by default, never used by the paper's presets): after line 8 a trace below the
// threshold is set to 0 and its row leaves the list, as RLLib and tiles3-era code do; a speed/accuracy trade-off
// (docs/sarsa_lambda.md shows its effect on Mountain Car).
#pragma once

#include <embevo/checkpoint/state_stream.hpp>
#include <embevo/features/feature_state.hpp>
#include <embevo/random/distributions.hpp>
#include <embevo/rl/action_selection.hpp>

#include <Eigen/Core>

#include <array>
#include <bit>
#include <cassert>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <type_traits>
#include <utility>
#include <vector>

namespace embevo {

enum class TraceKind {
  replacing_with_clearing,  // the paper (Eq. 5, Algorithm 3 lines 9-13): e(s,a) = 1, e(s,a' ≠ a) = 0
  replacing,                // e(s,a) = 1, the traces of the other actions in s only decay
  accumulating,             // e(s,a) = e(s,a) + 1, for comparison
};

// The divisor of Algorithm 3's step αδe/N_t (line 23). With tile coding every continuous state activates N_t
// features, so dividing by N_t makes α the fraction of the TD error by which Q(s, a) moves. A state that
// activates fewer features (the survival task's not-visible states, one tile each) then moves by α|I_s|/N_t;
// `active_features` divides by |I_s| of the state whose action value the TD error measures (the s of line 15)
// instead, so that every state's Q moves by α. The two agree whenever |I_s| = N_t.
enum class StepDivisor {
  tilings,          // N_t, Algorithm 3 line 23 as printed
  active_features,  // |I_s| of line 15's state
};

// The metaparameters the update uses (Section 2.3.3; τ belongs to the policy). α >= 0 and finite (the paper's
// genotype bounds it by 1, Section 3.5; the step is αδe/N_t, so α up to N_t moves Q by up to the whole TD error);
// γ and λ in [0, 1].
struct LearningRates {
  double alpha;   // learning rate α (line 23)
  double gamma;   // discount factor γ (lines 8 and 20)
  double lambda;  // trace-decay rate λ (line 8)
};

template <int NumActions, std::size_t NumTilings, class Policy = BoltzmannPolicy>
  requires(NumActions > 0 && NumTilings > 0 && ActionPolicy<Policy, NumActions>)
class SarsaLambda {
 public:
  static constexpr int num_actions = NumActions;
  static constexpr std::size_t num_tilings = NumTilings;  // N_t of line 23
  using Features = ActiveFeatures<NumTilings>;              // I_s
  using QVector = ActionValues<NumActions>;                 // Q_s
  // n_t × |A|, one row per feature: a state's action values are a sum of contiguous rows.
  using Matrix = Eigen::Matrix<double, Eigen::Dynamic, NumActions,
                               NumActions == 1 ? Eigen::ColMajor : Eigen::RowMajor>;

  // num_features: n_t, the number of features (tiles) of the module, > 0. Θ = 0 and e = 0 initially.
  // The rates must be set (set_rates) before the first step.
  explicit SarsaLambda(int num_features, TraceKind kind = TraceKind::replacing_with_clearing, Policy policy = {})
      : num_features_(checked_num_features(num_features)),
        theta_(Matrix::Zero(num_features_, NumActions)),
        trace_(Matrix::Zero(kind == TraceKind::replacing_with_clearing ? 0 : num_features_, NumActions)),
        active_(static_cast<std::size_t>(num_features_), TraceEntry{}),
        slot_(clearing_list_size(kind, num_features_)),
        position_(static_cast<std::size_t>(num_features_), -1),
        values_{std::vector<double>(clearing_list_size(kind, num_features_)),
                std::vector<double>(clearing_list_size(kind, num_features_))},
        dropped_(clearing_list_size(kind, num_features_)),
        kind_(kind),
        policy_(std::move(policy)) {
    if (kind != TraceKind::replacing_with_clearing && kind != TraceKind::replacing &&
        kind != TraceKind::accumulating) {
      throw std::invalid_argument("SarsaLambda: kind must be a TraceKind enumerator");
    }
  }

  // α >= 0 and finite; γ, λ in [0, 1] (Section 2.3.3). Throws std::invalid_argument naming the rate.
  void set_rates(const LearningRates& rates) {
    if (!(std::isfinite(rates.alpha) && rates.alpha >= 0.0)) {
      throw std::invalid_argument("SarsaLambda: alpha must be a finite number >= 0");
    }
    check_unit_interval(rates.gamma, "SarsaLambda: gamma must be in [0, 1]");
    check_unit_interval(rates.lambda, "SarsaLambda: lambda must be in [0, 1]");
    rates_ = rates;
    rates_set_ = true;
    if (decayed_ahead_) decay_ahead_again();  // the next line 8 uses the new γλ, as in Algorithm 3
  }
  [[nodiscard]] const LearningRates& rates() const noexcept { return rates_; }

  // The divisor of line 23's step (default: N_t, as printed).
  void set_step_divisor(StepDivisor divisor) {
    if (divisor != StepDivisor::tilings && divisor != StepDivisor::active_features) {
      throw std::invalid_argument("SarsaLambda: step divisor must be a StepDivisor enumerator");
    }
    divisor_ = divisor;
  }
  [[nodiscard]] StepDivisor step_divisor() const noexcept { return divisor_; }

  // Opt-in trace cutoff: after the decay of line 8 every trace e with |e| < cutoff is set to 0 (its row leaves the
  // list when all its traces are 0). cutoff = 0 (the default, and the paper's) keeps Algorithm 3 exact; > 0 trades
  // accuracy for speed when γλ is close to 1 and the list would otherwise hold every feature visited since the last
  // restart. Finite and >= 0, else std::invalid_argument. Takes effect from the next decay.
  void set_trace_cutoff(double cutoff) {
    if (!(std::isfinite(cutoff) && cutoff >= 0.0)) {
      throw std::invalid_argument("SarsaLambda: trace cutoff must be a finite number >= 0");
    }
    cutoff_ = cutoff;
    if (decayed_ahead_) decay_ahead_again();
  }
  [[nodiscard]] double trace_cutoff() const noexcept { return cutoff_; }

  // Restricts the actions that lines 7 and 19 may select from the next selection on (bit a: action a), until
  // changed; all_actions (the default) restores the plain policy. At least one existing action must be allowed,
  // and a restriction needs a policy that supports it (MaskedActionPolicy).
  void set_allowed_actions(ActionMask allowed) {
    if (existing_actions<NumActions>(allowed) == 0) {
      throw std::invalid_argument("SarsaLambda: set_allowed_actions must allow at least one action");
    }
    if constexpr (!MaskedActionPolicy<Policy, NumActions>) {
      if (existing_actions<NumActions>(allowed) != existing_actions<NumActions>(all_actions)) {
        throw std::invalid_argument("SarsaLambda: this policy cannot restrict the actions");
      }
    }
    allowed_ = allowed;
  }
  [[nodiscard]] ActionMask allowed_actions() const noexcept { return allowed_; }

  [[nodiscard]] Policy& policy() noexcept { return policy_; }
  [[nodiscard]] const Policy& policy() const noexcept { return policy_; }

  // Θ ← 0 (the start of a generation, Algorithm 1 line 3; Section 3.3) and e ← 0. The next step must be a
  // restart.
  void reset_weights() noexcept {
    theta_.setZero();
    clear_traces();
    phase_ = Phase::no_state;
  }

  // Lines 2-13 when the module was not the one running in the previous step (m ≠ m_old: the first step of a
  // time-sharing, after a module switch, the first step of an episode): e ← 0 (line 3), observe s = `current` and
  // its potential Φ(s) = `phi_current` (lines 4-5), select a from Q_s (lines 6-7), then lines 8-13. Returns a, which
  // the caller executes (line 14).
  template <RandomEngine64 G>
  int restart(const Features& current, double phi_current, G& rng) noexcept {
    assert(rates_set_ && "SarsaLambda: set_rates before the first step");
    assert(phase_ != Phase::awaiting_end && "SarsaLambda: a step began twice without end_step");
    assert(valid(current) && std::isfinite(phi_current));
    clear_traces();                                     // line 3: e ← 0
    features_ = current;                                // lines 4-5: s, I_s
    phi_ = phi_current;
    const QVector q = q_values(features_);              // line 6: Q_s
    action_ = select_action(q, rng);                    // line 7: a from the policy
    assert(action_ >= 0 && action_ < NumActions);
    // Line 8 on e = 0 changes nothing.
    set_traces();                                       // lines 9-13
    phase_ = Phase::awaiting_end;
    return action_;                                     // line 14: the caller executes a
  }

  // restart without shaping (plain Sarsa(lambda), Φ ≡ 0): restart(current, 0.0, rng).
  template <RandomEngine64 G>
  int restart(const Features& current, G& rng) noexcept {
    return restart(current, 0.0, rng);
  }

  // Lines 8-13 when the same module continues (m = m_old): the s and a of the previous end_step (lines 16-19) are
  // used, so nothing is observed or drawn. Returns a (line 14). Only after an end_step.
  int continue_step() noexcept {
    assert(phase_ == Phase::awaiting_begin &&
           "SarsaLambda: continue_step only after end_step (the first step, and the first after end_episode or "
           "reset_weights, is a restart)");
    if (decayed_ahead_) {
      take_decayed_traces();                            // line 8, already computed in end_step's fused pass
    } else {
      decay_traces(rates_.gamma * rates_.lambda);       // line 8: e ← γλe
    }
    set_traces();                                       // lines 9-13
    phase_ = Phase::awaiting_end;
    return action_;                                     // line 14
  }

  // Lines 2-13 as one call: restart(current, phi_current, rng) if `reinitialize` (the test m ≠ m_old of line 2),
  // else continue_step() and `current`, `phi_current` are ignored. Deprecated: call restart or continue_step.
  template <RandomEngine64 G>
  int begin_step(bool reinitialize, const Features& current, double phi_current, G& rng) noexcept {
    return reinitialize ? restart(current, phi_current, rng) : continue_step();
  }

  // Lines 15-23, after the caller executed a (line 14) and observed the reward r and the next state s'
  // (`next`, with potential `phi_next` = Φ(s')).
  template <RandomEngine64 G>
  void end_step(double reward, const Features& next, double phi_next, G& rng) noexcept {
    assert(phase_ == Phase::awaiting_end && "SarsaLambda: end_step without begin_step");
    assert(std::isfinite(reward) && valid(next) && std::isfinite(phi_next));
    double delta = reward - q_value(features_, action_) - phi_;  // line 15: δ ← r − Σ_{i∈I_s} Θ(i,a) − Φ(s)
    const int active = features_.count;                           // |I_s| of line 15's s (StepDivisor)
    features_ = next;                                             // lines 16-17: s ← s', I_s
    phi_ = phi_next;
    const QVector q = q_values(features_);                        // line 18: Q_s
    action_ = select_action(q, rng);                              // line 19: next a
    assert(action_ >= 0 && action_ < NumActions);
    delta += rates_.gamma * (q[action_] + phi_);                  // line 20: δ ← δ + γ(Σ Θ(i,a) + Φ(s'))
    if (kind_ == TraceKind::replacing_with_clearing) {
      update_weights_and_decay(delta, active);                    // lines 21-23, and the next step's line 8
    } else {
      update_weights(delta, active);                              // lines 21-23
    }
    phase_ = Phase::awaiting_begin;
  }

  // end_step without shaping (Φ ≡ 0): end_step(reward, next, 0.0, rng).
  template <RandomEngine64 G>
  void end_step(double reward, const Features& next, G& rng) noexcept {
    end_step(reward, next, 0.0, rng);
  }

  // A terminal transition for episodic tasks (not used by the survival task): Q(terminal, ·) = 0 and
  // Φ(terminal) = 0, so δ = r − Σ_{i∈I_s} Θ(i,a) − Φ(s) (line 15 with a zero line 20); then lines 21-23.
  // The next step must be a restart, which also clears the traces.
  void end_episode(double reward) noexcept {
    assert(phase_ == Phase::awaiting_end && "SarsaLambda: end_episode without begin_step");
    assert(std::isfinite(reward));
    const double delta = reward - q_value(features_, action_) - phi_;
    update_weights(delta, features_.count);
    phase_ = Phase::no_state;
  }

  // Q(s, ·) = Σ_{i∈I_s} Θ(i, ·) (Section 2.3.1), summed in the order of I_s.
  [[nodiscard]] QVector q_values(const Features& s) const noexcept {
    assert(valid(s));
    QVector q = QVector::Zero();
    for (const int i : s) q += theta_.row(i).transpose();
    return q;
  }

  [[nodiscard]] int action() const noexcept { return action_; }  // the current a
  [[nodiscard]] const Features& features() const noexcept { return features_; }  // the current I_s
  [[nodiscard]] double potential() const noexcept { return phi_; }                // the stored Φ(s)

  [[nodiscard]] double theta(int feature, int action) const noexcept {
    assert(in_range(feature, action));
    return theta_(feature, action);
  }
  // e(feature, action).
  [[nodiscard]] double trace(int feature, int action) const noexcept {
    assert(in_range(feature, action));
    if (kind_ != TraceKind::replacing_with_clearing) return trace_(feature, action);
    const int k = position_[static_cast<std::size_t>(feature)];
    if (k < 0) return 0.0;
    const TraceEntry& entry = active_[static_cast<std::size_t>(k)];
    return entry.action == action ? values_[current_][static_cast<std::size_t>(k)] : 0.0;
  }
  [[nodiscard]] const Matrix& weights() const noexcept { return theta_; }  // Θ
  // e as a dense matrix (a copy, allocated: for tests and analysis, not for the hot path).
  [[nodiscard]] Matrix traces() const {
    if (kind_ != TraceKind::replacing_with_clearing) return trace_;
    Matrix e = Matrix::Zero(num_features_, NumActions);
    for (int k = 0; k < active_count_; ++k) {
      const TraceEntry& entry = active_[static_cast<std::size_t>(k)];
      e(entry.row, entry.action) = values_[current_][static_cast<std::size_t>(k)];
    }
    return e;
  }

  [[nodiscard]] int num_features() const noexcept { return num_features_; }
  [[nodiscard]] TraceKind kind() const noexcept { return kind_; }
  // How many rows (features) are listed: those with a non-zero trace, and between end_step and the next step also
  // those whose trace the next decay will set to 0 (underflow, or below the cutoff).
  [[nodiscard]] int active_trace_rows() const noexcept { return active_count_; }

  // The learner's whole mutable state, for checkpoints (checkpoint/state_stream.hpp): Θ (its non-zero rows), the
  // trace list with the fused pass's decayed-ahead values and dropped positions (or the dense e), the stored s,
  // Φ(s) and a, the rates, divisor, cutoff, action mask, the policy and the phase. A learner built with the same
  // num_features and TraceKind and given the saved state by load_state continues bit for bit.
  void save_state(StateWriter& out) const {
    static_assert(std::is_trivially_copyable_v<Policy>, "save_state writes the policy as its bytes");
    out.put(num_features_);
    out.put(kind_);
    int rows = 0;
    for (int i = 0; i < num_features_; ++i) rows += theta_row_is_zero(i) ? 0 : 1;
    out.put(rows);
    for (int i = 0; i < num_features_; ++i) {
      if (theta_row_is_zero(i)) continue;  // Θ starts at 0 each lifetime: most rows are still 0
      out.put(i);
      out.put_raw(std::span<const double>(theta_.data() + static_cast<std::ptrdiff_t>(i) * NumActions, NumActions));
    }
    out.put(active_count_);
    const auto listed = static_cast<std::size_t>(active_count_);
    out.put_raw(std::span<const TraceEntry>(active_.data(), listed));
    if (kind_ == TraceKind::replacing_with_clearing) {
      out.put_raw(std::span<const int>(slot_.data(), listed));
      out.put_raw(std::span<const double>(values_[0].data(), listed));
      out.put_raw(std::span<const double>(values_[1].data(), listed));
      out.put(dropped_count_);
      out.put_raw(std::span<const int>(dropped_.data(), static_cast<std::size_t>(dropped_count_)));
    } else {
      for (std::size_t k = 0; k < listed; ++k) {
        const int row = active_[k].row;
        out.put_raw(std::span<const double>(trace_.data() + static_cast<std::ptrdiff_t>(row) * NumActions, NumActions));
      }
    }
    out.put(current_);
    out.put(decayed_ahead_);
    out.put(cutoff_);
    out.put(features_);
    out.put(phi_);
    out.put(action_);
    out.put(rates_);
    out.put(rates_set_);
    out.put(divisor_);
    out.put(allowed_);
    out.put(policy_);
    out.put(phase_);
  }

  // Restores what save_state wrote. Throws StateError, leaving the learner unusable until the next restart or
  // load, if the state is of another num_features or TraceKind, or is short or inconsistent.
  void load_state(StateReader& in) {
    expect_saved(in.get<int>("SarsaLambda num_features"), num_features_, "SarsaLambda num_features");
    expect_saved(in.get<TraceKind>("SarsaLambda trace kind"), kind_, "SarsaLambda trace kind");
    theta_.setZero();
    const int rows = in.get<int>("SarsaLambda theta");
    if (rows < 0 || rows > num_features_) throw StateError("SarsaLambda theta: a row count out of range");
    for (int k = 0; k < rows; ++k) {
      const int i = in.get<int>("SarsaLambda theta");
      if (i < 0 || i >= num_features_) throw StateError("SarsaLambda theta: a row out of range");
      in.get_raw(std::span<double>(theta_.data() + static_cast<std::ptrdiff_t>(i) * NumActions, NumActions),
                 "SarsaLambda theta");
    }
    if (kind_ != TraceKind::replacing_with_clearing) trace_.setZero();
    std::fill(position_.begin(), position_.end(), -1);
    const int listed = in.get<int>("SarsaLambda traces");
    if (listed < 0 || listed > num_features_) throw StateError("SarsaLambda traces: a count out of range");
    active_count_ = listed;
    const auto n = static_cast<std::size_t>(listed);
    in.get_raw(std::span<TraceEntry>(active_.data(), n), "SarsaLambda traces");
    for (std::size_t k = 0; k < n; ++k) {
      const TraceEntry& entry = active_[k];
      if (!in_range(entry.row, entry.action) || position_[static_cast<std::size_t>(entry.row)] >= 0) {
        throw StateError("SarsaLambda traces: a listed row out of range or listed twice");
      }
      position_[static_cast<std::size_t>(entry.row)] = static_cast<int>(k);
    }
    if (kind_ == TraceKind::replacing_with_clearing) {
      in.get_raw(std::span<int>(slot_.data(), n), "SarsaLambda traces");
      in.get_raw(std::span<double>(values_[0].data(), n), "SarsaLambda traces");
      in.get_raw(std::span<double>(values_[1].data(), n), "SarsaLambda traces");
      for (std::size_t k = 0; k < n; ++k) {
        if (slot_[k] != active_[k].row * NumActions + active_[k].action) {
          throw StateError("SarsaLambda traces: a slot that is not its row's");
        }
      }
      dropped_count_ = in.get<int>("SarsaLambda traces");
      if (dropped_count_ < 0 || dropped_count_ > listed) throw StateError("SarsaLambda traces: dropped out of range");
      in.get_raw(std::span<int>(dropped_.data(), static_cast<std::size_t>(dropped_count_)), "SarsaLambda traces");
    } else {
      dropped_count_ = 0;
      for (std::size_t k = 0; k < n; ++k) {
        const int row = active_[k].row;
        in.get_raw(std::span<double>(trace_.data() + static_cast<std::ptrdiff_t>(row) * NumActions, NumActions),
                   "SarsaLambda traces");
      }
    }
    in.get_into(current_, "SarsaLambda");
    in.get_into(decayed_ahead_, "SarsaLambda");
    in.get_into(cutoff_, "SarsaLambda");
    in.get_into(features_, "SarsaLambda");
    in.get_into(phi_, "SarsaLambda");
    in.get_into(action_, "SarsaLambda");
    in.get_into(rates_, "SarsaLambda");
    in.get_into(rates_set_, "SarsaLambda");
    in.get_into(divisor_, "SarsaLambda");
    in.get_into(allowed_, "SarsaLambda");
    in.get_into(policy_, "SarsaLambda");
    in.get_into(phase_, "SarsaLambda");
    if ((current_ != 0 && current_ != 1) || (features_.count != 0 && !valid(features_))) {
      throw StateError("SarsaLambda: a stored state out of range");
    }
  }

 private:
  enum class Phase { no_state, awaiting_begin, awaiting_end };

  // Every entry of Θ's row i is +0.0, bit for bit (a -0.0 is saved, so the restored Θ has the same bits).
  [[nodiscard]] bool theta_row_is_zero(int i) const noexcept {
    const double* row = theta_.data() + static_cast<std::ptrdiff_t>(i) * NumActions;
    for (int a = 0; a < NumActions; ++a) {
      if (std::bit_cast<std::uint64_t>(row[a]) != 0) return false;
    }
    return true;
  }

  static int checked_num_features(int n) {
    if (n <= 0) throw std::invalid_argument("SarsaLambda: num_features must be > 0");
    return n;
  }

  // The size of the buffers only replacing traces with clearing use: n_t for that kind, 0 for the others.
  static std::size_t clearing_list_size(TraceKind kind, int n) noexcept {
    return kind == TraceKind::replacing_with_clearing ? static_cast<std::size_t>(n) : 0;
  }

  static void check_unit_interval(double value, const char* message) {
    if (!(value >= 0.0 && value <= 1.0)) throw std::invalid_argument(message);
  }

  [[nodiscard]] bool in_range(int feature, int action) const noexcept {
    return feature >= 0 && feature < num_features_ && action >= 0 && action < NumActions;
  }

  [[nodiscard]] bool valid(const Features& s) const noexcept {
    if (s.count < 1 || s.count > static_cast<int>(NumTilings)) return false;
    for (const int i : s) {
      if (i < 0 || i >= num_features_) return false;
    }
    return true;
  }

  // Lines 7 and 19: the policy, restricted to the allowed actions when some are disabled.
  template <RandomEngine64 G>
  [[nodiscard]] int select_action(const QVector& q, G& rng) noexcept {
    if constexpr (MaskedActionPolicy<Policy, NumActions>) {
      if (allowed_ != all_actions) return policy_.select(q, rng, allowed_);
    }
    return policy_.select(q, rng);
  }

  [[nodiscard]] double q_value(const Features& s, int action) const noexcept {
    double q = 0.0;
    for (const int i : s) q += theta_(i, action);
    return q;
  }

  void clear_traces() noexcept {
    for (int k = 0; k < active_count_; ++k) {
      const int row = active_[static_cast<std::size_t>(k)].row;
      if (kind_ != TraceKind::replacing_with_clearing) trace_.row(row).setZero();
      position_[static_cast<std::size_t>(row)] = -1;
    }
    active_count_ = 0;
    decayed_ahead_ = false;
    dropped_count_ = 0;
  }

  // Line 8, e ← γλe, on the listed rows only (the others are zero). A row whose traces become exactly zero
  // (γλ = 0, or underflow), or all below the cutoff, leaves the list.
  void decay_traces(double decay) noexcept {
    if (decay == 1.0 && cutoff_ == 0.0) return;  // 1·e = e exactly
    int k = 0;
    if (kind_ == TraceKind::replacing_with_clearing) {
      // A local pointer and count, so the stores to the list do not force the count to be reloaded (it changes
      // only when a trace leaves, which is rare without a cutoff).
      double* const values = values_[current_].data();
      int count = active_count_;
      while (k < count) {
        const double e = values[k] * decay;
        values[k] = e;
        if (!(e >= cutoff_) || e == 0.0) {  // e >= 0 here; e == 0 catches a cutoff of 0
          active_count_ = count;
          remove_active(k);
          count = active_count_;
        } else {
          ++k;
        }
      }
    } else {
      while (k < active_count_) {
        auto e = trace_.row(active_[static_cast<std::size_t>(k)].row);
        e *= decay;
        if (cutoff_ > 0.0) {
          for (int a = 0; a < NumActions; ++a) {
            if (std::abs(e[a]) < cutoff_) e[a] = 0.0;
          }
        }
        if ((e.array() == 0.0).all()) {
          remove_active(k);
        } else {
          ++k;
        }
      }
    }
  }

  // Recomputes the fused pass's e' and dropped positions from e, for rates or a cutoff changed between end_step
  // and continue_step (the next line 8 must use them).
  void decay_ahead_again() noexcept {
    const double decay = rates_.gamma * rates_.lambda;
    const double* const values = values_[current_].data();
    double* const next = values_[current_ ^ 1].data();
    dropped_count_ = 0;
    for (int k = 0; k < active_count_; ++k) {
      next[k] = values[k] * decay;
      if (!(next[k] >= cutoff_) || next[k] == 0.0) dropped_[static_cast<std::size_t>(dropped_count_++)] = k;
    }
  }

  // The fused pass's line 8: the decayed values e' become current, and the rows whose e' is 0 or below the cutoff
  // leave the list (in decreasing position, so that each swap-remove moves a row that stays).
  void take_decayed_traces() noexcept {
    current_ ^= 1;
    decayed_ahead_ = false;
    for (int d = dropped_count_ - 1; d >= 0; --d) remove_active(dropped_[static_cast<std::size_t>(d)]);
    dropped_count_ = 0;
  }

  // Lines 9-13 for every i ∈ I_s.
  void set_traces() noexcept {
    for (const int i : features_) {
      int& k = position_[static_cast<std::size_t>(i)];
      if (k < 0) {
        k = active_count_++;
        active_[static_cast<std::size_t>(k)].row = i;
      }
      switch (kind_) {
        case TraceKind::replacing_with_clearing: {
          // line 10: e(i,a) ← 1 (replacing trace); lines 11-13: e(i,a') ← 0 for a' ≠ a (optional clearing),
          // which here means that the row's one non-zero trace is now the one of a.
          active_[static_cast<std::size_t>(k)].action = action_;
          slot_[static_cast<std::size_t>(k)] = i * NumActions + action_;
          values_[current_][static_cast<std::size_t>(k)] = 1.0;
          break;
        }
        case TraceKind::replacing:
          trace_(i, action_) = 1.0;  // line 10 only
          break;
        case TraceKind::accumulating:
          trace_(i, action_) += 1.0;
          break;
      }
    }
  }

  // Lines 21-23: Θ(i,a') ← Θ(i,a') + αδe(i,a')/N_t for all i, a'; rows off the list have e = 0. `active` is
  // |I_s| of line 15's state, the divisor under StepDivisor::active_features.
  void update_weights(double delta, int active) noexcept {
    assert(std::isfinite(delta) && active > 0);
    const double divisor = divisor_ == StepDivisor::tilings ? static_cast<double>(NumTilings) : active;
    const double step = rates_.alpha * delta / divisor;
    if (step == 0.0) return;  // Θ + 0·e = Θ
    if (kind_ == TraceKind::replacing_with_clearing) {
      // Θ is row-major with NumActions columns: entry (row, action) is at row * NumActions + action.
      double* const theta = theta_.data();
      const int* const slots = slot_.data();
      const double* const values = values_[current_].data();
      const int count = active_count_;
      for (int k = 0; k < count; ++k) theta[slots[k]] += step * values[k];
    } else {
      for (int k = 0; k < active_count_; ++k) {
        const int row = active_[static_cast<std::size_t>(k)].row;
        theta_.row(row) += step * trace_.row(row);
      }
    }
  }

  // Replacing traces with clearing: lines 21-23, Θ(i,a) += (αδ/N_t) e(i,a), and the next step's line 8,
  // e'(i,a) = γλ e(i,a), in one pass. e' goes to the other value array (e stays current until continue_step), and
  // the positions whose e' is 0 or below the cutoff are noted for removal then. Θ gets exactly update_weights's
  // values and e' exactly decay_traces's; a restart discards e' with e.
  void update_weights_and_decay(double delta, int active) noexcept {
    assert(std::isfinite(delta) && active > 0);
    const double decay = rates_.gamma * rates_.lambda;
    const double divisor = divisor_ == StepDivisor::tilings ? static_cast<double>(NumTilings) : active;
    const double step = rates_.alpha * delta / divisor;
    double* const theta = theta_.data();  // row-major: (row, action) is at slot row * NumActions + action
    const int* const slots = slot_.data();
    const double* const values = values_[current_].data();
    double* const next = values_[current_ ^ 1].data();
    int* const dropped = dropped_.data();
    const double cutoff = cutoff_;
    const int count = active_count_;
    int dropped_count = 0;
    if (cutoff == 0.0) {
      // Exact mode: a trace leaves only when it underflows to 0, which is rare; the smallest decayed value (one
      // minimum per row, no branch) tells whether any did, and a second pass collects the positions only then.
      double smallest = 1.0;
      if (step != 0.0) {  // Θ + 0·e = Θ: with a zero step only the decay runs
        for (int k = 0; k < count; ++k) {
          const double e = values[k];
          theta[slots[k]] += step * e;
          const double decayed = e * decay;
          next[k] = decayed;
          smallest = decayed < smallest ? decayed : smallest;
        }
      } else {
        for (int k = 0; k < count; ++k) {
          const double decayed = values[k] * decay;
          next[k] = decayed;
          smallest = decayed < smallest ? decayed : smallest;
        }
      }
      if (smallest == 0.0) {
        for (int k = 0; k < count; ++k) {
          if (next[k] == 0.0) dropped[dropped_count++] = k;
        }
      }
    } else {
      for (int k = 0; k < count; ++k) {
        const double e = values[k];
        if (step != 0.0) theta[slots[k]] += step * e;
        const double decayed = e * decay;
        next[k] = decayed;
        if (!(decayed >= cutoff)) dropped[dropped_count++] = k;  // decayed >= 0; below the cutoff (> 0) it leaves
      }
    }
    dropped_count_ = dropped_count;
    decayed_ahead_ = true;
  }

  // Swap-remove entry k of the list (order does not matter: each row is updated independently).
  void remove_active(int k) noexcept {
    const auto slot = static_cast<std::size_t>(k);
    position_[static_cast<std::size_t>(active_[slot].row)] = -1;
    const auto last = static_cast<std::size_t>(--active_count_);
    if (slot != last) {
      active_[slot] = active_[last];
      if (kind_ == TraceKind::replacing_with_clearing) {
        slot_[slot] = slot_[last];
        values_[0][slot] = values_[0][last];
        values_[1][slot] = values_[1][last];
      }
      position_[static_cast<std::size_t>(active_[slot].row)] = k;
    }
  }

  // One listed row. With clearing, `action` and values_[current_][k] are its one possibly non-zero trace
  // e(row, action); otherwise only `row` is used and the traces are in trace_.
  struct TraceEntry {
    int row = 0;
    int action = 0;
  };

  int num_features_;
  Matrix theta_;                             // Θ (n_t × |A|)
  Matrix trace_;                             // e (n_t × |A|); empty with clearing (the list holds e)
  std::vector<TraceEntry> active_;           // rows with non-zero traces: the first active_count_ entries
  std::vector<int> slot_;                    // with clearing: active_[k]'s index in Θ's data, row * |A| + action
  std::vector<int> position_;                // per row: its index in active_, or -1 if not listed
  // With clearing: the listed traces e, values_[current_][k] for active_[k]; the other array receives the next
  // step's decayed values in end_step's fused pass (decayed_ahead_), and dropped_ the positions that then leave.
  std::array<std::vector<double>, 2> values_;
  int current_ = 0;
  bool decayed_ahead_ = false;
  std::vector<int> dropped_;
  int dropped_count_ = 0;
  double cutoff_ = 0.0;
  int active_count_ = 0;
  Features features_{};                      // I_s of the current s
  double phi_ = 0.0;                         // Φ(s)
  int action_ = 0;                           // a
  LearningRates rates_{0.0, 0.0, 0.0};
  bool rates_set_ = false;
  StepDivisor divisor_ = StepDivisor::tilings;
  ActionMask allowed_ = all_actions;
  TraceKind kind_;
  Policy policy_;
  Phase phase_ = Phase::no_state;
};

}  // namespace embevo
