"""Pictures in a row as a video file: MP4 where an encoder is installed, an animated GIF where not.

MP4 goes through imageio's ffmpeg plugin (the ``imageio-ffmpeg`` wheel carries its own
ffmpeg binary: nothing is downloaded at run time; ``pip install sparta-bt[video]``). Where
that wheel is missing, :class:`Video` writes a GIF with Pillow instead and says so in
:attr:`Video.note`. Either way the file is complete only after :meth:`Video.close`.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np


def mp4_available() -> bool:
    """Whether an MP4 encoder is installed (imageio's ffmpeg plugin and its binary)."""
    try:
        import imageio  # noqa: F401  the writer
        import imageio_ffmpeg  # its ffmpeg binary

        return Path(imageio_ffmpeg.get_ffmpeg_exe()).exists()
    except Exception:  # not installed, or its binary is missing for this platform
        return False


class Video:
    """Frames (``(H, W, 3)`` uint8, all one size) written to ``path`` at ``fps``; ``path``'s suffix becomes ``.gif``
    where no MP4 encoder is installed (see :attr:`path` after the first frame, and :attr:`note`)."""

    def __init__(self, path, fps: float = 10.0):
        self.path = Path(path)
        self.fps = float(fps)
        self.frames = 0
        self.note = ""
        self._writer: Any = None
        self._gif: list = []
        if self.path.suffix.lower() == ".mp4" and not mp4_available():
            self.path = self.path.with_suffix(".gif")
            self.note = "no MP4 encoder installed (pip install 'sparta-bt[video]'): wrote a GIF"

    def add(self, frame: np.ndarray) -> None:
        """Append one picture."""
        frame = np.ascontiguousarray(frame[:, :, :3], dtype=np.uint8)
        if self.path.suffix.lower() == ".mp4":
            h, w = frame.shape[:2]  # H.264 in yuv420p needs even sides: the edge row or column repeats
            if h % 2 or w % 2:
                frame = np.pad(frame, ((0, h % 2), (0, w % 2), (0, 0)), mode="edge")
            if self._writer is None:
                import imageio.v2 as imageio

                self.path.parent.mkdir(parents=True, exist_ok=True)
                self._writer = imageio.get_writer(
                    self.path,
                    fps=self.fps,
                    codec="libx264",
                    quality=7,
                    pixelformat="yuv420p",
                    macro_block_size=2,
                    ffmpeg_log_level="error",
                )
            self._writer.append_data(frame)
        else:
            from PIL import Image

            self._gif.append(Image.fromarray(frame).quantize(colors=128, method=Image.Quantize.MEDIANCUT))
        self.frames += 1

    def close(self) -> Path | None:
        """Finish the file; its path, or None when no frame was added (no file is written then)."""
        if self._writer is not None:
            self._writer.close()
            self._writer = None
        elif self._gif:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            self._gif[0].save(
                self.path,
                save_all=True,
                append_images=self._gif[1:],
                duration=max(20, int(round(1000 / self.fps))),  # viewers play shorter delays at 100 ms
                loop=0,
            )
            self._gif = []
        return self.path if self.frames else None


__all__ = ["Video", "mp4_available"]
