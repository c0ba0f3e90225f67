"""``sparta-bt sim show``: the PyBullet scene of a task, as an image."""

from __future__ import annotations

from .args import add_camera_options, group, int_arg, out_path


def cmd_sim_show(args) -> int:
    """Render a task's initial scene with the robot to an image."""
    from ..sim.world import World
    from ..task import load_task

    task = load_task(args.task)
    with World(task) as world:
        world.settle(0.3)
        camera = world.camera(args.width, args.height).with_(
            azimuth=args.azimuth, elevation=args.elevation, distance=args.distance
        )
        out = world.save_image(args.output, camera=camera, labels=not args.no_labels)
    print(f"wrote {out}")
    return 0


def add_commands(sub) -> None:
    """Add this module's commands to the ``sparta-bt`` subparsers ``sub``."""
    simsub = group(sub, "sim", "the PyBullet world of a task")
    sshow = simsub.add_parser("show", help="render the initial scene with the robot (TinyRenderer)")
    sshow.add_argument("task", metavar="TASK.yaml")
    sshow.add_argument("-o", "--output", required=True, metavar="scene.png", type=out_path(".png", ".jpg"))
    sshow.add_argument("--width", type=int_arg(16, 8192), default=800, help="pixels (16..8192, default 800)")
    sshow.add_argument("--height", type=int_arg(16, 8192), default=600, help="pixels (16..8192, default 600)")
    add_camera_options(sshow)
    sshow.set_defaults(func=cmd_sim_show)
