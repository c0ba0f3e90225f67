"""Make ``robots/pr2/pr2.urdf`` from an official PR2 description (how the shipped file was made).

    python robots/pr2/build_urdf.py PATH/TO/pr2_description/pr2.urdf -o robots/pr2/pr2.urdf

Keeps every link and joint of the official description with its kinematics and dynamics
(origins, axes, limits, velocity limits, safety controllers, mimic relations, inertials).

- **Collision geometry** is a primitive of our own: the axis-aligned bounding box of the
  collision mesh in the link frame (a cylinder for the wheels, whose meshes are COLLADA).
- **Visual geometry** is the official visual mesh, derived into a compact binary STL beside
  the URDF (``meshes/``, with the BSD notice of the description it comes from): COLLADA read
  with trimesh in the link frame, near-coincident vertices merged on a 1.5 mm grid (vertex
  clustering), degenerate and repeated triangles dropped. Colours are our own PR2-like
  palette (the official colour textures are not part of the description's mesh set).

Gazebo, transmission and sensor elements are dropped. Links without an inertial (pure
frames such as the tool frames) get a negligible one (0.1 g), because PyBullet would give
them 1 kg.
"""

from __future__ import annotations

import argparse
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np

COLOURS = {  # first match of the link's name (after its l_/r_ side) wins
    "gripper_l_finger_tip": "0.2 0.2 0.22 1",
    "gripper_r_finger_tip": "0.2 0.2 0.22 1",
    "gripper": "0.32 0.32 0.35 1",
    "wrist": "0.32 0.32 0.35 1",
    "forearm_roll": "0.32 0.32 0.35 1",
    "upper_arm_roll": "0.32 0.32 0.35 1",
    "forearm": "0.86 0.86 0.88 1",
    "elbow": "0.55 0.55 0.6 1",
    "upper_arm": "0.86 0.86 0.88 1",
    "shoulder_lift": "0.55 0.55 0.6 1",
    "shoulder_pan": "0.86 0.86 0.88 1",
    "base": "0.86 0.86 0.88 1",
    "caster": "0.25 0.25 0.28 1",
    "torso": "0.75 0.75 0.78 1",
    "head_tilt": "0.2 0.2 0.22 1",
    "head": "0.86 0.86 0.88 1",
    "laser": "0.2 0.2 0.22 1",
}
GRID = 0.0015  # m: vertices closer than this merge in the derived visual meshes
NOTICE = """The visual meshes in this folder are derived by robots/pr2/build_urdf.py from the meshes of
the PR2 robot description (package pr2_description 1.13.1 of github.com/PR2/pr2_common):
read from COLLADA/STL, near-coincident vertices merged on a 1.5 mm grid, written as binary STL.

Software License Agreement (BSD License)

Copyright (c) 2008-2010, Willow Garage, Inc.
All rights reserved.

Redistribution and use in source and binary forms, with or without modification, are
permitted provided that the following conditions are met:

 * Redistributions of source code must retain the above copyright notice, this list of
   conditions and the following disclaimer.
 * Redistributions in binary form must reproduce the above copyright notice, this list of
   conditions and the following disclaimer in the documentation and/or other materials
   provided with the distribution.
 * Neither the name of Willow Garage, Inc. nor the names of its contributors may be used to
   endorse or promote products derived from this software without specific prior written
   permission.

THIS SOFTWARE IS PROVIDED BY THE COPYRIGHT HOLDERS AND CONTRIBUTORS "AS IS" AND ANY EXPRESS
OR IMPLIED WARRANTIES, INCLUDING, BUT NOT LIMITED TO, THE IMPLIED WARRANTIES OF
MERCHANTABILITY AND FITNESS FOR A PARTICULAR PURPOSE ARE DISCLAIMED. IN NO EVENT SHALL THE
COPYRIGHT OWNER OR CONTRIBUTORS BE LIABLE FOR ANY DIRECT, INDIRECT, INCIDENTAL, SPECIAL,
EXEMPLARY, OR CONSEQUENTIAL DAMAGES (INCLUDING, BUT NOT LIMITED TO, PROCUREMENT OF SUBSTITUTE
GOODS OR SERVICES; LOSS OF USE, DATA, OR PROFITS; OR BUSINESS INTERRUPTION) HOWEVER CAUSED AND
ON ANY THEORY OF LIABILITY, WHETHER IN CONTRACT, STRICT LIABILITY, OR TORT (INCLUDING
NEGLIGENCE OR OTHERWISE) ARISING IN ANY WAY OUT OF THE USE OF THIS SOFTWARE, EVEN IF ADVISED
OF THE POSSIBILITY OF SUCH DAMAGE.
"""
WHEEL = (0.079, 0.034)  # radius, length (m): the PR2 caster wheels


def _colour(link: str) -> str:
    name = link[2:] if link[:2] in ("l_", "r_") else link
    for k, v in COLOURS.items():
        if name.startswith(k) or (k == "caster" and "caster" in name):
            return v
    return "0.5 0.5 0.5 1"


def compact_mesh(mesh_path: Path, grid: float = GRID):
    """The mesh at ``mesh_path`` (COLLADA or STL, in its link frame) with vertices merged on a ``grid`` (m)
    and the triangles that collapse or repeat dropped: a trimesh.Trimesh."""
    import logging

    import trimesh

    logging.getLogger("trimesh").setLevel(logging.CRITICAL)  # the COLLADA files name textures not shipped with them
    m = trimesh.load(mesh_path, force="mesh", process=False)
    cell = np.round(np.asarray(m.vertices) / grid).astype(np.int64)
    _, first, inverse = np.unique(cell, axis=0, return_index=True, return_inverse=True)
    inverse = inverse.reshape(-1)
    counts = np.bincount(inverse)
    vertices = np.zeros((len(first), 3))
    np.add.at(vertices, inverse, np.asarray(m.vertices))
    vertices /= counts[:, None]
    faces = inverse[np.asarray(m.faces)]
    ok = (faces[:, 0] != faces[:, 1]) & (faces[:, 1] != faces[:, 2]) & (faces[:, 0] != faces[:, 2])
    faces = faces[ok]
    _, keep = np.unique(np.sort(faces, axis=1), axis=0, return_index=True)
    return trimesh.Trimesh(vertices, faces[np.sort(keep)], process=False)


def _visual_mesh(elem: ET.Element, src_dir: Path, out_dir: Path) -> bool:
    """Point the <visual> ``elem``'s mesh at a compact copy under ``out_dir`` (written once); False if it has none."""
    mesh = elem.find("geometry/mesh")
    if mesh is None:
        return False
    fname = mesh.get("filename", "")
    path = src_dir / fname
    if not path.exists():
        return False
    target = out_dir / (Path(fname).stem + ".stl")
    if not target.exists():
        out_dir.mkdir(parents=True, exist_ok=True)
        compact_mesh(path).export(target, file_type="stl")
    mesh.set("filename", f"{out_dir.name}/{target.name}")
    return True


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


def build(src: Path, meshes: Path | None = None) -> ET.ElementTree:
    """The compact PR2 URDF derived from the official one at ``src``: kinematics kept, primitive collision geometry,
    and, when ``meshes`` names a folder (beside the output URDF), visual meshes derived into it."""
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
                if not (tag == "visual" and meshes is not None and _visual_mesh(elem, src.parent, meshes)):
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
            " sparta-bt's PR2: the official kinematics and dynamics (pr2_description 1.13.1), primitive collision "
            "geometry of our own, visual meshes derived from the official ones (meshes/, BSD: meshes/LICENSE); "
            "made by robots/pr2/build_urdf.py "
        ),
    )
    return tree


def main() -> None:
    """Command line: read an official PR2 URDF, write the compact one."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("source", type=Path, help="an official PR2 URDF with its meshes beside it")
    ap.add_argument("-o", "--output", type=Path, default=Path(__file__).with_name("pr2.urdf"))
    ap.add_argument("--no-meshes", action="store_true", help="primitive visual geometry too (no mesh files)")
    args = ap.parse_args()
    meshes = None if args.no_meshes else args.output.parent / "meshes"
    if meshes is not None:
        for old in meshes.glob("*.stl"):  # derived afresh
            old.unlink()
    tree = build(args.source, meshes)
    if meshes is not None:
        (meshes / "LICENSE").write_text(NOTICE)
    ET.indent(tree, space="  ")
    tree.write(args.output, encoding="unicode", xml_declaration=True)
    print(f"wrote {args.output}")


if __name__ == "__main__":
    main()
