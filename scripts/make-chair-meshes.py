#!/usr/bin/python3
"""Writes the STL meshes of examples/chair-mesh.yaml: the chair's parts (examples/chair.yaml) as
closed triangle meshes in millimetres, from the same dimensions, and a back panel with a round
hole, which boxes and cylinders cannot describe.

Usage: scripts/make-chair-meshes.py [OUTPUT FOLDER]   (default: examples/meshes)

Only the standard library; the output is the same byte for byte on every run, and a test checks
that the files in the repository are what this script writes.
"""

import math
import os
import sys

# The chair's dimensions (m in chair.yaml), here in millimetres.
BACK = (240.0, 18.0, 220.0)  # x, y (thickness), z
BACK_HOLE_RADIUS = 35.0  # a hand hole through the back's thickness, at its centre
HOLE_SEGMENTS = 32
REAR_POST = (12.0, 18.0, 340.0)
FRONT_LEG = (12.0, 18.0, 160.0)
RAIL = (12.0, 182.0, 18.0)
SEAT = (240.0, 182.0, 12.0)
ROD_RADIUS = 9.0
ROD_LENGTH = 240.0
ROD_SIDES = 16  # a regular 16-gon around the rod's axis (z), a corner on +x


def number(value):
    """Shortest text that reads back as the same float32, so vertices weld exactly on reading."""
    text = "%.9g" % value
    return "0" if text == "-0" else text


def extrude(loops, cap_triangles, thickness):
    """A prism along z, centred on z = 0: `loops` are closed 2D polygons (the outer one
    counter-clockwise, holes clockwise), `cap_triangles` the triangles of the cross-section over
    the loop vertices (indices into their concatenation), counter-clockwise."""
    points = [p for loop in loops for p in loop]
    count = len(points)
    h = 0.5 * thickness
    vertices = [(x, y, -h) for x, y in points] + [(x, y, h) for x, y in points]
    triangles = []
    for a, b, c in cap_triangles:
        triangles.append((a + count, b + count, c + count))  # top, seen from +z
        triangles.append((a, c, b))  # bottom, seen from -z
    first = 0
    for loop in loops:
        n = len(loop)
        for i in range(n):
            a, b = first + i, first + (i + 1) % n
            triangles.append((a, b, b + count))
            triangles.append((a, b + count, a + count))
        first += n
    return vertices, triangles


def rectangle(width, height):
    w, h = 0.5 * width, 0.5 * height
    return [(-w, -h), (w, -h), (w, h), (-w, h)]


def box(size):
    """A box centred on its frame, as 12 triangles."""
    loop = rectangle(size[0], size[1])
    return extrude([loop], [(0, 1, 2), (0, 2, 3)], size[2])


def rod():
    """The rod, along z, as a prism over a regular polygon."""
    loop = [(ROD_RADIUS * math.cos(2 * math.pi * k / ROD_SIDES),
             ROD_RADIUS * math.sin(2 * math.pi * k / ROD_SIDES)) for k in range(ROD_SIDES)]
    fan = [(0, k, k + 1) for k in range(1, ROD_SIDES - 1)]
    return extrude([loop], fan, ROD_LENGTH)


def rectangle_point_at(angle, width, height):
    """Where the ray from the centre at `angle` leaves the rectangle."""
    dx, dy = math.cos(angle), math.sin(angle)
    t = min(0.5 * width / abs(dx) if dx else math.inf, 0.5 * height / abs(dy) if dy else math.inf)
    return (t * dx, t * dy)


def plate_with_hole(width, height, radius, segments):
    """A rectangle with a round hole at its centre, as an outer loop (the rectangle, with a point
    on each ray through a hole vertex, and its corners) and the hole loop, and the triangles
    between them: sector by sector, a fan from the hole vertex at the sector's start."""
    angles = [2 * math.pi * k / segments for k in range(segments)]
    corners = [math.atan2(s * height, c * width) % (2 * math.pi)
               for c, s in ((1, 1), (-1, 1), (-1, -1), (1, -1))]
    outer_angles = sorted(set(angles) | set(corners))
    outer = [rectangle_point_at(a, width, height) for a in outer_angles]
    for index, a in enumerate(outer_angles):
        if a in corners:
            outer[index] = (math.copysign(0.5 * width, math.cos(a)),
                            math.copysign(0.5 * height, math.sin(a)))
    hole_ccw = [(radius * math.cos(a), radius * math.sin(a)) for a in angles]
    n_outer = len(outer)
    hole_at = lambda k: n_outer + (segments - k) % segments  # the hole loop runs clockwise
    hole = [hole_ccw[(segments - i) % segments] for i in range(segments)]
    triangles = []
    for k in range(segments):
        start = outer_angles.index(angles[k])
        end = outer_angles.index(angles[(k + 1) % segments]) if k + 1 < segments else n_outer
        for j in range(start, end):
            triangles.append((hole_at(k), j, (j + 1) % n_outer))
        triangles.append((hole_at(k), end % n_outer, hole_at(k + 1)))
    return [outer, hole], triangles


def holed_back():
    """The back panel, its face in x-z, with the hole through its thickness (y)."""
    loops, triangles = plate_with_hole(BACK[0], BACK[2], BACK_HOLE_RADIUS, HOLE_SEGMENTS)
    vertices, triangles = extrude(loops, triangles, BACK[1])
    # Profile (x, y) to the panel's (x, z), thickness z to -y: a proper rotation.
    return [(x, -z, y) for x, y, z in vertices], triangles


def stl(name, mesh):
    vertices, triangles = mesh
    lines = ["solid " + name]
    for a, b, c in triangles:
        pa, pb, pc = vertices[a], vertices[b], vertices[c]
        u = [pb[i] - pa[i] for i in range(3)]
        v = [pc[i] - pa[i] for i in range(3)]
        n = [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]]
        length = math.sqrt(sum(x * x for x in n))
        lines.append("  facet normal " + " ".join(number(x / length) for x in n))
        lines.append("    outer loop")
        for p in (pa, pb, pc):
            lines.append("      vertex " + " ".join(number(x) for x in p))
        lines.append("    endloop")
        lines.append("  endfacet")
    lines.append("endsolid " + name)
    return "\n".join(lines) + "\n"


MESHES = {
    "back_with_hole": holed_back,
    "rear_post": lambda: box(REAR_POST),
    "front_leg": lambda: box(FRONT_LEG),
    "rail": lambda: box(RAIL),
    "seat": lambda: box(SEAT),
    "rod": rod,
}


def main():
    folder = sys.argv[1] if len(sys.argv) > 1 else os.path.join(
        os.path.dirname(os.path.abspath(__file__)), "..", "examples", "meshes")
    os.makedirs(folder, exist_ok=True)
    for name, make in MESHES.items():
        with open(os.path.join(folder, name + ".stl"), "w", newline="\n") as out:
            out.write(stl(name, make()))


if __name__ == "__main__":
    main()
