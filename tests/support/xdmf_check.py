"""Opens a pdcgm XDMF file with ParaView's two XDMF readers and checks what they load against
the HDF5 file it describes, read independently with h5dump (tests/cli/xdmf_reader.sh).

    python3 xdmf_check.py XMF H5 WHICH

WHICH names the frames of H5 that XMF must show, found here from the HDF5 file alone:
  peak  one snapshot, the frame nearest in time to the first row of the /history stress
        maximum (postproc's <name>_peak.xmf)
  end   one snapshot, the last frame (<name>_end.xmf)
  all   a temporal collection of every frame, less those whose time does not exceed the one
        before (pdsolve's sidecar)

Per reader — vtkXdmfReader (ParaView's "XDMF Reader", XDMF 2) and vtkXdmf3Reader (its Xdmf3
readers) — and per time step: the point count and cell count are /points/x's rows, the points
are /points/x, damage and u are /frames/<k>/{damage,u} and body is /points/body, all bit for
bit (the readers copy the doubles and integers from the file), and the time is /frames/<k>@t
(vtkXdmf3Reader gives a single grid no time: a snapshot is checked untimed there).
Exit status 0 if all hold, 1 otherwise, one line per problem on stdout.
"""
import array
import functools
import os
import subprocess
import sys
import tempfile

from vtkmodules.vtkCommonExecutionModel import vtkStreamingDemandDrivenPipeline
from vtkmodules.vtkIOXdmf2 import vtkXdmfReader
from vtkmodules.vtkIOXdmf3 import vtkXdmf3Reader


@functools.lru_cache(maxsize=None)
def h5_data(h5, path, typecode):
    """Dataset `path` of `h5` as a flat tuple: h5dump writes its little-endian bytes. Cached:
    both readers are checked against the same data."""
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "data.bin")
        subprocess.run(["h5dump", "-d", path, "-b", "LE", "-o", out, h5],
                       check=True, stdout=subprocess.DEVNULL)
        values = array.array(typecode)
        with open(out, "rb") as f:
            values.frombytes(f.read())
    if sys.byteorder != "little":
        values.byteswap()
    return tuple(values)


def h5_scalar_attribute(h5, path):
    """Attribute `path` (OBJECT/NAME) of `h5` as a float, printed by h5dump with 17 digits."""
    text = subprocess.run(["h5dump", "-m", "%.17g", "-a", path, h5], check=True,
                          capture_output=True, text=True).stdout
    for line in text.splitlines():
        if "(0):" in line:
            return float(line.split("(0):")[1])
    raise ValueError(f"{h5}: no value in h5dump -a {path}")


def frame_count(h5):
    text = subprocess.run(["h5ls", h5 + "/frames"], check=True, capture_output=True,
                          text=True).stdout
    return len(text.splitlines())


def expected_frames(h5, which):
    """Indices k of the frames the XDMF file must show, one per time step."""
    times = [h5_scalar_attribute(h5, f"/frames/{k}/t") for k in range(frame_count(h5))]
    if which == "end":
        return [len(times) - 1], times
    if which == "peak":
        t = h5_data(h5, "/history/t", "d")
        stress = h5_data(h5, "/history/stress", "d")
        row = max(range(len(stress)), key=lambda i: (stress[i], -i))
        best = 0
        for k in range(1, len(times)):
            if abs(times[k] - t[row]) < abs(times[best] - t[row]):
                best = k
        return [best], times
    frames = [0]
    for k in range(1, len(times)):
        if times[k] > times[frames[-1]]:
            frames.append(k)
    return frames, times


def vtk_values(array_):
    return tuple(array_.GetValue(i) for i in range(array_.GetNumberOfValues()))


def check(reader_class, xmf, h5, frames, times, problems):
    name = reader_class.__name__
    known = len(problems)
    reader = reader_class()
    reader.SetFileName(xmf)
    reader.UpdateInformation()
    info = reader.GetOutputInformation(0)
    steps = info.Get(vtkStreamingDemandDrivenPipeline.TIME_STEPS())
    steps = list(steps) if steps else []
    want_steps = [times[k] for k in frames]
    # vtkXdmf3Reader gives a time only to the grids of a temporal collection; a snapshot's
    # single grid loads without one (its <Time> is ignored), and is checked as it loads.
    untimed = not steps and len(frames) == 1 and reader_class is vtkXdmf3Reader
    if untimed:
        steps = [None]
    elif steps != want_steps:
        problems.append(f"{name}: {xmf}: time steps {steps[:4]}... ({len(steps)}), expected "
                        f"{want_steps[:4]}... ({len(want_steps)}) from {h5}")
        return
    x = h5_data(h5, "/points/x", "d")
    body = h5_data(h5, "/points/body", "i")
    n = len(body)
    for t, k in zip(steps, frames):
        if t is None:
            reader.Update()
        else:
            reader.UpdateTimeStep(t)
        grid = reader.GetOutputDataObject(0)
        where = f"{name}: {xmf} at t = {t!r} (frame {k})"
        if grid.GetNumberOfPoints() != n or grid.GetNumberOfCells() != n:
            problems.append(f"{where}: {grid.GetNumberOfPoints()} points and "
                            f"{grid.GetNumberOfCells()} cells, expected {n} ({h5} /points/body)")
            continue
        if vtk_values(grid.GetPoints().GetData()) != x:
            problems.append(f"{where}: the points differ from {h5} /points/x")
        data = grid.GetPointData()
        for field, want, components in (
                ("damage", h5_data(h5, f"/frames/{k}/damage", "d"), 1),
                ("u", h5_data(h5, f"/frames/{k}/u", "d"), 3),
                ("body", body, 1)):
            got = data.GetArray(field)
            if got is None:
                problems.append(f"{where}: no point array '{field}'")
            elif got.GetNumberOfComponents() != components or got.GetNumberOfTuples() != n:
                problems.append(f"{where}: '{field}' is {got.GetNumberOfTuples()} x "
                                f"{got.GetNumberOfComponents()}, expected {n} x {components}")
            elif vtk_values(got) != want:
                problems.append(f"{where}: '{field}' differs from {h5}")
    if len(problems) > known:
        return
    timing = "untimed" if untimed else f"{len(steps)} time step(s)"
    print(f"{name}: {os.path.basename(xmf)}: {n} points, {timing} (frames {frames[0]}.."
          f"{frames[-1]}) read")


def main():
    if len(sys.argv) != 4 or sys.argv[3] not in ("peak", "end", "all"):
        print(__doc__)
        return 2
    # An absolute path: vtkXdmf3Reader joins a relative HDF5 reference to a bare file name
    # without its folder ("r_peak.xmf../r.h5"); ParaView always hands it absolute paths.
    xmf, h5, which = os.path.abspath(sys.argv[1]), sys.argv[2], sys.argv[3]
    frames, times = expected_frames(h5, which)
    problems = []
    for reader_class in (vtkXdmfReader, vtkXdmf3Reader):
        check(reader_class, xmf, h5, frames, times, problems)
    for p in problems:
        print("FAIL:", p)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
