"""The designer's web application: a Starlette app serving one page and a JSON API.

The page (``static/``) is plain HTML, CSS and JavaScript with plotly.js, which is served from
the ``plotly`` package's own copy: nothing is fetched from the internet, and the
Content-Security-Policy lets the page talk to this server only.  Requests are JSON bodies of
at most :data:`MAX_BODY_BYTES`; they are parsed as data and handed to
:mod:`geoswim.designer.compute` (in a worker thread, so the server stays responsive), never
executed or evaluated.  A :class:`~geoswim.core.errors.GeoswimError` becomes a 400 answer
``{"error": MESSAGE}``, the one-line message the command line prints.
"""

from __future__ import annotations

import contextlib
import json
import threading
from collections.abc import AsyncIterator, Callable
from pathlib import Path
from typing import Any

from starlette.applications import Starlette
from starlette.concurrency import run_in_threadpool
from starlette.requests import Request
from starlette.responses import FileResponse, Response
from starlette.routing import Mount, Route
from starlette.staticfiles import StaticFiles

from geoswim.core.errors import GeoswimError
from geoswim.core.jsonio import to_jsonable
from geoswim.designer import compute, jobs

__all__ = ["MAX_BODY_BYTES", "STATIC", "create_app", "plotly_js", "warm_up"]

#: Largest request body accepted (an uploaded TOML file travels inside one).
MAX_BODY_BYTES = 256 * 1024

#: The page's own files.
STATIC = Path(__file__).with_name("static")

_CSP = (
    "default-src 'self'; img-src 'self' data: blob:; style-src 'self' 'unsafe-inline'; "
    "script-src 'self'; connect-src 'self'; frame-ancestors 'none'; base-uri 'none'; "
    "form-action 'none'"
)


def plotly_js() -> Path:
    """The minified plotly.js bundled in the ``plotly`` Python package."""
    import plotly

    path = Path(plotly.__file__).with_name("package_data") / "plotly.min.js"
    if not path.is_file():
        raise GeoswimError(f"the plotly package has no plotly.min.js at {path}: reinstall plotly")
    return path


def _json(obj: Any, status: int = 200) -> Response:
    body = json.dumps(to_jsonable(obj), allow_nan=False, separators=(",", ":"))
    return Response(body, status_code=status, media_type="application/json")


async def _body(request: Request) -> dict:
    raw = await request.body()
    if len(raw) > MAX_BODY_BYTES:
        raise GeoswimError(
            f"request of {len(raw)} bytes is more than the {MAX_BODY_BYTES} bytes accepted"
        )
    try:
        data = json.loads(raw or b"{}")
    except (ValueError, UnicodeDecodeError):
        raise GeoswimError("the request is not valid JSON") from None
    except RecursionError:
        raise GeoswimError("the request nests its JSON too deeply") from None
    if not isinstance(data, dict):
        raise GeoswimError("the request must be a JSON object")
    return data


def _endpoint(fn: Callable[[dict], Any]):
    async def handler(request: Request) -> Response:
        try:
            data = await _body(request)
            return _json(await run_in_threadpool(fn, data))
        except GeoswimError as err:
            return _json({"error": str(err)}, 400)

    return handler


async def _index(request: Request) -> Response:
    return FileResponse(STATIC / "index.html", media_type="text/html")


async def _plotly(request: Request) -> Response:
    return FileResponse(plotly_js(), media_type="text/javascript")


async def _presets(request: Request) -> Response:
    return _json(compute.presets())


async def _health(request: Request) -> Response:
    return _json({"ok": True, "warm": _WARM.is_set()})


_WARM = threading.Event()


def warm_up() -> None:
    """Compute the first page's maps (kept in memory) and compile the numba kernels the page
    uses (cached on disk after the first time) by one tiny run of each, so the first answers
    the user asks for are fast."""
    try:
        req = {
            "swimmer": {"toml": compute.SWIMMER_PRESETS["swimmer3d"], "name": "swimmer3d.toml"},
            "gait": compute.presets()["gaits"]["translation"],
            "cycles": 1,
        }
        compute.kinematic_maps(req)  # the page's first map, cached
        compute.predict(req)
        compute.simulate(req)
        compute.magnetic_simulate(
            {
                "magnetic": compute.MAGNETIC_PRESETS["two-link"],
                "field": {"type": "trans", "B0": 1.0, "frequency": 7.6},
                "cycles": 1,
            }
        )
    finally:
        _WARM.set()


class _Headers:
    """ASGI middleware adding the security headers to every answer."""

    def __init__(self, app) -> None:
        self.app = app

    async def __call__(self, scope, receive, send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return

        async def send_with_headers(message) -> None:
            if message["type"] == "http.response.start":
                headers = list(message.get("headers", []))
                headers += [
                    (b"content-security-policy", _CSP.encode()),
                    (b"x-content-type-options", b"nosniff"),
                ]
                if scope["path"].startswith("/api/"):
                    headers.append((b"cache-control", b"no-store"))
                message = {**message, "headers": headers}
            await send(message)

        await self.app(scope, receive, send_with_headers)


def _job_routes(runner: jobs.Jobs) -> list[Route]:
    """Start, poll and cancel gait optimisations."""

    async def start(request: Request) -> Response:
        try:
            data = await _body(request)
            return _json({"job": await run_in_threadpool(runner.start, data)})
        except GeoswimError as err:
            return _json({"error": str(err)}, 400)

    async def status(request: Request) -> Response:
        try:
            return _json(runner.status(request.path_params["job"]))
        except GeoswimError as err:
            return _json({"error": str(err)}, 404)

    async def cancel(request: Request) -> Response:
        try:
            return _json(runner.cancel(request.path_params["job"]))
        except GeoswimError as err:
            return _json({"error": str(err)}, 404)

    return [
        Route("/api/optimize", start, methods=["POST"]),
        Route("/api/optimize/{job}", status, methods=["GET"]),
        Route("/api/optimize/{job}/cancel", cancel, methods=["POST"]),
    ]


def create_app(*, warm: bool = True) -> Starlette:
    """The Starlette application (``warm``: compile the kernels in the background at start)."""

    @contextlib.asynccontextmanager
    async def lifespan(app: Starlette) -> AsyncIterator[None]:
        if warm:
            threading.Thread(target=warm_up, name="geoswim-warm-up", daemon=True).start()
        else:
            _WARM.set()
        yield

    routes = [
        Route("/", _index),
        Route("/static/plotly.min.js", _plotly),
        Mount("/static", StaticFiles(directory=STATIC), name="static"),
        Route("/api/health", _health),
        Route("/api/presets", _presets),
        Route("/api/maps", _endpoint(compute.kinematic_maps), methods=["POST"]),
        Route("/api/predict", _endpoint(compute.predict), methods=["POST"]),
        Route("/api/simulate", _endpoint(compute.simulate), methods=["POST"]),
        Route("/api/export", _endpoint(compute.export_files), methods=["POST"]),
        Route("/api/import", _endpoint(compute.import_file), methods=["POST"]),
        Route("/api/magnetic/simulate", _endpoint(compute.magnetic_simulate), methods=["POST"]),
        Route(
            "/api/magnetic/limit-cycle", _endpoint(compute.magnetic_limit_cycle), methods=["POST"]
        ),
        Route("/api/magnetic/sweep", _endpoint(compute.magnetic_sweep), methods=["POST"]),
        *_job_routes(jobs.Jobs()),
    ]
    app = Starlette(routes=routes, lifespan=lifespan)
    app.add_middleware(_Headers)
    return app
