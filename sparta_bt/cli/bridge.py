"""``sparta-bt bridge serve`` and ``keygen``: the robot side of the ZeroMQ bridge."""

from __future__ import annotations

import sys
from typing import Any

from .args import SEED, bridge_port, float_arg, group, out_path


def cmd_bridge_serve(args) -> int:
    """Serve the robot side of the bridge: a simulated PR2 (``--sim TASK``) or the PR2 through ROS (``--ros``)."""
    from ..bridge.server import RobotServer, SimAdapter

    adapter: Any
    if args.sim:
        from ..robot import load_robot
        from ..sim.backend import make_sim
        from ..task import load_task

        task = load_task(args.sim)
        robot = load_robot(task.robot_config)
        adapter = SimAdapter(make_sim(task, robot, args.seed), robot)
    elif args.ros:
        from ..robot import load_robot

        try:  # no master, or no joint states: a located error line (RosUnavailable)
            from ..bridge.ros import RosAdapter, check_master

            check_master()
            adapter = RosAdapter(load_robot("pr2"), horizon=args.horizon, sim_speeds=args.sim_speeds)
        except ImportError as exc:
            print(f"error: --ros needs ROS 1 with rospy on this machine ({exc})", file=sys.stderr)
            return 2
    else:
        print("error: serve what? --sim TASK.yaml or --ros", file=sys.stderr)
        return 2
    import zmq

    try:
        server = RobotServer(
            adapter,
            host=args.host,
            port=args.port,
            keys=args.keys,
            watchdog=args.watchdog,
            lease=args.lease,
            # on the robot's own computer a core stays free for its other processes
            wait=args.wait or ("poll" if args.ros else "spin"),
        )
    except (zmq.ZMQError, OSError) as exc:
        print(f"error: cannot serve on {args.host}:{args.port}..{args.port + 2}: {exc}", file=sys.stderr)
        return 2
    print(f"serving on tcp://{args.host}:{args.port} (commands {args.port + 1}, requests {args.port + 2})", flush=True)
    server.serve()
    return 0


def cmd_bridge_standin(args) -> int:
    """Run the PR2 stand-in: a simulated PR2 behind the PR2 controllers' ROS topics."""
    from ..task import load_task

    try:  # no master: a located error line (RosUnavailable)
        from ..bridge.ros import check_master
        from ..bridge.standin import Pr2StandIn

        check_master()
    except ImportError as exc:
        print(f"error: the stand-in needs ROS 1 with rospy on this machine ({exc})", file=sys.stderr)
        return 2
    standin = Pr2StandIn(load_task(args.task), seed=args.seed, real_speed=args.real_speed)
    print(f"PR2 stand-in for {args.task} (seed {args.seed}) on ROS", flush=True)
    standin.serve()
    return 0


def cmd_bridge_keygen(args) -> int:
    """Make CURVE keys for a robot-side server and one client."""
    from ..bridge.keys import keygen

    out = keygen(args.folder)
    print(f"wrote {out['server']} (robot side), {out['client']} (executive) and {args.folder}/clients/client.key")
    return 0


def add_commands(sub) -> None:
    """Add this module's commands to the ``sparta-bt`` subparsers ``sub``."""
    bsub = group(sub, "bridge", "the ZeroMQ bridge to a robot")
    serve = bsub.add_parser(
        "serve", help="the robot side: serve a simulated PR2 (--sim TASK.yaml) or the real one (--ros)"
    )
    serve.add_argument("--sim", metavar="TASK.yaml", help="a PyBullet world of this task")
    serve.add_argument("--ros", action="store_true", help="the PR2 through ROS (rospy)")
    serve.add_argument("--seed", type=SEED, default=0)
    serve.add_argument("--host", default="127.0.0.1", help="address to bind (default 127.0.0.1)")
    serve.add_argument("--port", type=bridge_port, default=5555, help="state port (1..65533); commands +1, requests +2")
    serve.add_argument("--keys", metavar="DIR", help="serve with CURVE; accept the public keys in DIR/clients")
    serve.add_argument(
        "--watchdog",
        type=float_arg(0.0, 10.0, low_open=True),
        default=0.1,
        help="seconds without a command before the arms stop",
    )
    serve.add_argument(
        "--lease",
        type=float_arg(0.0, 3600.0, low_open=True),
        default=1.0,
        help="seconds of silence after which the owning client loses the robot (default 1)",
    )
    serve.add_argument(
        "--wait",
        choices=("spin", "poll"),  # RobotServer.WAITS (the server module is imported only to serve)
        default=None,
        help="between periods, while a client holds the robot: spin on the sockets (one core busy, the lowest "
        "latency; the default with --sim) or sleep in poll (no core busy, about 0.1 ms more per command; the default "
        "with --ros)",
    )
    serve.add_argument(
        "--horizon",
        type=float_arg(0.0, 1.0, low_open=True),
        default=None,
        help="--ros: seconds from now at which each one-point trajectory is reached (default one control period)",
    )
    serve.add_argument(
        "--sim-speeds",
        action="store_true",
        help="--ros: the robot is simulated (the PR2 stand-in): plan with the simulation's velocity limits",
    )
    serve.set_defaults(func=cmd_bridge_serve)
    si = bsub.add_parser("pr2-standin", help="a simulated PR2 behind the PR2 controllers' ROS 1 topics (needs rospy)")
    si.add_argument("task", metavar="TASK.yaml", help="the task whose PyBullet world it simulates")
    si.add_argument("--seed", type=SEED, default=0)
    si.add_argument(
        "--real-speed", action="store_true", help="the URDF's velocity limits (the real torso), not the simulation's"
    )
    si.set_defaults(func=cmd_bridge_standin)
    kg = bsub.add_parser("keygen", help="make CURVE keys for a server and a client")
    kg.add_argument("folder", metavar="DIR", type=out_path(folder=True))
    kg.set_defaults(func=cmd_bridge_keygen)
