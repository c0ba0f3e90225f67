"""A run on film: the scene at a fixed rate of simulated time, the time and the active node written on it.

``sparta-bt run TASK --sim --record DIR`` writes ``DIR/run.mp4`` (a GIF where no MP4 encoder
is installed, :mod:`sparta_bt.sim.video`) and ``DIR/last.png``, the scene as the run ended.
Frames are taken every ``1/fps`` simulated seconds, so the video plays at the run's own
pace. A backend that cannot render (a robot through the bridge) records nothing.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from ..sim.video import Video

FRAME_RATE = 10  # frames per simulated second


class Recording:
    """Film of ``backend``'s scene into ``folder``: :meth:`tick` after each tree tick, :meth:`close` at the end."""

    def __init__(self, folder, backend, title: str = "", width: int = 640, height: int = 480, fps: int = FRAME_RATE):
        self.folder = Path(folder)
        self.backend = backend
        self.title = title
        self.camera = backend.camera(width, height)
        self.fps = fps
        self.video = Video(self.folder / "run.mp4", fps=fps)
        self._last: Any = None

    def tick(self, t: float, tip) -> None:
        """Add the frames due by time ``t`` (seconds), captioned with ``t`` and the tree's ``tip``."""
        if self.video.frames > t * self.fps:
            return
        node = tip.name.rsplit(".", 1)[-1] if tip is not None else "-"
        status = tip.status.name.lower() if tip is not None else ""
        msg = (tip.feedback_message or "") if tip is not None else ""
        msg = msg.rsplit(": ", 1)[-1][:70]
        lines = [f"{self.title}   t = {t:5.1f} s", f"{node} ({status}) {msg}".rstrip()]
        self._last = self.backend.render(self.camera, caption=lines)
        while self.video.frames <= t * self.fps:
            self.video.add(self._last)

    def close(self) -> Path | None:
        """Finish the video and write the last frame as ``last.png``; the video's path (None: no frame)."""
        path = self.video.close()
        if self._last is not None:
            from PIL import Image

            Image.fromarray(self._last).save(self.folder / "last.png")
        return path


__all__ = ["FRAME_RATE", "Recording"]
