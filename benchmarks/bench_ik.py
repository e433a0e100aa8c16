"""IK benchmark: praxis DLS vs pink (pin-pink + daqp) on the same targets, warm-started and cold.

Usage: python benchmarks/bench_ik.py [--n 1000] [--side left] [--pink-iterations 100]

Warm: a smooth joint trajectory of n keyframes, FK'd into EE targets; each solve starts from the previous
solution. Cold: n uniformly random reachable targets (FK of random joint angles); ours starts from the
nominal posture with seeded random restarts, pink from the nominal posture. Both stop at the same
tolerance (1e-4 m, 1e-3 rad). Prints median/p95 time per keyframe, success and the time ratio.
"""

from __future__ import annotations

import argparse
import time

import numpy as np
import pinocchio as pin

from praxis_cli.geometry import SE3
from praxis_cli.kinematics import ArmKinematics, IKOptions
from praxis_cli.kinematics.pin_model import arm_model
from praxis_cli.robots import ee_frame_name

OPTIONS = IKOptions()


def smooth_trajectory(kin: ArmKinematics, side: str, n: int) -> np.ndarray:
    lo, hi = kin.limits(side)
    mid, amp = kin.nominal(side), 0.25 * (hi - lo) * 0.5
    t = np.linspace(0.0, 2 * np.pi, n)[:, None]
    q = mid + amp * np.sin(t * np.arange(1, 8)[None, :] * 0.5 + np.arange(7)[None, :])
    return np.clip(q, lo, hi)


def run_ours(kin: ArmKinematics, side: str, targets: list[SE3], warm: bool) -> tuple[np.ndarray, np.ndarray]:
    times, ok, q = [], [], None
    for target in targets:
        t0 = time.perf_counter()
        result = kin.solve_ik(target, side, q if warm else None, OPTIONS)
        times.append(time.perf_counter() - t0)
        ok.append(result.success)
        q = result.q if result.success else q
    return np.array(times), np.array(ok)


def run_pink(side: str, targets: list[SE3], q_start: np.ndarray, warm: bool, max_iterations: int):
    import pink

    model, _ = arm_model(side)
    data = model.createData()
    frame = ee_frame_name(side)
    task = pink.FrameTask(frame, position_cost=1.0, orientation_cost=1.0)
    times, ok, q_prev = [], [], q_start
    for target in targets:
        pin_target = pin.SE3(target.rotation.as_matrix(), target.translation)
        t0 = time.perf_counter()
        conf = pink.Configuration(model, data, q_prev if warm else q_start)
        task.set_target(pin_target)
        success = False
        for _ in range(max_iterations):
            err = conf.get_transform_frame_to_world(frame).actInv(pin_target)
            if (
                np.linalg.norm(err.translation) <= OPTIONS.position_tolerance_m
                and np.linalg.norm(pin.log3(err.rotation)) <= OPTIONS.rotation_tolerance_rad
            ):
                success = True
                break
            try:
                v = pink.solve_ik(conf, [task], 1.0, solver="daqp", damping=1e-12, safety_break=False)
            except pink.exceptions.NoSolutionFound:
                break  # counted as a failure
            conf.integrate_inplace(v, 1.0)
        times.append(time.perf_counter() - t0)
        ok.append(success)
        q_prev = conf.q.copy() if success else q_prev
    return np.array(times), np.array(ok)


def row(name: str, times: np.ndarray, ok: np.ndarray) -> str:
    return (
        f"{name:<16} median {np.median(times) * 1e6:9.1f} us   p95 {np.percentile(times, 95) * 1e6:9.1f} us"
        f"   success {ok.mean() * 100:6.2f} % ({ok.sum()}/{ok.size})"
    )


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--n", type=int, default=1000)
    parser.add_argument("--side", default="left")
    parser.add_argument("--pink-iterations", type=int, default=100)
    args = parser.parse_args()
    kin, side = ArmKinematics(), args.side
    warm_targets = [kin.forward(q, side) for q in smooth_trajectory(kin, side, args.n)]
    lo, hi = kin.limits(side)
    cold_targets = [kin.forward(q, side) for q in np.random.default_rng(7).uniform(lo, hi, size=(args.n, 7))]
    start = smooth_trajectory(kin, side, args.n)[0]
    kin.solve_ik(warm_targets[0], side, start)  # build models outside the timing
    print(
        f"IK benchmark, {side} arm, {args.n} targets each, tolerance "
        f"{OPTIONS.position_tolerance_m} m / {OPTIONS.rotation_tolerance_rad} rad"
    )
    for label, targets, warm in (("warm", warm_targets, True), ("cold", cold_targets, False)):
        ours = _warm_ours(kin, side, targets, start) if warm else run_ours(kin, side, targets, warm)
        theirs = run_pink(side, targets, start if warm else kin.nominal(side), warm, args.pink_iterations)
        print(row(f"ours  {label}", *ours))
        print(row(f"pink  {label}", *theirs))
        print(
            f"{'ratio':<16} pink/ours median time {np.median(theirs[0]) / np.median(ours[0]):.1f}x, "
            f"mean time {theirs[0].mean() / ours[0].mean():.1f}x"
        )


def _warm_ours(kin: ArmKinematics, side: str, targets: list[SE3], start: np.ndarray):
    times, ok, q = [], [], start
    for target in targets:
        t0 = time.perf_counter()
        result = kin.solve_ik(target, side, q, OPTIONS)
        times.append(time.perf_counter() - t0)
        ok.append(result.success)
        q = result.q
    return np.array(times), np.array(ok)


if __name__ == "__main__":
    main()
