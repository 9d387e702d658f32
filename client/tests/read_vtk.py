"""Reads one exported frame with VTK's own XML readers (PyPI's `vtk`, what ParaView uses) and
prints it as JSON: the point count, the points and every point-data array, flattened in point
order, and the cell count and types.

Usage: read_vtk.py FILE.vtp|FILE.vtu
Exit code 3 when the `vtk` module is missing, so the test can tell that from a failed read.
"""

import json
import sys

try:
    from vtkmodules.vtkIOXML import vtkXMLPolyDataReader, vtkXMLUnstructuredGridReader
except ImportError as e:
    print(f"vtk module missing: {e}", file=sys.stderr)
    sys.exit(3)


def flat(array):
    """An array's tuples, flattened, as Python floats (exact for Float64)."""
    components = array.GetNumberOfComponents()
    return [
        array.GetComponent(i, c)
        for i in range(array.GetNumberOfTuples())
        for c in range(components)
    ]


def main():
    path = sys.argv[1]
    reader = vtkXMLPolyDataReader() if path.endswith(".vtp") else vtkXMLUnstructuredGridReader()
    reader.SetFileName(path)
    reader.Update()
    if reader.GetErrorCode() != 0:
        print(f"{path}: VTK reader error {reader.GetErrorCode()}", file=sys.stderr)
        sys.exit(1)
    data = reader.GetOutput()
    point_data = data.GetPointData()
    arrays = {}
    for k in range(point_data.GetNumberOfArrays()):
        array = point_data.GetArray(k)
        arrays[array.GetName()] = {
            "type": array.GetDataTypeAsString(),
            "components": array.GetNumberOfComponents(),
            "values": flat(array),
        }
    cells = data.GetNumberOfCells()
    print(
        json.dumps(
            {
                "points": data.GetNumberOfPoints(),
                "xyz": flat(data.GetPoints().GetData()) if data.GetPoints() else [],
                "arrays": arrays,
                "cells": cells,
                "cell_types": sorted({data.GetCellType(i) for i in range(cells)}),
                "cell_sizes": sorted({data.GetCell(i).GetNumberOfPoints() for i in range(cells)}),
            }
        )
    )


main()
