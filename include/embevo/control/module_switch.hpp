// The module bookkeeping of the controller (paper Algorithm 2 lines 2-5, with line 7's new choice):
//   2 if t = 1 then  3 m_old <- -1  4 else  5 m_old <- m      (m is preserved between calls)
//   7 m <- selected module
// select() returns m != m_old, which is exactly when the selected module's learner must re-initialize its
// traces, state and action (Algorithm 3 line 2). Because m_old = -1 on the first step of a time-sharing, the
// first selection of every time-sharing always re-initializes, even when the module is the same as at the
// end of the previous one.
#pragma once

#include <embevo/checkpoint/state_stream.hpp>

#include <cassert>

namespace embevo {

// One agent's m and m_old (Algorithm 2 lines 2-7).
class ModuleSwitch {
 public:
  static constexpr int none = -1;

  // Starts a time-sharing: the next select() sees m_old = -1 (line 3). A new ModuleSwitch starts this way too.
  void begin_time_sharing() noexcept { first_step_ = true; }

  // Lines 2-5 then line 7: m_old <- (first step ? -1 : m); m <- module. Returns m != m_old.
  [[nodiscard]] bool select(int module) noexcept {
    assert(module >= 0);
    previous_ = first_step_ ? none : current_;
    first_step_ = false;
    current_ = module;
    return current_ != previous_;
  }

  // m, m_old and whether the next select() starts a time-sharing, for checkpoints (checkpoint/state_stream.hpp).
  void save_state(StateWriter& out) const {
    out.put(current_);
    out.put(previous_);
    out.put(first_step_);
  }
  void load_state(StateReader& in) {
    in.get_into(current_, "ModuleSwitch");
    in.get_into(previous_, "ModuleSwitch");
    in.get_into(first_step_, "ModuleSwitch");
  }

  // m: the module selected by the last select(), -1 before any.
  [[nodiscard]] int current() const noexcept { return current_; }
  // m_old of the last select(): -1 on the first step of a time-sharing.
  [[nodiscard]] int previous() const noexcept { return previous_; }

 private:
  int current_ = none;
  int previous_ = none;
  bool first_step_ = true;
};

}  // namespace embevo
