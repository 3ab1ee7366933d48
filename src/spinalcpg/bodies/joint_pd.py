"""Torque motors turned into PD position servos, for any MuJoCo robot.

Many models (the menagerie Go2, Gymnasium's Ant) drive their joints with plain
torque motors (``<motor>``: fixed gain, no bias, ``torque = gear x ctrl``). A CPG
commands joint *angles*, so a body adapter turns each such motor, in its own
copy of the compiled model, into a MuJoCo position servo:

* ``gainprm[0] = kp``, ``biasprm[:3] = [0, -kp, -kd]`` (affine bias), so MuJoCo
  evaluates ``force = kp (ctrl - q) - kd qdot`` at every physics step (the
  derivative acts on the joint velocity alone; the target's is not fed forward);
* ``gear[0] = 1``: ``kp`` is in N m/rad (N/m for a slide joint) and ``ctrl`` is
  the joint-angle target itself;
* the force is limited to the motor's original torque range, ``ctrlrange x gear``
  (e.g. +-1 x 150 = +-150 N m on the Ant; the Go2's gear is 1);
* ``ctrlrange`` becomes the joint's range (MuJoCo clamps targets to it).

Each channel names its joint; its actuator is found by the joint it drives
(``actuator_trnid``; the Ant's motors are unnamed) or, if given, by name (and
then checked to drive that joint).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import mujoco
import numpy as np


@dataclass(frozen=True)
class ServoChannel:
    """One joint to drive with a PD servo.

    Attributes:
        joint: the joint's name in the model (a hinge or slide joint).
        kp: stiffness (N m/rad; N/m for a slide joint), finite and > 0.
        kd: damping (N m s/rad; N s/m), finite and >= 0.
        actuator: the motor's name, or None (default) to find the one motor that
            drives ``joint``.
    """

    joint: str
    kp: float
    kd: float
    actuator: str | None = None

    def __post_init__(self) -> None:
        if not (isinstance(self.kp, (int, float)) and math.isfinite(self.kp) and self.kp > 0.0):
            raise ValueError(f"kp of joint {self.joint!r} must be a finite number > 0, got {self.kp!r}")
        if not (isinstance(self.kd, (int, float)) and math.isfinite(self.kd) and self.kd >= 0.0):
            raise ValueError(f"kd of joint {self.joint!r} must be a finite number >= 0, got {self.kd!r}")


def joint_actuator(model: mujoco.MjModel, joint_id: int) -> int:
    """Id of the one actuator whose transmission is joint ``joint_id``.

    Raises:
        ValueError: naming the joint if no actuator, or more than one, drives it.
    """
    drives = (model.actuator_trntype == int(mujoco.mjtTrn.mjTRN_JOINT)) & (model.actuator_trnid[:, 0] == joint_id)
    found = np.flatnonzero(drives)
    if len(found) != 1:
        name = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_JOINT, joint_id)
        raise ValueError(f"joint {name!r} must be driven by exactly one actuator, found {len(found)}")
    return int(found[0])


def make_position_servos(model: mujoco.MjModel, channels: Sequence[ServoChannel]) -> np.ndarray:
    """Turn the torque motor of each channel into a PD position servo, in place (see the module doc).

    Args:
        model: a compiled model; modified in place (pass the adapter's own copy).
        channels: the joints to drive, each with its gains.

    Returns:
        The actuator id of each channel, in channel order (``ctrl[ids[c]]`` is the
        joint-angle target of channel ``c``, rad).

    Raises:
        ValueError: naming the joint or actuator if one is missing, is not a
            torque motor with a control range, does not drive the named joint,
            or serves two channels; nothing is modified then.
    """
    ids = [_channel_actuator(model, ch) for ch in channels]
    if len(set(ids)) != len(ids):
        raise ValueError(f"each actuator may serve one channel, got joints {[ch.joint for ch in channels]}")
    for aid, ch in zip(ids, channels, strict=True):
        jid = model.actuator_trnid[aid, 0]
        gear = model.actuator_gear[aid, 0]
        torque_range = np.sort(model.actuator_ctrlrange[aid] * gear)
        model.actuator_gear[aid, 0] = 1.0
        model.actuator_forcerange[aid] = torque_range
        model.actuator_forcelimited[aid] = 1
        model.actuator_ctrlrange[aid] = model.jnt_range[jid]
        model.actuator_ctrllimited[aid] = 1
        model.actuator_gaintype[aid] = mujoco.mjtGain.mjGAIN_FIXED
        model.actuator_gainprm[aid, :] = 0.0
        model.actuator_gainprm[aid, 0] = ch.kp
        model.actuator_biastype[aid] = mujoco.mjtBias.mjBIAS_AFFINE
        model.actuator_biasprm[aid, :] = 0.0
        model.actuator_biasprm[aid, 1] = -ch.kp
        model.actuator_biasprm[aid, 2] = -ch.kd
    return np.array(ids, dtype=int)


def servo_torques(model: mujoco.MjModel, actuators: np.ndarray, target: np.ndarray, q: np.ndarray,
                  qd: np.ndarray) -> np.ndarray:
    """The torques (N m) that the servos ``actuators`` of ``model`` (made by :func:`make_position_servos`)
    apply at joint angles ``q`` (rad) and velocities ``qd`` (rad/s) toward ``target`` (rad):
    ``clip(kp (target - q) - kd qd, force range)``, MuJoCo's own law, for a simulator that drives the
    same joints with plain torque motors (e.g. Gymnasium's Ant environment)."""
    kp = model.actuator_gainprm[actuators, 0]
    kd = -model.actuator_biasprm[actuators, 2]
    low, high = model.actuator_forcerange[actuators].T
    return np.clip(kp * (np.asarray(target) - q) - kd * np.asarray(qd), low, high)


def _channel_actuator(model: mujoco.MjModel, ch: ServoChannel) -> int:
    """The checked actuator id of one channel (nothing modified)."""
    if not isinstance(ch, ServoChannel):
        raise ValueError(f"channels must be ServoChannel, got {type(ch).__name__}")
    jid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, ch.joint)
    if jid < 0:
        raise ValueError(f"the model has no joint named {ch.joint!r}")
    if int(model.jnt_type[jid]) not in (int(mujoco.mjtJoint.mjJNT_HINGE), int(mujoco.mjtJoint.mjJNT_SLIDE)):
        raise ValueError(f"joint {ch.joint!r} must be a hinge or slide joint")
    if not model.jnt_limited[jid]:
        raise ValueError(f"joint {ch.joint!r} must have a range (the servo's control range)")
    if ch.actuator is None:
        aid = joint_actuator(model, jid)
    else:
        aid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_ACTUATOR, ch.actuator)
        if aid < 0:
            raise ValueError(f"the model has no actuator named {ch.actuator!r}")
        if int(model.actuator_trntype[aid]) != int(mujoco.mjtTrn.mjTRN_JOINT) or model.actuator_trnid[aid, 0] != jid:
            raise ValueError(f"actuator {ch.actuator!r} does not drive joint {ch.joint!r}")
    label = ch.actuator or f"driving joint {ch.joint!r}"
    if (int(model.actuator_gaintype[aid]) != int(mujoco.mjtGain.mjGAIN_FIXED)
            or int(model.actuator_biastype[aid]) != int(mujoco.mjtBias.mjBIAS_NONE)):
        raise ValueError(f"actuator {label} must be a torque motor (fixed gain, no bias)")
    if not model.actuator_ctrllimited[aid]:
        raise ValueError(f"actuator {label} must have a control range (its torque limit)")
    return aid
