"""Animations in place of the report's videos: matplotlib ``FuncAnimation`` as an embedded video.

The video is H.264 in an HTML5 ``<video>`` tag with the data inline, encoded by the ffmpeg binary
that the ``imageio-ffmpeg`` package ships, so the page needs no other file and no network. The tag
carries a poster: one frame of the animation as a PNG, drawn from the same figure at the video's own
pixel size and with the text metadata of every image of the book (:func:`scara.viz.style.png_metadata`),
so that the page shows the figure, not a black box, before the video plays.
"""

import base64
import io
import pathlib
import tempfile

from ..errors import ScaraValueError
from ..validate import int_index

__all__ = ["to_html"]


def _poster_writer(fps, bitrate, poster_frame):
    """An ``FFMpegWriter`` that also keeps frame ``poster_frame`` (an index from 0) as a PNG.

    The frame is kept as it is grabbed: while the animation saves, a draw of its figure does not start
    the animation over (after the save, the first draw would show its first frame again)."""
    from matplotlib.animation import FFMpegWriter

    from . import style

    class PosterWriter(FFMpegWriter):
        def setup(self, fig, outfile, dpi=None):
            super().setup(fig, outfile, dpi=dpi)
            self.frames, self.poster = 0, None

        def _keep(self):
            buf = io.BytesIO()
            self.fig.savefig(buf, format="png", dpi=self.dpi, metadata=style.png_metadata(self.fig, self.dpi))
            self.poster = buf.getvalue()

        def grab_frame(self, **savefig_kwargs):
            super().grab_frame(**savefig_kwargs)
            if self.frames == poster_frame:
                self._keep()
            self.frames += 1

    return PosterWriter(fps=fps, codec="h264", bitrate=bitrate, extra_args=["-pix_fmt", "yuv420p"])


def to_html(anim, fps=20, bitrate=600, fig=None, poster_frame=None):
    """An animation as an inline HTML5 video with a poster frame, wrapped for Jupyter's display.

    Parameters
    ----------
    anim : matplotlib.animation.Animation
    fps : int
        Frames per second of the video.
    bitrate : int
        Video bitrate, kbit/s (keeps the page light).
    fig : matplotlib.figure.Figure, optional
        The animated figure, closed once encoded so that it is not also shown as a still
        (default: the animation's own figure).
    poster_frame : int, optional
        Index (from 0) of the frame shown before the video plays, as a PNG of the video's pixel size
        (default: the last frame, where a run has reached its end).

    Returns
    -------
    IPython.display.HTML
        A ``<video>`` element with the MP4 inline as a ``data:`` URL and the poster as a ``data:`` PNG.

    Raises
    ------
    scara.errors.ScaraValueError
        If ``poster_frame`` is not a non-negative integer, or not below the number of frames.
    """
    import imageio_ffmpeg
    import matplotlib
    import matplotlib.pyplot as plt
    from IPython.display import HTML

    frames = sum(1 for _ in anim.new_saved_frame_seq())
    if poster_frame is None:
        poster_frame = frames - 1
    poster_frame = int_index(poster_frame, "poster_frame", low=0)
    if poster_frame >= frames:
        raise ScaraValueError(f"poster_frame must be below the number of frames ({frames}), got {poster_frame}")
    with matplotlib.rc_context({"animation.ffmpeg_path": imageio_ffmpeg.get_ffmpeg_exe()}):
        writer = _poster_writer(fps, bitrate, poster_frame)
        with tempfile.TemporaryDirectory() as tmp:
            path = pathlib.Path(tmp) / "animation.mp4"
            anim.save(path, writer=writer)
            data = base64.b64encode(path.read_bytes()).decode("ascii")
    fig = fig if fig is not None else getattr(anim, "_fig", None)
    if fig is not None:
        plt.close(fig)
    poster = base64.b64encode(writer.poster).decode("ascii")
    return HTML(
        f'<video controls loop muted playsinline poster="data:image/png;base64,{poster}"'
        ' style="max-width: 100%">'
        f'<source type="video/mp4" src="data:video/mp4;base64,{data}"></video>'
    )
