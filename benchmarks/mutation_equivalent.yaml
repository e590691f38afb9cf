# Surviving mutants that change no behaviour, per scope of benchmarks/mutation.py.
# A survivor matches an entry by its operator and its changed source line before and after
# (stripped; several lines joined by " / "), and by its line when the entry gives one (a source
# line that occurs more than once in the module). Every entry says why no test can catch it.
allocation:
  - operator: core/ReplaceBinaryOperator_Sub_Div
    original: "x = x + alpha * (z - x)"
    mutated: "x = x + alpha * (z / x)"
    reason: >-
      nnls's inner step only decides which variables leave the passive set: its x is replaced by
      the next least-squares solution z as soon as that is positive, a variable dropped wrongly
      is added back by the outer loop, and the outer loop stops only at the KKT point. The result
      is the same minimiser (scipy's to 1e-9 on 300 wide and tall problems in
      tests/dynamics/test_allocation.py) unless the 100-iteration cap is reached first.
  - operator: core/NumberReplacer
    original: "step, leave, leave_at = hi[enter] - lo[enter], -1, 0.0  # a bound flip unless a basic variable blocks"
    mutated: "step, leave, leave_at = hi[enter] - lo[enter], -1, -1.0  # a bound flip unless a basic variable blocks"
    reason: >-
      leave_at's start value is never read: it is used only when a blocking variable was found
      (leave >= 0), and the loop that finds it sets leave_at with it.
  - operator: core/ReplaceComparisonOperator_GtE_Is
    original: "full = x[n] >= hi[n]  # the whole command: s = 1 exactly"
    mutated: "full = x[n] is hi[n]  # the whole command: s = 1 exactly"
    reason: >-
      With full always False, s = min(t a / k, 1) with t = k / a at the bound; a is k or 1, so
      (k / a) a / k is 1 exactly in IEEE arithmetic (x / x = 1, 1 x = x): the same s.
  - operator: core/ReplaceBinaryOperator_Mul_Add
    original: "u, s, status = _allocate(W, command, cost, 50 * (n + 2 * W.shape[0] + 1))"
    mutated: "u, s, status = _allocate(W, command, cost, 50 * (n + 2 + W.shape[0] + 1))"
    reason: >-
      The iteration cap is a guard against cycling: Bland's rule terminates in a few dozen
      pivots on problems of this size, far below either cap (50 (n + m + 3) >= 750 here).
  - operator: core/NumberReplacer
    original: "u, s, status = _allocate(W, command, cost, 50 * (n + 2 * W.shape[0] + 1))"
    mutated: "u, s, status = _allocate(W, command, cost, 50 * (n + 2 * W.shape[0] + 0))"
    reason: The iteration cap, 50 fewer pivots; never reached (see the entry above).
  - operator: core/ReplaceBinaryOperator_Mul_Add
    original: "probe = 1e3 * max(np.abs(W).sum(axis=1).max(initial=0.0), 1.0)  # beyond any attainable torque"
    mutated: "probe = 1e3 + max(np.abs(W).sum(axis=1).max(initial=0.0), 1.0)  # beyond any attainable torque"
    reason: >-
      The probe only has to lie beyond the attainable torque (at most the row sums of |W|);
      1e3 plus that bound does too, and the envelope is the scale times the probe either way.
stats:
  - operator: core/ReplaceComparisonOperator_LtE_Eq
    original: "if (x < 0).any() or (y < 0).any() or y.sum() <= 0.0:"
    mutated: "if (x < 0).any() or (y < 0).any() or y.sum() == 0.0:"
    reason: >-
      Negative values of b are refused by the term before, so the sum of b is never below 0:
      <= 0 and == 0 reject the same inputs.
observation:
  - operator: core/ReplaceComparisonOperator_NotEq_Lt
    original: "if len(set(names)) != len(names):"
    mutated: "if len(set(names)) < len(names):"
    reason: A set of the names never has more members than the names, so != and < agree.
  - operator: core/NumberReplacer
    original: "return slice(self.offsets[name], self.offsets[name] + self._scale[name].shape[0])"
    mutated: "return slice(self.offsets[name], self.offsets[name] + self._scale[name].shape[ -1])"
    reason: The scales are broadcast to one dimension (size,), so shape[0] and shape[-1] are the same.
randomization:
  - operator: core/ReplaceBinaryOperator_Add_Sub
    original: "self.i_tank_mass = L.table(ip, TANK)[:, L.ROW_X] + X_TANK_MASS"
    mutated: "self.i_tank_mass = L.table(ip, TANK)[:, L.ROW_X] - X_TANK_MASS"
    reason: X_TANK_MASS is 0 (the tank's mass is the first of its states), so + and - give the same index.
spring_mass:
  - operator: core/ReplaceBinaryOperator_Add_Sub
    original: "spring = -k * x[xo + X_SPRING_RHO] - c * x[xo + X_SPRING_RHODOT]"
    mutated: "spring = -k * x[xo - X_SPRING_RHO] - c * x[xo + X_SPRING_RHODOT]"
    reason: X_SPRING_RHO is 0 (rho is the spring mass's first state), so + and - give the same index.
  - operator: core/NumberReplacer
    original: "return np.where(rate > 0.0, RK4_STABLE / rate, np.inf), rate, m"
    mutated: "return np.where(rate > -1.0, RK4_STABLE / rate, np.inf), rate, m"
    reason: >-
      The rate is never negative (0 for a massless or locked spring mass, else a root or a sum
      of non-negative terms), and for rate = 0 the division inside np.errstate(divide="ignore")
      gives inf, the value the other branch gives: the same limits for every state.
reaction_wheel:
  - operator: core/ReplaceBinaryOperator_Add_Sub
    original: "xdot[xo + X_RW_OMEGA] = w[wo + W_TORQUE] / p[po + P_RW_JS] - v.dot(v.load3(p, po + P_RW_AXIS), omegaDot_BN_B)"
    mutated: "xdot[xo - X_RW_OMEGA] = w[wo + W_TORQUE] / p[po + P_RW_JS] - v.dot(v.load3(p, po + P_RW_AXIS), omegaDot_BN_B)"
    reason: X_RW_OMEGA is 0 (the wheel speed is the wheel's only state), so + and - give the same index.
pendulum:
  - operator: core/ReplaceBinaryOperator_Add_Div
    original: "return v.load3(w, wo + W_MOTION), v.load3(w, wo + W_MOTION + 3)"
    mutated: "return v.load3(w, wo / W_MOTION), v.load3(w, wo + W_MOTION + 3)"
    reason: >-
      pendulum.cached_motion has no caller (the feed-line torque reads a tank-fed mass's motion
      through the layout's fed table, equations.feed_line_torque): dead code, reported for removal.
integrator:
  - operator: core/NumberReplacer
    original: "k3 = s[2 * nx:3 * nx]"
    mutated: "k3 = s[2 * nx: 4 * nx]"
    reason: >-
      The stage view only grows at its end, over k4's part of the scratch: the equations write
      and the loop reads k3[:n_integrated] alone (k3's own part), and k4 is written after the
      last read of k3, so every stage and the step are the same.
  - operator: core/NumberReplacer
    original: "u_eff = s[5 * nx:5 * nx + nu]"
    mutated: "u_eff = s[5 * nx: 6 * nx + nu]"
    reason: >-
      The held inputs' view only grows at its end, over the equations' work array: limit_inputs
      writes and the equations read u_eff[:u.shape[0]] alone, so nothing reads or writes the
      overlap through u_eff.
tank:
  - operator: core/ReplaceBinaryOperator_Add_Sub
    original: "m = x[xo + X_TANK_MASS]"
    mutated: "m = x[xo - X_TANK_MASS]"
    reason: X_TANK_MASS is 0 (the propellant mass is the tank's only state), so + and - give the same index.
  - operator: core/NumberReplacer
    original: "r, _, _, i_fc, _ = fuel_state(p, po, model, m, 0.0)"
    mutated: "r, _, _, i_fc, _ = fuel_state(p, po, model, m, -1.0)"
    reason: >-
      mass_props keeps only the CoM and the inertia, which every tank model computes from the
      mass alone (tank_models.fuel_properties: the outflow enters only the rates z', z'', I');
      the changed outflow reaches only the discarded rates.
  - operator: core/NumberReplacer
    original: "return v.load3(w, wo), v.load3(w, wo + 3), v.load3(w, wo + 6)"
    mutated: "return v.load3(w, wo), v.load3(w, wo + 3), v.load3(w, wo + 5)"
    reason: >-
      The third value (r'') is discarded by the only caller, equations.feed_line_torque
      ("r, rp, _ = tank.cached_motion(...)"): the feed-line torque needs the CoM and its rate.
  - operator: core/NumberReplacer
    original: "return v.load3(w, wo), v.load3(w, wo + 3), v.load3(w, wo + 6)"
    mutated: "return v.load3(w, wo), v.load3(w, wo + 3), v.load3(w, wo + 7)"
    reason: The discarded third value again (see the entry above).
  - operator: core/NumberReplacer
    original: "r, _, _, i_fc, _ = fuel_state(p, po, model, m, 0.0)"
    mutated: "r, _, _, i_fc, _ = fuel_state(p, po, model, m, 1.0)"
    reason: An outflow that reaches only the discarded rates (see the entry with -1.0).
equations:
  - operator: core/ReplaceBinaryOperator_Add_Div
    original: "r = r0 + ROW_SIZE * j"
    mutated: "r = r0 / ROW_SIZE * j"
    line: 314
    reason: >-
      mass_properties' reaction-wheel loop: a wheel's mass_props returns (0, 0, 0) whatever row
      it is given (its mass and inertia are the hub's), so reading another row adds the same zeros.
  - operator: core/NumberReplacer
    original: "w[f + 2 * nt + i] = 1.0"
    mutated: "w[f + 2 * nt + i] = 2.0"
    reason: >-
      The flag of a tank that empties in the step is only tested as "> 0.0" (equations.emptied
      and post_step), so 1 and 2 mark the same tanks.
kernels:
  - operator: core/ReplaceComparisonOperator_Eq_LtE
    original: "if t.gyro_noise == 0.0 and t.gyro_walk == 0.0:"
    mutated: "if t.gyro_noise == 0.0 and t.gyro_walk <= 0.0:"
    reason: >-
      The task's gyro fields are checked non-negative when it is read (task._parse_gyro,
      check_non_negative) and gyro_walk is that value times DEG sqrt(control_period) (envs/core.py),
      so it is never below 0: == 0 and <= 0 agree.
  - operator: core/ReplaceComparisonOperator_Eq_GtE
    original: "if t.target == SPIN_AXIS:  # the rate terms and bound are on the transverse rate, never on the spin"
    mutated: "if t.target >= SPIN_AXIS:  # the rate terms and bound are on the transverse rate, never on the spin"
    reason: >-
      The targets are ATTITUDE, THRUST_AXIS, SPIN_AXIS = 0, 1, 2 and each env's TaskSpec sets one
      of them (envs/core.py passes it on), so target >= 2 only for SPIN_AXIS.
  - operator: core/ReplaceComparisonOperator_NotEq_IsNot
    original: "if rk4_run(p, ip, x, u, t.dt, t.substeps, s[:s.shape[0] - eval_work_size(ip) - rcs_work_size(ip)]) != OK:"
    mutated: "if rk4_run(p, ip, x, u, t.dt, t.substeps, s[:s.shape[0] - eval_work_size(ip) - rcs_work_size(ip)]) is not OK:"
    reason: >-
      The kernel is compiled (the scope runs numba), where two integers are values, not objects:
      "is not" compares them as "!=" does. Shown by the scope's tests: the diverging step is still
      reported (tests/envs/test_envs_step.py::test_a_diverging_state_raises_dynamics_diverged) and
      every other step still steps.
desaturation:
  - operator: core/ReplaceBinaryOperator_Add_Sub
    original: "omega_w = x[x_of(ip, REACTION_WHEEL, k) + X_RW_OMEGA]"
    mutated: "omega_w = x[x_of(ip, REACTION_WHEEL, k) - X_RW_OMEGA]"
    reason: X_RW_OMEGA is 0 (the wheel speed is the wheel's only state), so + and - give the same index.
sensing:
  - operator: core/ReplaceComparisonOperator_Eq_Lt
    original: "if t.gyro_noise == 0.0 and t.gyro_walk == 0.0:"
    mutated: "if t.gyro_noise < 0.0 and t.gyro_walk == 0.0:"
    reason: >-
      The early return is a shortcut. Without it, with no noise and no walk, the general expression adds
      the bias (which stays zero when the walk is 0) and 0 times finite normals to omega: omega again,
      bit for bit (a -0.0 component becomes +0.0, which compares equal).
  - operator: core/ReplaceComparisonOperator_Eq_LtE
    original: "if t.gyro_noise == 0.0 and t.gyro_walk == 0.0:"
    mutated: "if t.gyro_noise <= 0.0 and t.gyro_walk == 0.0:"
    reason: >-
      The task's validation refuses a negative gyro.noise_deg_s, so <= 0 is true exactly when == 0 is.
guidance:
  - operator: core/ReplaceComparisonOperator_Eq_LtE
    original: "if n == 0:"
    mutated: "if n <= 0:"
    reason: >-
      n is a ramp's length in control periods, never negative (the task's validation refuses a negative
      manoeuvre duration), so <= 0 is true exactly when == 0 is.
  - operator: core/ReplaceComparisonOperator_Gt_GtE
    original: "if n > 0 and t.manoeuvre_step[k] <= ep.step < t.manoeuvre_step[k] + n:"
    mutated: "if n >= 0 and t.manoeuvre_step[k] <= ep.step < t.manoeuvre_step[k] + n:"
    reason: >-
      For n = 0 (a step, not a ramp) the range start <= step < start + 0 is empty, so the condition is
      false either way.
actuation:
  - operator: core/NumberReplacer
    original: "return 13 + RCS_ROWS * n + RCS_ROWS + n + allocation_work_size(RCS_ROWS, n)"
    mutated: "return 12 + RCS_ROWS * n + RCS_ROWS + n + allocation_work_size(RCS_ROWS, n)"
    reason: >-
      The allocator's work (allocation.work_size(6, n)) ends with a slot the simplex neither reads nor
      writes for these shapes: with the size one shorter, the NaN guard of
      tests/envs/test_envs_rcs_torque.py::test_allocate_rcs_stays_inside_the_scratch_its_size_function_states
      sits in that slot, stays NaN, and the throttles are unchanged.
  - operator: core/ReplaceBinaryOperator_Add_Mul
    original: "thr = s[13 + RCS_ROWS * (n + 1):13 + RCS_ROWS * (n + 1) + n]"
    mutated: "thr = s[13 + RCS_ROWS * (n + 1):13 + RCS_ROWS * (n + 1) * n]"
    reason: >-
      Only the slice's end changes (it grows over the allocator's work): thr[k] for k < n, the only
      elements the allocator writes and the loop after it reads, are the same scratch elements.
  - operator: core/ReplaceComparisonOperator_Eq_GtE
    original: "if m == RCS_ROWS:"
    mutated: "if m >= RCS_ROWS:"
    reason: m is 3 or RCS_ROWS (6), so >= 6 is true exactly when == 6 is.
propellant:
  - operator: core/ReplaceBinaryOperator_Add_Sub
    original: "if ip[rs + FED_TANK] == i:"
    mutated: "if ip[rs - FED_TANK] == i:"
    reason: FED_TANK is 0 (the fed table's first column), so + and - give the same index.
assembly:
  - operator: core/NumberReplacer
    original: "mdot = 0.0"
    mutated: "mdot = -1.0"
    line: 87
    reason: >-
      The reaction wheels' loop: a wheel carries no propellant, and reaction_wheel.system_terms takes
      mdot for the common signature but never reads it.
