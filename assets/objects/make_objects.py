#!/usr/bin/python3
"""Writes vfgrasp's shipped objects: meshes, textures and one-link URDFs (assets/objects/README.md).

    /usr/bin/python3 assets/objects/make_objects.py [--out DIR] [--table]

Each object goes to DIR/<name>/ (DIR defaults to this script's folder): its mesh (OBJ + MTL +
PNG, binary STL or binary PLY), and <name>.urdf whose <inertial> is integrated from the mesh as
written, at the object's density. The output is the same bytes on every run (no time stamps, no
random numbers). --table prints the README's table of the objects instead of writing files.
Needs only numpy and cv2 (Debian's python3-numpy, python3-opencv).
"""
import argparse
import math
import pathlib
import struct

import cv2
import numpy as np

HERE = pathlib.Path(__file__).resolve().parent
MM = 1e-3
CYLINDER_FACETS = 64
WOOD_BGR = (120, 170, 205)  # the box's light squares


# ---------------------------------------------------------------------------------------------
# Geometry: closed triangle meshes, outward winding (counter-clockwise seen from outside)


def extrude(polygon, z0, z1, caps):
    """A prism over a counter-clockwise polygon (K x 2) from z0 to z1: positions (2K x 3, the
    bottom ring then the top ring) and triangles. caps: triangles of polygon indices (CCW), or
    "centre" for a fan around an added centre vertex per cap (bottom 2K, top 2K + 1)."""
    k = len(polygon)
    bottom = np.column_stack([polygon, np.full(k, z0)])
    top = np.column_stack([polygon, np.full(k, z1)])
    positions = [bottom, top]
    triangles = []
    for i in range(k):
        j = (i + 1) % k
        triangles += [(i, j, k + j), (i, k + j, k + i)]  # side quad, normal outward
    if caps == "centre":
        positions.append(np.array([[0.0, 0.0, z0], [0.0, 0.0, z1]]))
        for i in range(k):
            j = (i + 1) % k
            triangles += [(2 * k, j, i), (2 * k + 1, k + i, k + j)]
    else:
        for a, b, c in caps:
            triangles += [(a, c, b), (k + a, k + b, k + c)]  # bottom faces -z, top +z
    return np.vstack(positions), np.array(triangles, dtype=np.int64)


def regular_polygon(n, radius):
    """n vertices on a circle of that radius (the circumradius), counter-clockwise from +x."""
    angles = 2.0 * math.pi * np.arange(n) / n
    return radius * np.column_stack([np.cos(angles), np.sin(angles)])


def clean(values, scale):
    """Values below 1e-12 of scale become exactly 0.0 (no -0.0, no 1e-18 noise of cos(pi/2))."""
    values = np.where(np.abs(values) < 1e-12 * scale, 0.0, values)
    return values + 0.0


# ---------------------------------------------------------------------------------------------
# Mass properties: signed tetrahedra from the origin to each triangle (exact for a closed mesh)


def mass_properties(positions, triangles, density):
    """(mass, centre of mass, inertia tensor about the centre of mass in the mesh's axes)."""
    a, b, c = (positions[triangles[:, i]] for i in range(3))
    vol = np.einsum("ij,ij->i", a, np.cross(b, c)) / 6.0
    s = a + b + c
    volume = vol.sum()
    com = (vol[:, None] * s).sum(axis=0) / (4.0 * volume)
    # Second moments of each tetrahedron (0, a, b, c): V/20 (a a' + b b' + c c' + s s').
    outer = lambda p: p[:, :, None] * p[:, None, :]
    second = (vol[:, None, None] * (outer(a) + outer(b) + outer(c) + outer(s))).sum(axis=0) / 20.0
    second_at_com = second - volume * np.outer(com, com)
    inertia = np.trace(second_at_com) * np.eye(3) - second_at_com
    return density * volume, com, density * inertia


# ---------------------------------------------------------------------------------------------
# Textures (cv2 draws in BGR; OBJ's v = 0 is the image's bottom row)


def wood(shape, x_m, y_m, tone):
    """A two-tone checker of 10 mm squares over face coordinates x_m, y_m (metres)."""
    light = np.array(tone, dtype=np.float64)
    dark = light * 0.82
    parity = (np.floor(x_m / (10 * MM)) + np.floor(y_m / (10 * MM))) % 2
    img = np.where(parity[..., None] > 0, dark, light)
    return np.broadcast_to(img, shape + (3,)).astype(np.uint8)


def box_texture(faces, cell, columns, rows, inset):
    """The box's atlas: one cell per face, a checker in the face's own millimetres and its
    name (+x, -y, ...) in the middle."""
    img = np.full((rows * cell, columns * cell, 3), WOOD_BGR, dtype=np.uint8)  # unused cells
    for index, (name, _, width, height) in enumerate(faces):
        r, col = divmod(index, columns)
        px = (np.arange(cell) + 0.5 - inset) / (cell - 2 * inset)
        s, t = np.meshgrid(np.clip(px, 0, 1), np.clip(px, 0, 1)[::-1])
        tile = np.ascontiguousarray(wood((cell, cell), s * width, t * height, WOOD_BGR))
        cv2.putText(tile, name, (cell // 2 - 22, cell // 2 + 12), cv2.FONT_HERSHEY_SIMPLEX, 1.0,
                    (40, 60, 90), 2, cv2.LINE_AA)
        img[r * cell:(r + 1) * cell, col * cell:(col + 1) * cell] = tile
    return img


def can_texture(width, height):
    """The can's atlas: the label in the top half (v in [0.5, 1]), the two lids as discs in the
    bottom half (bottom lid centred at u = 0.25, top lid at u = 0.75)."""
    img = np.full((height, width, 3), (235, 235, 235), dtype=np.uint8)
    band = height // 2
    img[:band] = (40, 40, 200)  # red label
    img[band // 8:band // 4] = (250, 250, 250)
    img[band - band // 4:band - band // 8] = (250, 250, 250)
    cv2.putText(img, "vfgrasp", (width // 2 - 95, band // 2 + 14), cv2.FONT_HERSHEY_SIMPLEX, 1.4,
                (250, 250, 250), 3, cv2.LINE_AA)
    for seam in range(0, width, width // 8):
        cv2.line(img, (seam, band // 4), (seam, band - band // 4), (30, 30, 150), 1)
    for centre_u in (0.25, 0.75):
        centre = (int(centre_u * width), band + band // 2)
        cv2.circle(img, centre, band // 2 - 4, (180, 180, 185), -1, cv2.LINE_AA)
        cv2.circle(img, centre, band // 2 - 14, (150, 150, 160), 2, cv2.LINE_AA)
    return img


def png_bytes(img):
    ok, data = cv2.imencode(".png", img, [cv2.IMWRITE_PNG_COMPRESSION, 9])
    assert ok
    return data.tobytes()


# ---------------------------------------------------------------------------------------------
# File formats


def num(x):
    """A coordinate as the shortest text that reads back as the same double (0.0, never -0.0)."""
    return repr(float(x) + 0.0)


def obj_text(name, positions, uvs, normals, corners, header):
    """An OBJ with one material <name>; corners: per triangle three (v, vt, vn), 0-based."""
    lines = [f"# {h}" for h in header]
    lines += [f"mtllib {name}.mtl", f"o {name}"]
    lines += ["v " + " ".join(num(x) for x in p) for p in positions]
    lines += ["vt " + " ".join(num(x) for x in t) for t in uvs]
    lines += ["vn " + " ".join(num(x) for x in n) for n in normals]
    lines += [f"usemtl {name}", "s off"]
    for tri in corners:
        lines.append("f " + " ".join(f"{v + 1}/{t + 1}/{n + 1}" for v, t, n in tri))
    return "\n".join(lines) + "\n"


def mtl_text(name):
    return (f"# vfgrasp {name}: diffuse map {name}.png (assets/objects/make_objects.py)\n"
            f"newmtl {name}\nKa 0 0 0\nKd 1 1 1\nKs 0.05 0.05 0.05\nNs 20\nd 1\nillum 2\n"
            f"map_Kd {name}.png\n")


def binary_stl(header, positions, triangles):
    """Binary STL: 80-byte header (not starting with 'solid'), count, per triangle the unit
    normal and three vertices (float32, little-endian), a zero attribute word."""
    assert not header.startswith("solid") and len(header) <= 80
    out = [header.encode("ascii").ljust(80, b" "), struct.pack("<I", len(triangles))]
    for tri in triangles:
        a, b, c = positions[tri]
        n = np.cross(b - a, c - a)
        n = n / np.linalg.norm(n)
        out.append(struct.pack("<12fH", *n, *a, *b, *c, 0))
    return b"".join(out)


def binary_ply(comments, positions, triangles):
    """Binary little-endian PLY: double x y z, faces as uchar-counted int lists."""
    head = ["ply", "format binary_little_endian 1.0"] + [f"comment {c}" for c in comments]
    head += [f"element vertex {len(positions)}", "property double x", "property double y",
             "property double z", f"element face {len(triangles)}",
             "property list uchar int vertex_indices", "end_header"]
    out = [("\n".join(head) + "\n").encode("ascii"), positions.astype("<f8").tobytes()]
    for tri in triangles:
        out.append(struct.pack("<B3i", 3, *tri))
    return b"".join(out)


def urdf_text(name, mesh_file, scale, mass, com, inertia, note, colour=None):
    """A one-link URDF: the mesh as visual and collision, the inertial at the centre of mass."""
    g = lambda x: f"{x:.12g}"
    scale_attr = f' scale="{scale} {scale} {scale}"' if scale != 1 else ""
    mesh = f'<mesh filename="{mesh_file}"{scale_attr}/>'
    material = ""
    if colour:
        material = (f'\n      <material name="{name}_{colour[0]}">'
                    f'<color rgba="{colour[1]}"/></material>')
    i = inertia
    return f"""<?xml version="1.0"?>
<!-- {note}
     Written by assets/objects/make_objects.py (assets/objects/README.md): the inertial is
     integrated from the mesh; origin = centre of mass in the mesh frame, inertia about it. -->
<robot name="{name}">
  <link name="{name}">
    <inertial>
      <origin xyz="{g(com[0])} {g(com[1])} {g(com[2])}" rpy="0 0 0"/>
      <mass value="{g(mass)}"/>
      <inertia ixx="{g(i[0, 0])}" ixy="{g(i[0, 1])}" ixz="{g(i[0, 2])}" iyy="{g(i[1, 1])}" \
iyz="{g(i[1, 2])}" izz="{g(i[2, 2])}"/>
    </inertial>
    <visual>
      <geometry>{mesh}</geometry>{material}
    </visual>
    <collision>
      <geometry>{mesh}</geometry>
    </collision>
  </link>
</robot>
"""


# ---------------------------------------------------------------------------------------------
# The objects: each returns (its files as {name: bytes}, its row of the README's table)

# Box faces: name, corners as (x, y, z) bits (counter-clockwise from outside: origin, +u,
# +u+v, +v), and which edge lengths (0 = x, 1 = y, 2 = z) the face's u and v span.
BOX_FACES = [("+x", [(1, 0, 0), (1, 1, 0), (1, 1, 1), (1, 0, 1)], 1, 2),
             ("-x", [(0, 1, 0), (0, 0, 0), (0, 0, 1), (0, 1, 1)], 1, 2),
             ("+y", [(1, 1, 0), (0, 1, 0), (0, 1, 1), (1, 1, 1)], 0, 2),
             ("-y", [(0, 0, 0), (1, 0, 0), (1, 0, 1), (0, 0, 1)], 0, 2),
             ("+z", [(0, 0, 1), (1, 0, 1), (1, 1, 1), (0, 1, 1)], 0, 1),
             ("-z", [(0, 1, 0), (1, 1, 0), (1, 0, 0), (0, 0, 0)], 0, 1)]
BOX_CELL, BOX_COLUMNS, BOX_ROWS, BOX_INSET = 128, 4, 2, 2  # atlas 512 x 256, 2 px margins


def cell_uvs(index):
    """The four UVs (origin, +u, +u+v, +v) of atlas cell `index`, inset by BOX_INSET pixels."""
    row, col = divmod(index, BOX_COLUMNS)
    w, h = BOX_COLUMNS * BOX_CELL, BOX_ROWS * BOX_CELL
    u0, u1 = (col * BOX_CELL + BOX_INSET) / w, ((col + 1) * BOX_CELL - BOX_INSET) / w
    v0, v1 = 1 - ((row + 1) * BOX_CELL - BOX_INSET) / h, 1 - (row * BOX_CELL + BOX_INSET) / h
    return [(u0, v0), (u1, v0), (u1, v1), (u0, v1)]


def box():
    """60 x 40 x 30 mm, centred, wood, a checker texture with each face's name."""
    name, size, density = "box", np.array([60, 40, 30]) * MM, 700.0
    bits = [(x, y, z) for x in (0, 1) for y in (0, 1) for z in (0, 1)]
    positions = clean((np.array(bits) - 0.5) * size, 1.0)
    uvs, normals, corners, triangles = [], [], [], []
    for f, (_, quad, _, _) in enumerate(BOX_FACES):
        q = [bits.index(c) for c in quad]
        uvs += cell_uvs(f)
        n = np.cross(positions[q[1]] - positions[q[0]], positions[q[3]] - positions[q[0]])
        normals.append(n / np.linalg.norm(n))
        for a, b, c in ((0, 1, 2), (0, 2, 3)):
            triangles.append((q[a], q[b], q[c]))
            corners.append([(q[i], 4 * f + i, f) for i in (a, b, c)])
    faces = [(n, q, size[u], size[v]) for n, q, u, v in BOX_FACES]
    texture = box_texture(faces, BOX_CELL, BOX_COLUMNS, BOX_ROWS, BOX_INSET)
    header = ["vfgrasp box: 60 x 40 x 30 mm, origin at its centre, edges along x, y, z.",
              "Units: metres. Outward (counter-clockwise) triangles; the atlas box.png holds",
              "one cell per face. Written by assets/objects/make_objects.py."]
    files = {f"{name}.obj": obj_text(name, positions, uvs, normals, corners, header).encode(),
             f"{name}.mtl": mtl_text(name).encode(), f"{name}.png": png_bytes(texture)}
    return finish(name, files, f"{name}.obj", 1, positions, np.array(triangles), density,
                  "box 60 x 40 x 30 mm, wood (700 kg/m^3), checker texture")


def cylinder():
    """A can: r 25 mm (vertices on the circle), h 80 mm, 64 facets, origin at the bottom
    centre, z = axis, a label texture and smooth side normals."""
    name, r, h, n, density = "cylinder", 25 * MM, 80 * MM, CYLINDER_FACETS, 1000.0
    positions, triangles = extrude(regular_polygon(n, r), 0.0, h, "centre")
    positions = clean(positions, r)
    angles = 2.0 * math.pi * np.arange(n) / n
    ring = lambda cu, cv: [(cu + 0.23 * math.cos(a), cv + 0.23 * math.sin(a)) for a in angles]
    uvs = [(i / n, 0.5) for i in range(n + 1)] + [(i / n, 1.0) for i in range(n + 1)]
    uvs += ring(0.25, 0.25) + [(0.25, 0.25)] + ring(0.75, 0.25) + [(0.75, 0.25)]
    normals = [(math.cos(a), math.sin(a), 0.0) for a in angles] + [(0, 0, -1.0), (0, 0, 1.0)]
    normals = clean(np.array(normals), 1.0)
    lid = 2 * (n + 1)  # first UV of the bottom lid; the top lid's follow its centre
    corners = []
    for i in range(n):  # side: seam at u = 0 / 1, UVs by ring position i, i + 1 (no wrap)
        j = (i + 1) % n
        corners.append([(i, i, i), (j, i + 1, j), (n + j, n + 2 + i, j)])
        corners.append([(i, i, i), (n + j, n + 2 + i, j), (n + i, n + 1 + i, i)])
    for i in range(n):  # lids: fans around their centres
        j = (i + 1) % n
        corners.append([(2 * n, lid + n, n), (j, lid + j, n), (i, lid + i, n)])
        top = lid + n + 1
        corners.append([(2 * n + 1, top + n, n + 1), (n + i, top + i, n + 1),
                        (n + j, top + j, n + 1)])
    header = ["vfgrasp cylinder (a can): radius 25 mm (vertices on the circle), height 80 mm,",
              "64 facets; origin at the bottom lid's centre, z = axis. Units: metres.",
              "Outward (counter-clockwise) triangles; cylinder.png: the label (v >= 0.5) and the",
              "two lids. Written by assets/objects/make_objects.py."]
    files = {f"{name}.obj": obj_text(name, positions, uvs, normals, corners, header).encode(),
             f"{name}.mtl": mtl_text(name).encode(),
             f"{name}.png": png_bytes(can_texture(512, 512))}
    tris = np.array([[c[0] for c in tri] for tri in corners])
    return finish(name, files, f"{name}.obj", 1, positions, tris, density,
                  "cylinder r 25 mm, h 80 mm, 64 facets, plastic (1000 kg/m^3), label texture")


def hex_prism():
    """A hexagonal bar: side (= circumradius) 20 mm, length 60 mm along z, centred; binary PLY
    in metres."""
    name, side, length, density = "hex_prism", 20 * MM, 60 * MM, 1150.0
    fan = [(0, 1, 2), (0, 2, 3), (0, 3, 4), (0, 4, 5)]
    positions, triangles = extrude(regular_polygon(6, side), -length / 2, length / 2, fan)
    positions = clean(positions, side)
    comments = ["vfgrasp hex_prism: regular hexagon of side 20 mm (corners on +-x), length 60 mm",
                "along z, origin at its centre. Units: metres. Outward (counter-clockwise) faces.",
                "Written by assets/objects/make_objects.py."]
    files = {f"{name}.ply": binary_ply(comments, positions, triangles)}
    return finish(name, files, f"{name}.ply", 1, positions, triangles, density,
                  "hexagonal prism side 20 mm, length 60 mm, nylon (1150 kg/m^3)",
                  ("nylon", "0.92 0.9 0.84 1"))


def l_bracket():
    """A non-convex angle bracket as CAD exports it: binary STL in millimetres, origin at the
    outer corner; legs 60 mm along x and 50 mm along z, 8 mm thick, 30 mm wide along y."""
    name, density = "l_bracket", 2700.0
    outline = np.array([(0, 0), (60, 0), (60, 8), (8, 8), (8, 50), (0, 50)], dtype=float)
    fan = [(0, 1, 2), (0, 2, 3), (0, 3, 4), (0, 4, 5)]  # all inside the L
    mm, triangles = extrude(outline, -30.0, 0.0, fan)
    mm = clean(mm @ np.array([[1, 0, 0], [0, 0, 1], [0, -1, 0]], dtype=float), 1.0)
    header = "vfgrasp l_bracket, units: mm (URDF scale 0.001), make_objects.py"
    files = {f"{name}.stl": binary_stl(header, mm, triangles)}
    stored = mm.astype(np.float32).astype(np.float64) * MM  # what the file holds, in metres
    return finish(name, files, f"{name}.stl", MM, stored, triangles, density,
                  "L-bracket 60 x 50 mm legs, 8 mm thick, 30 mm wide, aluminium (2700 kg/m^3)",
                  ("aluminium", "0.77 0.78 0.8 1"))


def finish(name, files, mesh_file, scale, positions_m, triangles, density, note, colour=None):
    """Adds the URDF (inertial from the mesh in metres) and the object's README row."""
    mass, com, inertia = mass_properties(positions_m, triangles, density)
    com = clean(com, np.abs(positions_m).max())
    inertia = clean(inertia, np.abs(inertia).max())
    note = f"vfgrasp {note}."
    urdf = urdf_text(name, mesh_file, f"{scale:g}", mass, com, inertia, note, colour)
    files[f"{name}.urdf"] = urdf.encode()
    return files, table_row(name, mesh_file, density, mass, com, inertia)


def table_row(name, mesh_file, density, mass, com, inertia):
    g = lambda x: f"{x:.4g}"
    products = ", ".join(f"{k} {g(inertia[i, j])}" for k, (i, j) in
                         (("xy", (0, 1)), ("xz", (0, 2)), ("yz", (1, 2))) if inertia[i, j] != 0)
    return (f"| `{name}` | `{mesh_file}` | {density:g} | {g(mass)} | "
            f"({', '.join(g(c) for c in com)}) | {', '.join(g(inertia[k, k]) for k in range(3))} |"
            f" {products or '0'} |")


OBJECTS = [box, cylinder, hex_prism, l_bracket]
TABLE_HEAD = ["| object | mesh | density kg/m³ | mass kg | centre of mass m | Ixx, Iyy, Izz kg m² "
              "| products kg m² |", "|---|---|---|---|---|---|---|"]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=pathlib.Path, default=HERE,
                        help="folder that receives <name>/ per object (default: %(default)s)")
    parser.add_argument("--table", action="store_true", help="print the README's table only")
    args = parser.parse_args()
    rows = []
    for make in OBJECTS:
        files, row = make()
        rows.append(row)
        if args.table:
            continue
        folder = args.out / make.__name__
        folder.mkdir(parents=True, exist_ok=True)
        for file_name, data in files.items():
            (folder / file_name).write_bytes(data)
    if args.table:
        print("\n".join(TABLE_HEAD + rows))


if __name__ == "__main__":
    main()
