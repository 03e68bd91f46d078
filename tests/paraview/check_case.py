"""Opens a cgdem run's output the way a user does, with ParaView's own readers, and checks it.

Run by ParaView's pvpython (tests/paraview/check_paraview.sh runs it inside a Debian root that holds
Debian's paraview package):

    pvpython check_case.py RUN_FOLDER MESH_VTU REFERENCE_JSON

- case.pvd through the PVD reader, at every time step: the gas block has the mesh's cells and points
  (from REFERENCE_JSON) and the parcel block as many points as its .vtp declares;
- at the last time step, every cell array and every parcel array, and the parcel positions, equal the values
  cgdem held (REFERENCE_JSON, from tests/paraview/paraview_reference) exactly: the files hold Float64, so
  "to the written precision" is bitwise;
- mesh.vtu through the XML unstructured-grid reader: the same cell and point counts and positive volumes.
Prints what it found and exits 1 on the first kind of failure (all failures listed), 0 when everything holds.
"""
import json
import os
import re
import sys

from paraview.simple import GetParaViewVersion, PVDReader, XMLUnstructuredGridReader

run_folder, mesh_vtu, reference_path = sys.argv[1:4]
with open(reference_path) as f:
    reference = json.load(f)
failures = []


def fail(message):
    failures.append(message)
    print("FAIL " + message, flush=True)


def leaves(data):
    """The leaf datasets of a composite output (the PVD reader gives one block per part)."""
    if data is None:
        return []
    if not data.IsA("vtkCompositeDataSet"):
        return [data]
    found = []
    iterator = data.NewIterator()
    iterator.InitTraversal()
    while not iterator.IsDoneWithTraversal():
        found.append(iterator.GetCurrentDataObject())
        iterator.GoToNextItem()
    return found


def declared_points(vtp_path):
    """NumberOfPoints of the file's <Piece>, from its first bytes (the XML header precedes any data)."""
    with open(vtp_path, "rb") as f:
        head = f.read(4096).decode("latin-1")
    match = re.search(r'<Piece NumberOfPoints="(\d+)"', head)
    return int(match.group(1)) if match else None


def pvd_files():
    with open(os.path.join(run_folder, "case.pvd")) as f:
        text = f.read()
    entries = re.findall(r'<DataSet timestep="([^"]+)"[^>]*file="([^"]+)"', text)
    by_time = {}
    for time, name in entries:
        by_time.setdefault(float(time), []).append(name)
    return by_time


def compare_array(what, vtk_array, expected, components):
    if vtk_array is None:
        fail(f"{what}: array missing")
        return
    if vtk_array.GetNumberOfComponents() != components:
        fail(f"{what}: {vtk_array.GetNumberOfComponents()} components, cgdem has {components}")
        return
    n = vtk_array.GetNumberOfTuples() * components
    if n != len(expected):
        fail(f"{what}: {n} values, cgdem has {len(expected)}")
        return
    worst, where = 0.0, -1
    for k in range(n):
        got = vtk_array.GetComponent(k // components, k % components)
        if got != expected[k]:
            difference = abs(got - expected[k])
            if difference > worst or where < 0:
                worst, where = difference, k
    if where >= 0:
        fail(f"{what}: differs from cgdem's value, worst at value {where} by {worst:.3g}")
    else:
        print(f"  {what}: {n} values equal cgdem's", flush=True)


print(f"ParaView {GetParaViewVersion()}", flush=True)
cells, points = reference["cells_count"], reference["points_count"]
files = pvd_files()

reader = PVDReader(FileName=os.path.join(run_folder, "case.pvd"))
times = list(reader.TimestepValues) if reader.TimestepValues else [0.0]
if len(times) != len(files):
    fail(f"case.pvd: ParaView sees {len(times)} time steps, the file lists {len(files)}")
algorithm = reader.GetClientSideObject()
last_gas = last_parcels = None
for time in times:
    reader.UpdatePipeline(time)
    blocks = leaves(algorithm.GetOutputDataObject(0))
    gas = [b for b in blocks if b is not None and b.IsA("vtkUnstructuredGrid")]
    parcels = [b for b in blocks if b is not None and b.IsA("vtkPolyData")]
    if len(gas) != 1 or gas[0].GetNumberOfCells() != cells or gas[0].GetNumberOfPoints() != points:
        got = [(g.GetNumberOfCells(), g.GetNumberOfPoints()) for g in gas]
        fail(f"t = {time:g}: gas block (cells, points) {got}, expected [({cells}, {points})]")
    vtp = [n for n in files.get(time, []) if n.endswith(".vtp")]
    expected_parcels = declared_points(os.path.join(run_folder, vtp[0])) if vtp else None
    if len(parcels) != 1 or expected_parcels is None or parcels[0].GetNumberOfPoints() != expected_parcels:
        fail(f"t = {time:g}: parcel block has {[p.GetNumberOfPoints() for p in parcels]} points, "
             f"its file declares {expected_parcels}")
    if gas:
        last_gas = gas[0]
    if parcels:
        last_parcels = parcels[0]
print(f"case.pvd: {len(times)} time steps read", flush=True)

if abs(times[-1] - reference["time"]) > 1e-12 * max(1.0, reference["time"]):
    fail(f"last time step {times[-1]} is not the reference time {reference['time']}")
if last_gas is not None and last_gas.GetNumberOfCells() == cells:
    for name, field in reference["cells"].items():
        compare_array(f"gas {name}", last_gas.GetCellData().GetArray(name), field["values"], field["components"])
if last_parcels is not None:
    positions = reference["parcel_positions"]
    if last_parcels.GetNumberOfPoints() * 3 != len(positions):
        fail(f"parcels: {last_parcels.GetNumberOfPoints()} at the end, cgdem has {len(positions) // 3}")
    else:
        compare_array("parcel positions", last_parcels.GetPoints().GetData(), positions, 3)
        for name, field in reference["parcels"].items():
            compare_array(f"parcel {name}", last_parcels.GetPointData().GetArray(name), field["values"],
                          field["components"])

mesh = XMLUnstructuredGridReader(FileName=[mesh_vtu])
mesh.UpdatePipeline()
grid = mesh.GetClientSideObject().GetOutputDataObject(0)
if grid is None or grid.GetNumberOfCells() != cells or grid.GetNumberOfPoints() != points:
    got = (grid.GetNumberOfCells(), grid.GetNumberOfPoints()) if grid else None
    fail(f"mesh.vtu: (cells, points) {got}, expected ({cells}, {points})")
else:
    volume = grid.GetCellData().GetArray("volume")
    if volume is None or min(volume.GetValue(k) for k in range(volume.GetNumberOfTuples())) <= 0.0:
        fail("mesh.vtu: no positive 'volume' array")
    else:
        print(f"mesh.vtu: {cells} cells, {points} points, volumes positive", flush=True)

if failures:
    print(f"{len(failures)} failures", flush=True)
    sys.exit(1)
print("ParaView read everything cgdem wrote", flush=True)
