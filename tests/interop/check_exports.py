#!/usr/bin/python3
"""Reads granudrag's exports back with independent readers and compares them
with the artifacts, read with h5py: extended XYZ with ASE, VTK with meshio,
`granudrag table --csv` with pandas, and the artifacts' grids themselves with
xarray's h5netcdf engine (the netCDF-4 dimension scales). Every comparison is
exact (the exports print round-trip digits), NaN equal to NaN.

usage: check_exports.py GRANUDRAG CONFIG CACHE WORKDIR
"""
import json
import os
import subprocess
import sys

import ase.io
import h5py
import meshio
import numpy as np
import pandas as pd
import xarray as xr

granudrag, config, cache, work = sys.argv[1:5]
os.makedirs(work, exist_ok=True)
failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)


def same(a, b):
    # meshio gives a column (n, 1) for each scalar field.
    a, b = np.asarray(a, dtype=float).squeeze(), np.asarray(b, dtype=float).squeeze()
    return a.shape == b.shape and np.array_equal(a, b, equal_nan=True)


def run(*args):
    return subprocess.run([granudrag, *args], check=True, capture_output=True, text=True).stdout


status = json.loads(run("status", config, "--json", "--cache", cache))
cached = {}
for t in status["tasks"]:
    if t["state"] == "cached":
        cached.setdefault(t["stage"], []).append(t)
for stage in ("drag", "frames", "contacts", "stress", "fit", "steady"):
    check(stage in cached, f"the ci cache holds a current {stage} artifact")
if failures:
    sys.exit(1)


def export(task, fmt):
    out = os.path.join(work, f"{task['stage']}-{task['key'][:16]}.{fmt}")
    run("export", task["path"], "--format", fmt, "--out", out)
    return out


# --- particles: a drag run's final state (with velocities, spin, forces)
t = cached["drag"][0]
with h5py.File(t["path"], "r") as h5:
    s = {k: h5["final_state/" + k][()] for k in ("x", "y", "vx", "vy", "fx", "fy", "radius",
                                                  "omega", "lx", "ly", "kind", "species")}
atoms = ase.io.read(export(t, "xyz"), format="extxyz")
check(len(atoms) == len(s["x"]), f"xyz drag: {len(atoms)} particles")
check(same(atoms.positions[:, 0], s["x"]) and same(atoms.positions[:, 1], s["y"]),
      "xyz drag: positions equal the artifact's")
check(same(atoms.positions[:, 2], np.zeros(len(s["x"]))), "xyz drag: z = 0")
check(same(atoms.arrays["radius"], s["radius"]), "xyz drag: radii")
check(same(atoms.arrays["velo"][:, 0], s["vx"]) and same(atoms.arrays["velo"][:, 1], s["vy"]),
      "xyz drag: velocities")
check(same(atoms.arrays["force"][:, 0], s["fx"]) and same(atoms.arrays["force"][:, 1], s["fy"]),
      "xyz drag: forces")
if len(s["omega"]) == len(s["x"]):
    check(same(atoms.arrays["spin"], s["omega"]), "xyz drag: spin (omega)")
check(same(atoms.cell.lengths()[:2], [s["lx"], s["ly"]]), "xyz drag: Lattice = lx, ly")
check(list(atoms.pbc) == [True, False, False], "xyz drag: periodic in x only")
walls = np.array(atoms.get_chemical_symbols()) == "W"
check(same(walls, s["kind"] == 1), "xyz drag: the wall disks are species W")

# --- particles: every frame of a frames artifact
t = cached["frames"][0]
with h5py.File(t["path"], "r") as h5:
    fx, fy, ftime = h5["x"][()], h5["y"][()], h5["time"][()]
frames = ase.io.read(export(t, "xyz"), index=":", format="extxyz")
check(len(frames) == len(ftime), f"xyz frames: {len(frames)} frames")
check(all(same(a.positions[:, 0], fx[k]) and same(a.positions[:, 1], fy[k])
          for k, a in enumerate(frames)), "xyz frames: every frame's positions")
check(same([a.info["Time"] for a in frames], ftime), "xyz frames: the frame times")

# --- the contact network as VTK lines
t = cached["contacts"][0]
with h5py.File(t["path"], "r") as h5:
    c = {k: h5["contacts/" + k][()] for k in ("i", "fn", "ft", "overlap", "sliding", "branch_x",
                                              "branch_y")}
    px, py = h5["particles/x"][()], h5["particles/y"][()]
mesh = meshio.read(export(t, "vtk"))
lines = mesh.cells_dict["line"]
check(len(lines) == len(c["i"]), f"vtk contacts: {len(lines)} lines")
start, end = mesh.points[lines[:, 0]], mesh.points[lines[:, 1]]
check(same(start[:, 0], px[c["i"]]) and same(start[:, 1], py[c["i"]]),
      "vtk contacts: each line starts at r_i")
check(same(end[:, 0], px[c["i"]] - c["branch_x"]) and same(end[:, 1], py[c["i"]] - c["branch_y"]),
      "vtk contacts: and ends at r_i - branch")
for k in ("fn", "ft", "overlap", "sliding"):
    check(same(mesh.cell_data[k][0], c[k]), f"vtk contacts: {k} per line")

# --- grids: the coarse-grained stress and the Airy stress
for stage, fields in (("stress", ("field/sigma_xx", "field/sigma_xy", "field/sigma_yy",
                                  "field/density")),
                      ("fit", ("airy/sigma_xx", "airy/sigma_xy", "airy/sigma_yy"))):
    t = cached[stage][0]
    mesh = meshio.read(export(t, "vtk"))
    with h5py.File(t["path"], "r") as h5:
        group = fields[0].split("/")[0]
        gx, gy = h5[group + "/x"][()], h5[group + "/y"][()]
        X, Y = np.meshgrid(gx, gy)  # [y, x]: x fastest, as VTK orders points
        check(same(mesh.points[:, 0], X.ravel()) and same(mesh.points[:, 1], Y.ravel()),
              f"vtk {stage}: the grid nodes")
        for f in fields:
            check(same(mesh.point_data[f.replace("/", ".")], h5[f][()].ravel()),
                  f"vtk {stage}: {f}")

# --- the grids opened by xarray (h5netcdf) with their coordinates and units
for stage, group, fields in (("stress", "field", ("sigma_xx", "sigma_xy", "sigma_yx", "sigma_yy",
                                                  "density")),
                             ("fit", "airy", ("sigma_xx", "sigma_xy", "sigma_yy")),
                             ("fit", "two_term", ("sigma_xx", "sigma_xy", "sigma_yy"))):
    t = cached[stage][0]
    with xr.open_dataset(t["path"], engine="h5netcdf", group=group) as ds, \
            h5py.File(t["path"], "r") as h5:
        check(same(ds["x"], h5[group + "/x"][()]) and same(ds["y"], h5[group + "/y"][()]),
              f"xarray {stage}/{group}: the coordinates x, y")
        for f in fields:
            v = ds[f]
            check(v.dims == ("y", "x") and same(v, h5[f"{group}/{f}"][()]),
                  f"xarray {stage}/{group}: {f} (y, x)")
            check(v.attrs.get("units") == h5[f"{group}/{f}"].attrs["units"] and
                  isinstance(v.attrs.get("description"), str),
                  f"xarray {stage}/{group}: {f} units and description as text")
        if stage == "stress":
            v = ds["sigma_xx_seed"]
            check(v.dims == ("seed", "y", "x") and len(ds["seed"]) == v.shape[0] and
                  same(v.mean("seed"), ds["sigma_xx"]),
                  "xarray stress: the per-seed fields over the seed coordinate average to the mean")
    with xr.open_dataset(t["path"], engine="h5netcdf", phony_dims="sort") as root:
        check(isinstance(root.attrs.get("granudrag_manifest"), str),
              f"xarray {stage}: the root attributes read as text")

# --- the table of a stage, with pandas
table = os.path.join(work, "steady.csv")
with open(table, "w") as out:
    out.write(run("table", "steady", "--csv", "--cache", cache))
df = pd.read_csv(table, float_precision="round_trip")
current = [t for t in cached["steady"]]
check(len(df) >= len(current), f"table steady: {len(df)} rows for {len(current)} tasks of the config")
by_key = {t["key"][:16]: t for t in current}
matched = 0
for _, row in df.iterrows():
    t = by_key.get(row["key"])
    if t is None:
        continue
    with h5py.File(t["path"], "r") as h5:
        attr = h5.attrs["granudrag_summary"]
        summary = json.loads(attr.decode() if isinstance(attr, bytes) else attr)
    ok = row["V"] == summary["V"] and row["V_error"] == summary["V_error"]
    ok = ok and row["drag.force"] == summary["F_drag"]
    matched += ok
check(matched == len(current), f"table steady: V, V_error, drag.force of {matched} rows equal "
      "the artifacts'")
v_by_force = df.groupby("drag.force")["V"].count()
check(len(v_by_force) > 1, "table steady: pandas groups the rows by drag.force")

print(f"{len(failures)} failure(s)")
sys.exit(1 if failures else 0)
