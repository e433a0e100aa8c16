"""Tactile grasp regulation, as the paper's "Tactile Grasp Regulation".

Per finger i: contact c_i = [f_n,i > tau_n]; the grasp is stable once sum c_i >= M. Then the contact stiffness
kappa = mean(Δf_n,i / Δx_n,i) over contacting fingers, the grasp force f* = clip(alpha kappa + beta, f_min,
f_max), and per finger f*_n,i = min(max(f*, ||f_t,i|| / (mu_i - delta)), f_finger_max) (no slip under Coulomb
friction, up to a ceiling: see below). The regulator acts on the hand motor commands after the demonstrated
feed-forward closure: an integral law moves each contacting finger's motor by k_f (f*_n,i - f_n,i), at most
``band_units`` below the feed-forward command.

Squeeze fast, yield slowly: k_f is 60 units/(N s) while a finger presses less than its target and 15 while it
presses more. At 60 both ways, Pour Water's left fingers limit-cycled on the paper cup between 0 and 25 N about
twice a second (one finger's overshoot opened it off the cup within 0.1 s, it closed again at the seek speed,
and its neighbour, across the cup's pivot, went the other way) and walked the cup 65 deg round in a still hand;
at 15 both ways the grip settles at its target within 0.3 N, but Hand Over lost its cup far more often, at the
hand-over and on the tray (10 of its first 16 layouts failed). Over 33 layouts 60 / 15 completes Pour Water in
31 (26 at 60 / 60) and Hand Over in 20 (23; docs/RUNTIME.md).

The opposed thumb is the anchor the four fingers press against: the integral law only closes it (toward f*),
never opens it below its contact stop (below). By force balance it carries the sum of the finger forces, part
of it on its proximal link, where the Revo2 has no sensor, so its fingertip reading is not its share of the
grip. Regulated to f* both ways, a thumb under three fingers read 16 N, was opened to its floor, and the paper
cup slid out; regulated to the sum of the finger forces, it read 11 N against 18 N, kept closing, and rolled
the cup out of a still hand within 2 s; held at its stop, a thumb that had touched the bottle while still
open stayed open at 1 N (scripted Pour Water, ``docs/RUNTIME.md``).

The ceiling: a curled Revo2 finger pressing on a round object reads part of its own squeeze as tangential
force, so an unbounded slip condition feeds back on itself. Carrying Pour Water's bottle, a pinky's tangential
reading rose from 6 to 15 N while the regulator closed it from 510 to 900 units; the squeeze turned the bottle
30 deg in the hand and the place failed (scripted trials 2 and 4; both place it with the ceiling).

Closure to contact: a demonstrated closure is a human hand's finger angles, which do not close the Revo2 on the
object (its fingers are shorter and stiffer: the paper cup needs about 1000 where the human angles give 680).
While the grasp is held, a finger without contact keeps closing at ``seek_units_per_s`` until it touches
(up to 1000), so the feed-forward is only where the closure starts.

Contact stop: a finger stops where it touches. At its first contact (while closing or held) the finger's
command is pinned ``contact_margin_units`` past its measured position there (its *cap*), and from then on the
regulator moves the cap, not the feed-forward: the integral law above once the grasp is stable, at most
``band_units`` below and ``close_band_units`` above the contact position; re-seeking at ``seek_units_per_s``
if contact is lost. The upper bound stops a wind-up: a pinky at the edge of a cup read 4 N against 8 N, the law
closed it to 1000 under the cup's floor, and opening there flung the cup off the table (Pour Water, place cup).
The opposed thumb, the anchor the fingers press against (``CLOSE_ONLY``), is exempt; wrapped round the bottle
its flexion measures near 0 whatever it is commanded (its proximal link rests on the bottle). A human
closure carried on past the contact point would otherwise squeeze the Revo2 fingers at full effort (40 N
pinches tip a 10 g paper cup over in simulation). The cap is dropped when the demonstrated command opens
more than twice the margin below the highest command it gave since the contact (a release).

The anchor gives: the thumb's rotation (ThumbAux, 0.5 N m) is the weakest joint of the grip. Once the measured
rotation has been pushed back more than ``thumb_give_units`` from where it stood when the grasp became stable,
the fingers no longer close (they may still yield). Closing then only pushes the object through the gap: at
Hand Over's hand-over (layout 5), once the giving hand was gone, the left's four fingers sat 0.1-0.5 N under
their 8 N target, kept closing (440 -> 515 units in 1.5 s) without their force rising, the thumb's rotation was
pushed back from 938 to 636, and the cup slid out of a still grip.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field

import numpy as np

from praxis_cli.runtime.interface import TactileReading

FINGER_MOTOR = (0, 2, 3, 4, 5)
"""Motor index (SDK order) that closes each finger (thumb, index, middle, ring, pinky); motor 1 is the thumb's
metacarpal (ThumbAux), which the regulator leaves at its feed-forward value."""
CLOSE_ONLY = np.array([True, False, False, False, False])
"""Fingers (thumb, index, middle, ring, pinky) the integral force law only closes: the opposed thumb."""
_CLOSE_ONLY_MOTORS = np.isin(np.arange(6), np.asarray(FINGER_MOTOR)[CLOSE_ONLY])
"""``CLOSE_ONLY`` as motors (SDK order): the opposed thumb's flexion."""


@dataclass(frozen=True)
class TactileConfig:
    """Parameters of the grasp regulator (all recorded in the run log).

    Attributes:
        tau_n: Contact threshold on the normal force [N].
        min_contacts: M, the number of contacts for a stable grasp.
        alpha: Gain on the stiffness [N per N/m].
        beta: Offset [N].
        f_min: Lower bound of the grasp force [N].
        f_max: Upper bound of the grasp force [N].
        f_finger_max: Ceiling of a finger's target normal force (the slip condition included) [N].
        mu: (5,) friction coefficient per finger.
        delta: Friction safety margin (0 < delta < mu).
        gain_units_per_n_s: Integral gain from force error to motor command while a finger presses less than
            its target (closing) [units / (N s)].
        open_gain_units_per_n_s: The same while it presses more (opening) [units / (N s)].
        band_units: Largest opening below the feed-forward motor command [units].
        close_band_units: Largest closing past a finger's position at first contact [units] (anti-windup).
        seek_units_per_s: Closing speed of a finger without contact while the grasp is held [units/s].
        min_indentation_change_m: Smallest Δx used in a stiffness sample [m].
        contact_margin_units: How far past its position at first contact a finger is commanded [units].
        grip_tolerance_n: How far under its target a touching finger may press while the grasp counts as
            gripped (:attr:`RegulatorState.gripped`) [N].
        thumb_give_units: How far the measured thumb rotation may be pushed back from where it stood when the
            grasp became stable before the fingers stop closing [units].
    """

    tau_n: float = 0.3
    min_contacts: int = 2
    alpha: float = 2e-3
    beta: float = 1.0
    f_min: float = 3.0
    f_max: float = 8.0
    f_finger_max: float = 12.0
    mu: tuple[float, ...] = (0.8, 0.8, 0.8, 0.8, 0.8)
    delta: float = 0.2
    gain_units_per_n_s: float = 60.0
    open_gain_units_per_n_s: float = 15.0
    band_units: float = 100.0
    close_band_units: float = 250.0
    seek_units_per_s: float = 800.0
    min_indentation_change_m: float = 1e-5
    contact_margin_units: float = 50.0
    grip_tolerance_n: float = 1.0
    thumb_give_units: float = 30.0

    def as_dict(self) -> dict[str, object]:
        """The parameters as a JSON-ready dict."""
        return asdict(self)


def contacts(normal_force_n: np.ndarray, tau_n: float) -> np.ndarray:
    """c_i = [f_n,i > tau_n], (5,) bool."""
    return np.asarray(normal_force_n, float) > tau_n


def stable(c: np.ndarray, min_contacts: int) -> bool:
    """The stability criterion sum c_i >= M."""
    return int(np.sum(c)) >= min_contacts


def stiffness(df_n: np.ndarray, dx_n: np.ndarray, c: np.ndarray, min_dx: float = 1e-5) -> float | None:
    """Kappa = mean(Δf_n,i / Δx_n,i) over contacting fingers with a usable Δx [N/m]; None if none has one."""
    df, dx = np.asarray(df_n, float), np.asarray(dx_n, float)
    usable = c & (np.abs(dx) >= min_dx)
    if not usable.any():
        return None
    return float(np.mean(df[usable] / dx[usable]))


def grasp_force(kappa: float, config: TactileConfig) -> float:
    """f* = clip(alpha kappa + beta, f_min, f_max) [N]."""
    return float(np.clip(config.alpha * kappa + config.beta, config.f_min, config.f_max))


def finger_targets(f_star: float, tangential_force_n: np.ndarray, config: TactileConfig) -> np.ndarray:
    """f*_n,i = min(max(f*, ||f_t,i|| / (mu_i - delta)), f_finger_max) (5,) [N]."""
    ft = np.linalg.norm(np.asarray(tangential_force_n, float).reshape(5, 2), axis=1)
    return np.minimum(np.maximum(f_star, ft / (np.asarray(config.mu) - config.delta)), config.f_finger_max)


@dataclass
class RegulatorState:
    """What the regulator remembers between ticks (one hand)."""

    offset_units: np.ndarray = field(default_factory=lambda: np.zeros(6))
    cap_units: np.ndarray = field(default_factory=lambda: np.full(6, np.nan))
    contact_units: np.ndarray = field(default_factory=lambda: np.full(6, np.nan))
    peak_ff_units: np.ndarray = field(default_factory=lambda: np.full(6, np.nan))
    previous_ff_units: np.ndarray | None = None
    last_units: np.ndarray | None = None
    previous: TactileReading | None = None
    kappa: float | None = None
    engaged: bool = False
    gripped: bool = False
    """Engaged, and no touching finger presses more than ``grip_tolerance_n`` under its target."""
    thumb_anchor_units: float | None = None
    """The measured thumb rotation (ThumbAux) when the grasp became stable [units]."""


@dataclass(frozen=True)
class TactileOutput:
    """One regulator step.

    Attributes:
        motors: (6,) regulated motor command (int, 0..1000).
        engaged: Whether the stability criterion held and the regulator acted.
        contacts: (5,) contact indicators.
        f_star: Grasp force [N] (0 when not engaged).
        targets_n: (5,) per-finger target normal forces [N] (0 when not engaged).
        kappa: Stiffness estimate [N/m] or None.
    """

    motors: np.ndarray
    engaged: bool
    contacts: np.ndarray
    f_star: float
    targets_n: np.ndarray
    kappa: float | None


class TactileRegulator:
    """The paper's tactile grasp regulation for one hand (state kept in :class:`RegulatorState`)."""

    def __init__(self, config: TactileConfig = TactileConfig()) -> None:
        self.config = config
        self.state = RegulatorState()

    def reset(self) -> None:
        """Forget the grasp (on release or restart)."""
        self.state = RegulatorState()

    def step(self, feedforward: np.ndarray, reading: TactileReading, closed: bool, dt: float,
             measured: np.ndarray | None = None) -> TactileOutput:
        """Regulate one tick.

        Args:
            feedforward: (6,) the demonstrated motor command at this tick.
            reading: The hand's tactile reading.
            closed: True once the demonstrated feed-forward closure has completed (the grasp keyframe reached
                and the command not opening); False resets the regulator, except the contact stops.
            dt: Tick duration [s].
            measured: (6,) measured motor positions [units]; None = the last command (where a contact
                stop pins a finger).
        """
        c_cfg, st = self.config, self.state
        ff = np.asarray(feedforward, float)
        c = contacts(reading.normal_force_n, c_cfg.tau_n)
        self._update_caps(ff, c, measured, closed)
        if not closed:
            pins = (st.cap_units, st.contact_units, st.peak_ff_units, st.previous_ff_units)
            self.reset()
            st = self.state
            st.cap_units, st.contact_units, st.peak_ff_units, st.previous_ff_units = pins
            st.previous = reading
            return self._output(ff, False, c, 0.0, np.zeros(5))
        self._update_stiffness(reading, c)
        st.previous = reading
        seek = np.zeros(6)
        for finger, motor in enumerate(FINGER_MOTOR):
            seek[motor] = 0.0 if c[finger] else c_cfg.seek_units_per_s * dt
        if not stable(c, c_cfg.min_contacts):
            st.gripped = False
            self._offset(ff, seek)
            self._move_caps(seek)
            return self._output(ff, False, c, 0.0, np.zeros(5))
        st.engaged = True
        f_star = grasp_force(st.kappa if st.kappa is not None else 0.0, c_cfg)
        targets = finger_targets(f_star, reading.tangential_force_n, c_cfg)
        error = np.where(c, targets - reading.normal_force_n, 0.0)
        st.gripped = bool(np.all(error <= c_cfg.grip_tolerance_n))
        if measured is not None and st.thumb_anchor_units is None:
            st.thumb_anchor_units = float(measured[1])
        if self._thumb_gives(measured):
            error = np.minimum(error, 0.0)
        error = np.where(CLOSE_ONLY, np.maximum(error, 0.0), error)
        gain = np.where(error > 0.0, c_cfg.gain_units_per_n_s, c_cfg.open_gain_units_per_n_s)
        for finger, motor in enumerate(FINGER_MOTOR):
            seek[motor] += gain[finger] * error[finger] * dt
        self._offset(ff, seek)
        self._move_caps(seek)
        return self._output(ff, True, c, f_star, targets)

    def summary(self, out: TactileOutput, feedforward: np.ndarray, measured: np.ndarray | None) -> dict[str, object]:
        """The step's state, JSON-ready, for the run log: forces [N], motor units [/1000], stiffness [N/m].

        ``out`` is what :meth:`step` returned for ``feedforward`` (6,) and the ``measured`` motor positions (6,).
        Caps are null for fingers without a contact stop.
        """
        st = self.state
        return {
            "engaged": bool(out.engaged), "gripped": bool(st.gripped), "contacts": [bool(c) for c in out.contacts],
            "f_star_n": round(float(out.f_star), 4), "targets_n": [round(float(f), 4) for f in out.targets_n],
            "kappa_n_per_m": None if out.kappa is None else round(float(out.kappa), 2),
            "feedforward_units": [round(float(u), 1) for u in feedforward],
            "command_units": [int(u) for u in out.motors],
            "cap_units": [None if np.isnan(u) else round(float(u), 1) for u in st.cap_units],
            "thumb_anchor_units": None if st.thumb_anchor_units is None else round(st.thumb_anchor_units, 1),
            "thumb_gives": bool(self._thumb_gives(measured)),
        }

    def _thumb_gives(self, measured: np.ndarray | None) -> bool:
        """Whether the measured thumb rotation is more than ``thumb_give_units`` behind its anchor."""
        anchor = self.state.thumb_anchor_units
        return measured is not None and anchor is not None and measured[1] < anchor - self.config.thumb_give_units

    def _output(self, ff: np.ndarray, engaged: bool, c: np.ndarray, f_star: float,
                targets: np.ndarray) -> TactileOutput:
        """The command: each capped finger at its cap, the others at feed-forward plus offset."""
        st = self.state
        units = np.where(np.isnan(st.cap_units), ff + st.offset_units, st.cap_units)
        st.last_units = units
        return TactileOutput(_motors(units), engaged, c, f_star, targets, st.kappa)

    def _update_caps(self, ff: np.ndarray, c: np.ndarray, measured: np.ndarray | None, closed: bool) -> None:
        """Pin fingers at their first contact; drop a pin once the demonstration opens the finger.

        A pin drops when the demonstrated command falls more than twice the margin below the highest one it
        gave since that contact (a release). A new pin forms only while the grasp is held (``closed``) or the
        demonstrated command is closing: an open hand that touches something stays open. (Pinned ``margin``
        past where it touched, Hand Over's giving thumb, just opened, pressed on the cup it had let go at
        3-6 N as the hand backed away.)
        """
        st, margin = self.state, self.config.contact_margin_units
        where = measured if measured is not None else st.last_units if st.last_units is not None else ff
        prev_ff, st.previous_ff_units = st.previous_ff_units, ff
        st.peak_ff_units = np.fmax(st.peak_ff_units, np.where(np.isnan(st.cap_units), np.nan, ff))
        for finger, motor in enumerate(FINGER_MOTOR):
            if ff[motor] < st.peak_ff_units[motor] - 2.0 * margin:
                st.cap_units[motor] = st.contact_units[motor] = st.peak_ff_units[motor] = np.nan
            closing = closed or prev_ff is None or ff[motor] > prev_ff[motor]
            if c[finger] and np.isnan(st.cap_units[motor]) and closing:
                st.contact_units[motor] = float(where[motor])
                st.cap_units[motor] = min(1000.0, float(where[motor]) + margin)
                st.peak_ff_units[motor] = ff[motor]

    def _move_caps(self, change: np.ndarray) -> None:
        """Add ``change`` (6,) to the caps, each kept near its finger's contact position.

        Within ``band_units`` below and ``close_band_units`` above it (and 0..1000); the opposed thumb, the anchor
        the fingers press against, may close fully.
        """
        st, c = self.state, self.config
        pinned = ~np.isnan(st.cap_units)
        upper = np.where(_CLOSE_ONLY_MOTORS, 1000.0, np.minimum(st.contact_units + c.close_band_units, 1000.0))
        moved = np.clip(st.cap_units + change, st.contact_units - c.band_units, upper)
        st.cap_units = np.where(pinned, moved, np.nan)

    def _offset(self, feedforward: np.ndarray, change: np.ndarray) -> None:
        """Add ``change`` (6,) to the offset, kept between -band and full closure."""
        st = self.state
        st.offset_units = np.clip(st.offset_units + change, -self.config.band_units, 1000.0 - feedforward)

    def _update_stiffness(self, reading: TactileReading, c: np.ndarray) -> None:
        prev = self.state.previous
        if prev is None:
            return
        df = reading.normal_force_n - prev.normal_force_n
        dx = reading.indentation_m - prev.indentation_m
        kappa = stiffness(df, dx, c, self.config.min_indentation_change_m)
        if kappa is not None and kappa > 0.0:
            self.state.kappa = kappa


def _motors(values: np.ndarray) -> np.ndarray:
    return np.clip(np.rint(values), 0, 1000).astype(int)


__all__ = [
    "FINGER_MOTOR",
    "CLOSE_ONLY",
    "RegulatorState",
    "TactileConfig",
    "TactileOutput",
    "TactileRegulator",
    "contacts",
    "finger_targets",
    "grasp_force",
    "stable",
    "stiffness",
]
