"""``berenson kiosk``: teach Berenson with your webcam in a web page, and watch it react."""

from __future__ import annotations

import argparse
import time

from berenson.commands._common import finite_float
from berenson.errors import BerensonError

HELP = "a web page where your webcam is Berenson's eye: teach it objects, watch its face react"


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--brain",
        metavar="FILE",
        default=None,
        help="start from this brain (.npz; default: a new one)",
    )
    p.add_argument(
        "--fer", metavar="FER.npz", default=None,
        help="read faces with this ISP (berenson imitation; default: learned in the imitation mode)",
    )  # fmt: skip
    p.add_argument("--port", type=int, default=8765, help="port (default 8765; 0: any free one)")
    p.add_argument("--host", default="127.0.0.1", help="address to listen on (default 127.0.0.1)")
    p.add_argument(
        "--camera", metavar="SOURCE", default=None,
        help="frames from the server instead of the page: an OpenCV camera index (0), a video file or a folder of images",
    )  # fmt: skip
    p.add_argument(
        "--dir", metavar="DIR", default="out/kiosk",
        help="the only folder the page may save brains to and load them from (default out/kiosk)",
    )  # fmt: skip
    p.add_argument(
        "--mode",
        choices=("teaching", "use", "imitation"),
        default="teaching",
        help="starting mode (default teaching)",
    )
    p.add_argument(
        "--seconds",
        type=finite_float(),
        default=None,
        help="stop after this many seconds (default: at Ctrl-C)",
    )


def run(args: argparse.Namespace) -> int:
    from pathlib import Path

    from berenson.live import require_live

    require_live("berenson kiosk")
    from berenson.live.kiosk import CameraSource, Kiosk
    from berenson.live.server import Broadcast, ServerThread, kiosk_app
    from berenson.live.session import LOOPBACK

    if not 0 <= args.port <= 65535:
        raise BerensonError(f"must be in [0, 65535], got {args.port}", path="--port")
    if args.seconds is not None and not args.seconds > 0:
        raise BerensonError(f"must be > 0, got {args.seconds:g}", path="--seconds")
    brain = None
    if args.brain is not None:
        from berenson.brain import Brain

        brain = Brain.load(args.brain)
    isp = None
    if args.fer is not None:
        from berenson.social.isp import ISP

        isp = ISP.load(args.fer)
    folder = Path(args.dir)
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise BerensonError(f"cannot create the folder ({exc.strerror})", path=folder) from None
    kiosk = Kiosk(brain, brain_dir=folder, mode=args.mode, isp=isp)
    broadcast = Broadcast() if args.camera is not None else None
    camera = None if broadcast is None else CameraSource(args.camera, kiosk, broadcast.publish)
    with ServerThread(kiosk_app(kiosk, broadcast), host=args.host, port=args.port) as server:
        if args.host not in LOOPBACK:
            print(
                f"berenson: warning: listening on {args.host}: anyone who reaches it can use the camera page"
            )
        print(
            f"Berenson kiosk: {server.url}  (brains saved in {kiosk.brain_dir}; Ctrl-C to stop)",
            flush=True,
        )
        if camera is not None:
            camera.start()
        try:
            t_end = None if args.seconds is None else time.monotonic() + args.seconds
            while t_end is None or time.monotonic() < t_end:
                time.sleep(0.2)
        finally:
            if camera is not None:
                camera.stop()
    print(f"kiosk stopped: {len(kiosk.taught)} views taught, {kiosk.brain.n_neurons} neurons")
    return 0
