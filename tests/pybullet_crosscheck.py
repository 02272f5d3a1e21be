#!/usr/bin/env python3
"""Plays a dammp.joint_trajectory.v1 throw in PyBullet and prints where the ring landed.

An independent check of the `sim` backend: the same URDF, position control of the six
arm joints at the file's rate (240 Hz, PyBullet's default 50 solver iterations, each
joint's force capped at its URDF effort), the ring (a torus of capsules with the file's
radius, tube radius and mass) held by a fixed constraint in the file's grasp
`ring_in_tcp` until `release_step`, then the constraint is removed and both fingers are
driven open at 0.25 m/s. No air drag (PyBullet's default damping of the ring is set to
zero), so the landing compares with `dammp execute --backend sim --drag off`.

The landing is where the ring centre crosses z = peg height (0.1 m) going down,
interpolated linearly between the two bracketing steps.

PyBullet's own C++ warnings go to stdout too: with --json, read each result from the
first `{` of its line.

Agreement with `sim` (no drag), measured on eight built throws to 1.6 and 1.8 m
(`dammp test-throw`): 0.027-0.032 m, mean 0.030 m; PyBullet lands about 2 cm further
and 2.5 cm to the left (its position control targets the next sample, i.e. leads the
plan by one step, while `sim` targets the current one; its fixed constraint is soft).

On planned throws (ten throws of a `dammp plan` dataset, r = 1.09-2.31 m, exported with
`dammp export-trajectory`): 10 of 10 within 0.10 m of `sim` without drag, mean 0.029 m,
largest 0.040 m.

Usage:
    pip install pybullet numpy
    python3 tests/pybullet_crosscheck.py THROW.json [THROW2.json ...] [--json]
"""

import argparse
import json
import math
import os
import sys

PEG_HEIGHT_M = 0.1
FINGER_OPEN_SPEED = 0.25
FINGER_FORCE_N = 200.0
CAPSULE_SEGMENTS = 16
MAX_FLIGHT_S = 3.0


def quat_mul(a, b):
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return (
        aw * bx + ax * bw + ay * bz - az * by,
        aw * by - ax * bz + ay * bw + az * bx,
        aw * bz + ax * by - ay * bx + az * bw,
        aw * bw - ax * bx - ay * by - az * bz,
    )


def make_ring(p, ring, position, orientation):
    """A torus of capsules in the ring frame's x-y plane (normal z), as one body."""
    big, small, mass = ring["radius"], ring["tube_radius"], ring["mass"]
    shapes, positions, orientations, lengths = [], [], [], []
    for i in range(CAPSULE_SEGMENTS):
        a0 = 2 * math.pi * i / CAPSULE_SEGMENTS
        a1 = 2 * math.pi * (i + 1) / CAPSULE_SEGMENTS
        mid = (a0 + a1) / 2
        chord = 2 * big * math.sin((a1 - a0) / 2)
        r_mid = big * math.cos((a1 - a0) / 2)
        # PyBullet capsules run along local z: turn z onto the chord direction.
        tangent_angle = mid + math.pi / 2
        q_z = p.getQuaternionFromEuler([0, math.pi / 2, tangent_angle])
        shapes.append(p.GEOM_CAPSULE)
        positions.append([r_mid * math.cos(mid), r_mid * math.sin(mid), 0.0])
        orientations.append(q_z)
        lengths.append(chord)
    collision = p.createCollisionShapeArray(
        shapeTypes=shapes,
        radii=[small] * CAPSULE_SEGMENTS,
        lengths=lengths,
        collisionFramePositions=positions,
        collisionFrameOrientations=orientations,
    )
    body = p.createMultiBody(
        baseMass=mass,
        baseCollisionShapeIndex=collision,
        basePosition=position,
        baseOrientation=orientation,
    )
    # Torus inertia about its centre: I_z = m (R^2 + 3/4 r^2), I_x = I_y = m (R^2/2 + 5/8 r^2).
    i_xy = mass * (0.5 * big * big + 0.625 * small * small)
    i_z = mass * (big * big + 0.75 * small * small)
    p.changeDynamics(
        body, -1, localInertiaDiagonal=[i_xy, i_xy, i_z], linearDamping=0.0, angularDamping=0.0
    )
    return body


def play(p, throw, repo_root):
    p.resetSimulation()
    p.setGravity(0, 0, -9.81)
    rate = throw["rate_hz"]
    p.setTimeStep(1.0 / rate)
    base = throw["base_in_world"]
    robot = p.loadURDF(
        os.path.join(repo_root, throw["robot"]),
        basePosition=base["xyz"],
        baseOrientation=base["quaternion_xyzw"],
        useFixedBase=True,
        flags=p.URDF_USE_INERTIA_FROM_FILE,
    )
    index = {}
    efforts = {}
    for j in range(p.getNumJoints(robot)):
        info = p.getJointInfo(robot, j)
        index[info[1].decode()] = j
        index["link:" + info[12].decode()] = j
        efforts[info[1].decode()] = info[10]
    arm = [index[n] for n in throw["joint_names"]]
    forces = [efforts[n] for n in throw["joint_names"]]
    fingers = [index[n] for n in ("gripper1_axis", "gripper2_axis")]
    q, qd = throw["positions"], throw["velocities"]
    for j, value in zip(arm, q[0]):
        p.resetJointState(robot, j, value, 0.0)
    for f in fingers:
        p.resetJointState(robot, f, 0.0, 0.0)
        p.setJointMotorControl2(robot, f, p.POSITION_CONTROL, targetPosition=0.0, force=FINGER_FORCE_N)
    tcp_link = index["link:" + throw["tcp"]["link"]]
    # The tcp link has no <inertial>; PyBullet would give it 1 kg. Make it massless in
    # effect (it is a frame, not a body).
    p.changeDynamics(robot, tcp_link, mass=1e-6, localInertiaDiagonal=[1e-9, 1e-9, 1e-9])
    state = p.getLinkState(robot, tcp_link, computeForwardKinematics=True)
    tcp_pos, tcp_orn = state[4], state[5]  # URDF link frame of the TCP
    grasp = throw["ring_in_tcp"]
    ring_pos, ring_orn = p.multiplyTransforms(tcp_pos, tcp_orn, grasp["xyz"], grasp["quaternion_xyzw"])
    ring = make_ring(p, throw["ring"], ring_pos, ring_orn)
    for link in range(-1, p.getNumJoints(robot)):
        p.setCollisionFilterPair(robot, ring, link, -1, 0)
    # Constraint frames are relative to the links' centres of mass: the tcp link has no
    # inertial (its COM frame is its URDF frame) and the ring's COM is its centre.
    constraint = p.createConstraint(
        robot, tcp_link, ring, -1, p.JOINT_FIXED, [0, 0, 0],
        parentFramePosition=grasp["xyz"],
        childFramePosition=[0, 0, 0],
        parentFrameOrientation=grasp["quaternion_xyzw"],
        childFrameOrientation=[0, 0, 0, 1],
    )
    p.changeConstraint(constraint, maxForce=1e4)
    release = throw["release_step"]
    n = len(q)
    path = []
    release_state = None
    max_steps = release + int(MAX_FLIGHT_S * rate)
    for k in range(max_steps):
        if k + 1 < n:
            target_q, target_qd = q[k + 1], qd[k + 1]
        else:
            target_q, target_qd = q[n - 1], [0.0] * 6
        p.setJointMotorControlArray(
            robot, arm, p.POSITION_CONTROL,
            targetPositions=target_q, targetVelocities=target_qd, forces=forces,
        )
        if k == release:
            p.removeConstraint(constraint)
            for link in range(-1, p.getNumJoints(robot)):
                p.setCollisionFilterPair(robot, ring, link, -1, 1)
            for f in fingers:
                p.setJointMotorControl2(
                    robot, f, p.VELOCITY_CONTROL, targetVelocity=FINGER_OPEN_SPEED, force=FINGER_FORCE_N
                )
            pos, _ = p.getBasePositionAndOrientation(ring)
            lin, ang = p.getBaseVelocity(ring)
            release_state = {"position": pos, "velocity": lin, "angular_velocity": ang}
            path.append(pos)
        p.stepSimulation()
        if k >= release:
            pos, _ = p.getBasePositionAndOrientation(ring)
            path.append(pos)
            a, b = path[-2], path[-1]
            if a[2] >= PEG_HEIGHT_M > b[2]:
                f = (a[2] - PEG_HEIGHT_M) / (a[2] - b[2])
                landing = [a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1])]
                return {"landing": landing, "target": throw["target"], "release": release_state}
    return {"landing": None, "target": throw["target"], "release": release_state}


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("throws", nargs="+", help="dammp.joint_trajectory.v1 files")
    parser.add_argument("--json", action="store_true", help="one JSON object per throw")
    parser.add_argument(
        "--repo", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."),
        help="repository root the file's `robot` path is relative to",
    )
    args = parser.parse_args()
    try:
        import pybullet as p
    except ImportError:
        sys.exit("pybullet is not installed: pip install pybullet")
    p.connect(p.DIRECT)
    p.setPhysicsEngineParameter(numSolverIterations=50)
    for path in args.throws:
        with open(path) as f:
            throw = json.load(f)
        if throw.get("format") != "dammp.joint_trajectory.v1":
            sys.exit(f"{path}: not a dammp.joint_trajectory.v1 file")
        result = play(p, throw, args.repo)
        result["file"] = path
        if args.json:
            print(json.dumps(result))
        else:
            land = result["landing"]
            text = "no landing" if land is None else f"landed at [{land[0]:.4f}, {land[1]:.4f}] m"
            print(f"{path}: {text}, target {throw['target']}")


if __name__ == "__main__":
    main()
