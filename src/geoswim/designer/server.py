"""Running the designer: bind the address first (so a port in use is a one-line error), start
the application (its computing modules load in the background), print the URL, serve until
Ctrl-C.  A browser that connects before the server loop runs waits in the socket's queue."""

from __future__ import annotations

import errno
import socket
import sys

from geoswim.core.errors import GeoswimError
from geoswim.core.validate import integer

__all__ = ["bind", "serve"]


def bind(host: str, port: int) -> socket.socket:
    """A listening TCP socket on ``host:port``; a port in use or an address that cannot be
    bound is a :class:`GeoswimError`."""
    port = integer("--port", port, minimum=0, maximum=65535)
    try:
        infos = socket.getaddrinfo(host, port, type=socket.SOCK_STREAM)
    except socket.gaierror as err:
        raise GeoswimError(
            f"--host {host}: not an address of this machine ({err.strerror})"
        ) from None
    family, _, _, _, addr = infos[0]
    sock = socket.socket(family, socket.SOCK_STREAM)
    try:
        sock.bind(addr)
        sock.listen(128)
    except OSError as err:
        sock.close()
        if err.errno == errno.EADDRINUSE:
            raise GeoswimError(
                f"port {port} on {host} is in use: stop what uses it or give another --port"
            ) from None
        raise GeoswimError(f"cannot listen on {host}:{port}: {err.strerror or err}") from None
    return sock


def serve(host: str = "127.0.0.1", port: int = 8050, *, warm: bool = True) -> None:
    """Serve the designer on ``host:port`` until interrupted (Ctrl-C); prints its URL."""
    from geoswim.designer.app import create_app

    sock = bind(host, port)
    real_port = sock.getsockname()[1]
    shown = f"[{host}]" if ":" in host else host
    app = create_app(warm=warm)
    print(f"geoswim designer: http://{shown}:{real_port}/  (Ctrl-C stops it)", flush=True)
    import uvicorn

    config = uvicorn.Config(app, log_level="warning", access_log=False, lifespan="on")
    server = uvicorn.Server(config)
    try:
        server.run(sockets=[sock])
    except KeyboardInterrupt:
        pass
    finally:
        sock.close()
    print("geoswim designer: stopped", file=sys.stderr, flush=True)
