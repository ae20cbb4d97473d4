"""Python bindings against the C++ command and against themselves (run by ctest with Debian's
/usr/bin/python3 and PYTHONPATH set to the built module)."""
import json
import os
import subprocess
import threading

import numpy as np
import pytest

import grft

GRFT_CLI = os.environ["GRFT_CLI"]


def cli_json(*args):
    out = subprocess.run([GRFT_CLI, *args, "--json"], check=True, capture_output=True, text=True).stdout
    return json.loads(out)


def yaw(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def test_evaluate_matches_the_command():
    # Same primitive, model, pose and velocity through the CLI: the same C++ code path from
    # another front end, so agreement to rounding of the printed JSON (17 digits).
    for model in ("table", "li2013", "rft3d"):
        ev = grft.Evaluator(grft.primitives.sphere(0.02, 48), model=model)
        w = ev.evaluate(np.eye(3), [0, 0, -0.01], [0.1, 0.02, 0.0])
        j = cli_json("force", "--body", "sphere", "--radius", "0.02", "--segments", "48", "--pose", "0,0,-0.01",
                     "--velocity", "0.1,0.02,0", "--model", model)
        assert w["F"] == pytest.approx([j["Fx"], j["Fy"], j["Fz"]], rel=1e-12, abs=1e-15)
        assert w["M"] == pytest.approx([j["Mx"], j["My"], j["Mz"]], rel=1e-12, abs=1e-15)
        assert ev.elements == j["elements"]


def test_jacobian_against_differences_of_evaluate():
    # 3D-RFT: the evaluator and the jacobian run the same law, so central differences of
    # evaluate() (step 1e-7 m; truncation and rounding ~1e-9 of the entries) check the
    # position block and the velocity block to 1e-6 of their largest entry.
    mesh = grft.primitives.sphere(0.02, 24)
    ev = grft.Evaluator(mesh, model="rft3d")
    R, p, v, w = yaw(0.3), np.array([0.0, 0.0, -0.005]), np.array([0.1, 0.03, -0.02]), np.array([0.0, 1.0, 0.5])
    J = ev.jacobian(R, p, v, w)
    assert J["vertices"].shape == (6, 3 * mesh.vertices.shape[0])
    assert J["F"] == pytest.approx(ev.evaluate(R, p, v, w)["F"], rel=1e-11)
    h = 1e-7
    for name, base in (("position", p), ("velocity", v)):
        for k in range(3):
            e = np.zeros(3)
            e[k] = h
            args = lambda s: (R, base + s * e, v, w) if name == "position" else (R, p, base + s * e, w)
            a, c = ev.evaluate(*args(1)), ev.evaluate(*args(-1))
            fd = np.concatenate([a["F"] - c["F"], a["M"] - c["M"]]) / (2 * h)
            assert np.max(np.abs(J[name][:, k] - fd)) <= 1e-6 * np.max(np.abs(J[name]))


def test_force_2d_matches_the_command():
    for shape, opt in (("cylinder", "--diameter"), ("square", "--side"), ("half-cylinder", "--diameter")):
        fx, fz, my = grft.force_2d(shape, 0.0254, 0.04, 0.1)
        j = cli_json("force", "--shape", shape, opt, "0.0254", "--depth", "0.04", "--length", "0.1")
        assert (fx, fz) == pytest.approx((j["Fx"], j["Fz"]), rel=1e-12)


def random_states(n, seed=1):
    rng = np.random.default_rng(seed)
    R = np.stack([yaw(a) for a in rng.uniform(0, 2 * np.pi, n)])
    p = np.column_stack([rng.uniform(-1, 1, n), rng.uniform(-1, 1, n), rng.uniform(-0.03, 0.0, n)])
    v = np.column_stack([rng.uniform(-0.2, 0.2, n), rng.uniform(-0.2, 0.2, n), np.zeros(n)])
    w = np.column_stack([np.zeros(n), np.zeros(n), rng.uniform(-1, 1, n)])
    return R, p, v, w


def test_batch_equals_single_calls_and_reads_any_layout():
    ev = grft.Evaluator(grft.primitives.cylinder(0.0254, 0.1, 32), model="rft3d")
    R, p, v, w = random_states(200)
    F, M, flags = ev.evaluate_batch(R, p, v, w)
    assert F.shape == (200, 3) and M.shape == (200, 3) and flags.shape == (200,)
    for i in range(0, 200, 17):
        s = ev.evaluate(R[i], p[i], v[i], w[i])
        assert F[i] == pytest.approx(s["F"], rel=1e-13, abs=1e-15)
        assert M[i] == pytest.approx(s["M"], rel=1e-13, abs=1e-15)
        assert flags[i] == s["flags"]
    # Fortran-ordered and strided inputs are converted, not misread.
    F2, _, _ = ev.evaluate_batch(np.asfortranarray(R), p[:, :].copy(order="F"), v, w)
    assert np.array_equal(F, F2)
    # Yaw and horizontal shift applied to body and velocity together move the force with them.
    a = 0.7
    Rz = yaw(a)
    s0 = ev.evaluate(np.eye(3), [0, 0, -0.02], [0.1, 0, 0])
    s1 = ev.evaluate(Rz, [0.3, -0.2, -0.02], Rz @ np.array([0.1, 0, 0]))
    assert s1["F"] == pytest.approx(Rz @ s0["F"], rel=1e-12, abs=1e-14)


def test_batches_from_several_python_threads():
    # The GIL is released inside evaluate_batch; several Python threads may call it at once.
    ev = grft.Evaluator(grft.primitives.sphere(0.02, 32), model="li2013")
    R, p, v, w = random_states(400, seed=2)
    ref, _, _ = ev.evaluate_batch(R, p, v, w)
    out = [None] * 4

    def work(k):
        out[k] = ev.evaluate_batch(R, p, v, w)[0]

    ts = [threading.Thread(target=work, args=(k,)) for k in range(4)]
    for t in ts:
        t.start()
    for t in ts:
        t.join()
    for o in out:
        assert np.array_equal(o, ref)


def test_meshes_tables_and_errors():
    m = grft.primitives.box(0.03, 0.1, 0.02, 0.01)
    m2 = grft.TriMesh(m.vertices, m.faces)
    assert m2.volume() == pytest.approx(0.03 * 0.1 * 0.02, rel=1e-12)
    t = grft.PlateTable.wedge()
    assert t.depth == pytest.approx(0.04)
    assert t.sigma(np.pi / 2) > 0
    with pytest.raises(ValueError, match="expected an array of shape"):
        grft.Evaluator(m).evaluate(np.eye(2), [0, 0, 0], [1, 0, 0])
    with pytest.raises(ValueError, match="model 'sand'"):
        grft.Evaluator(m, model="sand")
    with pytest.raises(ValueError, match="refers to vertex 1000000"):
        grft.TriMesh(m.vertices, np.array([[0, 1, 10**6]]))
    with pytest.raises(ValueError, match="cannot open"):
        grft.PlateTable.read_csv("/nonexistent.csv")
    with pytest.raises(ValueError, match="shape 'blob'"):
        grft.force_2d("blob", 0.02, 0.04, 0.1)


def test_arrays_are_checked_as_a_body():
    # Issue 16, defect 11: an inward-wound foot pressed down got a third of its force, an open
    # mesh and float indices were accepted. Now each is refused with what is wrong; holes can be
    # accepted on request, and then every result is flagged.
    foot = grft.primitives.box(0.04, 0.06, 0.01, 0.01)
    V, F = foot.vertices, foot.faces
    with pytest.raises(ValueError, match="wound inward"):
        grft.Evaluator(grft.TriMesh(V, F[:, [0, 2, 1]]), model="rft3d")
    with pytest.raises(ValueError, match="expected integer vertex indices, got an array of dtype float64"):
        grft.TriMesh(V, F.astype(float) + 0.7)
    top = [i for i, f in enumerate(F) if (V[f, 2] > 0.004).all()]
    open_foot = grft.TriMesh(V, np.delete(F, top, axis=0))
    with pytest.raises(ValueError, match="open: 1 hole"):
        grft.Evaluator(open_foot, model="rft3d")
    ev = grft.Evaluator(open_foot, model="rft3d", allow_open=True)
    r = ev.evaluate(np.eye(3), [0, 0, -0.02], [0, 0, -0.1])
    assert r["flags"] & grft.Flags.OPEN_SURFACE
    assert ev.jacobian(np.eye(3), [0, 0, -0.02], [0, 0, -0.1])["flags"] & grft.Flags.OPEN_SURFACE
    closed = grft.Evaluator(foot, model="rft3d").evaluate(np.eye(3), [0, 0, -0.02], [0, 0, -0.1])
    assert not closed["flags"] & grft.Flags.OPEN_SURFACE
    # The sole is what leads when pressed down: the open foot (no top) feels the same force.
    assert r["F"] == pytest.approx(closed["F"], rel=1e-12)
    import pickle
    again = pickle.loads(pickle.dumps(ev))
    assert again.evaluate(np.eye(3), [0, 0, -0.02], [0, 0, -0.1])["flags"] & grft.Flags.OPEN_SURFACE


def test_gravity_is_a_medium_parameter():
    # xi_n = rho_c g (...) is linear in g: the Moon's 1.62 m/s^2 scales every force.
    mesh = grft.primitives.sphere(0.02, 32)
    earth = grft.Evaluator(mesh, model="rft3d").evaluate(np.eye(3), [0, 0, -0.03], [0.1, 0, 0])
    moon = grft.Evaluator(mesh, model="rft3d", gravity=1.62).evaluate(np.eye(3), [0, 0, -0.03], [0.1, 0, 0])
    assert np.asarray(moon["F"]) == pytest.approx(np.asarray(earth["F"]) * 1.62 / 9.81, rel=1e-12)
    with pytest.raises(ValueError, match="gravity"):
        grft.Evaluator(mesh, model="rft3d", gravity=0.0)


def test_lead_ramp_makes_the_force_continuous():
    # A flat sole dragged with v_z = 0 and -1e-8 m/s: Li's strict rule jumps as the sole starts
    # to lead; with lead_ramp=0.05 the force moves by O(1e-7 / 0.05).
    foot = grft.primitives.box(0.04, 0.04, 0.01, 0.005)
    rule, ramp = grft.Evaluator(foot, model="li2013"), grft.Evaluator(foot, model="li2013", lead_ramp=0.05)
    p = [0, 0, -0.03]
    a, b = (np.asarray(ramp.evaluate(np.eye(3), p, [0.1, 0, vz])["F"]) for vz in (0.0, -1e-8))
    assert np.linalg.norm(a - b) <= 1e-4 * np.linalg.norm(a)
    c, d = (np.asarray(rule.evaluate(np.eye(3), p, [0.1, 0, vz])["F"]) for vz in (0.0, -1e-8))
    assert np.linalg.norm(c - d) > 0.1 * np.linalg.norm(c)
    for bad in (-0.1, 1.0, float("nan")):
        with pytest.raises(ValueError, match="lead_ramp"):
            grft.Evaluator(foot, model="li2013", lead_ramp=bad)


def test_underside_weight_scales_faces_looking_down_and_survives_pickling():
    # Pressed down, every leading face of a sphere looks down: the force is w times the plain
    # one; the jacobian and a pickled copy use the same weight; bad weights are refused.
    import pickle
    ball = grft.primitives.sphere(0.0127, 48)
    plain, weighted = grft.Evaluator(ball, model="li2013"), grft.Evaluator(ball, model="li2013", underside_weight=0.9)
    p, down = [0, 0, -0.04], [0, 0, -0.1]
    f1, f9 = (np.asarray(e.evaluate(np.eye(3), p, down)["F"]) for e in (plain, weighted))
    assert f9 == pytest.approx(0.9 * f1, rel=1e-12, abs=1e-15)
    assert np.asarray(weighted.jacobian(np.eye(3), p, down, vertices=False)["F"]) == pytest.approx(f9, rel=1e-5)
    again = pickle.loads(pickle.dumps(weighted))
    assert np.asarray(again.evaluate(np.eye(3), p, down)["F"]) == pytest.approx(f9, rel=1e-15, abs=0)
    assert "underside_weight 0.9" in repr(weighted)
    assert "underside_weight" not in repr(plain)  # Li's own default: the plain sum
    # A DEM generic table's whole plate takes its own, 0.85 (the model-error benchmark's choice
    # for this law): pressed down, 0.85 times the plain sum asked as 1; None is the law's.
    t = grft.GenericTable.read_csv(GENERIC_TABLE)
    dem, dem1 = (grft.Evaluator(ball, model="generic", table=t, underside_weight=u) for u in (None, 1.0))
    g, g1 = (np.asarray(e.evaluate(np.eye(3), p, down)["F"]) for e in (dem, dem1))
    assert g == pytest.approx(0.85 * g1, rel=1e-12, abs=1e-15)
    assert "underside_weight 0.85" in repr(dem) and "the law's" in repr(dem)
    assert np.array_equal(np.asarray(pickle.loads(pickle.dumps(dem)).evaluate(np.eye(3), p, down)["F"]), g)
    # A pickle from before the underside weight (mesh, medium args, lead_ramp, allow_open) had the
    # plain sum and keeps it; a pickle whose weight is None takes the law's.
    state = dem.__getstate__()
    assert state[4] is None
    for old, expect in ((state[:4], g1), (state, g)):
        e = grft.Evaluator.__new__(grft.Evaluator)
        e.__setstate__(old)
        assert np.array_equal(np.asarray(e.evaluate(np.eye(3), p, down)["F"]), expect)
    for bad in (0.0, 1.5, float("nan")):
        with pytest.raises(ValueError, match="underside_weight"):
            grft.Evaluator(ball, model="li2013", underside_weight=bad)


def test_flags_options_and_per_element_forces():
    # Flags are an IntFlag; the torque about another point follows M_q = M_p + (p - q) x F;
    # per-element forces (by input face) sum to F; omega defaults to zero.
    ev = grft.Evaluator(grft.primitives.sphere(0.02, 32), model="table")
    assert grft.Flags.OUTSIDE_MODEL == 2 and isinstance(grft.Flags(3), grft.Flags)
    p, q = np.array([0.0, 0.0, -0.01]), np.array([0.1, 0.0, 0.2])
    a = ev.evaluate(np.eye(3), p, [0.1, 0, 0])
    b = ev.evaluate(np.eye(3), p, [0.1, 0, 0], moment_point=q, per_element=True)
    assert a["flags"] == grft.Flags.OK
    assert np.asarray(b["M"]) == pytest.approx(np.asarray(a["M"]) + np.cross(p - q, a["F"]), rel=1e-12, abs=1e-15)
    assert b["element_forces"].shape == (ev.elements, 3)
    assert b["element_forces"].sum(axis=0) == pytest.approx(a["F"], rel=1e-12, abs=1e-15)
    down = ev.evaluate(np.eye(3), p, [0, 0, -0.1])
    assert down["flags"] & grft.Flags.OUTSIDE_MODEL and down["outside_model"] > 0
    assert np.linalg.norm(down["F"]) == 0.0


def test_batch_per_state_surface_and_default_omega():
    ev = grft.Evaluator(grft.primitives.cylinder(0.0254, 0.1, 32), model="li2013")
    n = 4
    R = np.stack([np.eye(3)] * n)
    p = np.zeros((n, 3))
    v = np.tile([0.1, 0.0, 0.0], (n, 1))
    z = np.array([0.0, 0.005, 0.01, 0.02])
    F, M, flags = ev.evaluate_batch(R, p, v, surface_z=z)
    for i in range(n):
        w = ev.evaluate(R[i], p[i], v[i], surface_z=z[i])
        assert F[i] == pytest.approx(w["F"], rel=0, abs=0)
        assert flags[i] == w["flags"]
    assert abs(F[3, 0]) > abs(F[0, 0])  # deeper: more drag
    with pytest.raises(ValueError, match="surface_z"):
        ev.evaluate_batch(R, p, v, surface_z=np.zeros(n + 1))


def test_primitives_paths_reprs_and_data():
    # Every 3D primitive builds a closed outward mesh (positive volume); paths may be path-like;
    # the shipped data is found.
    import pathlib
    prims = [grft.primitives.sphere(0.02, 16), grft.primitives.box(0.02, 0.03, 0.01, 0.005),
             grft.primitives.cylinder(0.02, 0.05, 16), grft.primitives.half_cylinder(0.02, 0.05, 16),
             grft.primitives.cone(0.01, 0.02, 16), grft.primitives.ellipsoid(0.02, 0.01, 0.015, 16),
             grft.primitives.plate(0.02, 0.05, 0.002, 0.5, 0.005),
             grft.primitives.extrude(np.array([[-0.01, -0.01], [0.01, -0.01], [0.0, 0.01]]), 0.05)]
    for m in prims:
        assert m.volume() > 0 and "grft.TriMesh" in repr(m)
    tri = prims[-1]
    assert tri.volume() == pytest.approx(0.5 * 0.02 * 0.02 * 0.05, rel=1e-12)
    path = pathlib.Path(grft.data_path("tables/dem_glass_ding2011.csv"))
    t = grft.PlateTable.read_csv(path)
    assert "13 rows" in repr(t) and "source dem" in repr(t)
    assert "3D-RFT" in repr(grft.Evaluator(prims[0], model="rft3d"))
    with pytest.raises(ValueError, match="data_path"):
        grft.data_path("tables/no_such_table.csv")


def test_sections_laws_pitch_and_depth_arrays_in_2d():
    # Every 2D section and law against the command on the same inputs; a rectangle pitched by
    # 90 degrees is the rectangle with its sides swapped; an array of depths equals the calls.
    cases = [(grft.Section.ellipse(0.03, 0.015), ["--shape", "ellipse", "--width", "0.03", "--height", "0.015"]),
             (grft.Section.plate(0.02, 0.002, np.radians(30)),
              ["--shape", "plate", "--width", "0.02", "--thickness", "0.002", "--angle", "30"]),
             (grft.Section.half_cylinder(0.0254, False), ["--shape", "half-cylinder", "--diameter", "0.0254", "--flip"])]
    for sec, args in cases:
        for model in ("wedge", "li2013"):
            fx, fz, my = grft.integrate_2d(sec, 0.04, 0.1, model=model)
            j = cli_json("force", *args, "--depth", "0.04", "--length", "0.1", "--model", model)
            assert [fx, fz, my] == pytest.approx([j["Fx"], j["Fz"], j["My"]], rel=1e-12, abs=1e-15)
    wide = grft.Section.polygon(np.array([[-0.02, -0.005], [0.02, -0.005], [0.02, 0.005], [-0.02, 0.005]]))
    tall = grft.Section.polygon(np.array([[-0.005, -0.02], [0.005, -0.02], [0.005, 0.02], [-0.005, 0.02]]))
    assert grft.integrate_2d(wide, 0.05, 0.1, pitch_rad=np.pi / 2) == pytest.approx(
        grft.integrate_2d(tall, 0.05, 0.1), rel=1e-9, abs=1e-12)
    depths = np.array([0.02, 0.03, 0.05])
    fx, fz, my = grft.integrate_2d(grft.Section.cylinder(0.0254), depths, 0.1)
    for i, d in enumerate(depths):
        assert (fx[i], fz[i], my[i]) == grft.integrate_2d(grft.Section.cylinder(0.0254), float(d), 0.1)
    with pytest.raises(ValueError, match="rft3d is a 3D law"):
        grft.integrate_2d(grft.Section.cylinder(0.0254), 0.04, 0.1, model="rft3d")


def test_tables_from_arrays_li_tables_and_pickling(tmp_path):
    import copy
    import pickle
    t = grft.PlateTable.read_csv(grft.data_path("tables/dem_glass_ding2011.csv"))
    rows = t.rows
    u = grft.PlateTable.from_arrays(rows[:, 0], rows[:, 1], rows[:, 2], t.metadata, rows[:, 3], rows[:, 4])
    a = np.linspace(0, np.pi, 37)
    assert np.array_equal(u.sigma(a), t.sigma(a)) and np.array_equal(u.tau(a), t.tau(a))
    assert u.sigma(0.5) == t.sigma(0.5) and t.metadata["source"] == "dem"
    with pytest.raises(ValueError):
        grft.PlateTable.from_arrays(rows[:, 0], rows[:, 1], rows[:, 2], {"source": "file"})  # no depth_m
    # Li 2013's table equals the command's.
    out = tmp_path / "li.csv"
    subprocess.run([GRFT_CLI, "table", "li2013", "-o", str(out)], check=True, capture_output=True)
    assert np.array_equal(grft.Li2013().to_table(0.04).rows[:, :3], grft.PlateTable.read_csv(out).rows[:, :3])
    # Meshes, tables and evaluators survive pickling and copying with the same results.
    mesh = grft.primitives.sphere(0.02, 24)
    ev = grft.Evaluator(mesh, model="table", table=t, lead_ramp=0.02)
    for clone in (pickle.loads(pickle.dumps(ev)), copy.deepcopy(ev)):
        assert clone.evaluate(np.eye(3), [0, 0, -0.01], [0.1, 0, 0])["F"] == pytest.approx(
            ev.evaluate(np.eye(3), [0, 0, -0.01], [0.1, 0, 0])["F"], rel=0, abs=0)
    m2 = pickle.loads(pickle.dumps(mesh))
    assert np.array_equal(m2.vertices, mesh.vertices) and np.array_equal(m2.faces, mesh.faces)
    t2 = copy.copy(t)
    assert np.array_equal(t2.rows, t.rows, equal_nan=True)


def test_vtk_output(tmp_path):
    ev = grft.Evaluator(grft.primitives.sphere(0.02, 16), model="li2013")
    out = tmp_path / "sphere.vtk"
    ev.write_vtk(out, np.eye(3), [0, 0, -0.01], [0.1, 0, 0])
    text = out.read_text()
    assert "DATASET POLYDATA" in text and f"CELL_DATA {ev.elements}" in text and "VECTORS force double" in text


def test_install_layout_is_where_debians_python_looks(tmp_path):
    # cmake --install puts the module under <prefix>/lib/python3.X/dist-packages; with the
    # default prefix /usr/local that directory is on /usr/bin/python3's path, and the installed
    # module imports and computes.
    build, rel = os.environ["GRFT_BUILD_DIR"], os.environ["GRFT_PYTHON_INSTALL_DIR"]
    subprocess.run(["cmake", "--install", build, "--prefix", str(tmp_path)], check=True, capture_output=True)
    site = tmp_path / rel
    assert any(p.name.startswith("grft") and p.suffix == ".so" for p in site.iterdir())
    paths = subprocess.run(["/usr/bin/python3", "-c", "import sys; print('\\n'.join(sys.path))"], check=True,
                           capture_output=True, text=True).stdout.split()
    assert "/usr/local/" + rel in paths
    code = "import grft, numpy as np; print(grft.__file__); " \
           "print(grft.Evaluator(grft.primitives.sphere(0.02, 16)).evaluate(np.eye(3), [0, 0, -0.01], [0.1, 0, 0])['F'][0])"
    env = dict(os.environ, PYTHONPATH=str(site))
    r = subprocess.run(["/usr/bin/python3", "-c", code], check=True, capture_output=True, text=True, env=env)
    assert r.stdout.splitlines()[0].startswith(str(site)) and float(r.stdout.splitlines()[1]) < 0


def test_new_arguments_refuse_bad_values():
    ev = grft.Evaluator(grft.primitives.sphere(0.02, 16), model="li2013")
    with pytest.raises(ValueError, match="moment_point"):
        ev.evaluate(np.eye(3), [0, 0, -0.01], [0.1, 0, 0], moment_point=[0.0, 0.0])
    with pytest.raises(ValueError, match="omega"):
        ev.evaluate_batch(np.stack([np.eye(3)] * 2), np.zeros((2, 3)), np.zeros((2, 3)), omega=np.zeros((3, 3)))
    with pytest.raises(ValueError, match="resolution"):
        grft.integrate_2d(grft.Section.cylinder(0.02), 0.04, 0.1, resolution=2)
    with pytest.raises(ValueError, match="xz"):
        grft.Section.polygon(np.zeros((4, 3)))
    with pytest.raises(ValueError, match="xz"):
        grft.primitives.extrude(np.zeros(6), 0.05)
    nan = ev.evaluate(np.eye(3), [0, 0, -0.01], [0.1, 0, 0], moment_point=[np.nan, 0, 0])
    assert nan["flags"] & grft.Flags.NONFINITE_INPUT and np.linalg.norm(nan["F"]) == 0.0


GENERIC_TABLE = os.path.join(os.path.dirname(__file__), "..", "..", "data", "tables", "generic_glass_ding2011.csv")


def test_generic_table_in_3d():
    # Li's own formula tabulated as a generic table gives Li 2013's wrench, to the table's
    # interpolation (3.5e-3 zeta per element at 15 degrees) and resampling bounds: both are
    # per-element stress errors, so the force is within them times the depth-weighted area of
    # the leading elements, well under 1% of |F| here. The measured table reads from a file
    # (str or path), pickles, and refuses a table of the wrong kind by name.
    import pickle
    import pathlib

    sphere = grft.primitives.sphere(0.02, 48)
    R, p = np.eye(3), np.array([0.0, 0.0, -0.01])
    li = grft.Evaluator(sphere, model="li2013")
    tab = grft.Evaluator(sphere, model="generic", table=grft.GenericTable.li2013(step_deg=15.0))
    for v in ([0.1, 0.0, 0.0], [0.07, 0.02, -0.07], [0.0, 0.0, -0.1]):
        a, b = li.evaluate(R, p, np.array(v))["F"], tab.evaluate(R, p, np.array(v))["F"]
        assert np.linalg.norm(a - b) <= 1e-2 * np.linalg.norm(a)
    t = grft.GenericTable.read_csv(pathlib.Path(GENERIC_TABLE))
    assert t.metadata["source"] == "dem"
    ax, az = t.alpha(0.0, np.pi / 2)  # a horizontal plate pushed down: pushed up
    assert az > 0
    ev = grft.Evaluator(sphere, model="generic", table=t)
    F = ev.evaluate(R, p, np.array([0.1, 0.0, 0.0]))["F"]
    assert F[0] < 0
    # The same table through the command (--model generic:FILE in 3D): the same C++ path.
    w = ev.evaluate(R, p, np.array([0.07, 0.02, -0.07]))
    j = cli_json("force", "--body", "sphere", "--radius", "0.02", "--segments", "48", "--pose", "0,0,-0.01",
                 "--velocity", "0.07,0.02,-0.07", "--model", "generic:" + GENERIC_TABLE)
    assert w["F"] == pytest.approx([j["Fx"], j["Fy"], j["Fz"]], rel=1e-12, abs=1e-15)
    assert j["inputs"]["medium"]["law"].startswith("generic table")
    again = pickle.loads(pickle.dumps(ev))
    assert np.array_equal(again.evaluate(R, p, np.array([0.1, 0.0, 0.0]))["F"], F)
    assert "generic table" in repr(ev)
    with pytest.raises(ValueError, match="reads a generic table .* not a plate table object"):
        grft.Evaluator(sphere, model="generic", table=grft.PlateTable.wedge())
    with pytest.raises(ValueError, match="generic needs its table"):
        grft.Evaluator(sphere, model="generic")
    with pytest.raises(ValueError, match="generic table object is read by the model generic only"):
        grft.Evaluator(sphere, model="table", table=t)
    with pytest.raises(ValueError, match="generic table object is read by the model generic only"):
        grft.Evaluator(sphere, model="li2013", table=t)
    # A generic table's file with model "generic": that file's table, as "generic:FILE" (and
    # its leading-face columns with "generic-leading").
    by_file = grft.Evaluator(sphere, model="generic", table=pathlib.Path(GENERIC_TABLE))
    assert np.array_equal(by_file.evaluate(R, p, np.array([0.1, 0.0, 0.0]))["F"], F)
    lead = grft.Evaluator(sphere, model="generic-leading", table=GENERIC_TABLE).evaluate(R, p, np.array([0.1, 0.0, 0.0]))
    assert lead["F"][0] != F[0]
    with pytest.raises(TypeError, match="PlateTable, a grft.GenericTable, a file name or None"):
        grft.Evaluator(sphere, model="table", table=3)


def test_li2013_tension_rule():
    # Li 2013's default clips the outward normal part where the law pulls a face; tension="allowed"
    # is the law as published. Both against the command (the same C++ path) in 3D and 2D; the two
    # differ (on the cylinder's bottom in 2D by far more); only Li takes the option; a pickle
    # keeps the rule.
    import pickle

    sphere = grft.primitives.sphere(0.02, 32)
    R, p, v = np.eye(3), np.array([0.0, 0.0, -0.01]), np.array([0.1, 0.0, -0.02])
    base = ["force", "--body", "sphere", "--radius", "0.02", "--segments", "32", "--pose", "0,0,-0.01",
            "--velocity", "0.1,0,-0.02", "--model", "li2013"]
    F = {}
    for rule, extra in (("clipped", []), ("allowed", ["--tension", "allowed"])):
        ev = grft.Evaluator(sphere, model="li2013", tension=rule)
        F[rule] = ev.evaluate(R, p, v)["F"]
        j = cli_json(*base, *extra)
        assert F[rule] == pytest.approx([j["Fx"], j["Fy"], j["Fz"]], rel=1e-12, abs=1e-15)
        assert np.array_equal(pickle.loads(pickle.dumps(ev)).evaluate(R, p, v)["F"], F[rule])
    # The sphere's pulled elements carry little here (6e-5 of |F|), but they are there.
    assert np.linalg.norm(F["clipped"] - F["allowed"]) > 1e-5 * np.linalg.norm(F["allowed"])
    cyl = grft.Section.cylinder(0.0254)
    a = grft.integrate_2d(cyl, 0.04, 0.1, model="li2013")
    b = grft.integrate_2d(cyl, 0.04, 0.1, model="li2013", tension="allowed")
    j = cli_json("force", "--shape", "cylinder", "--diameter", "0.0254", "--depth", "0.04", "--model", "li2013",
                 "--tension", "allowed")
    assert b[1] == pytest.approx(j["Fz"], rel=1e-9)
    assert a[1] != pytest.approx(b[1], rel=1e-3)
    with pytest.raises(ValueError, match="Li 2013's rule"):
        grft.Evaluator(sphere, model="rft3d", tension="allowed")
    with pytest.raises(ValueError, match="expected clipped"):
        grft.Evaluator(sphere, model="li2013", tension="off")


def test_the_refusal_matrix_through_python():
    # Every case of tests/front/refusals.json as Python's keywords: the front layer's words,
    # after the keyword. Shipped tables by name, from a folder that is not the source tree.
    import json
    with open(os.path.join(os.path.dirname(__file__), "..", "front", "refusals.json")) as f:
        cases = json.load(f)["cases"]
    sphere = grft.primitives.sphere(0.02, 16)
    n = 0
    here = os.getcwd()
    os.chdir("/")
    try:
        for c in cases:
            if "python" not in c.get("doors", ["python"]):
                continue
            want = c["option"] + c["expect"]
            kw = dict(c["options"])
            if "polygon" in c:
                with pytest.raises(ValueError) as e:
                    grft.Section.polygon(np.array(c["polygon"], dtype=float))
                assert want in str(e.value), c["name"]
                with pytest.raises(ValueError) as e:
                    grft.primitives.extrude(np.array(c["polygon"], dtype=float), 0.1, 64)
                assert want in str(e.value), c["name"]
            else:
                with pytest.raises(ValueError) as e:
                    grft.Evaluator(sphere, model=c["model"], **kw)
                assert want in str(e.value), c["name"]
                if c["model"] != "rft3d" and not c.get("three_d_only"):  # the 2D engine: the same words
                    with pytest.raises(ValueError) as e:
                        grft.integrate_2d(grft.Section.cylinder(0.0254), 0.05, 0.1, model=c["model"], **kw)
                    assert want in str(e.value), c["name"]
            n += 1
    finally:
        os.chdir(here)
    assert n == 18


def test_python_parity_pickles_arrays_and_moment_points():
    # Li2013 and Section pickle and copy to the same law and outline (the same force to the last
    # bit); GenericTable.alpha takes arrays that broadcast, equal to the calls one by one;
    # evaluate_batch and jacobian take the torque point evaluate takes.
    import copy
    import pickle
    li = grft.Li2013(2.5e5, tension="allowed")
    again = pickle.loads(pickle.dumps(li))
    assert (again.zeta, again.tension) == (2.5e5, "allowed")
    assert np.array_equal(again.to_table(0.04).sigma(np.linspace(0.1, 3.0, 7)), li.to_table(0.04).sigma(np.linspace(0.1, 3.0, 7)))
    with pytest.raises(ValueError, match="expected clipped"):
        grft.Li2013(tension="off")
    for sec in (grft.Section.cylinder(0.0254), grft.Section.half_cylinder(0.0254, False),
                grft.Section.polygon(np.array([[0.0, 0.0], [0.03, 0.0], [0.0, 0.01]]))):
        for twin in (pickle.loads(pickle.dumps(sec)), copy.deepcopy(sec)):
            assert twin.name == sec.name and twin.area == sec.area
            assert grft.integrate_2d(twin, 0.04, 0.1, model="li2013") == grft.integrate_2d(sec, 0.04, 0.1, model="li2013")
    t = grft.GenericTable.read_csv(GENERIC_TABLE)
    beta = np.linspace(-np.pi, np.pi, 9)
    gamma = np.array([[0.0], [0.7], [-1.2]])
    ax, az = t.alpha(beta, gamma)
    assert ax.shape == (3, 9) and az.shape == (3, 9)
    for i in range(3):
        for j in range(9):
            assert (ax[i, j], az[i, j]) == t.alpha(float(beta[j]), float(gamma[i, 0]))
    sphere = grft.primitives.sphere(0.02, 24)
    ev = grft.Evaluator(sphere, model="li2013")
    R = np.stack([np.eye(3)] * 2)
    p = np.array([[0.0, 0.0, -0.03], [0.01, 0.0, -0.04]])
    v = np.array([[0.1, 0.0, -0.02], [0.05, 0.03, 0.0]])
    q = np.array([0.02, -0.01, 0.0])
    F, M, _ = ev.evaluate_batch(R, p, v, moment_point=q)
    Fe, Me, _ = ev.evaluate_batch(R, p, v, moment_point=np.stack([q, q]))
    assert np.array_equal(M, Me)
    for i in range(2):
        one = ev.evaluate(R[i], p[i], v[i], moment_point=q)
        assert np.allclose(M[i], one["M"], rtol=1e-13, atol=1e-16) and np.array_equal(F[i], one["F"])
        assert not np.allclose(M[i], ev.evaluate(R[i], p[i], v[i])["M"], rtol=1e-3)  # q is not p: not idle
    # The Jacobian about q: its value is evaluate's about q, and its velocity block the central
    # difference of evaluate's torque about q (the law is smooth in v here; h = 1e-7 m/s:
    # truncation and rounding both below 1e-6 of the block). Both to 1e-3: the Jacobian takes
    # Treers' speed fractions exactly, the evaluator from their 1025-point table.
    J = ev.jacobian(R[0], p[0], v[0], moment_point=q, vertices=False)
    one = ev.evaluate(R[0], p[0], v[0], moment_point=q)
    assert np.allclose(J["M"], one["M"], rtol=1e-3)
    h = 1e-7
    for k in range(3):
        dv = np.zeros(3)
        dv[k] = h
        dM = (ev.evaluate(R[0], p[0], v[0] + dv, moment_point=q)["M"] - ev.evaluate(R[0], p[0], v[0] - dv, moment_point=q)["M"]) / (2 * h)
        block = np.abs(J["velocity"][3:, :]).max()
        assert np.allclose(J["velocity"][3:, k], dM, atol=1e-3 * block), (k, J["velocity"][3:, k], dM)


def test_table_statistics_match_the_command():
    # The statistics that were the command's alone, now the library's (grft/media/table_stats.hpp):
    # the shipped 30-degree table at its DEM probes (the command's figures, rms 4.59 and 2.01
    # standard errors), a coarsened Li table, and a resampled plate table against the command's.
    import re
    import tempfile
    shipped = grft.data_path("tables/generic_glass_ding2011.csv")
    t = grft.GenericTable.read_csv(shipped)
    h = t.held_out(shipped + ".probes.csv")
    out = subprocess.run([GRFT_CLI, "table", "coarsen-check", "--every", "1", shipped, "--against", shipped + ".probes.csv"],
                         capture_output=True, text=True, check=True).stdout
    for name in ("tensor", "crease"):
        rms = float(re.search(name + r": rms ([0-9.]+)", out).group(1))
        assert h[name]["rms"] == pytest.approx(rms, rel=5e-3)  # the command prints 3 digits
    assert h["tensor"]["rms"] == pytest.approx(4.59, abs=0.005) and h["crease"]["rms"] == pytest.approx(2.01, abs=0.005)
    with pytest.raises(ValueError, match="has no error columns"):
        grft.GenericTable.li2013(step_deg=15.0).coarsen_check(2)
    with pytest.raises(ValueError, match="must divide"):
        t.coarsen_check(4)
    p = grft.PlateTable.read_csv(grft.data_path("tables/dem_glass_ding2011.csv"))
    r = p.resampled(5.0)
    assert r.rows.shape[0] == 37 and np.array_equal(r.rows[:, 0], np.arange(0, 181, 5.0))
    assert np.array_equal(r.rows[:, 1], p.sigma(np.radians(r.rows[:, 0])))
    with tempfile.TemporaryDirectory() as d:
        f = os.path.join(d, "t5.csv")
        subprocess.run([GRFT_CLI, "table", "convert", grft.data_path("tables/dem_glass_ding2011.csv"), "--step", "5", "--output", f],
                       capture_output=True, check=True)
        assert np.array_equal(grft.PlateTable.read_csv(f).rows[:, :3], r.rows[:, :3])


def test_new_arguments_refuse_bad_values():
    # Each array or keyword added for parity, given a wrong shape or value: a ValueError naming it,
    # never a force from a misread input.
    import pickle
    sphere = grft.primitives.sphere(0.02, 16)
    ev = grft.Evaluator(sphere, model="li2013")
    R = np.stack([np.eye(3)] * 2)
    p = np.array([[0.0, 0.0, -0.03]] * 2)
    v = np.array([[0.1, 0.0, 0.0]] * 2)
    with pytest.raises(ValueError, match="moment_point"):
        ev.evaluate_batch(R, p, v, moment_point=np.zeros((3, 3)))
    with pytest.raises(ValueError, match="moment_point"):
        ev.evaluate_batch(R, p, v, moment_point=np.zeros(2))
    with pytest.raises(ValueError, match="moment_point"):
        ev.jacobian(R[0], p[0], v[0], moment_point=np.zeros(4))
    cyl = grft.Section.cylinder(0.0254)
    with pytest.raises(ValueError, match="velocity"):
        grft.integrate_2d(cyl, 0.04, 0.1, model="li2013", velocity=[0.1, 0.0, 0.0])
    with pytest.raises(ValueError, match="moment_point"):
        grft.integrate_2d(cyl, 0.04, 0.1, moment_point=[0.0, 0.0, 0.0])
    with pytest.raises(ValueError, match="per_edge=True takes one depth"):
        grft.integrate_2d(cyl, np.array([0.03, 0.04]), 0.1, per_edge=True)
    with pytest.raises(ValueError, match="underside_weight must be in"):
        grft.integrate_2d(cyl, 0.04, 0.1, underside_weight=0.0)
    with pytest.raises(ValueError, match="lead_ramp must be in"):
        grft.Evaluator(sphere, lead_ramp=float("nan"))
    for bad in (float("nan"), 11.0, -1.0):
        with pytest.raises(ValueError, match="finite_body_scale must be in"):
            grft.Evaluator(sphere, model="li2013", finite_body_scale=bad)
    with pytest.raises(ValueError, match="finite_body_scale is a 3D correction"):
        grft.integrate_2d(cyl, 0.04, 0.1, model="li2013", finite_body_scale=1.5)
    t = grft.GenericTable.read_csv(GENERIC_TABLE)
    with pytest.raises(ValueError):  # numpy: shapes that do not broadcast
        t.alpha(np.zeros(3), np.zeros(4))
    with pytest.raises(ValueError, match="every must be at least 2"):
        t.coarsen_check(1)
    with pytest.raises(ValueError, match="every point is a node"):
        t.held_out(GENERIC_TABLE)
    with pytest.raises(ValueError, match="divide"):
        grft.PlateTable.wedge().resampled(7.0)
    # Pickles whose contents were tampered with are refused by the constructors' own checks.
    with pytest.raises(ValueError, match="expected clipped"):
        pickle.loads(pickle.dumps(grft.Li2013()).replace(b"clipped", b"clapped"))
    sec = grft.Section.polygon(np.array([[0.0, 0.0], [0.03, 0.0], [0.0, 0.01]]))
    name, pieces = sec.__getstate__()
    with pytest.raises(ValueError, match="must join into one closed outline"):
        grft.Section.__new__(grft.Section).__setstate__((name, pieces[:-1]))
    with pytest.raises(ValueError, match="a piece is"):
        grft.Section.__new__(grft.Section).__setstate__((name, [("spline", 0.0)]))
