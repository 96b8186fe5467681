#!/usr/bin/env python
"""Screenshots of a replay in Rerun's web viewer, in headless Chromium (what a user would see).

    python tools/screenshot_replay.py RUN.mcap --at 0 --at end --out docs/seed001 [--size 1600x900]

RUN.mcap is replayed to an .rrd (:func:`railsim.replay.replay`, panels collapsed) unless an .rrd
is given; ``rerun --serve-web`` serves the web viewer on free local ports and the viewer opens the
.rrd over HTTP from a local file server (``--via grpc``: streamed by ``rerun --serve-web RRD``
itself, as a user would; the viewer then cannot tell when the stream is complete, so the
screenshots can come early); Playwright opens the web viewer in
the system Chromium (``/usr/bin/chromium``, Debian's ``chromium`` package) with WebGL through
SwiftShader (``--use-angle=swiftshader`` and the viewer's ``renderer=webgl`` option: the default
WebGPU path gives blank frames headless), waits for the recording, moves the time cursor to each
``--at`` time (seconds of ``sim_time``, or ``start`` / ``end``) and saves ``<out>_<time>.png``.
``--max-kb`` quantises the PNGs to a palette when they are larger (for docs/).

Needs: ``pip install playwright`` (the ``browser`` extra of railsim; no browser download: the
system Chromium is used) and ``apt-get install chromium``. Requests that would leave the machine
(web fonts, the viewer's example list) are answered locally with empty bodies, so the page has
no network errors. The console's errors and the page's exceptions are returned (and printed).

The module is also the library of ``tests/replay/test_replay_browser.py``.
"""

from __future__ import annotations

import argparse
import contextlib
import os
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
import urllib.parse
import urllib.request
from dataclasses import dataclass, field
from pathlib import Path

CHROMIUM = "/usr/bin/chromium"
CHROMIUM_ARGS = ["--use-angle=swiftshader", "--enable-unsafe-swiftshader", "--ignore-gpu-blocklist",
                 "--disable-dev-shm-usage"]


def missing() -> str | None:
    """Why screenshots cannot be taken here (None: they can)."""
    if not Path(CHROMIUM).exists():
        return f"no Chromium at {CHROMIUM} (Debian: apt-get install chromium)"
    try:
        import playwright.sync_api  # noqa: F401
    except ImportError:
        return "the playwright package is not installed (pip install playwright, or railsim[browser])"
    if _rerun_cli() is None:
        return "no rerun executable (rerun-sdk) next to the interpreter"
    return None


def _rerun_cli() -> list[str] | None:
    exe = Path(sys.executable).parent / "rerun"
    if exe.exists():
        return [str(exe)]
    found = shutil.which("rerun")
    return [found] if found else None


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@contextlib.contextmanager
def _file_server(rrd: Path):
    import http.server
    import threading

    class Handler(http.server.BaseHTTPRequestHandler):
        def do_GET(self):  # noqa: N802
            data = rrd.read_bytes()
            self.send_response(200)
            self.send_header("Content-Type", "application/octet-stream")
            self.send_header("Content-Length", str(len(data)))
            self.send_header("Access-Control-Allow-Origin", "*")
            self.end_headers()
            self.wfile.write(data)

        def log_message(self, *args):
            pass

    srv = http.server.ThreadingHTTPServer(("127.0.0.1", 0), Handler)
    th = threading.Thread(target=srv.serve_forever, daemon=True)
    th.start()
    try:
        yield f"http://127.0.0.1:{srv.server_address[1]}/{rrd.name}"
    finally:
        srv.shutdown()
        srv.server_close()


@contextlib.contextmanager
def serve(rrd, env: dict | None = None, log=None, via: str = "file"):
    """Rerun's web viewer (``rerun --serve-web``) on free local ports with ``rrd``; yields the page URL.

    ``via="file"`` (default): the viewer is served empty and opens the .rrd over HTTP (from a
    local file server), so that its state says when the recording has fully loaded;
    ``via="grpc"``: ``rerun --serve-web RRD`` streams the recording through its gRPC proxy (as a
    user would run it; the viewer cannot tell when the stream is complete). The server runs in
    its own process group and is ended (the whole group) on exit."""
    rrd = Path(rrd)
    web, grpc = _free_port(), _free_port()
    cmd = _rerun_cli() + ["--serve-web", "--web-viewer-port", str(web), "--port", str(grpc), "--bind", "127.0.0.1",
                          "--hide-welcome-screen"]
    if via == "grpc":
        cmd.insert(len(_rerun_cli()) + 1, str(rrd))
    out = open(log, "w") if log else subprocess.DEVNULL
    proc = subprocess.Popen(cmd, env={**os.environ, "CI": "1", **(env or {})}, stdout=out, stderr=subprocess.STDOUT,
                            start_new_session=True)
    try:
        t0 = time.time()
        while True:
            try:
                urllib.request.urlopen(f"http://127.0.0.1:{web}/", timeout=2).read(16)
                break
            except OSError:
                if proc.poll() is not None or time.time() - t0 > 60:
                    raise RuntimeError(f"rerun --serve-web did not start (exit {proc.poll()})") from None
                time.sleep(0.3)
        if via == "grpc":
            data = f"rerun+http://127.0.0.1:{grpc}/proxy"
            yield f"http://127.0.0.1:{web}/?url={urllib.parse.quote(data, safe='')}&renderer=webgl"
        else:
            with _file_server(rrd) as data:
                yield f"http://127.0.0.1:{web}/?url={urllib.parse.quote(data, safe='')}&renderer=webgl"
    finally:
        with contextlib.suppress(ProcessLookupError):
            os.killpg(proc.pid, signal.SIGTERM)
        try:
            proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            with contextlib.suppress(ProcessLookupError):
                os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
        if log:
            out.close()


@dataclass
class Shots:
    """What :func:`screenshots` made."""

    files: list[Path] = field(default_factory=list)     #: the PNGs, in the order of ``times``
    times: list[float] = field(default_factory=list)    #: the sim_time of each [s]
    errors: list[str] = field(default_factory=list)     #: console errors and page exceptions
    state: dict = field(default_factory=dict)           #: the viewer's last state (:func:`viewer_state`)
    load_seconds: float = 0.0


_OFFLINE_BODIES = {".css": ("text/css", ""), ".json": ("application/json", "[]")}


def _offline(route):
    """Answer a request for another host locally (no network here, and no error in the console)."""
    url = route.request.url
    host = urllib.parse.urlparse(url).hostname or ""
    if host in ("127.0.0.1", "localhost") or url.startswith("data:") or url.startswith("blob:"):
        return route.continue_()
    path = urllib.parse.urlparse(url).path
    ctype, body = next((v for k, v in _OFFLINE_BODIES.items() if path.endswith(k)), ("text/plain", ""))
    if "fonts.googleapis" in host:
        ctype, body = "text/css", ""
    return route.fulfill(status=200, content_type=ctype, body=body)


# ---------------------------------------------------------------------------- viewer control
# The web viewer's handle (``window._handle``) takes and gives Rerun's viewer-control protobuf
# messages (rerun.viewer_control.v1alpha1, ``viewer_control.proto``): ``viewer_state()`` returns a
# GetViewerStateResponse, ``viewer_control(bytes)`` takes a ViewerControlRequest. The few fields
# used here are encoded and read by hand:
#   ViewerControlRequest.set_time_cursor = 6: SetTimeCursorRequest {timeline = 2: Timeline {name = 1},
#       time = 3: TimelineTime {time = 1 (int64)}}
#   GetViewerStateResponse {recordings = 3: ViewerRecording {timelines = 2: ViewerTimeline {
#       timeline = 1: Timeline {name = 1}, time_range = 3: TimeRange {start = 1, end = 2}}},
#       loading = 7}
def _varint(v: int) -> bytes:
    v &= (1 << 64) - 1
    out = bytearray()
    while v >= 0x80:
        out.append((v & 0x7F) | 0x80)
        v >>= 7
    out.append(v)
    return bytes(out)


def _len_field(number: int, body: bytes) -> bytes:
    return _varint(number << 3 | 2) + _varint(len(body)) + body


def _read_varint(buf: bytes, p: int) -> tuple[int, int]:
    v, shift = 0, 0
    while True:
        b = buf[p]
        p += 1
        v |= (b & 0x7F) << shift
        shift += 7
        if b < 0x80:
            return v, p


def _parse(buf: bytes) -> dict[int, list]:
    """Fields of a protobuf message: number -> values (int for varints and fixed, bytes for length-delimited)."""
    out: dict[int, list] = {}
    p = 0
    while p < len(buf):
        tag, p = _read_varint(buf, p)
        f, wt = tag >> 3, tag & 7
        if wt == 0:
            v, p = _read_varint(buf, p)
            if v >= 1 << 63:
                v -= 1 << 64
        elif wt in (1, 5):
            w = 8 if wt == 1 else 4
            v = int.from_bytes(buf[p:p + w], "little", signed=True)
            p += w
        elif wt == 2:
            n, p = _read_varint(buf, p)
            v = bytes(buf[p:p + n])
            p += n
        else:
            raise ValueError(f"wire type {wt}")
        out.setdefault(f, []).append(v)
    return out


def set_time_request(timeline: str, ns: int) -> bytes:
    """ViewerControlRequest moving the time cursor of the active recording to ``ns`` on ``timeline``."""
    body = _len_field(2, _len_field(1, timeline.encode())) + _len_field(3, _varint(1 << 3 | 0) + _varint(ns))
    return _len_field(6, body)


def viewer_state(page) -> dict:
    """{"loading": number of sources still loading, "timelines": {name: (start, end) or None}}."""
    raw = page.evaluate("async () => { const r = await window._handle.viewer_state(); return Array.from(r); }")
    st = _parse(bytes(raw))
    timelines = {}
    for rec in st.get(3, []):
        for tl in _parse(rec).get(2, []):
            t = _parse(tl)
            name = _parse(t[1][0]).get(1, [b""])[0].decode() if 1 in t else ""
            rng = None
            if 3 in t:
                r = _parse(t[3][0])
                rng = (r.get(1, [0])[0], r.get(2, [0])[0])
            timelines[name] = rng
    return {"loading": len(st.get(7, [])), "timelines": timelines, "recordings": len(st.get(3, []))}


def entity_paths(page) -> set[str]:
    """Entity paths of the active recording that have reached the viewer (GetRecordingSchema, paths only):
    ViewerControlRequest.get_recording_schema = 7 {max_entities = 3, paths_only = 4}; the response's
    get_recording_schema = 7 {entities = 2: {entity_path = 1}}."""
    req = list(_len_field(7, _varint(3 << 3 | 0) + _varint(100000) + _varint(4 << 3 | 0) + _varint(1)))
    try:
        raw = page.evaluate("async ([b]) => { const r = await window._handle.viewer_control(new Uint8Array(b));"
                            " return r ? Array.from(r) : []; }", [req])
    except Exception:  # noqa: BLE001 - no recording yet
        return set()
    resp = _parse(bytes(raw)).get(7, [b""])[0]
    return {_parse(e).get(1, [b""])[0].decode() for e in _parse(resp).get(2, [])}


def current_time(page) -> int | None:
    """The time cursor [ns] of the first recording (ViewerRecording.current_time = 3: TimeCursor
    {time = 3: TimelineTime {time = 1}})."""
    raw = page.evaluate("async () => { const r = await window._handle.viewer_state(); return Array.from(r); }")
    for rec in _parse(bytes(raw)).get(3, []):
        cur = _parse(rec).get(3)
        if cur:
            t = _parse(cur[0]).get(3)
            if t:
                return _parse(t[0]).get(1, [0])[0]
    return None


def set_time(page, timeline: str, ns: int, check: float = 1.5) -> None:
    """Move the time cursor to ``ns`` and make sure the viewer is paused there: if the cursor moves
    on by itself (the viewer plays), Space pauses it and the cursor is set again."""
    def send():
        page.evaluate("async ([b]) => { await window._handle.viewer_control(new Uint8Array(b)); }",
                      [list(set_time_request(timeline, ns))])

    for _ in range(3):
        send()
        if check <= 0:
            return
        time.sleep(check)
        if current_time(page) in (ns, None):
            return
        page.locator("canvas").first.focus()
        page.keyboard.press("Space")             # the viewer's play / pause shortcut
        time.sleep(check)
    send()


def screenshots(rrd, times, out_prefix, size=(1600, 900), timeout: float = 600.0, settle: float = 6.0,
                max_kb: float | None = None, log=None, verbose: bool = True, last_entity: str = "/run/info",
                via: str = "file") -> Shots:
    """Serve ``rrd``, open it in headless Chromium, and save one PNG per time of ``times``.

    ``times``: seconds of sim_time, or "start" / "end". Files ``<out_prefix>_<t>s.png``.
    ``last_entity``: the entity logged last (the recording is complete in the viewer once it is there);
    ``via``: how the recording reaches the viewer (:func:`serve`).
    """
    from playwright.sync_api import sync_playwright

    shots = Shots()
    out_prefix = Path(out_prefix)
    out_prefix.parent.mkdir(parents=True, exist_ok=True)
    with serve(rrd, log=log, via=via) as url, sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS, headless=True)
        try:
            page = browser.new_page(viewport={"width": size[0], "height": size[1]})
            page.set_default_timeout(timeout * 1000)
            page.on("console", lambda m: shots.errors.append(f"console.{m.type}: {m.text}") if m.type == "error"
                    else None)
            page.on("pageerror", lambda e: shots.errors.append(f"pageerror: {e}"))
            page.route("**/*", _offline)
            t0 = time.time()
            page.goto(url)
            page.wait_for_function("window._handle !== undefined", timeout=timeout * 1000)
            # a file being opened is listed as loading until it is all in; then the entity logged
            # last must be there too
            rng = None
            while time.time() - t0 < timeout:
                st = viewer_state(page)
                rng = st["timelines"].get("sim_time")
                if rng is not None and st["loading"] == 0 and (not last_entity or last_entity in entity_paths(page)):
                    break
                time.sleep(3.0)
            else:
                raise RuntimeError("the recording did not load into the viewer in time")
            shots.state = st
            shots.load_seconds = time.time() - t0
            if verbose:
                print(f"recording loaded in {shots.load_seconds:.0f} s; "
                      f"sim_time {rng[0] / 1e9:g} .. {rng[1] / 1e9:g} s", flush=True)
            for at in times:
                ns = rng[0] if at == "start" else rng[1] if at == "end" else int(round(float(at) * 1e9))
                ns = min(max(ns, rng[0]), rng[1])
                set_time(page, "sim_time", ns)
                time.sleep(settle)
                # once more right before the picture: a viewer that still plays has moved on meanwhile
                set_time(page, "sim_time", ns, check=0.0)
                time.sleep(1.0)
                f = Path(f"{out_prefix}_{ns / 1e9:.2f}s.png")
                page.screenshot(path=str(f), timeout=timeout * 1000)
                if max_kb is not None:
                    _shrink(f, max_kb)
                shots.files.append(f)
                shots.times.append(ns / 1e9)
                if verbose:
                    print(f"wrote {f} ({f.stat().st_size / 1e3:.0f} kB) at sim_time {ns / 1e9:.3f} s", flush=True)
            shots.state = viewer_state(page)
        finally:
            browser.close()
    for e in shots.errors:
        if verbose:
            print("page error:", e[:300], file=sys.stderr)
    return shots


def _shrink(f: Path, max_kb: float) -> None:
    """Quantise a PNG to a palette (fewer colours until it fits ``max_kb``)."""
    from PIL import Image

    if f.stat().st_size <= max_kb * 1e3:
        return
    img = Image.open(f).convert("RGB")
    for colors in (256, 128, 64, 32):
        img.quantize(colors=colors, method=Image.Quantize.MEDIANCUT, dither=Image.Dither.NONE).save(
            f, optimize=True)
        if f.stat().st_size <= max_kb * 1e3:
            return


def _terminate_cleanly():
    """SIGTERM ends the script like Ctrl-C, so that the server and the browser are ended too."""
    def handler(signum, frame):
        raise KeyboardInterrupt(f"signal {signum}")

    signal.signal(signal.SIGTERM, handler)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[1].strip())
    ap.add_argument("run", type=Path, help="results file (.mcap, also a .partial) or a recording (.rrd)")
    ap.add_argument("--at", action="append", default=None,
                    help="sim_time [s] of a screenshot, or start / end (repeatable; default: start and end)")
    ap.add_argument("--out", type=Path, default=None, help="prefix of the PNGs (default: the run's name)")
    ap.add_argument("--size", default="1600x900", help="viewport WxH in pixels")
    ap.add_argument("--max-kb", type=float, default=None, help="quantise larger PNGs to fit this size")
    ap.add_argument("--timeout", type=float, default=600.0, help="seconds for the recording to load")
    ap.add_argument("--via", default="file", choices=("file", "grpc"), help="how the viewer gets the recording")
    ap.add_argument("--panels", default="collapsed", choices=("collapsed", "expanded"),
                    help="viewer panels of the replay made from an .mcap")
    a = ap.parse_args(argv)
    _terminate_cleanly()
    reason = missing()
    if reason:
        sys.exit(f"screenshot_replay: {reason}")
    w, h = (int(x) for x in a.size.lower().split("x"))
    out = a.out or a.run.with_suffix("")
    with tempfile.TemporaryDirectory() as d:
        rrd = a.run
        if a.run.suffix != ".rrd":
            from railsim.replay import replay

            rrd = Path(d) / "replay.rrd"
            rep = replay(a.run, save=rrd, panels=a.panels)
            print(f"replayed {rep.frames} steps of {a.run} ({rep.reader} reader, {rep.elapsed:.1f} s)"
                  + "".join(f"\n  warning: {x}" for x in rep.warnings))
        shots = screenshots(rrd, a.at or ["start", "end"], out, size=(w, h), timeout=a.timeout, max_kb=a.max_kb,
                            log=Path(d) / "rerun.log", via=a.via)
    return 1 if shots.errors else 0


if __name__ == "__main__":
    sys.exit(main())
