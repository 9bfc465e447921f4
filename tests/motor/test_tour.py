"""The motor loop alone tours a museum of several rooms (route following through doorways)."""

from __future__ import annotations

import numpy as np

from _motor import drive  # tests/_motor.py (tests/ is on pythonpath)
from berenson.experiments.visit.run import rooms_reached
from berenson.motor.behaviours import BehaviourParams, RouteFollower
from berenson.motor.controller import MotorController, MotorParams
from berenson.world.museum import default_museum
from berenson.world.sim import SimRobot


def _walk(museum, seconds: float, seed: int, **sim) -> np.ndarray:
    params = MotorParams()
    robot = SimRobot(museum, None, rng=seed, **sim)
    ctrl = MotorController(params, route=museum.route, rng=seed)
    xy = drive(robot, ctrl, seconds)
    assert robot.collisions == 0
    return xy


def test_the_default_museum_is_toured_room_by_room() -> None:
    museum = default_museum()
    assert len(museum.rooms) == 3
    for seed in (0, 1):
        xy = _walk(museum, 300.0, seed)
        assert rooms_reached(museum, xy) == [r.name for r in museum.rooms]


def test_route_follower_passes_a_waypoint_it_was_taken_past() -> None:
    w = np.array([[0.0, 0.0], [10.0, 0.0], [10.0, 10.0]])
    rf = RouteFollower(w, BehaviourParams(), 360)
    assert rf.target_heading(-5.0, 0.0) is not None and rf.index == 0  # nearest first
    rf.target_heading(4.0, 0.5)  # on the leg after waypoint 0: going on to waypoint 1
    assert rf.index == 1
    rf.target_heading(4.0, 5.0)  # off the leg: keeps heading for waypoint 1
    assert rf.index == 1


def _two_rooms():
    """Two 8 m x 8 m rooms joined by a 2 m doorway, a clear route through it and back."""
    from berenson.body.robot import Pose
    from berenson.world.museum import Doorway, Museum, Room

    walls = np.array(
        [[0, 0, 16, 0], [16, 0, 16, 8], [16, 8, 0, 8], [0, 8, 0, 0], [8, 0, 8, 3], [8, 5, 8, 8]],
        float,
    )
    west = np.array([[0, 0], [8, 0], [8, 8], [0, 8]], float)
    east = np.array([[8, 0], [16, 0], [16, 8], [8, 8]], float)
    route = [[2, 2], [6.6, 4], [9.4, 4], [14, 2], [14, 6], [9.4, 4], [6.6, 4], [2, 6]]
    return Museum(
        name="two rooms", size_m=(16.0, 8.0), outline=np.array([[0, 0], [16, 0], [16, 8], [0, 8]], float),
        walls=walls, rooms=(Room("west", west), Room("east", east)),
        doorways=(Doorway("door", 8.0, 4.0, 2.0),), artworks=(), obstacles=(),
        route=np.array(route, float), start=Pose(2.0, 4.0, 0.0),
    )  # fmt: skip


def test_a_two_room_museum_is_toured_there_and_back() -> None:
    from berenson.world.route import route_problems

    museum = _two_rooms()
    assert route_problems(museum) == []
    for seed in (0, 1):
        xy = _walk(museum, 150.0, seed, visitors=[])  # nobody standing in the doorway
        assert rooms_reached(museum, xy) == ["west", "east"]
        east = np.flatnonzero(xy[:, 0] > 8.5)
        assert len(east) and (xy[east[0] :, 0] < 7.5).any()  # and came back west
