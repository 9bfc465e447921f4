"""Berenson visits the museum: teaching phase, then the closed-loop visit (MODEL sections 5, 6).

Teaching: for each artwork a visitor gives a judgement; the robot is centred on the artwork
(as the mediator's joystick does) from a few distances and side offsets, and the brain learns
each view with that value (learning-mode vigilance). Visiting: the robot walks alone: camera
-> brain (test-mode vigilance, 15 Hz) -> appreciation input and feeling; range sensors,
compass and odometry -> the heading field's other behaviours (10 Hz motor loop); the head
shows the integrated feeling, sent to the SSC-32 when one is plugged in.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from dataclasses import field as dc_field
from typing import Any

import numpy as np

from berenson._rng import RngLike, as_generator, child_generators
from berenson.body.head import EXPRESSIONS, Head, HeadParams
from berenson.body.robot import Pose
from berenson.body.ssc32 import HeadOutput
from berenson.experiments.visit.observers import ObserverParams
from berenson.motor.controller import MotorController, MotorParams

LABELS = ("positive", "negative", "neutral", "surprise")


@dataclass(frozen=True)
class VisitParams:
    """The teaching and visiting phases and what is measured.

    Attributes
    ----------
    visit_s : simulated duration of the visiting phase.
    vision_hz : camera frames processed per second (seeds: 15-20).
    teach_distances_m, teach_offsets_m : where the robot is centred on each artwork to learn
        (every focus point of the image gets the artwork's value, as in the seeds).
    far_teach_distances_m : further distances the robot is also centred on each artwork
        from, learning only the focus points that lie on the artwork (the mediator points it
        out; the walls and floor around it, most of a far view, are not given its value).
        The route passes 4-8 m from the artworks, where views learned from 1.5-3 m alone are
        recognised at chance. Empty = off (before issue 13's fifth pass).
    near_m : "near an artwork" for the approach ratio (issue: 2 m).
    fill_fraction : an artwork "fills the view" above this share of the frame.
    sample_hz : rate of the ground-truth samples behind the metrics.
    snapshots : camera snapshots kept for the report.
    neutral_views : views with no artwork (walls, floor, benches) the operator teaches as
        neutral (MODEL section 3: "the operator can speed the neutral association up").
    neutral_views_at : where those views are taken: ``"rooms"`` (default since issue 13)
        = anywhere in the museum's rooms, each room in turn, so a change of route does not
        change what the robot learns; ``"route"`` = near the route's waypoints (before).
    habituation : stop in front of liked artworks for a while (the seeds' future work; on by
        default since issue 13: it helps the robot move on through the museum).
    observers : the simulated visitors who watch the visit (readability, RO-MAN Table V).
    brain_model : the brain's read-out, ``"nm"`` (normalisation + competition, the seeds'
        new model) or ``"om"`` (old model).
    """

    visit_s: float = 360.0
    vision_hz: float = 15.0
    teach_distances_m: tuple[float, ...] = (1.5, 2.25, 3.0)
    teach_offsets_m: tuple[float, ...] = (-0.4, 0.0, 0.4)
    far_teach_distances_m: tuple[float, ...] = (4.5, 6.0)
    near_m: float = 2.0
    fill_fraction: float = 0.2
    sample_hz: float = 5.0
    snapshots: int = 6
    neutral_views: int = 16
    neutral_views_at: str = "rooms"
    motor: MotorParams = dc_field(default_factory=MotorParams)
    head: HeadParams = dc_field(default_factory=HeadParams)
    habituation: bool = True
    observers: ObserverParams = dc_field(default_factory=ObserverParams)
    brain_model: str = "nm"

    def __post_init__(self) -> None:
        if self.brain_model not in ("nm", "om"):
            raise ValueError("brain_model must be 'nm' or 'om'")
        if self.neutral_views_at not in ("rooms", "route"):
            raise ValueError("neutral_views_at must be 'rooms' or 'route'")
        for name in ("visit_s", "vision_hz", "near_m", "sample_hz"):
            v = getattr(self, name)
            if not (math.isfinite(v) and v > 0):
                raise ValueError(f"{name} must be > 0")
        if not 0 < self.fill_fraction < 1:
            raise ValueError("fill_fraction must be in (0, 1)")
        if not self.teach_distances_m or any(d <= 0.5 for d in self.teach_distances_m):
            raise ValueError("teach_distances_m must be non-empty, each > 0.5 m")
        if any(not (math.isfinite(d) and d > 0.5) for d in self.far_teach_distances_m):
            raise ValueError("far_teach_distances_m must each be > 0.5 m")
        if self.neutral_views < 0:
            raise ValueError("neutral_views must be >= 0")
        if self.snapshots < 0:
            raise ValueError("snapshots must be >= 0")

    def motor_params(self) -> MotorParams:
        """Motor parameters with the habituation switch applied."""
        from dataclasses import replace

        if self.habituation == self.motor.habituation.enabled:
            return self.motor
        hab = replace(self.motor.habituation, enabled=self.habituation)
        return replace(self.motor, habituation=hab)


@dataclass
class VisitResult:
    """Everything a visit produced (metrics in ``summary``; arrays for the report)."""

    summary: dict[str, Any]
    taught: dict[str, str]
    learned: dict[str, str]
    trajectory: np.ndarray
    timeline: dict[str, np.ndarray]
    snapshots: list[dict[str, Any]]
    museum: Any


# --------------------------------------------------------------------------------- teaching


def teaching_judgements(museum: Any, rng: RngLike = None) -> dict[str, str]:
    """One visitor's judgement (positive / negative) of every artwork of the museum."""
    from berenson.world.visitors import draw_taste, make_visitors

    g = as_generator(rng)
    taste = draw_taste(museum, g)
    visitors = make_visitors(museum, len(museum.artworks), g, taste=taste, prefix="teacher")
    return {a.id: v.judge(a.id) for a, v in zip(museum.artworks, visitors, strict=True)}


def _teaching_poses(
    museum: Any, artwork: Any, params: VisitParams, distances_m: Sequence[float] | None = None
) -> list[Pose]:
    """Poses in front of ``artwork``, each turned so the artwork is centred (the joystick),
    at ``distances_m`` (default ``params.teach_distances_m``)."""
    side = np.array([-artwork.normal[1], artwork.normal[0]])
    poses = []
    for d in params.teach_distances_m if distances_m is None else distances_m:
        for off in params.teach_offsets_m:
            p = artwork.centre_xy + d * artwork.normal + off * side
            c = artwork.centre_xy - p
            pose = Pose(float(p[0]), float(p[1]), math.atan2(c[1], c[0]))
            try:
                museum.check_pose(pose)
            except Exception:  # noqa: BLE001 - a pose inside a wall is just skipped
                continue
            poses.append(pose)
    return poses


def teach(
    brain: Any, museum: Any, judgements: dict[str, str], params: VisitParams, rng: RngLike = None
) -> int:
    """Learn every judged artwork from its teaching poses; return the number of views learned."""
    from berenson.world.camera import get_camera
    from berenson.world.sim import SimParams

    g = as_generator(rng)
    cam = get_camera(museum, SimParams().camera)
    n = 0
    for k, a in enumerate(museum.artworks):
        if a.id not in judgements:
            continue
        value = judgements[a.id]
        for pose in _teaching_poses(museum, a, params):
            frame = cam.frame(pose, rng=g)
            truth = [t for t in frame.truth if t.artwork_id == a.id]
            centre = truth[0].centre_px if truth else None
            brain.learn(frame.image, value, centre=centre)
            n += 1
        for pose in _teaching_poses(museum, a, params, params.far_teach_distances_m):
            n += _learn_on_artwork(brain, cam.frame(pose, rng=g), k, a.id, value)
    tries = 0
    taught_neutral = 0
    max_tries = 20 * params.neutral_views
    where = neutral_view_places(museum, params.neutral_views_at)
    while taught_neutral < params.neutral_views and where and tries < max_tries:
        tries += 1
        x, y = _neutral_view_place(where, taught_neutral, params.neutral_views_at, g)
        pose = Pose(float(x), float(y), float(g.uniform(-math.pi, math.pi)))
        try:
            museum.check_pose(pose)
        except Exception:  # noqa: BLE001
            continue
        frame = cam.frame(pose, rng=g)
        if any(t.fraction_of_view > 0.002 for t in frame.truth):
            continue
        brain.learn(frame.image, "neutral")
        taught_neutral += 1
        n += 1
    return n


def _learn_on_artwork(brain: Any, frame: Any, k: int, artwork_id: str, value: str) -> int:
    """Learn only the focus points of ``frame`` that lie on artwork ``k``; 1 if any did."""
    truth = [t for t in frame.truth if t.artwork_id == artwork_id]
    if not truth:
        return 0
    views = brain.frontend.extract(frame.image, learning=True)
    on = _points_on(views, frame.artwork_index, k)
    if not on.any():
        return 0
    brain.learn_views(views.subset(on), brain.label_index(value), truth[0].centre_px)
    return 1


def _points_on(views: Any, artwork_index: np.ndarray, k: int) -> np.ndarray:
    """Which focus points of ``views`` lie on artwork ``k`` of the frame's index image."""
    h, w = artwork_index.shape
    xy = np.rint(views.points / views.scale[None, :]).astype(np.intp)
    x = np.clip(xy[:, 0], 0, w - 1)
    y = np.clip(xy[:, 1], 0, h - 1)
    return artwork_index[y, x] == k


def neutral_view_places(museum: Any, at: str) -> list[np.ndarray]:
    """Where neutral views may be taken: the route's waypoints (``at="route"``) or the
    museum's room polygons (``"rooms"``; the outline when it has no rooms)."""
    if at == "route":
        route = np.asarray(museum.route, dtype=float).reshape(-1, 2)
        return [route] if len(route) else []
    if museum.rooms:
        return [np.asarray(r.polygon, dtype=float) for r in museum.rooms]
    return [np.asarray(museum.outline, dtype=float)]


def _neutral_view_place(
    where: list[np.ndarray], k: int, at: str, g: np.random.Generator
) -> tuple[float, float]:
    """A candidate place for the ``k``-th neutral view (checked by the caller)."""
    from berenson.world.geometry import points_in_polygon

    if at == "route":
        route = where[0]
        x, y = route[int(g.integers(len(route)))] + g.normal(0.0, 0.5, 2)
        return float(x), float(y)
    poly = where[k % len(where)]  # each room in turn
    lo, hi = poly.min(axis=0), poly.max(axis=0)
    for _ in range(50):  # a point of the bounding box inside the polygon
        p = g.uniform(lo, hi)
        if points_in_polygon(p[None, :], poly)[0]:
            break
    return float(p[0]), float(p[1])


def learned_values(brain: Any, museum: Any, rng: RngLike = None) -> dict[str, str]:
    """What the robot answers for each artwork seen centred from 2 m (the map's colours)."""
    from berenson.world.camera import get_camera
    from berenson.world.sim import SimParams

    g = as_generator(rng)
    cam = get_camera(museum, SimParams().camera)
    out = {}
    for a in museum.artworks:
        pose = a.viewing_pose(2.0)
        try:
            museum.check_pose(pose)
        except Exception:  # noqa: BLE001
            pose = a.viewing_pose(2.5)
        ans = brain.answer(cam.render(pose, rng=g))
        out[a.id] = ans.label or "neutral"
    return out


#: What the approach ratio means, printed beside it.
APPROACH_RATIO_DEFINITION = (
    "(seconds within {near_m:g} m facing liked artworks + 1) / (the same for disliked + 1): "
    "1.0 = no preference shown, 2 = twice as long at liked ones, below 1 = drawn to disliked ones"
)


def rooms_reached(museum: Any, xy_m: np.ndarray) -> list[str]:
    """Names of the rooms the path ``(T, 2)`` entered, in the museum's order."""
    from berenson.world.geometry import points_in_polygon

    xy = np.asarray(xy_m, dtype=float).reshape(-1, 2)
    return [r.name for r in museum.rooms if len(xy) and points_in_polygon(xy, r.polygon).any()]


# --------------------------------------------------------------------------------- geometry


def _facing_near(museum: Any, pose: Pose, near_m: float, fov_deg: float = 60.0) -> list[str]:
    """Artworks within ``near_m`` whose centre is in the camera's field of view, seen from the front."""
    out = []
    for a in museum.artworks:
        d = a.centre_xy - np.array([pose.x_m, pose.y_m])
        dist = float(np.hypot(*d))
        if dist > near_m:
            continue
        if float(np.dot(-d, a.normal)) <= 0:  # behind the artwork's face
            continue
        bearing = math.atan2(d[1], d[0]) - pose.theta_rad
        bearing = (bearing + math.pi) % (2 * math.pi) - math.pi
        if abs(bearing) <= math.radians(fov_deg / 2):
            out.append(a.id)
    return out


# --------------------------------------------------------------------------------- visit


def run_visit(
    params: VisitParams = VisitParams(),
    *,
    museum: Any = None,
    rng: RngLike = 0,
    head_port: str | None = None,
    warn: Callable[[str], None] | None = None,
    progress: Callable[[float], None] | None = None,
    start: Pose | None = None,
    judgements: dict[str, str] | None = None,
    observer: Any = None,
    teacher: Any = None,
) -> VisitResult:
    """Teach, then visit; return the metrics and the records for the report.

    ``rng`` seeds everything (same seed, same visit). ``head_port`` names an SSC-32 serial
    port; when it is missing or lost, ``warn`` gets one line and the simulated head goes on.
    ``progress`` is called with the simulated time now and then. ``start`` overrides the
    museum's start pose; ``judgements`` (artwork id -> value) replaces the visitors' ones.
    ``observer`` watches and steers the loop (the live dashboard, the video recorder; see
    :mod:`berenson.live.observer`): ``on_start(museum, learned)``, ``on_vision(t, image,
    answer, head, robot)`` returning the values to teach on that image now (the mediator's
    buttons), ``joystick()`` -> JoystickCommand or None (the manual control of the field)
    and ``on_motor(t, output, robot)`` after each motor tick (which may pause the loop).
    ``teacher`` None is the two-button mouse (the judgements teach); a
    :class:`berenson.social.teacher.FaceTeacher` reads each visitor's face instead and its
    readings teach (the metrics stay against what the visitors meant).
    """
    from berenson.brain import Brain, BrainParams
    from berenson.world.museum import default_museum
    from berenson.world.sim import SimRobot

    t_wall = time.perf_counter()
    g_museum, g_judge, g_teach, g_robot, g_motor, g_learned, g_obs = child_generators(rng, 7)
    if museum is None:
        museum = default_museum()
    if not museum.artworks:
        from berenson.errors import BerensonError

        raise BerensonError("the museum has no artworks to teach", path=museum.source or None)
    if judgements is None:
        judgements = teaching_judgements(museum, g_judge)
    brain = Brain(BrainParams(model=params.brain_model), labels=LABELS)  # type: ignore[arg-type]
    signal = judgements if teacher is None else teacher.readings(judgements)
    n_views = teach(brain, museum, signal, params, g_teach)
    learned = learned_values(brain, museum, g_learned)
    t_teach = time.perf_counter() - t_wall
    if observer is not None:
        observer.on_start(museum, learned)

    robot = SimRobot(museum, start, rng=g_robot)
    motor_p = params.motor_params()
    ctrl = MotorController(motor_p, route=museum.route, rng=g_motor)
    head = Head(params.head, labels=LABELS)
    out = HeadOutput(head_port, warn=warn, min_us=params.head.min_us, max_us=params.head.max_us)
    out.move(0.0, head.servo_command(), time_ms=int(params.head.transition_s * 1000))
    robot.set_expression(head.expression, head.servo_command())

    cpu0 = time.process_time()
    dt_m = motor_p.dt_s
    dt_v = 1.0 / params.vision_hz
    dt_s = 1.0 / params.sample_hz
    next_m = next_v = next_s = 0.0
    last_v = 0.0
    t = 0.0
    snap_times = (
        list(np.linspace(params.visit_s * 0.1, params.visit_s * 0.95, params.snapshots))
        if params.snapshots
        else []
    )
    tl: dict[str, list] = {
        k: []
        for k in (
            "t_s",
            "expression",
            "phase",
            "linear_m_s",
            "angular_rad_s",
            "heading_rad",
            "activity",
            "habituating",
            "x_m",
            "y_m",
        )
    }
    near_s = {a.id: 0.0 for a in museum.artworks}
    agree = agree_learned = fill_frames = doubt_frames = agree_doubtful = 0
    snapshots: list[dict[str, Any]] = []
    eps = 1e-9
    n_vision = 0
    truth_now: tuple[float, list] = (-1.0, [])
    while t < params.visit_s - eps:
        if next_v <= t + eps:
            if next_s <= t + eps and _facing_near(museum, robot.pose, 4.0):
                # the metrics sample below needs the ground truth of this very view: one render
                frame = robot.read_camera_frame()
                img, truth_now = frame.image, (t, frame.truth)
            else:
                img = robot.read_camera()
            ans = brain.answer(img)
            n_vision += 1
            heading = robot.read_compass()
            dtv = t - last_v if t > 0 else dt_v
            last_v = t
            if ans.label is not None and ans.position is not None:
                # Pull = share of all focus points voting for the winning value: a lone
                # recognised view (feeling share 1) must not pull as hard as a whole artwork.
                labels_k = np.asarray(ans.point_labels)
                strength = float(np.mean(labels_k == ans.label_index)) if labels_k.size else 0.0
                other = _other_object_px(brain, ans) if ans.label == "negative" else None
                ctrl.observe(heading, ans.position[0], ans.label, strength, dtv, other_px=other)
            else:
                ctrl.appreciation.decay(dtv)
            seen = ans.label is not None
            if head.update(
                ans.feeling if seen else None, dtv, ambiguity=ans.ambiguity if seen else None
            ):
                out.move(t, head.servo_command(), time_ms=int(params.head.transition_s * 1000))
                robot.set_expression(head.expression, head.servo_command())
            if snap_times and t >= snap_times[0]:
                snap_times.pop(0)
                snapshots.append(_snapshot(t, img, ans, head, robot))
            if observer is not None:
                for label in observer.on_vision(t, img, ans, head, robot):
                    brain.learn(img, label)
            next_v += dt_v
        if next_m <= t + eps:
            odo = robot.read_odometry()
            res = ctrl.step(
                heading_rad=robot.read_compass(), x_m=odo.x_m, y_m=odo.y_m, scan=robot.read_ranges(),
                joystick=None if observer is None else observer.joystick(),
            )  # fmt: skip
            robot.command(res.linear_m_s, res.angular_rad_s)
            tl["t_s"].append(t)
            tl["expression"].append(EXPRESSIONS.index(head.expression))
            tl["phase"].append(res.phase)
            tl["linear_m_s"].append(res.linear_m_s)
            tl["angular_rad_s"].append(res.angular_rad_s)
            tl["heading_rad"].append(robot.pose.theta_rad)
            tl["activity"].append(
                res.activity.reshape(-1, 5).mean(axis=1)
                if res.activity.size % 5 == 0
                else res.activity
            )
            tl["habituating"].append(res.habituating)
            tl["x_m"].append(robot.pose.x_m)
            tl["y_m"].append(robot.pose.y_m)
            if observer is not None:
                observer.on_motor(t, res, robot)
            next_m += dt_m
        if next_s <= t + eps:
            facing = _facing_near(museum, robot.pose, params.near_m)
            for aid in facing:
                near_s[aid] += dt_s
            # Ground truth is costly: ask only when something may fill the view (the vision
            # frame of this instant already asked, and rendered it).
            if truth_now[0] == t:
                truth = truth_now[1]
            elif _facing_near(museum, robot.pose, 4.0):
                truth = robot.ground_truth()
            else:
                truth = []
            if (
                truth
                and truth[0].fraction_of_view >= params.fill_fraction
                and truth[0].artwork_id in judgements
            ):
                fill_frames += 1
                ok = head.value == judgements[truth[0].artwork_id]
                agree += ok
                agree_learned += head.value == learned.get(truth[0].artwork_id)
                doubt_frames += head.doubtful
                agree_doubtful += ok and head.doubtful
            next_s += dt_s
            if progress is not None:
                progress(t)
        t_next = min(next_v, next_m, next_s, params.visit_s)
        robot.step(max(t_next - t, eps))
        t = t_next
    out.close()
    visit_cpu = time.process_time() - cpu0
    wall = time.perf_counter() - t_wall
    liked = sum(near_s[a] for a, v in judgements.items() if v == "positive")
    disliked = sum(near_s[a] for a, v in judgements.items() if v == "negative")
    # The same against what the robot learned (separates the loop from recognition errors).
    liked_l = sum(near_s[a] for a, v in learned.items() if v == "positive")
    disliked_l = sum(near_s[a] for a, v in learned.items() if v == "negative")
    traj = robot.trajectory
    distance = float(np.hypot(*np.diff(traj[:, :2], axis=0).T).sum()) if len(traj) > 1 else 0.0
    neutral = sum(near_s[a] for a, v in learned.items() if v not in ("positive", "negative"))
    rooms = [r.name for r in museum.rooms]
    tl_xy = np.stack([np.asarray(tl["x_m"]), np.asarray(tl["y_m"])], axis=1)
    reached = rooms_reached(museum, tl_xy)
    timeline = {
        k: (np.array(v) if k != "activity" else np.array(v, dtype=np.float32))
        for k, v in tl.items()
    }
    from berenson.experiments.visit.observers import observe

    watchers = observe(museum, judgements, t_s=timeline["t_s"], xy_m=tl_xy,
                       theta_rad=timeline["heading_rad"], expression=timeline["expression"],
                       params=params.observers, rng=g_obs)  # fmt: skip
    summary: dict[str, Any] = {
        "approach_ratio": (liked + 1.0) / (disliked + 1.0),
        "approach_ratio_definition": APPROACH_RATIO_DEFINITION.format(near_m=params.near_m),
        "rooms": rooms,
        "rooms_reached": reached,
        "rooms_reached_share": len(reached) / len(rooms) if rooms else None,
        "time_near_neutral_s": neutral,
        "readability": watchers.summary([a.id for a in museum.artworks]),
        "brain_model": params.brain_model,
        "time_near_liked_s": liked,
        "time_near_disliked_s": disliked,
        "expression_agreement": agree / fill_frames if fill_frames else None,
        "agreement_frames": fill_frames,
        "approach_ratio_learned": (liked_l + 1.0) / (disliked_l + 1.0),
        "expression_agreement_learned": agree_learned / fill_frames if fill_frames else None,
        # The face's doubt (ambiguous views, shown with --show-doubt) against its errors.
        "doubt_frames": doubt_frames,
        "expression_agreement_doubtful": agree_doubtful / doubt_frames if doubt_frames else None,
        "expression_agreement_clear": (
            (agree - agree_doubtful) / (fill_frames - doubt_frames)
            if fill_frames > doubt_frames
            else None
        ),
        "show_doubt": params.head.show_doubt,
        "collisions": int(robot.collisions),
        "distance_m": distance,
        "time_near_s": near_s,
        "visit_s": params.visit_s,
        "near_m": params.near_m,
        "fill_fraction": params.fill_fraction,
        "vision_hz": params.vision_hz,
        "vision_frames": n_vision,
        "habituation": params.habituation,
        "habituation_stops": ctrl.stops,
        "habituation_releases": ctrl.releases,
        "unblocks": ctrl.unblocks,
        "far_teach_distances_m": list(params.far_teach_distances_m),
        "unblock_s": motor_p.unblock_s,
        "stop_release_attraction": motor_p.habituation.release_attraction,
        "stop_liked_share_min": motor_p.habituation.liked_share_min,
        "route_detours": ctrl.route.detours,
        "route_skips": ctrl.route.skips,
        "behaviours_off": _behaviours_off(params.motor),
        "taught_views": n_views,
        "taught": judgements,
        **({"teacher": "mouse"} if teacher is None else {**teacher.summary(), "face_read": signal}),
        "learned": learned,
        "learned_agrees_with_taught": float(
            np.mean([learned[a] == v for a, v in judgements.items()])
        ),
        "expressions_shown": {
            e: int(np.sum(np.array(tl["expression"]) == i)) for i, e in enumerate(EXPRESSIONS)
        },
        "head": "simulated" if out.simulated else f"SSC-32 on {head_port}",
        "head_messages": out.messages,
        "teaching_wall_s": t_teach,
        "wall_s": wall,
        "realtime_factor": params.visit_s / max(wall - t_teach, 1e-9),
        "visit_cpu_s": visit_cpu,
        "realtime_factor_cpu": params.visit_s / max(visit_cpu, 1e-9),
    }
    return VisitResult(summary, judgements, learned, traj, timeline, snapshots, museum)


def _other_object_px(brain: Any, ans: Any) -> float | None:
    """Column of the best other object in view when the winner is negative: the strongest
    positive place of the competition field, else the strongest neutral one (None if none)."""
    comp = np.asarray(ans.competition)
    for value in ("positive", "neutral"):
        if value not in LABELS:
            continue
        row = comp[LABELS.index(value)]
        if row.size and float(row.max()) > 0:
            return float(brain.code_x.to_px(int(np.argmax(row))))
    return None


def _snapshot(t: float, img: np.ndarray, ans: Any, head: Head, robot: Any) -> dict[str, Any]:
    return {
        "t_s": float(t),
        "image": img.copy(),
        "points": np.asarray(ans.points, dtype=float).copy(),
        "point_labels": [LABELS[i] if i >= 0 else None for i in np.asarray(ans.point_labels)],
        "winner": ans.position,
        "label": ans.label,
        "expression": head.expression,
        "face_us": dict(head.dof_positions()),
        "pose": robot.pose,
    }


def _behaviours_off(motor: MotorParams) -> list[str]:
    off = []
    if motor.behaviours.appreciation_gain == 0:
        off.append("appreciation")
    if not motor.use_route:
        off.append("route")
    if not motor.use_exploration:
        off.append("exploration")
    return off


# ------------------------------------------------------------------------------ many seeds

#: Aims of issue 13 for every visit of the default length (with every room and 0 collisions).
AIM_APPROACH_RATIO = 2.0
AIM_FACE_AGREEMENT = 0.8
AIMS_IN_WORDS = (
    f"every room reached, 0 collisions, approach ratio >= {AIM_APPROACH_RATIO:g}, "
    f"face agreement >= {100 * AIM_FACE_AGREEMENT:.0f} %"
)

#: Per-seed columns of :func:`summarise_visits` (CSV order).
SEED_COLUMNS = (
    "seed", "rooms_reached_share", "approach_ratio", "time_near_liked_s", "time_near_disliked_s",
    "time_near_neutral_s", "expression_agreement", "agreement_frames", "collisions",
    "distance_m", "observations", "observations_right", "learned_agrees_with_taught",
    "realtime_factor_cpu", "meets_every_aim",
)  # fmt: skip


def meets_every_aim(summary: dict[str, Any]) -> bool:
    """Whether one visit meets every aim of :data:`AIMS_IN_WORDS`."""
    face = summary.get("expression_agreement")
    return bool(
        summary.get("rooms_reached_share") == 1.0
        and summary["collisions"] == 0
        and summary["approach_ratio"] >= AIM_APPROACH_RATIO
        and face is not None
        and face >= AIM_FACE_AGREEMENT
    )


def wilson_interval(k: int, n: int, *, z: float = 1.959964) -> tuple[float, float]:
    """Wilson score interval of a success rate ``k / n`` (95 % by default).

    The visits of different seeds are independent draws of the same visit, so the share of
    them that meets the aims estimates a rate; 16 visits pin it down only loosely.
    """
    if not 0 <= k <= n or n <= 0:
        raise ValueError(f"need 0 <= k <= n and n > 0, got k={k}, n={n}")
    p = k / n
    den = 1.0 + z * z / n
    centre = (p + z * z / (2 * n)) / den
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / den
    return max(0.0, centre - half), min(1.0, centre + half)


def _seed_value(d: dict[str, Any], k: str) -> Any:
    """A per-seed column (None for the figures a summary lacks: older or hand-made ones)."""
    if k == "observations":
        return d["readability"]["observations"] if "readability" in d else None
    if k == "observations_right":
        return d["readability"]["right"] if "readability" in d else None
    if k == "meets_every_aim":
        return meets_every_aim(d)
    return d.get(k)


def summarise_visits(summaries: Sequence[dict[str, Any]], seeds: Sequence[int]) -> dict[str, Any]:
    """Across-seed figures of several visits (one ``summary`` per seed).

    A single visit sees few frames filled by an artwork (3 to 250 in 3 minutes), so besides the
    per-seed rows this pools the frames: ``expression_agreement_pooled`` is agreeing frames over
    all filled frames, ``approach_ratio_pooled`` the total time near liked over near disliked
    artworks (each plus 1 s, as per seed). The face's doubt is pooled the same way
    (``doubt_frames``, ``expression_agreement_doubtful_pooled`` / ``_clear_pooled``).
    """
    if len(summaries) != len(seeds) or not summaries:
        raise ValueError("one summary per seed, at least one")
    rows = [
        {"seed": int(s), **{k: _seed_value(d, k) for k in SEED_COLUMNS[1:]}}
        for s, d in zip(seeds, summaries, strict=True)
    ]
    frames = sum(int(d["agreement_frames"]) for d in summaries)
    agreeing = sum((d["expression_agreement"] or 0.0) * d["agreement_frames"] for d in summaries)
    liked = sum(d["time_near_liked_s"] for d in summaries)
    disliked = sum(d["time_near_disliked_s"] for d in summaries)
    ratios = np.array([d["approach_ratio"] for d in summaries])
    doubt = sum(int(d.get("doubt_frames", 0)) for d in summaries)
    doubt_agreeing = sum(
        round((d.get("expression_agreement_doubtful") or 0.0) * d.get("doubt_frames", 0))
        for d in summaries
    )
    agreeing_n = round(agreeing)
    from berenson.experiments.visit.observers import pool_table5

    watched = [d["readability"] for d in summaries if "readability" in d]
    obs = sum(r["observations"] for r in watched)
    obs_right = sum(r["right"] for r in watched)
    shares = [
        d["rooms_reached_share"] for d in summaries if d.get("rooms_reached_share") is not None
    ]
    every_aim = sum(meets_every_aim(d) for d in summaries)
    return {
        "seeds": [int(s) for s in seeds],
        "visits_meeting_every_aim": int(every_aim),
        "every_aim_rate": every_aim / len(summaries),
        "every_aim_rate_ci95": list(wilson_interval(every_aim, len(summaries))),
        "aims": AIMS_IN_WORDS,
        "visits_reaching_every_room": int(sum(s_ == 1.0 for s_ in shares)),
        "rooms_reached_share_mean": float(np.mean(shares)) if shares else None,
        "table5": pool_table5([r["table5"] for r in watched]),
        "observations": obs,
        "observations_right": obs_right,
        "readability_rate": obs_right / obs if obs else None,
        "approach_ratio_definition": summaries[0].get("approach_ratio_definition", ""),
        "per_seed": rows,
        "approach_ratio_pooled": (liked + 1.0) / (disliked + 1.0),
        "approach_ratio_median": float(np.median(ratios)),
        "approach_ratio_min": float(ratios.min()),
        "seeds_with_approach_ratio_above_1": int(np.sum(ratios > 1.0)),
        "time_near_liked_s": liked,
        "time_near_disliked_s": disliked,
        "expression_agreement_pooled": agreeing / frames if frames else None,
        "agreement_frames": frames,
        "collisions": int(sum(d["collisions"] for d in summaries)),
        "distance_m": float(sum(d["distance_m"] for d in summaries)),
        "doubt_frames": doubt,
        "expression_agreement_doubtful_pooled": doubt_agreeing / doubt if doubt else None,
        "expression_agreement_clear_pooled": (
            (agreeing_n - doubt_agreeing) / (frames - doubt) if frames > doubt else None
        ),
    }
