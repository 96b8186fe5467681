"""The ``railsim info RUN.mcap`` text: channels, duration, stop reason, summary."""

from __future__ import annotations

import io
import os

from rich.console import Console, Group
from rich.table import Table
from rich.text import Text

from railsim.results.reader import _scan, _stats_channels, _decode_json

_STEP_PREFIXES = ("/bodies/", "/wheelsets/", "/contacts/")


def _short(value: str, width: int = 70) -> str:
    value = str(value)
    lines = value.splitlines()
    if len(lines) > 1:
        return f"({len(lines)} lines) {lines[0][:width - 12]}…"
    return value if len(value) <= width else value[:width - 1] + "…"


def _renderables(path) -> list:
    path = str(path)
    sc = _scan(path, keep_messages=True)
    chans = _stats_channels(sc)
    out: list = []

    head = Table.grid(padding=(0, 2))
    head.add_column(style="bold")
    head.add_column()
    head.add_row("file", path)
    head.add_row("size", f"{os.path.getsize(path) / 1e6:.3f} MB, {sc.chunks} chunk(s)")
    times = [lt for cid, msgs in sc.messages.items() for lt, _ in (msgs[:1] + msgs[-1:])
             if cid in sc.channels and sc.channels[cid].topic.startswith(_STEP_PREFIXES)]
    steps = [c.message_count for c in chans if c.topic.startswith(_STEP_PREFIXES)]
    if times:
        t0, t1 = min(times) / 1e9, max(times) / 1e9
        head.add_row("simulated time", f"{t0:.6g} s to {t1:.6g} s (duration {t1 - t0:.6g} s)")
    else:
        head.add_row("simulated time", "no steps")
    head.add_row("steps", str(min(steps)) if steps else "0")
    stop = [c for c in chans if c.topic == "/run/stop"]
    reason = "none (the run was not closed)"
    if stop and sc.messages.get(stop[0].id):
        from railsim.results import schema as S
        m = S.StopReason.FromString(sc.messages[stop[0].id][-1][1])
        reason = m.reason + (f" ({_short(m.message)})" if m.message else "")
    head.add_row("stop reason", reason)
    if sc.truncated:
        head.add_row(Text("incomplete", style="bold yellow"), Text(sc.note, style="yellow"))
    out.append(head)

    meta = sc.metadata.get("railsim", {})
    if meta:
        t = Table(title="run metadata", title_justify="left", show_header=True)
        t.add_column("key", style="cyan")
        t.add_column("value", overflow="fold")
        for k, v in meta.items():
            t.add_row(k, _short(v))
        out.append(t)

    t = Table(title="channels", title_justify="left")
    t.add_column("topic", style="cyan")
    t.add_column("schema")
    t.add_column("messages", justify="right")
    for c in chans:
        t.add_row(c.topic, c.schema, str(c.message_count))
    out.append(t)

    summary = _decode_json(sc.metadata.get("summary", {}))
    if summary:
        t = Table(title="summary", title_justify="left")
        t.add_column("quantity", style="cyan")
        t.add_column("value", justify="right", overflow="fold")
        for k, v in summary.items():
            if isinstance(v, float):
                v = f"{v:.6g}"
            t.add_row(k, _short(v))
        out.append(t)
    else:
        out.append(Text("summary: none (the run was not closed)", style="yellow"))
    return out


def print_info(path, console: Console | None = None) -> None:
    """Print the description of a results file to ``console`` (a new rich Console if None).

    Raises :class:`railsim.errors.RailsimInputError` for a missing or non-MCAP file.
    """
    console = console or Console()
    console.print(Group(*_renderables(path)))


def info_text(path, width: int = 100) -> str:
    """The same description as plain text."""
    buf = io.StringIO()
    console = Console(file=buf, width=width, color_system=None, force_terminal=False, highlight=False, markup=False,
                      emoji=False)
    print_info(path, console)
    return buf.getvalue()


__all__ = ["info_text", "print_info"]
