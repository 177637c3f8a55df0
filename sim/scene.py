"""Build the simulated kitchen from a scenario's world into a MuJoCo model.

The scene is assembled with MuJoCo's own model-editing API, :class:`mujoco.MjSpec`,
not by writing MJCF text or through dm_control's ``mjcf``: MjSpec ships with the
``mujoco`` package we already depend on (no second library, no version coupling with
dm_control), builds bodies, joints, actuators and equalities as typed objects, compiles
in-process in milliseconds, and can still write the MJCF (``spec.to_xml()``) for anyone
who wants to look at the scene in MuJoCo's viewer.

Furniture frames have local ``-y`` as the front (where the robot stands and the doors
open). Everything named in the scenario keeps its name in the model: objects are free
bodies named like the object, support surfaces are geoms ``<location>_surface``, doors
are hinge joints named like the door, particles are bodies ``<container>_p<i>``. The
result is a :class:`sim.world.KitchenWorld`.

One idea: assembling the scene (furniture, doors, objects, grains, the person) into one model.
"""

from __future__ import annotations

import logging
import math
import time as _time
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import mujoco
import numpy as np

from knowledge.geometry import FloatArray
from knowledge.scenario.doors import (
    DOOR_HANDLE_HALF,
    DOOR_HANDLE_HEIGHT,
    DOOR_HANDLE_INSET,
    DOOR_HANDLE_OUT,
    DOOR_MAX_ANGLE,
    DOOR_PANEL_GAP,
    DOOR_PANEL_HALF_THICKNESS,
    DOOR_PANEL_OUT,
)
from knowledge.scenario.model import (
    TABLE_LEG_HALF,
    TABLE_LEG_INSET,
    FurnitureSpec,
    LocationSpec,
    WorldSpec,
    stands_on_legs,
)
from sim.errors import SceneError
from sim.objects import (
    PARTICLE_CONAFFINITY,
    PARTICLE_CONTYPE,
    PARTICLE_RADIUS,
    ObjectGeometry,
    add_object_geoms,
    geometry_for,
)
from sim.particles import particle_layout, particle_mass, particle_radius_for
from sim.robot import HANDS, add_robot, rest_posture
from sim.world import (
    DOOR_OPEN_ANGLE,
    HUMAN_HAND,
    TIMESTEP,
    DoorInfo,
    KitchenWorld,
    ObjectInfo,
    Region,
    yaw_quat,
)

__all__ = ["build_world", "human_grip_name", "human_hand_rest", "load_world"]

logger = logging.getLogger(__name__)

#: sliding friction of a grain on furniture and the floor (a kernel on a countertop)
GRAIN_SURFACE_FRICTION = 0.5
FURNITURE_RGBA = (0.55, 0.42, 0.3, 1.0)
#: grains' colour where the scenario gives none for the object's contents
GRAIN_RGBA = (0.9, 0.75, 0.2, 0.9)


@dataclass
class _Builder:
    world: WorldSpec
    geometry: Mapping[str, ObjectGeometry] | None
    spec: mujoco.MjSpec = field(default_factory=mujoco.MjSpec)
    surface_geoms: dict[str, str] = field(default_factory=dict)  # geom name -> location
    furniture_geom_names: dict[str, str] = field(default_factory=dict)  # geom name -> furniture
    regions: dict[str, Region] = field(default_factory=dict)
    door_geoms: dict[str, list[str]] = field(default_factory=dict)
    object_geometry: dict[str, ObjectGeometry] = field(default_factory=dict)
    furniture_bodies: dict[str, mujoco.MjsBody] = field(default_factory=dict)

    def furniture(self, name: str) -> FurnitureSpec | None:
        return next((f for f in self.world.furniture if f.name == name), None)

    def add_static_box(
        self,
        body: mujoco.MjsBody,
        owner: str,
        name: str,
        size: tuple[float, float, float],
        pos: tuple[float, float, float],
        rgba: tuple[float, float, float, float] = FURNITURE_RGBA,
    ) -> mujoco.MjsGeom:
        geom = body.add_geom(
            name=name,
            type=mujoco.mjtGeom.mjGEOM_BOX,
            size=list(size),
            pos=list(pos),
            rgba=list(rgba),
            friction=[1.0, 0.01, 0.001],
            condim=4,
        )
        self.furniture_geom_names[name] = owner
        return geom

    # -- environment
    def add_environment(self) -> None:
        s = self.spec
        s.modelname = "taskexec_kitchen"
        s.compiler.degree = False  # every angle in this package is in radians
        s.option.timestep = TIMESTEP
        s.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
        s.option.cone = mujoco.mjtCone.mjCONE_ELLIPTIC
        s.option.impratio = 5.0
        s.option.enableflags |= int(mujoco.mjtEnableBit.mjENBL_SLEEP)
        s.visual.global_.offwidth = 1280
        s.visual.global_.offheight = 960
        s.visual.quality.shadowsize = 0
        tex = s.add_texture(
            name="floor_tex",
            type=mujoco.mjtTexture.mjTEXTURE_2D,
            builtin=mujoco.mjtBuiltin.mjBUILTIN_CHECKER,
            rgb1=[0.82, 0.8, 0.76],
            rgb2=[0.72, 0.7, 0.66],
            width=256,
            height=256,
        )
        mat = s.add_material(name="floor_mat", texrepeat=[8, 8], reflectance=0.0)
        mat.textures[mujoco.mjtTextureRole.mjTEXROLE_RGB] = tex.name
        floor = s.worldbody.add_geom(
            name="floor", type=mujoco.mjtGeom.mjGEOM_PLANE, size=[8.0, 8.0, 0.1], material="floor_mat"
        )
        floor.friction = [1.0, 0.01, 0.001]
        s.worldbody.add_light(
            name="sun", pos=[0.0, 0.0, 4.0], dir=[0.2, 0.1, -1.0], castshadow=False, diffuse=[0.7, 0.7, 0.7]
        )
        s.worldbody.add_light(
            name="fill",
            pos=[0.0, -3.0, 3.0],
            dir=[0.0, 0.6, -0.8],
            castshadow=False,
            diffuse=[0.35, 0.35, 0.35],
        )
        eye, target = np.array([3.0, -2.9, 3.1]), np.array([-0.3, 0.9, 0.5])
        cam = s.worldbody.add_camera(name="scene", pos=eye.tolist(), fovy=58.0)
        cam.quat = _look_quat(eye, target - eye)
        s.add_texture(
            name="sky",
            type=mujoco.mjtTexture.mjTEXTURE_SKYBOX,
            builtin=mujoco.mjtBuiltin.mjBUILTIN_GRADIENT,
            rgb1=[0.75, 0.8, 0.88],
            rgb2=[0.95, 0.95, 0.97],
            width=64,
            height=64,
        )
        top = s.worldbody.add_camera(name="top", pos=[0.2, 0.5, 7.0], fovy=70.0)
        top.quat = [1.0, 0.0, 0.0, 0.0]

    # -- furniture
    def add_furniture(self, f: FurnitureSpec) -> None:
        if f.movable:
            self._add_chair(f)
            return
        body = self.spec.worldbody.add_body(
            name=f.name, pos=[f.position[0], f.position[1], 0.0], quat=yaw_quat(f.yaw)
        )
        self.furniture_bodies[f.name] = body
        door = next((d for d in self.world.doors if d.of == f.name), None)
        if door is not None:  # a piece with a door is an enclosure behind it (a fridge, a cabinet)
            self._add_cabinet_with_door(f, body, door)
        elif stands_on_legs(f):  # legs as the map has them (knowledge.scenario.model.floor_footprints)
            w, dpt, h = f.size
            t = 0.04
            self.add_static_box(body, f.name, f"{f.name}_top", (w / 2, dpt / 2, t / 2), (0.0, 0.0, h - t / 2))
            for sx in (-1, 1):
                for sy in (-1, 1):
                    self.add_static_box(
                        body,
                        f.name,
                        f"{f.name}_leg_{sx}_{sy}",
                        (TABLE_LEG_HALF, TABLE_LEG_HALF, (h - t) / 2),
                        (sx * (w / 2 - TABLE_LEG_INSET), sy * (dpt / 2 - TABLE_LEG_INSET), (h - t) / 2),
                    )
        else:
            w, dpt, h = f.size
            self.add_static_box(body, f.name, f"{f.name}_top", (w / 2, dpt / 2, h / 2), (0.0, 0.0, h / 2))

    def _add_chair(self, f: FurnitureSpec) -> None:
        w, dpt, h = f.size
        body = self.spec.worldbody.add_body(
            name=f.name, pos=[f.position[0], f.position[1], 0.0], quat=yaw_quat(f.yaw)
        )
        body.add_freejoint(name=f"{f.name}_free")
        seat = 0.45
        rgba = (0.45, 0.3, 0.2, 1.0)
        self.add_static_box(
            body, f.name, f"{f.name}_seat", (w / 2, dpt / 2, 0.02), (0, 0, seat), rgba
        ).mass = 2.0
        self.add_static_box(
            body,
            f.name,
            f"{f.name}_back",
            (w / 2, 0.02, (h - seat) / 2),
            (0, dpt / 2 - 0.02, seat + (h - seat) / 2),
            rgba,
        ).mass = 1.0
        for sx in (-1, 1):
            for sy in (-1, 1):
                g = self.add_static_box(
                    body,
                    f.name,
                    f"{f.name}_leg_{sx}_{sy}",
                    (0.02, 0.02, seat / 2 - 0.01),
                    (sx * (w / 2 - 0.03), sy * (dpt / 2 - 0.03), seat / 2 - 0.01),
                    rgba,
                )
                g.mass = 0.5

    def _add_cabinet_with_door(self, f: FurnitureSpec, body: mujoco.MjsBody, door: Any) -> None:
        w, dpt, h = f.size
        t = 0.04
        white = (0.93, 0.94, 0.96, 1.0)
        n = f.name
        self.add_static_box(body, n, f"{n}_back", (w / 2, t / 2, h / 2), (0, dpt / 2 - t / 2, h / 2), white)
        for sx in (-1, 1):
            self.add_static_box(
                body, n, f"{n}_side_{sx}", (t / 2, dpt / 2, h / 2), (sx * (w / 2 - t / 2), 0, h / 2), white
            )
        self.add_static_box(body, n, f"{n}_roof", (w / 2, dpt / 2, t / 2), (0, 0, h - t / 2), white)
        # Shelves inside: any support surface of a location inside this footprint below the top.
        shelves = [
            loc
            for loc in self.world.locations
            if loc.surface is not None
            and self._inside_footprint(f, loc)
            and loc.surface.height < h - 0.05
            and abs(loc.surface.height - h) > 0.03
            and not self._is_sub_region(loc)
        ]
        base_top = min((loc.surface.height for loc in shelves if loc.surface), default=0.2)
        self.add_static_box(
            body, n, f"{n}_base", (w / 2 - t, dpt / 2 - t / 2, base_top / 2), (0, t / 2, base_top / 2), white
        )
        for loc in shelves:
            assert loc.surface is not None
            hgt = loc.surface.height
            if abs(hgt - base_top) < 1e-6:
                self.surface_geoms[f"{n}_base"] = loc.name
            else:
                name = f"{loc.name}_surface"
                self.add_static_box(body, n, name, (w / 2 - t, dpt / 2 - t, 0.01), (0, 0, hgt - 0.01), white)
                self.surface_geoms[name] = loc.name
        if door is None:
            return
        hinge_sign = -1.0 if door.hinge == "left" else 1.0
        door_body = body.add_body(name=door.name, pos=[hinge_sign * w / 2, -dpt / 2, 0.0])
        joint = door_body.add_joint(
            name=door.name,
            type=mujoco.mjtJoint.mjJNT_HINGE,
            axis=[0.0, 0.0, 1.0 if hinge_sign > 0 else -1.0],
            range=[0.0, DOOR_MAX_ANGLE],
            damping=[2.0, 0.0, 0.0],
            frictionloss=0.5,
            armature=0.1,
        )
        joint.limited = mujoco.mjtLimited.mjLIMITED_TRUE
        # the map's numbers (knowledge.scenario.doors): the robot's map and the world agree
        panel = door_body.add_geom(
            name=f"{door.name}_panel",
            type=mujoco.mjtGeom.mjGEOM_BOX,
            size=[w / 2 - DOOR_PANEL_GAP, DOOR_PANEL_HALF_THICKNESS, h / 2 - DOOR_PANEL_GAP],
            pos=[-hinge_sign * w / 2, -DOOR_PANEL_OUT, h / 2],
            rgba=[0.88, 0.9, 0.93, 1.0],
            mass=6.0,
        )
        handle = door_body.add_geom(
            name=f"{door.name}_handle",
            type=mujoco.mjtGeom.mjGEOM_BOX,
            size=list(DOOR_HANDLE_HALF),
            pos=[-hinge_sign * (w - DOOR_HANDLE_INSET), -DOOR_HANDLE_OUT, DOOR_HANDLE_HEIGHT],
            rgba=[0.3, 0.3, 0.3, 1.0],
            mass=0.3,
        )
        for dz in (-0.13, 0.13):
            door_body.add_geom(
                type=mujoco.mjtGeom.mjGEOM_BOX,
                size=[0.01, 0.025, 0.01],
                pos=[-hinge_sign * (w - DOOR_HANDLE_INSET), -0.06, DOOR_HANDLE_HEIGHT + dz],
                rgba=[0.3, 0.3, 0.3, 1.0],
                mass=0.05,
            )
        self.door_geoms[door.name] = [str(panel.name), str(handle.name)]

    def _inside_footprint(self, f: FurnitureSpec, loc: LocationSpec) -> bool:
        assert loc.surface is not None
        dx = loc.surface.center[0] - f.position[0]
        dy = loc.surface.center[1] - f.position[1]
        c, s = math.cos(-f.yaw), math.sin(-f.yaw)
        lx, ly = c * dx - s * dy, s * dx + c * dy
        return abs(lx) <= f.size[0] / 2 + 1e-6 and abs(ly) <= f.size[1] / 2 + 1e-6

    def _is_sub_region(self, loc: LocationSpec) -> bool:
        if loc.part_of is None:
            return False
        parent = next((p for p in self.world.locations if p.name == loc.part_of), None)
        return parent is not None and parent.surface is not None

    # -- surfaces and regions
    def map_surfaces(self) -> None:
        for loc in self.world.locations:
            if loc.surface is None:
                continue
            surf = loc.surface
            if not self._is_sub_region(loc) and loc.name not in self.surface_geoms.values():
                owner = next(
                    (
                        f
                        for f in self.world.furniture
                        if not f.movable
                        and self._inside_footprint(f, loc)
                        and abs(f.size[2] - surf.height) < 0.03
                    ),
                    None,
                )
                if owner is None:
                    raise SceneError(
                        f"location {loc.name!r}: no furniture has its top at height {surf.height} under "
                        f"{surf.center}; furniture: {', '.join(f.name for f in self.world.furniture)}"
                    )
                self.surface_geoms[f"{owner.name}_top"] = loc.name
            support = loc.name
            if self._is_sub_region(loc):
                support = str(loc.part_of)
                body = self.spec.worldbody
                mat = body.add_geom(
                    name=f"{loc.name}_mat",
                    type=mujoco.mjtGeom.mjGEOM_BOX,
                    size=[surf.size[0] / 2, surf.size[1] / 2, 0.0008],
                    pos=[surf.center[0], surf.center[1], surf.height + 0.0008],
                    rgba=[0.3, 0.5, 0.7, 0.5],
                )
                mat.contype = 0
                mat.conaffinity = 0
                mat.group = 2
            hz = 0.2
            self.regions[loc.name] = Region(
                loc.name,
                (surf.center[0], surf.center[1], surf.height + hz - 0.02),
                (surf.size[0] / 2, surf.size[1] / 2, hz),
                support,
            )

    def support_height(self, location: str) -> float:
        loc = next((loc for loc in self.world.locations if loc.name == location), None)
        if loc is None or loc.surface is None:
            raise SceneError(f"objects can only rest on a location with a surface; {location!r} has none")
        return loc.surface.height

    # -- objects
    def add_objects(self) -> None:
        for obj in self.world.objects:
            geometry = geometry_for(obj.name, obj.class_name, self.geometry)
            if geometry is None:
                raise SceneError(
                    f"object {obj.name!r}: the simulator has no geometry for class {obj.class_name!r} "
                    f"(add it to sim/object_geometry.yaml)"
                )
            grain = particle_radius_for(geometry, obj.particles) if obj.particles else PARTICLE_RADIUS
            if obj.particles:  # the model's mass includes the contents
                empty = max(geometry.mass - obj.particles * particle_mass(grain), 0.3 * geometry.mass)
                geometry = ObjectGeometry(
                    geometry.kind, geometry.dims, empty, geometry.rgba, geometry.place_quat
                )
            self.object_geometry[obj.name] = geometry
            z = self.support_height(obj.on) + geometry.rest_half_height() + 0.0005
            quat = np.zeros(4)
            mujoco.mju_mulQuat(quat, np.array(yaw_quat(obj.yaw)), np.array(geometry.place_quat))
            body = self.spec.worldbody.add_body(
                name=obj.name, pos=[obj.xy[0], obj.xy[1], z], quat=quat.tolist()
            )
            body.add_freejoint(name=f"{obj.name}_free")
            add_object_geoms(body, obj.name, geometry)
            if obj.particles:
                if not geometry.is_open_container:
                    raise SceneError(
                        f"object {obj.name!r}: class {obj.class_name!r} is not an open container; "
                        "only open containers can hold particles"
                    )
                rgba = obj.particle_rgba if obj.particle_rgba is not None else GRAIN_RGBA
                self._add_particles(obj.name, geometry, (obj.xy[0], obj.xy[1], z), obj.particles, grain, rgba)

    def _add_particles(
        self,
        name: str,
        geometry: ObjectGeometry,
        center: tuple[float, float, float],
        n: int,
        pr: float,
        rgba: tuple[float, float, float, float],
    ) -> None:
        layout = particle_layout(geometry, n, pr)
        if len(layout) < n:
            raise SceneError(
                f"object {name!r}: {n} particles do not fit even at radius {pr} m; at most {len(layout)} do"
            )
        for i, (x, y, dz) in enumerate(layout):
            start = (center[0] + x, center[1] + y, center[2] + dz)
            body = self.spec.worldbody.add_body(name=f"{name}_p{i}", pos=list(start))
            # Three slide joints, not a free joint: a frictionless sphere feels no torque (every
            # contact force and its weight pass through its centre), so its turning is never
            # changed and three dofs of six would only grow the island's solve (a held can and
            # its 12 grains were 78 of the pour's 103 awake dofs). The joints' reference is the
            # start, so their positions are the grain's world coordinates, as a free joint's are.
            for axis, ref in zip(((1, 0, 0), (0, 1, 0), (0, 0, 1)), start, strict=True):
                body.add_joint(type=mujoco.mjtJoint.mjJNT_SLIDE, axis=list(axis), ref=ref)
            body.add_geom(
                type=mujoco.mjtGeom.mjGEOM_SPHERE,
                size=[pr, 0, 0],
                mass=particle_mass(pr),
                rgba=list(rgba),
                # Frictionless grains pour like a liquid. The priority makes every contact of a
                # grain use its condim 1 (equal priorities take the larger condim: 4 against a
                # container wall): one constraint row per contact instead of an elliptic cone's four.
                condim=1,
                priority=1,
                contype=PARTICLE_CONTYPE,
                conaffinity=PARTICLE_CONAFFINITY,
                name=f"{name}_p{i}_geom",
            )
            # On the furniture and the floor a spilled grain slides to a stop, as a kernel
            # does, where a look around the target can see it (frictionless, it slides on out
            # of every look). One explicit pair per surface (MuJoCo then skips the dynamic
            # contact of that pair), so inside containers the grains stay frictionless.
            for surface in ("floor", *self.furniture_geom_names):
                self.spec.add_pair(
                    geomname1=f"{name}_p{i}_geom",
                    geomname2=surface,
                    condim=3,
                    friction=[GRAIN_SURFACE_FRICTION, GRAIN_SURFACE_FRICTION, 0.005, 1e-4, 1e-4],
                )

    # -- agents
    def add_human(self, name: str, pose: tuple[float, float, float]) -> None:
        x, y, yaw = pose
        body = self.spec.worldbody.add_body(name=name, pos=[x, y, 0.0], quat=yaw_quat(yaw))
        skin = [0.85, 0.7, 0.6, 1.0]
        shirt = [0.3, 0.45, 0.6, 1.0]
        for gname, attributes in (
            (
                f"{name}_legs",
                {
                    "type": mujoco.mjtGeom.mjGEOM_CAPSULE,
                    "fromto": [0, 0, 0.1, 0, 0, 0.85],
                    "size": [0.12, 0, 0],
                    "rgba": [0.25, 0.25, 0.3, 1.0],
                },
            ),
            (
                f"{name}_torso",
                {
                    "type": mujoco.mjtGeom.mjGEOM_CAPSULE,
                    "fromto": [0, 0, 0.95, 0, 0, 1.4],
                    "size": [0.17, 0, 0],
                    "rgba": shirt,
                },
            ),
            (
                f"{name}_head",
                {
                    "type": mujoco.mjtGeom.mjGEOM_SPHERE,
                    "pos": [0, 0, 1.68],
                    "size": [0.11, 0, 0],
                    "rgba": skin,
                },
            ),
        ):
            body.add_geom(name=gname, **attributes)
            self.furniture_geom_names[gname] = name
        hand = self.spec.worldbody.add_body(name=HUMAN_HAND, mocap=True)
        hand.pos = list(human_hand_rest(pose))
        hand.quat = yaw_quat(yaw)
        # A cradle: a palm disc and a ring of low walls that close around what is put in it.
        # Its walls stand 8.5 cm from the middle, beyond the corners of the widest object
        # handed over (a carton, turned and a little tipped) as the palm rises under it:
        # walls nearer would push it out of the robot's fingers.
        hand.add_geom(
            name=f"{HUMAN_HAND}_palm",
            type=mujoco.mjtGeom.mjGEOM_CYLINDER,
            size=[0.09, 0.006, 0.0],
            rgba=skin,
            friction=[1.2, 0.01, 0.001],
            condim=4,
        )
        n_walls = 12
        for i in range(n_walls):
            a = 2 * math.pi * i / n_walls
            hand.add_geom(
                name=f"{HUMAN_HAND}_wall{i}",
                type=mujoco.mjtGeom.mjGEOM_BOX,
                size=[0.006, 0.024, 0.025],
                pos=[0.085 * math.cos(a), 0.085 * math.sin(a), 0.025],
                quat=[math.cos(a / 2), 0, 0, math.sin(a / 2)],
                rgba=skin,
                friction=[1.2, 0.01, 0.001],
                condim=4,
            )
        # The fingers that close on what the person takes: one weld per object, inactive
        # until the person grips (sim.human.SimHuman.grip). A palm and walls that only
        # cradled an object let a tall carton tip over them once the robot let go.
        for obj in self.world.objects:
            self.spec.add_equality(
                name=human_grip_name(obj.name),
                type=mujoco.mjtEq.mjEQ_WELD,
                objtype=mujoco.mjtObj.mjOBJ_BODY,
                name1=HUMAN_HAND,
                name2=obj.name,
                active=False,
            )


def human_grip_name(obj: str) -> str:
    """The name of the weld by which the person's hand holds ``obj``."""
    return f"{HUMAN_HAND}_grips_{obj}"


def human_hand_rest(pose: tuple[float, float, float]) -> tuple[float, float, float]:
    """Where the human's hand rests: in front of the body, to its right, at 0.95 m."""
    x, y, yaw = pose
    return (
        x + 0.25 * math.cos(yaw) + 0.25 * math.sin(yaw),
        y + 0.25 * math.sin(yaw) - 0.25 * math.cos(yaw),
        0.95,
    )


def _look_quat(eye: FloatArray, direction: FloatArray) -> list[float]:
    fwd = direction / np.linalg.norm(direction)
    up = np.array([0.0, 0.0, 1.0])
    xaxis = np.cross(fwd, up)
    xaxis /= np.linalg.norm(xaxis)
    yaxis = np.cross(xaxis, fwd)
    mat = np.column_stack([xaxis, yaxis, -fwd])
    quat = np.zeros(4)
    mujoco.mju_mat2Quat(quat, mat.flatten())
    return [float(v) for v in quat]


def build_world(
    world: WorldSpec, *, geometry: Mapping[str, ObjectGeometry] | None = None, settle: float = 0.3
) -> KitchenWorld:
    """Compile a scenario's world into a :class:`KitchenWorld` standing in its settled initial state.

    ``geometry``: class -> the simulator's geometry (default: ``sim/object_geometry.yaml``,
    :func:`sim.objects.default_geometry`). Raises :class:`SceneError` naming the entry
    that cannot be built.
    """
    start = _time.perf_counter()
    b = _Builder(world, geometry)
    b.add_environment()
    for f in world.furniture:
        b.add_furniture(f)
    b.map_surfaces()
    b.add_objects()
    robot = next((a for a in world.agents if a.kind == "robot"), None)
    if robot is None:
        raise SceneError("the world has no agent of kind 'robot'; the simulator needs one")
    robot_pose = world.agent_pose(robot.name)
    add_robot(b.spec)
    humans = [a for a in world.agents if a.kind == "human"]
    for human in humans:
        b.add_human(human.name, world.agent_pose(human.name))
        break  # one simulated human (its hand is the fixed name human_hand)
    try:
        model = b.spec.compile()
    except ValueError as exc:
        raise SceneError(f"MuJoCo could not compile the scene: {exc}") from exc

    def gid(name: str) -> int:
        return int(mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, name))

    surfaces = {gid(g): loc for g, loc in b.surface_geoms.items()}
    furniture_geoms = {gid(g): owner for g, owner in b.furniture_geom_names.items()}
    objects: dict[str, ObjectInfo] = {}
    for obj in world.objects:
        bid = int(mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, obj.name))
        jnt = int(model.body_jntadr[bid])
        pbodies = tuple(
            int(mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, f"{obj.name}_p{i}"))
            for i in range(obj.particles)
        )
        objects[obj.name] = ObjectInfo(
            obj.name,
            obj.class_name,
            bid,
            int(model.jnt_qposadr[jnt]),
            int(model.jnt_dofadr[jnt]),
            b.object_geometry[obj.name],
            pbodies,
            tuple(int(model.jnt_qposadr[model.body_jntadr[p]]) for p in pbodies),
        )
    doors: dict[str, DoorInfo] = {}
    for door in world.doors:
        jid = int(mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, door.name))
        doors[door.name] = DoorInfo(
            door.name,
            door.of,
            jid,
            int(model.jnt_qposadr[jid]),
            int(model.jnt_dofadr[jid]),
            tuple(gid(g) for g in b.door_geoms.get(door.name, [])),
        )
    kitchen = KitchenWorld(world, b.spec, model, objects, surfaces, b.regions, doors, furniture_geoms, 0.0)
    # Initial state: robot at its pose with tucked arms and open grippers, doors as written.
    d = kitchen.data
    for jname, value in (("base_x", robot_pose[0]), ("base_y", robot_pose[1]), ("base_yaw", robot_pose[2])):
        d.qpos[kitchen.joint_qpos_adr(jname)] = value
        d.ctrl[kitchen.actuator_id(jname)] = value
    for hand in HANDS:
        for jname, value in rest_posture(hand).items():
            d.qpos[kitchen.joint_qpos_adr(jname)] = value
            d.ctrl[kitchen.actuator_id(jname)] = value
        d.ctrl[kitchen.actuator_id(f"{hand}_grip")] = 10.0
    for door in world.doors:
        if door.open:
            d.qpos[doors[door.name].qpos_adr] = DOOR_OPEN_ANGLE
    mujoco.mj_forward(model, d)
    if settle > 0:
        mujoco.mj_step(model, d, nstep=int(settle / model.opt.timestep))
    d.qvel[:] = 0.0
    d.time = 0.0
    kitchen._store_initial()
    kitchen.reset(0)
    kitchen.build_seconds = _time.perf_counter() - start
    logger.info("built world: %d bodies, %d dofs in %.3f s", model.nbody, model.nv, kitchen.build_seconds)
    return kitchen


def load_world(
    scenario: str | Path = "dinner", *, geometry: Mapping[str, ObjectGeometry] | None = None
) -> KitchenWorld:
    """Load a scenario (shipped name or YAML path) and build its world."""
    from knowledge.scenario import load_scenario

    return build_world(load_scenario(scenario).world, geometry=geometry)
