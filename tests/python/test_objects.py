"""The shipped objects (assets/objects/README.md) against things made without the generator: its
files regenerate byte for byte; each mesh, read here by its own small reader (OBJ, binary STL,
binary PLY), is closed, manifold and outward; volume, centre of mass and inertia integrated by
the divergence theorem (surface integrals, a cubic-exact triangle rule) equal the closed forms of
a box, a regular n-gon prism and two boxes within 1e-9; the URDF inertials equal the closed
forms; textures exist and are mapped. Needs only numpy and cv2 (no vfgrasp build)."""
import math
import pathlib
import struct
import subprocess
import sys
import xml.etree.ElementTree as ET

import cv2
import numpy as np
import pytest

OBJECTS_DIR = pathlib.Path(__file__).resolve().parents[2] / "assets" / "objects"
SCRIPT = OBJECTS_DIR / "make_objects.py"
NAMES = ["box", "cylinder", "hex_prism", "l_bracket"]
RTOL = 1e-9
MAX_FILE_BYTES = 200_000
GENERATED_SUFFIXES = {".obj", ".mtl", ".png", ".stl", ".ply", ".urdf"}


# ---------------------------------------------------------------------------------------------
# Closed forms: (volume, centre of mass, inertia about it per unit density), from the README's
# dimensions alone


def box_solid(size, centre):
    a, b, c = size
    volume = a * b * c
    return volume, np.array(centre, float), volume / 12 * np.diag([b * b + c * c, a * a + c * c,
                                                                  a * a + b * b])


def regular_prism_solid(n, circumradius, length, centre):
    """A prism over a regular n-gon (axis z): area (n/2) R^2 sin(2pi/n), polar second moment of
    area (n/12) R^4 sin(2pi/n) (2 + cos(2pi/n)), half of it about each in-plane axis."""
    theta = 2 * math.pi / n
    area = n / 2 * circumradius**2 * math.sin(theta)
    polar = n / 12 * circumradius**4 * math.sin(theta) * (2 + math.cos(theta))
    volume = area * length
    lateral = polar / 2 * length + volume * length**2 / 12
    return volume, np.array(centre, float), np.diag([lateral, lateral, polar * length])


def hexagonal_prism_solid(side, length):
    """Regular hexagon of side a: area 3 sqrt(3)/2 a^2, polar moment 5 sqrt(3)/8 a^4."""
    area, polar = 1.5 * math.sqrt(3) * side**2, 5 * math.sqrt(3) / 8 * side**4
    volume = area * length
    lateral = polar / 2 * length + volume * length**2 / 12
    return volume, np.zeros(3), np.diag([lateral, lateral, polar * length])


def union(*solids):
    """Disjoint solids as one: volumes add, inertia moved to the common centre (parallel axes)."""
    volume = sum(v for v, _, _ in solids)
    com = sum(v * c for v, c, _ in solids) / volume
    inertia = np.zeros((3, 3))
    for v, c, i in solids:
        d = c - com
        inertia += i + v * (d @ d * np.eye(3) - np.outer(d, d))
    return volume, com, inertia


MM = 1e-3
CLOSED = {  # density kg/m^3, solid
    "box": (700.0, box_solid([60 * MM, 40 * MM, 30 * MM], [0, 0, 0])),
    "cylinder": (1000.0, regular_prism_solid(64, 25 * MM, 80 * MM, [0, 0, 40 * MM])),
    "hex_prism": (1150.0, hexagonal_prism_solid(20 * MM, 60 * MM)),
    "l_bracket": (2700.0, union(box_solid([60 * MM, 30 * MM, 8 * MM], [30 * MM, 15 * MM, 4 * MM]),
                                box_solid([8 * MM, 30 * MM, 42 * MM], [4 * MM, 15 * MM, 29 * MM]))),
}


# ---------------------------------------------------------------------------------------------
# Readers, one per format, written from the formats' descriptions


def read_obj(path):
    """{'v', 'vt', 'vn': arrays, 'f': per triangle three (v, vt, vn) 0-based, 'mtllib'}."""
    out = {"v": [], "vt": [], "vn": [], "f": [], "mtllib": None}
    for line in path.read_text().splitlines():
        key, *rest = line.split() or [""]
        if key in ("v", "vt", "vn"):
            out[key].append([float(x) for x in rest])
        elif key == "f":
            assert len(rest) == 3, f"{path}: not a triangle: {line}"
            out["f"].append([[int(i) - 1 for i in corner.split("/")] for corner in rest])
        elif key == "mtllib":
            out["mtllib"] = rest[0]
    return {k: (np.array(v) if k != "mtllib" else v) for k, v in out.items()}


def read_stl(path):
    """Binary STL: triangles (M x 3 x 3) and the stored normals (M x 3)."""
    data = path.read_bytes()
    assert not data.startswith(b"solid"), "a binary STL must not look like an ASCII one"
    (count,) = struct.unpack_from("<I", data, 80)
    assert len(data) == 84 + 50 * count
    rec = np.dtype([("n", "<f4", 3), ("p", "<f4", (3, 3)), ("attr", "<u2")])
    records = np.frombuffer(data, rec, count, 84)
    return records["p"].astype(float), records["n"].astype(float)


def read_ply(path):
    """Binary little-endian PLY with double x y z and uchar-counted int triangles."""
    data = path.read_bytes()
    end = data.index(b"end_header\n") + len(b"end_header\n")
    header = [line for line in data[:end].decode("ascii").splitlines()
              if not line.startswith("comment")]
    assert header[:2] == ["ply", "format binary_little_endian 1.0"]
    vertices, faces = (int(line.split()[2]) for line in header if line.startswith("element"))
    assert header[3:6] == [f"property double {c}" for c in "xyz"], header
    assert header[7] == "property list uchar int vertex_indices"
    positions = np.frombuffer(data, "<f8", 3 * vertices, end).reshape(-1, 3)
    face_dtype = np.dtype([("count", "u1"), ("index", "<i4", 3)])
    records = np.frombuffer(data, face_dtype, faces, end + 24 * vertices)
    assert (records["count"] == 3).all() and end + 24 * vertices + 13 * faces == len(data)
    return positions, records["index"].astype(np.int64)


def weld(corners):
    """Triangles (M x 3 x 3) to shared positions and indices, by exact coordinates."""
    positions, index = np.unique(corners.reshape(-1, 3), axis=0, return_inverse=True)
    return positions, index.reshape(-1, 3)


def urdf_of(name):
    root = ET.parse(OBJECTS_DIR / name / f"{name}.urdf").getroot()
    (link,) = root.findall("link")
    return link


def mesh_in_metres(name):
    """(positions in metres, triangles) of the object's collision mesh, as its URDF names it."""
    mesh = urdf_of(name).find("collision/geometry/mesh")
    path = OBJECTS_DIR / name / mesh.get("filename")
    scale = np.array([float(s) for s in mesh.get("scale", "1 1 1").split()])
    if path.suffix == ".obj":
        obj = read_obj(path)
        positions, triangles = obj["v"], obj["f"][:, :, 0]
    elif path.suffix == ".stl":
        positions, triangles = weld(read_stl(path)[0])
    else:
        positions, triangles = read_ply(path)
    return positions * scale, triangles


# ---------------------------------------------------------------------------------------------
# Mass properties by the divergence theorem: volume integrals as surface integrals over the
# triangles, each exact with the 7-point rule of degree 3 (vertices 1/20, edge midpoints 2/15,
# centroid 9/20)

RULE_WEIGHTS = np.array([1 / 20] * 3 + [2 / 15] * 3 + [9 / 20])
RULE_POINTS = np.array([[1, 0, 0], [0, 1, 0], [0, 0, 1], [0.5, 0.5, 0], [0, 0.5, 0.5],
                        [0.5, 0, 0.5], [1 / 3, 1 / 3, 1 / 3]])  # barycentric


def surface_integral(positions, triangles, f):
    """Sum over triangles of the integral of f(x) n dA: f maps points (..., 3) to (..., k);
    returns (k, 3), row a = integral of f_a n."""
    corners = positions[triangles]  # M x 3 x 3
    area_vectors = 0.5 * np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0])
    points = np.einsum("qk,mkd->mqd", RULE_POINTS, corners)  # M x 7 x 3
    means = np.einsum("q,mqa->ma", RULE_WEIGHTS, f(points))  # M x k: mean of f over each
    return means.T @ area_vectors


def mesh_solid(positions, triangles):
    """(volume, centre of mass, inertia about it per unit density) from surface integrals."""
    x = lambda p, i: p[..., i]
    vol = surface_integral(positions, triangles, lambda p: p)  # integral of x_a n_b
    volume = vol[0, 0]
    assert np.allclose(np.diag(vol), volume, rtol=1e-12, atol=0)  # div of x e_a, every a
    first = np.diag(surface_integral(positions, triangles, lambda p: p**2)) / 2
    cubes = np.diag(surface_integral(positions, triangles, lambda p: p**3)) / 3
    second = np.diag(cubes)
    for i, j in ((0, 1), (0, 2), (1, 2)):  # x_i x_j = div(x_i^2 x_j / 2 e_i)
        mixed = surface_integral(positions, triangles, lambda p: (x(p, i)**2 * x(p, j))[..., None])
        second[i, j] = second[j, i] = mixed[0, i] / 2
    com = first / volume
    at_com = second - volume * np.outer(com, com)
    return volume, com, np.trace(at_com) * np.eye(3) - at_com


def assert_solid_equal(got, want, size):
    """Volume relative, centre of mass relative to the object's size, inertia relative to its
    largest entry, each within RTOL."""
    assert got[0] == pytest.approx(want[0], rel=RTOL, abs=0)
    assert np.abs(got[1] - want[1]).max() <= RTOL * size, (got[1], want[1])
    assert np.abs(got[2] - want[2]).max() <= RTOL * np.abs(want[2]).max(), (got[2], want[2])


# ---------------------------------------------------------------------------------------------
# Tests


def test_the_script_regenerates_the_committed_files_byte_for_byte(tmp_path):
    """Every file it writes is committed as written, and every committed mesh, texture or URDF
    of an object is one it writes (hand-made files, a tag layout say, may sit beside them)."""
    subprocess.run([sys.executable, str(SCRIPT), "--out", str(tmp_path)], check=True)
    assert sorted(p.name for p in tmp_path.iterdir()) == NAMES
    for name in NAMES:
        made = sorted(p.name for p in (tmp_path / name).iterdir())
        committed = sorted(p.name for p in (OBJECTS_DIR / name).iterdir()
                           if p.suffix in GENERATED_SUFFIXES)
        assert made == committed, name
        for file_name in made:
            same = (tmp_path / name / file_name).read_bytes() == \
                (OBJECTS_DIR / name / file_name).read_bytes()
            assert same, f"{name}/{file_name} differs from what make_objects.py writes"


def test_every_shipped_file_is_small():
    for path in OBJECTS_DIR.rglob("*"):
        assert not path.is_file() or path.stat().st_size < MAX_FILE_BYTES, path


@pytest.mark.parametrize("name", NAMES)
def test_mesh_is_closed_manifold_and_outward(name):
    positions, triangles = mesh_in_metres(name)
    assert len(np.unique(positions, axis=0)) == len(positions), "duplicate vertices"
    corners = positions[triangles]
    doubled_areas = np.linalg.norm(np.cross(corners[:, 1] - corners[:, 0],
                                            corners[:, 2] - corners[:, 0]), axis=1)
    assert doubled_areas.min() > 1e-12, "degenerate triangle"
    directed = np.concatenate([triangles[:, [0, 1]], triangles[:, [1, 2]], triangles[:, [2, 0]]])
    assert len(np.unique(directed, axis=0)) == len(directed), "a directed edge twice: not oriented"
    reversed_ = {tuple(e) for e in directed[:, ::-1]}
    assert all(tuple(e) in reversed_ for e in directed), "an edge with one triangle: open"
    edges = len(directed) // 2
    assert len(positions) - edges + len(triangles) == 2, "not one closed genus-0 surface"
    assert mesh_solid(positions, triangles)[0] > 0, "inward winding (negative volume)"


@pytest.mark.parametrize("name", NAMES)
def test_mass_properties_match_the_closed_forms(name):
    positions, triangles = mesh_in_metres(name)
    assert_solid_equal(mesh_solid(positions, triangles), CLOSED[name][1], np.ptp(positions))


@pytest.mark.parametrize("name", NAMES)
def test_urdf_inertial_equals_the_closed_form(name):
    link = urdf_of(name)
    density, (volume, com, inertia) = CLOSED[name]
    inertial = link.find("inertial")
    assert inertial.find("origin").get("rpy") == "0 0 0"
    origin = np.array([float(v) for v in inertial.find("origin").get("xyz").split()])
    mass = float(inertial.find("mass").get("value"))
    e = inertial.find("inertia").attrib
    urdf_inertia = np.array([[e["ixx"], e["ixy"], e["ixz"]], [e["ixy"], e["iyy"], e["iyz"]],
                             [e["ixz"], e["iyz"], e["izz"]]], dtype=float)
    size = np.ptp(mesh_in_metres(name)[0])
    assert_solid_equal((mass, origin, urdf_inertia), (density * volume, com, density * inertia),
                       size)
    visual, collision = link.find("visual/geometry/mesh"), link.find("collision/geometry/mesh")
    assert visual.attrib == collision.attrib
    assert (OBJECTS_DIR / name / visual.get("filename")).is_file()


def test_the_l_bracket_is_not_convex_and_its_frame_is_off_its_centre():
    """The non-convex part: its convex hull (the 60 x 30 x 50 mm bounding box less the wedge cut
    off from the inner corner's 52 x 42 mm notch) holds half the notch more than the mesh, and
    its inertia has an x-z product in the mesh frame, whose origin is the outer corner."""
    positions, triangles = mesh_in_metres("l_bracket")
    volume, com, inertia = mesh_solid(positions, triangles)
    corner = positions.min(axis=0)
    notch = 52 * 42 * 30 * MM**3
    hull = np.prod(positions.max(axis=0) - corner) - notch / 2
    assert hull - volume == pytest.approx(notch / 2, rel=RTOL)
    assert np.all(corner == 0) and np.linalg.norm(com) > 0.02 and inertia[0, 2] > 0


@pytest.mark.parametrize("name", ["box", "cylinder"])
def test_textured_obj_maps_its_png(name):
    obj = read_obj(OBJECTS_DIR / name / f"{name}.obj")
    mtl = (OBJECTS_DIR / name / obj["mtllib"]).read_text().split()
    texture = OBJECTS_DIR / name / mtl[mtl.index("map_Kd") + 1]
    img = cv2.imread(str(texture), cv2.IMREAD_UNCHANGED)
    assert img is not None and img.ndim == 3 and img.std() > 10, f"{texture}: no picture"
    assert all(s & (s - 1) == 0 for s in img.shape[:2]), "texture sides not powers of two"
    uv = obj["vt"][obj["f"][:, :, 1]]  # M x 3 x 2
    assert obj["vt"].min() >= 0 and obj["vt"].max() <= 1
    uv_areas = np.cross(uv[:, 1] - uv[:, 0], uv[:, 2] - uv[:, 0])
    assert np.abs(uv_areas).min() > 1e-6, "a triangle without texture area"
    corners = obj["v"][obj["f"][:, :, 0]]
    face_normals = np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0])
    vertex_normals = obj["vn"][obj["f"][:, :, 2]]  # M x 3 x 3
    assert np.allclose(np.linalg.norm(obj["vn"], axis=1), 1)
    assert (np.einsum("md,mkd->mk", face_normals, vertex_normals) > 0).all(), "normals inward"


def test_the_readme_table_is_what_the_script_computes():
    table = subprocess.run([sys.executable, str(SCRIPT), "--table"], check=True,
                           capture_output=True, text=True).stdout
    readme = (OBJECTS_DIR / "README.md").read_text()
    for row in table.splitlines():
        assert row in readme, f"assets/objects/README.md lacks: {row}"
