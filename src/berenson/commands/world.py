"""``berenson world``: draw a museum's map and a few camera views (PNG) with an index (JSON)."""

from __future__ import annotations

import argparse

from berenson.commands._common import finite_float, int_in, seed_int

HELP = "draw the simulated museum: top-down map and camera views (PNG + JSON index)"


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--out", metavar="DIR", default="out/world", help="output folder (default out/world)"
    )
    src = p.add_mutually_exclusive_group()
    src.add_argument(
        "--museum", metavar="FILE", help="museum file (YAML or JSON); default: the built-in museum"
    )
    src.add_argument(
        "--hang", metavar="FOLDER", help="hang this folder of images on the default floor plan"
    )
    p.add_argument(
        "--seed", type=seed_int, default=0, help="seed for visitors and camera noise (default 0)"
    )
    p.add_argument(
        "--views", type=int_in(0, 1000), default=6,
        help="how many artworks to photograph (default 6)",
    )  # fmt: skip
    p.add_argument("--force", action="store_true",
                   help="write into a non-empty --out folder (replacing only world's files)")  # fmt: skip
    p.add_argument(
        "--walk-s",
        type=finite_float(0, 3600),
        default=60.0,
        help="seconds of route walk drawn on the map (default 60)",
    )


def run(args: argparse.Namespace) -> int:
    import math

    import numpy as np
    from rich.console import Console

    from berenson.body.robot import Pose, wrap_angle
    from berenson.errors import BerensonError
    from berenson.io import write_image, write_json
    from berenson.progress import progress_bar
    from berenson.world.museum import default_museum, hang_folder, load_museum, museum_file_dict
    from berenson.world.render import draw_map, save_map
    from berenson.world.sim import SimRobot

    if args.views < 0:
        raise BerensonError(f"--views must be >= 0, got {args.views}")
    if not math.isfinite(args.walk_s) or args.walk_s < 0:
        raise BerensonError(f"--walk-s must be >= 0, got {args.walk_s}")
    from berenson.io import check_output_dir

    out = check_output_dir(args.out, "--out", force=args.force, command="world")
    if args.museum and out.is_dir():  # --force over the folder the museum file came from
        from berenson.io import check_output_file

        check_output_file(out / "museum.json", "--out", inputs=[args.museum])
    # Build everything that can fail on user input before writing anything.
    if args.museum:
        museum = load_museum(args.museum)
    elif args.hang:
        museum = hang_folder(args.hang)
    else:
        museum = default_museum()
    console = Console(stderr=True)

    # A short walk along the route (a simple compass-free pursuit of the waypoints).
    robot = SimRobot(museum, rng=args.seed)
    route = museum.route
    wp = 0
    n_steps = int(round(args.walk_s * 10))
    files: list[dict[str, object]] = []
    with progress_bar(n_steps, "walking the route") as walk:
        for _ in range(n_steps):
            if len(route):
                p = robot.pose
                target = route[wp % len(route)]
                d = target - np.array([p.x_m, p.y_m])
                if np.hypot(*d) < 0.6:
                    wp += 1
                err = wrap_angle(math.atan2(d[1], d[0]) - p.theta_rad)
                scan = robot.read_ranges()
                front = float(np.min(scan.laser_m[np.abs(scan.laser_angles_rad) < 0.5]))
                v = 0.3 * max(0.0, math.cos(err)) * min(1.0, max(0.0, (front - 0.3) / 0.7))
                robot.command(v, 1.5 * err)
            robot.step(0.1)
            walk.advance(1)

    truth_now = robot.ground_truth()
    img = draw_map(
        museum,
        pose=robot.pose,
        visitors=robot.visitors.circles(),
        trajectory=robot.trajectory,
        highlight=[t.artwork_id for t in truth_now],
    )
    save_map(out / "map.png", img)
    files.append(
        {
            "file": "map.png",
            "kind": "map",
            "robot_pose": _pose(robot.pose),
            "collisions": robot.collisions,
        }
    )
    plan = draw_map(museum, pose=museum.start)
    save_map(out / "plan.png", plan)
    files.append({"file": "plan.png", "kind": "map", "robot_pose": _pose(museum.start)})

    # Camera views: the start, then artworks spread over the museum, seen from in front.
    poses: list[tuple[str, Pose]] = [("start", museum.start), ("walk_end", robot.pose)]
    arts = museum.artworks
    picks = (
        np.unique(np.linspace(0, len(arts) - 1, min(args.views, len(arts))).round().astype(int))
        if arts and args.views
        else []
    )
    for k in picks:
        a = arts[int(k)]
        for dist in (2.5, 2.0, 3.0, 1.5):
            pose = a.viewing_pose(dist)
            try:
                museum.check_pose(pose)
            except BerensonError:
                continue
            poses.append((a.id, pose))
            break
    sheet = []
    with progress_bar(len(poses), "camera views") as bar:
        for name, pose in poses:
            view = (
                SimRobot(museum, pose, rng=args.seed, params=robot.params)
                if name != "walk_end"
                else robot
            )
            frame = view.read_camera_frame()
            truth = frame.truth
            fname = f"view_{_safe(name)}.png"
            write_image(out / fname, frame.image)
            sheet.append(frame.image)
            files.append(
                {
                    "file": fname,
                    "kind": "camera",
                    "robot_pose": _pose(pose),
                    "visible": [t._asdict() for t in truth],
                }
            )
            bar.advance(1)
    if sheet:
        cols = 3
        blank = np.zeros_like(sheet[0])
        rows = [
            np.hstack((sheet + [blank] * cols)[i : i + cols]) for i in range(0, len(sheet), cols)
        ]
        write_image(out / "views.png", np.vstack(rows))
        files.append({"file": "views.png", "kind": "contact sheet", "views": [n for n, _ in poses]})
    write_json(out / "museum.json", museum_file_dict(museum))  # demo --museum reads it
    files.append({"file": "museum.json", "kind": "museum file (berenson demo --museum)"})
    from berenson.world.route import route_problems

    problems = route_problems(museum)  # legs the compass follower cannot take straight
    for problem in problems:
        console.print(f"berenson: warning: route: {problem}")
    write_json(out / "index.json", {"museum": museum.name, "seed": args.seed, "files": files,
                                    "route_problems": problems})  # fmt: skip
    console.print(f"wrote {len(files) + 1} files to {out} (index.json)")
    return 0


def _pose(p: object) -> dict[str, float]:
    import math

    return {
        "x_m": round(p.x_m, 4),
        "y_m": round(p.y_m, 4),
        "theta_deg": round(math.degrees(p.theta_rad), 3),
    }  # type: ignore[attr-defined]


def _safe(name: str) -> str:
    return "".join(c if c.isalnum() or c in "-_" else "_" for c in name)[:60]
