"""A reference spiking actor in numpy: LIF neurons, a cerebellar motor-error rule and reward-modulated STDP.

Network (sizes for 12 commands and the defaults: 124 input + 192 output = 316 neurons)

* **Input encoding** (LIF encoder neurons driven by a current in [0, ``input_drive``]):
  ``phase_cells`` cells per leg with von Mises tuning to that leg's CPG phase
  (the "CPG phase" input, an efference copy of the rhythm); push-pull pairs for
  each joint's angle (relative to its slowly adapting mean) and velocity
  (proprioception); push-pull pairs for the trunk's tilt ``1 - up_z``, forward
  and vertical speed, yaw rate, height error and heading error from the start
  heading (trunk attitude).
* **Output decoding**: per command a pool of ``pool_size`` LIF neurons with
  heterogeneous bias currents (they fire at rest, so STDP always sees
  post-synaptic spikes); the command is ``clip(decode_gain x (rate - rest_rate), -1, 1)``,
  with ``rate`` the pool's spike train filtered with ``tau_rate_s`` and
  ``rest_rate`` the pool's rate with zero weights (measured at construction).
* **Plastic synapses**: all-to-all input -> output weights, starting at 0 (the
  untrained actor proposes ~0, a zero actor), bounded to ``[-w_max, w_max]``
  (signed: a simplification of separate excitatory and inhibitory paths).

Learning, two terms:

    * **motor error** (``error_rate``; Marr 1969, Albus 1971, Ito 2001: at the cerebellum's
      parallel-fibre synapses a climbing fibre's error signal changes the synapses whose
      parallel fibre was just active, whatever the Purkinje cell's own firing): the efference
      copy of the command executed after the gate's blend, ``m``, minus the actor's own, ``a``,
      per command, times each input's eligibility ``e_i``, its presynaptic trace ``x_pre`` (the
      spike train filtered with ``tau_stdp_s``) filtered again as the decoder filters the output
      (``tau_rate_s``), so the error meets the input activity that made the command it corrects:
      ``dw_ij = error_rate x e_i x (m_j - a_j)`` for every neuron of command ``j``'s pool. This is
      what teaches the actor the walking command. It is a delta rule on the inputs' rates, and a
      neuron that a negative command has silenced still learns. The rule before it took its
      eligibility from the STDP pairs of the dopamine term below (a 10 ms trace of them), and so
      from the output neurons' own spikes: a pool driven silent by a command near -1 stopped
      learning. On the Go2's evolved default trot with the default reflexes (4.4 Hz, the knee's
      command reaching -1 every stride) the knee's pools fell silent, and with the CPG in control
      the imitation's R^2 swung between 0.45 and -0.94 over 40k steps (seed 0); with this rule it
      holds 0.91-0.92 after the first 5k steps (0.80); on the hand-tuned trot 0.87-0.88 against
      0.74-0.85 (``benchmarks/bench_handover.py --imitation``). The second filter is what the actor
      walks on: at ``error_rate`` 2e-3, with the presynaptic trace alone it imitated as well (R^2
      0.92) but, behind the probe gate on the hand-tuned trot, walked at 86.9 % of the CPG-only speed
      (seed 0) against 91.3 % with it (``bench_probe_gate.py --case snn``).
    * **dopamine** (Izhikevich 2007, "Solving the distal reward problem"; ``reward_rate``): every
      spike pair makes an STDP event, ``A+ x_pre`` at a post-synaptic spike and ``-A- y_post`` at a
      pre-synaptic spike (traces with ``tau_stdp_s``; ``A- < A+`` so that coincident firing is
      potentiated even before the weights make it causal). The events feed an eligibility trace
      (``tau_reward_trace_s`` = 1 s), which phasic dopamine, released
      once per ``reward_interval_s``: ``dw = reward_rate x (R - R_bar) x E_slow``, with ``R`` the
      interval's mean
      :func:`~spinalcpg.gating.competence.walking_reward` (forward speed /
      target speed + 0.5 uprightness) and ``R_bar`` its running mean
      (``tau_reward_baseline_s``): a reward prediction error. It credits the
      synapses active in the second before the robot walked better or worse
      than usual. Its contribution is small (Go2, hand-tuned trot, seed 0): it
      does not teach the gait, but once the actor holds most of the control it
      nudges speed up, 73 % of the CPG-only speed without it (60k steps), 75 %
      at reward_rate 1e-4 and 78 % at 1e-3 (150k steps; all with the earlier STDP-gated
      motor-error rule at error_rate 1e-3).

Speed: one :meth:`act` + :meth:`learn` costs 0.13-0.18 ms on one core of this project's VM in
2026-12-24 (5,800-7,500 control steps per CPU second; the STDP-gated rule before, on the same
host, 5,600-7,000; ``benchmarks/bench_handover.py --actor-speed`` measures it).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

import numpy as np

from spinalcpg.actors.base import Actor, ActorObservation
from spinalcpg.conventions import N_LEGS, TWO_PI, wrap_angle

#: Firing threshold of every LIF neuron (membrane units; reset to 0).
THRESHOLD = 1.0
#: Trunk signals encoded (tilt 1 - up_z, forward speed, vertical speed, yaw rate, height error,
#: heading error from the start heading).
N_TRUNK_SIGNALS = 6
#: Updates simulated at construction to measure the output pools' resting rate.
REST_RATE_UPDATES = 20000
#: Of which the first are a transient, not counted.
REST_RATE_TRANSIENT = 100


@dataclass(frozen=True)
class SpikingActorConfig:
    """Parameters of :class:`SpikingActor` (unit, default, valid range).

    Attributes:
        phase_cells: phase-tuned encoder cells per leg [-, 16, 4..64].
        phase_kappa: von Mises concentration of their tuning [-, 3.0, (0, 50]].
        pool_size: output neurons per command [-, 16, 1..64].
        dt_s: neuron update step [s, 0.005, (0, 0.02]]; the control period must be a whole multiple.
        tau_m_s: membrane time constant [s, 0.01, (0, 0.1]].
        tau_rate_s: decoder filter time constant [s, 0.02, (0, 0.2]].
        input_drive: encoder current at full stimulation [threshold units, 2.0, (1, 10]].
        output_bias: (low, high) range of the output neurons' bias currents
            [threshold units, (1.5, 2.5), each in [0, 5]]; they set the
            pools' resting rate, about half the maximum, so a pool can swing both ways without
            falling silent (a silent neuron makes no STDP events and cannot learn).
        noise_std: output current noise per update (exploration) [threshold units, 0.1, [0, 2]].
        decode_gain: command per unit of the pool's rate change from rest [-, 2.5, (0, 10]].
        proprio_gain: joint-angle deviation (rad) that drives its encoder fully [1/rad, 4.0, (0, 100]].
        velocity_gain: joint velocity that drives fully, inverse [s/rad, 0.1, (0, 10]].
        trunk_gain: trunk signals (m/s, rad/s, -) that drive fully, inverse [-, 2.0, (0, 100]].
        tau_adapt_s: adaptation of the joint-angle reference [s, 1.0, (0, 100]].
        a_plus: STDP potentiation per pair [-, 1.0, [0, 10]].
        a_minus: STDP depression per pair [-, 0.5, [0, 10]].
        tau_stdp_s: STDP trace time constant [s, 0.02, (0, 0.2]].
        tau_reward_trace_s: eligibility trace read by dopamine [s, 1.0, (0, 10]].
        error_rate: learning rate of the motor-error term, per unit of eligibility [-, 0.001, [0, 1]].
            Measured on the Go2's default trot with the CPG in control (seed 0, 40k steps, the
            eligibility the presynaptic trace alone): R^2 0.90, 0.92 and 0.93 at 4e-4, 1e-3 and 2e-3.
            Behind the probe gate on the hand-tuned trot (150k steps, seeds 0-5; README, *The
            competence gate*), 1e-3 against 2e-3: w at the end 0.403-0.475 against 0.426-0.553, at or
            below 0.45 for 26-74 % of the last 50k steps against 18-54 %, at 88.6-92.7 % of the
            CPG-only speed against 89.4-92.1 %; 0 falls in both.
        reward_rate: learning rate of the dopamine term, per release [-, 1e-3, [0, 1]].
        tau_reward_baseline_s: running mean of the reward [s, 5.0, (0, 1000]].
        reward_interval_s: dopamine is released once per interval, for the interval's mean
            reward [s, 1.0, (0, 100]] (per-step release would correlate with the gait's
            within-cycle speed ripple and drift the phase-tuned weights).
        w_max: weight bound [threshold units, 1.0, (0, 10]].
        weight_decay: fraction of every weight lost per control step [-, 1e-4, [0, 0.1]]
            (a 100 s time constant at 100 Hz): without it, weights onto saturated or silent
            output neurons, which STDP updates without the command changing, drift for
            tens of thousands of steps and the imitation decays (measured on the Go2).
        seed: seed of the biases and the noise [-, 0, >= 0].
    """

    phase_cells: int = 16
    phase_kappa: float = 3.0
    pool_size: int = 16
    dt_s: float = 0.005
    tau_m_s: float = 0.01
    tau_rate_s: float = 0.02
    input_drive: float = 2.0
    output_bias: tuple[float, float] = (1.5, 2.5)
    noise_std: float = 0.1
    decode_gain: float = 2.5
    proprio_gain: float = 4.0
    velocity_gain: float = 0.1
    trunk_gain: float = 2.0
    tau_adapt_s: float = 1.0
    a_plus: float = 1.0
    a_minus: float = 0.5
    tau_stdp_s: float = 0.02
    tau_reward_trace_s: float = 1.0
    error_rate: float = 0.001
    reward_rate: float = 1e-3
    tau_reward_baseline_s: float = 5.0
    reward_interval_s: float = 1.0
    w_max: float = 1.0
    weight_decay: float = 1e-4
    seed: int = 0

    def __post_init__(self) -> None:
        bounds = {
            "phase_cells": (4, 64), "pool_size": (1, 64), "phase_kappa": (0, 50), "dt_s": (0, 0.02),
            "tau_m_s": (0, 0.1), "tau_rate_s": (0, 0.2), "input_drive": (1, 10), "noise_std": (0, 2),
            "decode_gain": (0, 10), "proprio_gain": (0, 100), "velocity_gain": (0, 10), "trunk_gain": (0, 100),
            "tau_adapt_s": (0, 100), "a_plus": (0, 10), "a_minus": (0, 10), "tau_stdp_s": (0, 0.2),
            "tau_reward_trace_s": (0, 10), "error_rate": (0, 1),
            "reward_rate": (0, 1), "tau_reward_baseline_s": (0, 1000),
            "reward_interval_s": (0, 100), "weight_decay": (0, 0.1), "w_max": (0, 10), "seed": (0, 2**63),
        }
        closed_low = {"phase_cells", "pool_size", "noise_std", "a_plus", "a_minus", "error_rate", "reward_rate", "seed",
                      "weight_decay"}
        for f in fields(self):
            if f.name == "output_bias":
                continue
            value = getattr(self, f.name)
            low, high = bounds[f.name]
            integer = f.name in ("phase_cells", "pool_size", "seed")
            ok = (isinstance(value, (int, np.integer)) if integer else isinstance(value, (int, float))) and not (
                isinstance(value, bool)) and math.isfinite(value) and value <= high and (
                value >= low if f.name in closed_low else value > low)
            if not ok:
                raise ValueError(f"{f.name} must be {'an integer' if integer else 'a number'} in "
                                 f"{'[' if f.name in closed_low else '('}{low}, {high}], got {value!r}")
        lo, hi = self.output_bias
        if not (0.0 <= lo <= hi <= 5.0):
            raise ValueError(f"output_bias must be (low, high) with 0 <= low <= high <= 5, got {self.output_bias!r}")


class SpikingActor(Actor):
    """Spiking actor (see the module docstring).

    Args:
        n_commands: command length (12 for both robots), >= 1.
        control_dt: the body's control period (s); a whole multiple of ``config.dt_s``.
        config: network and learning parameters.

    Attributes:
        weights: (n_inputs, n_outputs) plastic synapses.
        n_neurons: input + output neurons.
    """

    learns = True

    def __init__(self, n_commands: int, control_dt: float, config: SpikingActorConfig = SpikingActorConfig()):
        super().__init__(n_commands)
        if not isinstance(config, SpikingActorConfig):
            raise ValueError(f"config must be a SpikingActorConfig, got {type(config).__name__}")
        substeps = control_dt / config.dt_s
        if not (math.isfinite(control_dt) and control_dt > 0) or abs(substeps - round(substeps)) > 1e-6:
            raise ValueError(f"control_dt must be a whole multiple of config.dt_s {config.dt_s}, got {control_dt!r}")
        self.config = c = config
        self.control_dt = float(control_dt)
        self.substeps = int(round(substeps))
        n = self.n_commands
        self.n_inputs = N_LEGS * c.phase_cells + 2 * (2 * n + N_TRUNK_SIGNALS)
        self.n_outputs = n * c.pool_size
        self.n_neurons = self.n_inputs + self.n_outputs
        self.rng = np.random.default_rng(c.seed)
        self.preferred = np.tile(np.arange(c.phase_cells) * TWO_PI / c.phase_cells, N_LEGS)
        self.bias = self.rng.uniform(*c.output_bias, self.n_outputs)
        # output neuron i drives command i // pool_size
        self.post_command = np.repeat(np.arange(n), c.pool_size)
        dt = c.dt_s
        self._d_m = math.exp(-dt / c.tau_m_s)
        self._d_rate = math.exp(-dt / c.tau_rate_s)
        self._d_stdp = math.exp(-dt / c.tau_stdp_s)
        self._d_rew = math.exp(-control_dt / c.tau_reward_trace_s)
        self._k_adapt = control_dt / c.tau_adapt_s
        self._steps_per_reward = max(1, int(round(c.reward_interval_s / control_dt)))
        self._k_baseline = self._steps_per_reward * control_dt / c.tau_reward_baseline_s
        self.weights = np.zeros((self.n_inputs, self.n_outputs), dtype=np.float32)
        #: the STDP eligibility trace that dopamine reads
        self.trace = np.zeros((self.n_inputs, self.n_outputs), dtype=np.float32)
        self._buffer = np.empty_like(self.weights)
        self._pre_terms = np.zeros((self.n_inputs, 2 * self.substeps), dtype=np.float32)
        self._post_terms = np.zeros((self.n_outputs, 2 * self.substeps), dtype=np.float32)
        self._stdp_amplitudes = np.tile(np.array([c.a_plus, -c.a_minus], dtype=np.float32), self.substeps)
        self.rest_rate = np.zeros(n)
        self.reset_learning()
        self.rest_rate = self._measure_rest_rate()
        self.reset()

    def _measure_rest_rate(self) -> np.ndarray:
        """Each pool's decoded rate with zero weights (the decoder's zero): the filtered spike
        trains sampled once per control step, as :meth:`act` reads them (regular firing locks to
        the update grid, so the sampled mean differs from the spike count's)."""
        c = self.config
        total = np.zeros(self.n_outputs)
        v = np.zeros(self.n_outputs)
        rate = np.zeros(self.n_outputs)
        samples = 0
        for k in range(REST_RATE_UPDATES):
            v *= self._d_m
            v += (1.0 - self._d_m) * (self.bias + self.rng.normal(0.0, c.noise_std, self.n_outputs))
            spikes = v >= THRESHOLD
            v[spikes] = 0.0
            rate *= self._d_rate
            rate += (1.0 - self._d_rate) * spikes
            if k >= REST_RATE_TRANSIENT and (k + 1) % self.substeps == 0:
                total += rate
                samples += 1
        return (total / samples).reshape(self.n_commands, c.pool_size).mean(axis=1)

    def reset_learning(self) -> None:
        """Forget what was learned: zero weights and traces (a newborn actor)."""
        self.weights[:] = 0.0
        self.reward_baseline = None
        self._reward_sum, self._reward_steps = 0.0, 0
        self.reset()

    def reset(self, rng: np.random.Generator | None = None) -> None:
        """Clear membrane state and traces of the episode; weights and reward baseline are kept."""
        self.v_in = np.zeros(self.n_inputs)
        self.v_out = np.zeros(self.n_outputs)
        self.rate = np.zeros(self.n_outputs)
        self.x_pre = np.zeros(self.n_inputs)
        self.x_elig = np.zeros(self.n_inputs)
        self.y_post = np.zeros(self.n_outputs)
        self.trace[:] = 0.0
        self.joint_ref = None
        self.command = np.zeros(self.n_commands)
        self.spikes_per_step = 0.0

    # -- encoding -------------------------------------------------------------------
    def encode(self, obs: ActorObservation) -> np.ndarray:
        """Encoder currents (n_inputs,), in [0, input_drive]."""
        c = self.config
        s = obs.state
        if self.joint_ref is None:
            self.joint_ref = s.joint_positions.copy()
        self.joint_ref += self._k_adapt * (s.joint_positions - self.joint_ref)
        phases = np.repeat(obs.phases, c.phase_cells)
        tuning = np.exp(c.phase_kappa * (np.cos(phases - self.preferred) - 1.0))
        cy, sy = math.cos(s.yaw), math.sin(s.yaw)
        v = s.linear_velocity
        signals = np.concatenate([
            c.proprio_gain * (s.joint_positions - self.joint_ref),
            c.velocity_gain * s.joint_velocities,
            (1.0 / c.trunk_gain) * np.array([
                10.0 * (1.0 - s.up_z), v[0] * cy + v[1] * sy, v[2], s.yaw_rate,
                10.0 * (s.height / obs.standing_height - 1.0), 4.0 * float(wrap_angle(s.yaw - obs.start_yaw)),
            ]),
        ])
        push_pull = np.minimum(np.concatenate([np.maximum(signals, 0.0), np.maximum(-signals, 0.0)]), 1.0)
        return c.input_drive * np.concatenate([tuning, push_pull])

    # -- the interface --------------------------------------------------------------
    def act(self, obs: ActorObservation) -> np.ndarray:
        c = self.config
        current_in = (1.0 - self._d_m) * self.encode(obs)
        d_m, d_stdp, d_rate = self._d_m, self._d_stdp, self._d_rate
        # STDP events of this control step as a low-rank product pre_terms @ post_terms.T
        pre_terms, post_terms = self._pre_terms, self._post_terms
        spikes = 0
        for k in range(self.substeps):
            v_in = self.v_in
            v_in *= d_m
            v_in += current_in
            s_in = v_in >= THRESHOLD
            v_in[s_in] = 0.0
            self.x_pre *= d_stdp
            self.x_pre += s_in
            self.x_elig *= d_rate
            self.x_elig += (1.0 - d_rate) * self.x_pre
            drive = s_in @ self.weights
            drive += self.bias
            if c.noise_std > 0.0:
                drive += self.rng.normal(0.0, c.noise_std, self.n_outputs)
            v_out = self.v_out
            v_out *= d_m
            v_out += (1.0 - d_m) * drive
            s_out = v_out >= THRESHOLD
            v_out[s_out] = 0.0
            # pre-before-post potentiates (x_pre at a post spike), post-before-pre depresses
            pre_terms[:, 2 * k] = self.x_pre
            post_terms[:, 2 * k] = s_out
            pre_terms[:, 2 * k + 1] = s_in
            post_terms[:, 2 * k + 1] = self.y_post
            self.y_post *= d_stdp
            self.y_post += s_out
            self.rate *= d_rate
            self.rate += (1.0 - d_rate) * s_out
            spikes += int(np.count_nonzero(s_in)) + int(np.count_nonzero(s_out))
        post_terms *= self._stdp_amplitudes
        stdp = pre_terms @ post_terms.T
        trace = self.trace
        trace *= self._d_rew
        trace += stdp
        self.spikes_per_step = spikes
        pools = self.rate.reshape(self.n_commands, c.pool_size).mean(axis=1)
        self.command = np.clip(c.decode_gain * (pools - self.rest_rate), -1.0, 1.0)
        return self.command.copy()

    def learn(self, reward: float, motor_command: np.ndarray) -> None:
        """Apply both modulated STDP terms (see the module docstring)."""
        c = self.config
        if not math.isfinite(reward):
            raise ValueError(f"reward must be finite, got {reward!r}")
        w, buf = self.weights, self._buffer
        if c.error_rate > 0.0:
            error = np.asarray(motor_command, dtype=float) - self.command
            np.multiply.outer(self.x_elig.astype(np.float32),
                              (c.error_rate * error[self.post_command]).astype(np.float32), out=buf)
            w += buf
        self._reward_sum += reward
        self._reward_steps += 1
        if self._reward_steps >= self._steps_per_reward:
            self._dopamine(self._reward_sum / self._reward_steps)
            self._reward_sum, self._reward_steps = 0.0, 0
        if c.weight_decay > 0.0:
            w *= 1.0 - c.weight_decay
        np.clip(w, -c.w_max, c.w_max, out=w)

    def _dopamine(self, reward: float) -> None:
        """One phasic dopamine release: ``reward_rate x (R - R_bar) x E_slow``."""
        c = self.config
        if self.reward_baseline is None:
            self.reward_baseline = reward
        dopamine = reward - self.reward_baseline
        self.reward_baseline += self._k_baseline * dopamine
        if c.reward_rate > 0.0 and dopamine != 0.0:
            np.multiply(self.trace, c.reward_rate * dopamine, out=self._buffer)
            self.weights += self._buffer
