#!/usr/bin/env python3
"""Writes the meshes of the VDR four-finger hand (urdf/vdr_four_finger.urdf).

The meshes imitate what a vendor's CAD export gives: the palm is a shell
without its back (dorsal) face and every phalanx is a tube without end caps,
so none of the collision meshes is a closed surface. Each is written in its
link's frame (metres), as the URDF uses it with an identity <origin>:

  base_link.stl         binary  palm shell, x 0..95 mm, y -40..40 mm,
                                z -12.5..12.5 mm, open at z = +12.5 mm
  thumb_metacarpal.stl  binary  tube r 10 mm, x 0..45 mm
  thumb_proximal.stl    binary  tube r 8.5 mm, x 0..32 mm
  thumb_distal.stl      ASCII   tube r 6 mm, x 0..19 mm (to the tip centre)
  finger_proximal.stl   binary  tube r 8 mm, x 0..45 mm
  finger_middle.stl     binary  tube r 7 mm, x 0..28 mm
  finger_distal.stl     ASCII   tube r 6 mm, x 0..16 mm (to the tip centre)
  fingertip.stl         ASCII   closed sphere r 6 mm about the origin (visual
                                only: the tips collide as sphere primitives)

The output is deterministic: every coordinate is rounded to a whole
micrometre before it is written, so that the last bit of a sine from the C
library cannot change a file. The committed meshes are this script's output
(checked byte for byte by the test four_finger_meshes_match_the_script).

Python 3 standard library only.
"""

import argparse
import math
import os
import struct
import sys

UM = 1e-6  # coordinates are whole micrometres
TUBE_SIDES = 24


def snap(value_m):
    return round(value_m / UM) * UM


def point(x, y, z):
    return (snap(x), snap(y), snap(z))


def normal(a, b, c):
    u = [b[i] - a[i] for i in range(3)]
    v = [c[i] - a[i] for i in range(3)]
    n = (u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0])
    length = math.sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2])
    return tuple(x / length for x in n)


def tube(radius_m, length_m, sides=TUBE_SIDES):
    """Side wall of a cylinder along +x from 0 to length_m, normals outward, no caps."""
    ring = [(math.cos(2 * math.pi * k / sides), math.sin(2 * math.pi * k / sides))
            for k in range(sides)]
    near = [point(0.0, radius_m * c, radius_m * s) for c, s in ring]
    far = [point(length_m, radius_m * c, radius_m * s) for c, s in ring]
    triangles = []
    for k in range(sides):
        j = (k + 1) % sides
        triangles.append((near[k], near[j], far[k]))
        triangles.append((near[j], far[j], far[k]))
    return triangles


def grid_face(origin, u, v, nu, nv):
    """Rectangle origin + s u + t v (s, t in [0, 1]) as nu x nv cells, normal u x v."""
    def at(i, j):
        return point(*(origin[a] + u[a] * i / nu + v[a] * j / nv for a in range(3)))

    triangles = []
    for i in range(nu):
        for j in range(nv):
            p00, p10, p01, p11 = at(i, j), at(i + 1, j), at(i, j + 1), at(i + 1, j + 1)
            triangles.append((p00, p10, p11))
            triangles.append((p00, p11, p01))
    return triangles


def palm_shell():
    """Box x 0..0.095, y -0.04..0.04, z -0.0125..0.0125 without its +z face."""
    x0, x1, y0, y1, z0, z1 = 0.0, 0.095, -0.04, 0.04, -0.0125, 0.0125
    dx, dy, dz = x1 - x0, y1 - y0, z1 - z0
    cells = 10e-3  # a grid of cells of 10 mm or less, as CAD tessellates a face

    def n(length):
        return max(1, math.ceil(length / cells - 1e-9))

    triangles = []
    # Palmar face z = z0, normal -z: u = +y, v = +x gives y x x = -z.
    triangles += grid_face((x0, y0, z0), (0, dy, 0), (dx, 0, 0), n(dy), n(dx))
    # x = x0 (wrist), normal -x: u = +z, v = +y.
    triangles += grid_face((x0, y0, z0), (0, 0, dz), (0, dy, 0), n(dz), n(dy))
    # x = x1 (knuckles), normal +x: u = +y, v = +z.
    triangles += grid_face((x1, y0, z0), (0, dy, 0), (0, 0, dz), n(dy), n(dz))
    # y = y0, normal -y: u = +x, v = +z.
    triangles += grid_face((x0, y0, z0), (dx, 0, 0), (0, 0, dz), n(dx), n(dz))
    # y = y1, normal +y: u = +z, v = +x.
    triangles += grid_face((x0, y1, z0), (0, 0, dz), (dx, 0, 0), n(dz), n(dx))
    return triangles


def sphere(radius_m, stacks=8, slices=16):
    """Closed UV sphere about the origin, normals outward."""
    def at(i, j):
        polar = math.pi * i / stacks
        azimuth = 2 * math.pi * j / slices
        return point(radius_m * math.sin(polar) * math.cos(azimuth),
                     radius_m * math.sin(polar) * math.sin(azimuth),
                     radius_m * math.cos(polar))

    triangles = []
    for i in range(stacks):
        for j in range(slices):
            a, b = at(i, j), at(i, j + 1)
            c, d = at(i + 1, j), at(i + 1, j + 1)
            if i > 0:
                triangles.append((a, c, b))
            if i < stacks - 1:
                triangles.append((b, c, d))
    return triangles


def binary_stl(name, triangles):
    # A binary header must not start with "solid": readers take that for ASCII.
    header = ("binary STL %s, vdr_four_finger_description/scripts/make_meshes.py" % name)
    out = [header.encode("ascii").ljust(80, b" ")[:80], struct.pack("<I", len(triangles))]
    for t in triangles:
        out.append(struct.pack("<12fH", *normal(*t), *t[0], *t[1], *t[2], 0))
    return b"".join(out)


def text(values):
    # round() first and + 0.0 so that no "-0.000000" is written
    return " ".join("%.6f" % (round(v, 6) + 0.0) for v in values)


def ascii_stl(name, triangles):
    lines = ["solid " + name]
    for t in triangles:
        lines.append("  facet normal " + text(normal(*t)))
        lines.append("    outer loop")
        for p in t:
            lines.append("      vertex " + text(p))
        lines.append("    endloop")
        lines.append("  endfacet")
    lines.append("endsolid " + name)
    return ("\n".join(lines) + "\n").encode("ascii")


# file name -> (format, triangles)
MESHES = {
    "base_link.stl": ("binary", palm_shell),
    "thumb_metacarpal.stl": ("binary", lambda: tube(0.010, 0.045)),
    "thumb_proximal.stl": ("binary", lambda: tube(0.0085, 0.032)),
    "thumb_distal.stl": ("ascii", lambda: tube(0.006, 0.019)),
    "finger_proximal.stl": ("binary", lambda: tube(0.008, 0.045)),
    "finger_middle.stl": ("binary", lambda: tube(0.007, 0.028)),
    "finger_distal.stl": ("ascii", lambda: tube(0.006, 0.016)),
    "fingertip.stl": ("ascii", lambda: sphere(0.006)),
}


def main(argv):
    default_out = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)),
                                                "..", "meshes"))
    parser = argparse.ArgumentParser(
        description="Writes the STL meshes of the VDR four-finger hand (binary and ASCII; the "
        "collision meshes deliberately have open edges) into a folder.")
    parser.add_argument("--out", default=default_out,
                        help="folder to write into, created if missing (default: %(default)s)")
    args = parser.parse_args(argv)
    try:
        os.makedirs(args.out, exist_ok=True)
        for file_name, (kind, make) in MESHES.items():
            stem = os.path.splitext(file_name)[0]
            triangles = make()
            data = binary_stl(stem, triangles) if kind == "binary" else ascii_stl(stem, triangles)
            with open(os.path.join(args.out, file_name), "wb") as f:
                f.write(data)
            print("%s: %d triangles, %s, %d bytes" % (file_name, len(triangles), kind, len(data)))
    except OSError as e:
        print("make_meshes.py: cannot write into %s: %s" % (args.out, e), file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
