# PyAV: two buffer sources -> polaroverture -> buffersink, in the Python of
# the system. Writes the output frames' gray samples to OUT (raw) and one
# line "pts" per frame to stdout; the inputs are the frames that
# drop_in.sh also gives the project's own ffmpeg (A.gray, B.gray).
#   python3 pyav_graph.py A.gray B.gray WIDTH HEIGHT FRAMES OPTIONS OUT
import sys
from fractions import Fraction

import av
import av.filter
import numpy as np

a_path, b_path, width, height, count, options, out_path = sys.argv[1:]
width, height, count = int(width), int(height), int(count)
size = width * height
args = "video_size=%dx%d:pix_fmt=gray:time_base=1/25:pixel_aspect=1/1" % (width, height)

graph = av.filter.Graph()
main = graph.add("buffer", args)
second = graph.add("buffer", args)
transition = graph.add("polaroverture", options)
sink = graph.add("buffersink")
main.link_to(transition, 0, 0)
second.link_to(transition, 0, 1)
transition.link_to(sink)
graph.configure()


def frames(path):
    data = np.fromfile(path, np.uint8)
    for k in range(count):
        frame = av.VideoFrame.from_ndarray(
            data[k * size:(k + 1) * size].reshape(height, width), format="gray")
        frame.pts = k
        frame.time_base = Fraction(1, 25)
        yield frame


out = []


def drain():
    while True:
        try:
            out.append(sink.pull())
        except (BlockingIOError, EOFError, av.AVError):
            return


for fa, fb in zip(frames(a_path), frames(b_path)):
    main.push(fa)
    second.push(fb)
    drain()
main.push(None)
second.push(None)
drain()

with open(out_path, "wb") as f:
    for frame in out:
        f.write(frame.to_ndarray().tobytes())
        print(frame.pts)
