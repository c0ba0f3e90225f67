"""ZeroMQ CURVE keys for the bridge: ``sparta-bt bridge keygen DIR``.

``DIR/server.key_secret`` (+ ``.key``) for the robot side, ``DIR/client.key_secret`` for
the executive; the server accepts exactly the public keys in ``DIR/clients/``.
"""

from __future__ import annotations

import shutil
from pathlib import Path

import zmq
import zmq.auth
from zmq.auth.thread import ThreadAuthenticator


def keygen(folder) -> dict:
    """Write CURVE key pairs for a server and a client into ``folder``; the client's public key also into ``clients/``.

    Returns the secret-key files by name (``server``, ``client``); existing keys are overwritten.
    """
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "clients").mkdir(exist_ok=True)
    out = {}
    for name in ("server", "client"):
        pub, sec = zmq.auth.create_certificates(str(folder), name)
        out[name] = Path(sec)
    shutil.copy(folder / "client.key", folder / "clients" / "client.key")
    return out


def server_options(ctx, folder):
    """Start a ZAP authenticator on ``ctx`` for the keys in ``folder/clients/``; returns it and the CURVE options.

    A client is accepted by its key, from whatever address: no address list is set, since
    any list (even one address) makes the authenticator refuse every other host, and an
    executive on another machine than the robot's is what keys are for.
    """
    folder = Path(folder)
    auth = ThreadAuthenticator(ctx)
    auth.start()
    auth.configure_curve(domain="*", location=str(folder / "clients"))
    pub, sec = zmq.auth.load_certificate(str(folder / "server.key_secret"))
    return auth, {zmq.CURVE_SERVER: 1, zmq.CURVE_PUBLICKEY: pub, zmq.CURVE_SECRETKEY: sec}


def client_options(folder, secret: str = "client.key_secret"):
    """The CURVE options of a client with the key pair ``folder/secret``, for the server with ``folder/server.key``."""
    folder = Path(folder)
    pub, sec = zmq.auth.load_certificate(str(folder / secret))
    server_pub, _ = zmq.auth.load_certificate(str(folder / "server.key"))
    return {zmq.CURVE_PUBLICKEY: pub, zmq.CURVE_SECRETKEY: sec, zmq.CURVE_SERVERKEY: server_pub}
