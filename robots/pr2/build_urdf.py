"""Make ``robots/pr2/pr2.urdf`` from an official PR2 description (how the shipped file was made).

    python robots/pr2/build_urdf.py PATH/TO/pr2_description/pr2.urdf -o robots/pr2/pr2.urdf

Keeps every link and joint of the official description with its kinematics and dynamics
(origins, axes, limits, velocity limits, safety controllers, mimic relations, inertials)
and replaces every mesh by a primitive of our own: the axis-aligned bounding box of the
collision mesh in the link frame (a cylinder for the wheels, whose meshes are COLLADA).
Gazebo, transmission and sensor elements are dropped. Links without an inertial (pure
frames such as the tool frames) get a negligible one (0.1 g), because PyBullet would give
them 1 kg. The output needs no mesh files.
"""

from __future__ import annotations

import argparse
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np

COLOURS = {
    "l_": "0.75 0.75 0.78 1",
    "r_": "0.75 0.75 0.78 1",
    "base": "0.25 0.25 0.28 1",
    "torso": "0.55 0.55 0.6 1",
    "head": "0.3 0.3 0.35 1",
}
WHEEL = (0.079, 0.034)  # radius, length (m): the PR2 caster wheels


def _colour(link: str) -> str:
    for k, v in COLOURS.items():
        if link.startswith(k):
            return v
    return "0.5 0.5 0.5 1"


def _box_for(mesh_path: Path, scale) -> tuple[list[float], list[float]] | None:
    import trimesh

    if mesh_path.suffix.lower() != ".stl" or not mesh_path.exists():
        return None
    m = trimesh.load(mesh_path, force="mesh")
    lo, hi = m.bounds
    lo, hi = lo * scale, hi * scale
    return list((lo + hi) / 2), list(np.maximum(hi - lo, 0.005))


def _fmt(v) -> str:
    return " ".join(f"{float(x):.6g}" for x in v)


def _geometry(elem: ET.Element, src_dir: Path, link: str) -> None:
    """Replace the mesh of a <visual> or <collision> element by a primitive, in place."""
    geom = elem.find("geometry")
    mesh = geom.find("mesh") if geom is not None else None
    if mesh is None:
        return
    scale = np.array([float(s) for s in mesh.get("scale", "1 1 1").split()])
    fname = mesh.get("filename", "")
    box = _box_for(src_dir / fname, scale)
    if box is None:  # look for the STL twin of a COLLADA visual
        box = _box_for(src_dir / (fname.rsplit(".", 1)[0] + ".stl"), scale)
    geom.remove(mesh)
    origin = elem.find("origin")
    if origin is None:
        origin = ET.SubElement(elem, "origin", xyz="0 0 0", rpy="0 0 0")
        elem.remove(origin)
        elem.insert(0, origin)
    if box is None and "wheel" in fname:
        r, length = WHEEL
        ET.SubElement(geom, "cylinder", radius=f"{r}", length=f"{length}")
        origin.set("rpy", "1.5707963 0 0")
        return
    if box is None:
        ET.SubElement(geom, "sphere", radius="0.02")
        return
    centre, size = box
    ox = np.array([float(v) for v in origin.get("xyz", "0 0 0").split()])
    rpy = np.array([float(v) for v in origin.get("rpy", "0 0 0").split()])
    from scipy.spatial.transform import Rotation

    origin.set("xyz", _fmt(ox + Rotation.from_euler("xyz", rpy).apply(centre)))
    ET.SubElement(geom, "box", size=_fmt(size))


def build(src: Path) -> ET.ElementTree:
    """The compact PR2 URDF derived from the official one at ``src`` (kinematics kept, primitive geometry)."""
    tree = ET.parse(src)
    root = tree.getroot()
    for child in list(root):
        if child.tag in ("gazebo", "transmission", "sensor"):
            root.remove(child)
    materials: set[str] = set()
    for link in root.findall("link"):
        name = link.get("name")
        for tag in ("visual", "collision"):
            for elem in link.findall(tag):
                _geometry(elem, src.parent, name)
                if tag == "visual":
                    mat = elem.find("material")
                    if mat is not None:
                        elem.remove(mat)
                    colour = _colour(name)
                    mname = "c" + colour.replace(" ", "_").replace(".", "")
                    ET.SubElement(elem, "material", name=mname)
                    materials.add((mname, colour))
    for link in root.findall("link"):  # frames without inertia: a negligible one, not pybullet's 1 kg default
        if link.find("inertial") is None:
            inertial = ET.SubElement(link, "inertial")
            ET.SubElement(inertial, "mass", value="1e-4")
            ET.SubElement(inertial, "origin", xyz="0 0 0", rpy="0 0 0")
            ET.SubElement(inertial, "inertia", ixx="1e-8", ixy="0", ixz="0", iyy="1e-8", iyz="0", izz="1e-8")
    for child in list(root):
        if child.tag == "material":
            root.remove(child)
    for k, (mname, colour) in enumerate(sorted(materials)):
        m = ET.Element("material", name=mname)
        ET.SubElement(m, "color", rgba=colour)
        root.insert(k, m)
    root.insert(
        0,
        ET.Comment(
            " sparta-bt's PR2: the official kinematics and dynamics (pr2_description 1.13.1) with primitive "
            "geometry of our own; made by robots/pr2/build_urdf.py "
        ),
    )
    return tree


def main() -> None:
    """Command line: read an official PR2 URDF, write the compact one."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("source", type=Path, help="an official PR2 URDF with its meshes beside it")
    ap.add_argument("-o", "--output", type=Path, default=Path(__file__).with_name("pr2.urdf"))
    args = ap.parse_args()
    tree = build(args.source)
    ET.indent(tree, space="  ")
    tree.write(args.output, encoding="unicode", xml_declaration=True)
    print(f"wrote {args.output}")


if __name__ == "__main__":
    main()
