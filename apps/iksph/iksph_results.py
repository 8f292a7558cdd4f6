"""Reads a results folder's last frame with VTK's own reader (Debian's python3-vtk9).
Shared by the program's scripts (iksph_failures.py) and by the tests, the benchmarks and
the reference models, which import it from here; nothing in apps/ imports from tests/."""
import csv

import vtk
from vtk.util.numpy_support import vtk_to_numpy


def read_frame(run_dir, file):
    """(points as an N x 3 array, {array name: values}) of one frame, `file` as frames.csv
    names it."""
    reader = vtk.vtkXMLUnstructuredGridReader()
    reader.SetFileName(f"{run_dir}/{file}")
    reader.Update()
    grid = reader.GetOutput()
    data = grid.GetPointData()
    arrays = {data.GetArrayName(k): vtk_to_numpy(data.GetArray(k))
              for k in range(data.GetNumberOfArrays())}
    return vtk_to_numpy(grid.GetPoints().GetData()), arrays


def last_frame(run_dir):
    """(points as an N x 3 array, {array name: values}) of the last frame in frames.csv."""
    with open(f"{run_dir}/frames.csv") as f:
        rows = list(csv.DictReader(f))
    return read_frame(run_dir, rows[-1]["file"])
