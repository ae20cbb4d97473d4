# Type stubs of the grft module (PEP 561): made by scripts/python-stubs from the module's own
# signatures; do not edit (the test suite checks that they are current).
import enum
import os
from typing import Any, Dict, List, Optional, Tuple, Union, overload

import numpy


class DomainError(ValueError): ...

class Error(RuntimeError): ...

class Evaluator:
    """The 3D hot path, built once for a body and a medium. The mesh is checked as a body (closed, consistently and outward wound, finite; inner shells and cavities left out): a ValueError says what is wrong and where. allow_open=True accepts holes and flags every result OPEN_SURFACE"""
    def __getstate__(self) -> tuple: ...
    def __init__(self, mesh: TriMesh, model: str = ..., table: Any = ..., zeta: Optional[float] = ..., rft_density: Optional[float] = ..., rft_mu: Optional[float] = ..., rft_mu_surface: Optional[float] = ..., gravity: Optional[float] = ..., lead_ramp: float = ..., allow_open: bool = ..., tension: Optional[str] = ..., underside_weight: Optional[float] = ..., finite_body_scale: Optional[float] = ...) -> None:
        """model: the command's names (wedge, table, li2013, rft3d, generic:FILE, generic-leading:FILE, a table FILE.csv, a shipped one by its name under data/; 'generic' with table=GenericTable). Keywords the law does not read are refused (ValueError naming the law); None: the law's own (zeta 0.33e6 N/m^3, rft_density 1530 kg/m^3, rft_mu 0.36, rft_mu_surface 0.27, gravity 9.81 m/s^2, tension 'clipped'). finite_body_scale: the stresses times this factor (every law but rft3d), a finite-body correction of laws measured in the plane-strain slab (docs/model_error.md); None: none"""
    def __repr__(self) -> str: ...
    def __setstate__(self, arg0: tuple) -> None: ...
    @property
    def elements(self) -> int: ...
    def evaluate(self, R: numpy.ndarray, p: numpy.ndarray, v: numpy.ndarray, omega: Optional[numpy.ndarray] = ..., surface_z: float = ..., moment_point: Optional[numpy.ndarray] = ..., per_element: bool = ...) -> dict:
        """Wrench on the body for one state. R (3, 3) body to world; p (3,) body origin (m); v (3,) its velocity (m/s); omega (3,) angular velocity (rad/s, default 0); surface_z the free surface's height (m); moment_point (3,) the world point of the torque (m, default p). Returns a dict: F (N), M (N m) about point, flags (grft.Flags), leading, clipped, outside_model (element counts), and with per_element=True element_forces (n, 3) in N, by input face index."""
    def evaluate_batch(self, R: numpy.ndarray, p: numpy.ndarray, v: numpy.ndarray, omega: Optional[numpy.ndarray] = ..., surface_z: numpy.ndarray = ..., moment_point: Optional[numpy.ndarray] = ...) -> tuple:
        """(F (n, 3) N, M (n, 3) N m about each p (or moment_point: (3,) one world point, (n, 3) one per state), flags (n,) uint32 of grft.Flags bits) for n states: R (n, 3, 3), p, v, omega (n, 3; omega default 0), surface_z a number or (n,) heights (m). On all cores, GIL released"""
    def jacobian(self, R: numpy.ndarray, p: numpy.ndarray, v: numpy.ndarray, omega: numpy.ndarray = ..., surface_z: float = ..., vertices: bool = ..., moment_point: Optional[numpy.ndarray] = ...) -> dict:
        """Wrench and its derivatives (dict adds position, rotation, velocity, omega: 6 x 3, rows Fx..Mz; vertices: 6 x 3n): the derivatives of evaluate() itself (its laws on their tables, its clip; Evaluator::jacobian). Rotation: R -> exp([theta]x) R with p fixed, theta about world-frame axes through the body origin. moment_point (3,): the fixed world point of M and its derivatives (default p, which moves with the body)."""
    def write_vtk(self, path: Any, R: numpy.ndarray, p: numpy.ndarray, v: numpy.ndarray, omega: Optional[numpy.ndarray] = ..., surface_z: float = ...) -> None:
        """Write the surface at this state with per-element forces (N), stresses (Pa), normals and depths (m) as legacy VTK for ParaView (str or path-like), atomically"""

class Flags(enum.IntFlag):
    NONFINITE_INPUT = 1
    OUTSIDE_MODEL = 2
    SPEED_BELOW_FLOOR = 4
    BAD_ROTATION = 8
    OVERFLOW = 16
    BAD_OPTION = 32
    OPEN_SURFACE = 64

class GenericTable:
    """Generic plate stresses alpha_x, alpha_z(beta, gamma) for any direction of motion (N/m^3, Li 2013's frame; grft dem generic-sweep makes them); Evaluator(model='generic', table=...)"""
    def __getstate__(self) -> tuple: ...
    def __repr__(self) -> str: ...
    def __setstate__(self, arg0: tuple) -> None: ...
    def alpha(self, beta_rad: Any, gamma_rad: Any) -> tuple:
        """(alpha_x, alpha_z) in N/m^3 at attack angle beta and direction gamma (rad, any: folded into the domain); numbers, or arrays that broadcast (then two arrays of their shape)"""
    def coarsen_check(self, every: int) -> dict:
        """The table kept at every every-th node in beta and gamma, scored on the independent nodes it drops: for each interpolant the coarse grid admits, a dict of |error| / (standard error): rms, worst, at (beta, gamma deg), component, points, above (components beyond 1). grft table coarsen-check --every"""
    def held_out(self, points_csv: Any) -> dict:
        """The table at another file's measured points that are not its nodes (a table or a probes CSV), scored as coarsen_check does. grft table coarsen-check --every 1 --against"""
    @staticmethod
    def li2013(zeta: float = ..., step_deg: float = ...) -> GenericTable:
        """Li 2013's fit sampled every step_deg degrees (a divisor of 90)"""
    @property
    def metadata(self) -> dict: ...
    @staticmethod
    def read_csv(path: Any, leading: bool = ...) -> GenericTable:
        """Read a generic table CSV (str or path-like; docs/model.md section 6): its whole-plate columns, or with leading=True its leading-face columns"""
    def write_csv(self, path: Any) -> None:
        """Write the table as CSV (atomically)"""

class InputError(ValueError): ...

class Li2013:
    """Li, Zhang & Goldman 2013: any motion in the vertical plane"""
    def __getstate__(self) -> tuple: ...
    def __init__(self, zeta: float = ..., tension: str = ...) -> None:
        """zeta: the medium's scale (N/m^3); tension: 'clipped' (default) or 'allowed' (as published)"""
    def __repr__(self) -> str: ...
    def __setstate__(self, arg0: tuple) -> None: ...
    @property
    def tension(self) -> str: ...
    def to_table(self, depth_m: float, step_deg: float = ...) -> PlateTable:
        """The plate table of horizontal motion at depth d (m), every step_deg degrees"""
    @property
    def zeta(self) -> float: ...

class NumericalError(ArithmeticError): ...

class PlateTable:
    """Plate stresses sigma(alpha), tau(alpha) at a reference depth"""
    def __getstate__(self) -> tuple: ...
    def __repr__(self) -> str: ...
    def __setstate__(self, arg0: tuple) -> None: ...
    @property
    def depth(self) -> float: ...
    @staticmethod
    def from_arrays(alpha_deg: numpy.ndarray, sigma_Pa: numpy.ndarray, tau_Pa: numpy.ndarray, metadata: dict, sigma_err_Pa: Optional[numpy.ndarray] = ..., tau_err_Pa: Optional[numpy.ndarray] = ...) -> PlateTable:
        """A table from arrays: alpha (deg, 0 to 180), sigma and tau (Pa) at the reference depth, and a metadata dict of str (depth_m and source required; docs/model.md); optional standard errors"""
    @property
    def metadata(self) -> dict: ...
    @staticmethod
    def read_csv(path: Any) -> PlateTable:
        """Read a plate table CSV (str or path-like); docs/model.md has the format"""
    def resampled(self, step_deg: float) -> PlateTable:
        """The table's interpolant sampled every step_deg degrees over [0, 180] (grft table convert)"""
    @property
    def rows(self) -> numpy.ndarray: ...
    def sigma(self, alpha_rad: Any) -> Any:
        """normal stress (Pa) at the reference depth; alpha (rad), a number or an array"""
    def tau(self, alpha_rad: Any) -> Any:
        """tangential stress (Pa) at the reference depth; alpha (rad), a number or an array"""
    @staticmethod
    def wedge() -> PlateTable:
        """The paper's wedge model (default parameters) tabulated every degree"""
    def write_csv(self, path: Any) -> None:
        """Write the table as CSV (atomically)"""

class Section:
    """A long intruder's exact cross-section in the x-z plane (m), reference point at its bounding-box centre"""
    def __getstate__(self) -> tuple: ...
    def __repr__(self) -> str: ...
    def __setstate__(self, arg0: tuple) -> None: ...
    @property
    def area(self) -> float: ...
    @staticmethod
    def cylinder(diameter: float) -> Section:
        """circle of diameter d (m)"""
    @staticmethod
    def ellipse(width: float, height: float) -> Section:
        """ellipse of extent width along x and height along z (m)"""
    @staticmethod
    def half_cylinder(diameter: float, curved_side_up: bool = ...) -> Section:
        """half disc of diameter d (m)"""
    @property
    def name(self) -> str: ...
    @staticmethod
    def plate(width: float, thickness: float, alpha_rad: float) -> Section:
        """A flat plate of width w in the plane of motion and thickness (0: a slit) at tangent angle alpha"""
    @staticmethod
    def polygon(xz: numpy.ndarray) -> Section:
        """A simple polygon from an (n, 2) array of x, z vertices (m)"""
    @staticmethod
    def square(side: float) -> Section:
        """square of the given side (m), faces along x and z"""

class TriMesh:
    """Triangle mesh (outward, counter-clockwise faces)"""
    def __getstate__(self) -> tuple: ...
    def __init__(self, vertices: numpy.ndarray, faces: numpy.ndarray) -> None: ...
    def __repr__(self) -> str: ...
    def __setstate__(self, arg0: tuple) -> None: ...
    def area(self) -> float:
        """surface area (m^2)"""
    @property
    def faces(self) -> numpy.ndarray: ...
    @property
    def vertices(self) -> numpy.ndarray: ...
    def volume(self) -> float:
        """enclosed volume (m^3; positive when the faces point outward)"""
    def write_stl(self, path: Any) -> None:
        """Write as binary STL (atomically; str or path-like)"""

def data_path(relative: Any) -> str:
    """The path of a file of grft's data folder (e.g. 'tables/dem_glass_ding2011.csv'), as the command finds it: $GRFT_DATA_DIR, share/grft beside the installed module (so a moved prefix works), the configured prefix, the source tree's data/, the first that has it"""

def force_2d(shape: str, size: float, depth: float, length: float, table: PlateTable = ..., resolution: int = ...) -> tuple:
    """(Fx, Fz, My) on a long rod, 2D engine (motion +x, surface z = 0)"""

def integrate_2d(section: Section, depth: Any, length: float, model: str = ..., table: Any = ..., zeta: Optional[float] = ..., pitch_rad: float = ..., resolution: int = ..., surface_z: float = ..., tension: Optional[str] = ..., velocity: Optional[numpy.ndarray] = ..., omega: float = ..., moment_point: Optional[numpy.ndarray] = ..., underside_weight: Optional[float] = ..., per_edge: bool = ..., rft_density: Optional[float] = ..., rft_mu: Optional[float] = ..., rft_mu_surface: Optional[float] = ..., gravity: Optional[float] = ..., finite_body_scale: Optional[float] = ...) -> tuple:
    """(Fx, Fz, My) in N and N m on a long intruder: the section's reference point depth (m) below the surface at surface_z, a number or an array (then arrays of its shape), extrusion length (m), turned by pitch_rad counter-clockwise in x-z about the reference point. model and its keywords as grft.Evaluator and the command (wedge, table with table=PlateTable or a file, li2013 with zeta and tension, generic:FILE, generic with table=GenericTable, FILE.csv); keywords the law does not read are refused. velocity (vx, vz) of the reference point (m/s; default +x), omega about +y (rad/s), moment_point (x, z) world point of My (default the reference point), underside_weight in (0, 1] (None: the law's own). per_edge=True (one depth) adds a 4th item, a dict of per-edge arrays: a, b (n, 2) endpoints, leading, alpha (rad), submerged (m), Fx, Fz, My"""

def load_mesh(path: Any, scale: float = ...) -> TriMesh:
    """Read and check an STL, OBJ, OFF or PLY file (CGAL repair)"""

class primitives:
    """3D primitives (body frame: x forward, y along rods, z up)"""
    @staticmethod
    def box(lx: float, ly: float, lz: float, cell: float) -> TriMesh:
        """Box lx x ly x lz (m) centred at the origin, faces cut into cells of about `cell` (m)"""
    @staticmethod
    def cone(radius: float, height: float, segments: int = ...) -> TriMesh:
        """Cone, axis along z, apex up, base cap down, centred on its mid-height (m)"""
    @staticmethod
    def cylinder(diameter: float, length: float, segments: int = ...) -> TriMesh:
        """Rod of diameter d and length l (m) along y, centred, with end caps"""
    @staticmethod
    def ellipsoid(a: float, b: float, c: float, segments: int = ...) -> TriMesh:
        """Ellipsoid with semi-axes a, b, c (m)"""
    @staticmethod
    def extrude(xz: numpy.ndarray, length: float, segments: int = ...) -> TriMesh:
        """A simple polygon in the x-z plane, xz (n, 2) in m, extruded along y over length (m), centred"""
    @staticmethod
    def half_cylinder(diameter: float, length: float, segments: int = ..., curved_side_up: bool = ...) -> TriMesh:
        """Half rod (the paper's half cylinder) of diameter d and length l (m) along y"""
    @staticmethod
    def plate(width: float, length: float, thickness: float, alpha_rad: float, cell: float) -> TriMesh:
        """Plate at tangent angle alpha from +x (m, rad)"""
    @staticmethod
    def sphere(radius: float, segments: int = ...) -> TriMesh:
        """UV sphere of radius r (m) at the origin, segments around"""
