"""What the MPI tests do alike: a film against the 1-rank film, to the bit,
a render's errors as this rank sees them, a render's film and piece stats,
and a volume written as 4 pieces."""

import numpy as np
from vtkmodules.util.misc import calldata_type
from vtkmodules.util.vtkConstants import VTK_STRING


def against_one_rank(film, ref, ranks, problems, name=None):
    """The film's difference from the 1-rank film `ref`, as text for the
    test's line; a problem unless the two are the same bits."""
    difference = float(np.max(np.abs(film - ref)))
    off = int(np.count_nonzero(film != ref))
    if difference != 0:
        problems.append("%sthe %d-rank film differs from the 1-rank film by %g in %d pixels"
                        % (name + ": " if name else "", ranks, difference, off))
    return ", largest difference from 1 rank %.3g (%d of %d pixels differ, RMS %.2g)" % (
        difference, off, film.size, float(np.sqrt(np.mean((film - ref) ** 2))))


def messages_of(img, event, time=None):
    """Updates `img` (a SchlierenImage proxy; at `time` if given) and returns
    the messages of `event` ("ErrorEvent", "WarningEvent") it gave on this
    rank."""
    messages = []

    @calldata_type(VTK_STRING)
    def on_message(caller, name, message):
        messages.append(str(message))

    tag = img.GetClientSideObject().AddObserver(event, on_message)
    img.UpdatePipeline(time) if time is not None else img.UpdatePipeline()
    img.GetClientSideObject().RemoveObserver(tag)
    return messages


def errors_of(img):
    """The errors an update of `img` raised on this rank."""
    return messages_of(img, "ErrorEvent")


def warnings_of(img):
    """The warnings an update of `img` gave on this rank."""
    return messages_of(img, "WarningEvent")


def stops_with_its_message(img, rank, problems, words):
    """A render of a faulty density: on this rank it must raise an error
    holding every one of `words` and leave the film empty."""
    errors = errors_of(img)
    mine = img.GetClientSideObject().GetOutputDataObject(0).GetNumberOfPoints()
    said = " ".join(errors)
    named = all(w in said for w in words)
    print("rank %d: %d error(s), film points %d, density named: %s" % (rank, len(errors), mine,
                                                                      named))
    if not named or mine != 0:
        problems.append("rank %d: the NaN density did not stop it with its message (%r)"
                        % (rank, said[:300]))


def piece_render(img, settings):
    """`img` (a SchlierenImage proxy, Density "rho" at 48 x 40 unless
    `settings` say otherwise) rendered: rank 0's film, its PieceTrace and
    PieceMemory rows, this rank's warnings and the film's TracedRays."""
    from paraview import servermanager
    from vtkmodules.util import numpy_support
    img.Density = ["POINTS", "rho"]
    img.ImageResolution = [48, 40]
    for key, value in settings.items():
        setattr(img, key, value)
    warnings = warnings_of(img)
    data = servermanager.Fetch(img, 0)
    values = data.GetPointData().GetArray("Irradiance")
    if values is None:
        raise RuntimeError("no Irradiance on rank 0")
    stats = data.GetFieldData().GetArray("PieceTrace")
    rows = (numpy_support.vtk_to_numpy(stats).reshape(-1, stats.GetNumberOfComponents())
            if stats is not None else np.zeros((0, 8)))
    memory = data.GetFieldData().GetArray("PieceMemory")
    held = (numpy_support.vtk_to_numpy(memory).reshape(-1, 3) if memory is not None
            else np.zeros((0, 3)))
    traced = data.GetFieldData().GetArray("TracedRays").GetValue(0)
    return numpy_support.vtk_to_numpy(values).astype(np.float64), rows, held, warnings, traced


def write_pieces(writer, data, path):
    """`data` written by the parallel XML `writer` as 4 pieces."""
    writer.SetFileName(path)
    writer.SetInputData(data)
    writer.SetNumberOfPieces(4)
    writer.SetStartPiece(0)
    writer.SetEndPiece(3)
    # Inline binary, not appended: Debian 12's expat breaks VTK 9.2's reading
    # of appended data in some files.
    writer.SetDataModeToBinary()
    writer.Write()
