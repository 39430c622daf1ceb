"""Oracles of the time-domain simulation (src/spectral/time/): scipy.linalg.expm of assorted
matrices, and scipy.signal.lsim (interp=True: the input linear between samples) of the half-car
(SPEC 1.5, preset barbosa-2011 with tyre damping) and of a 3-axle 2D vehicle (SPEC 1.13's energies
without roll) driven over a seeded random road with wheel delays.

The tyre damping makes u' enter the equations. The reference removes it by the state shift
x~ = x - B1 u (x~' = A x~ + (A B1 + B0) u, an ordinary system lsim integrates), an independent
formulation of what the Rust code does with the augmented matrix exponential.

    scripts/.venv/bin/python scripts/gen_time_fixtures.py   # writes tests/fixtures/time.json
"""

import json
import pathlib

import numpy as np
import scipy
import scipy.linalg
import scipy.signal

OUT = pathlib.Path(__file__).resolve().parent.parent / "tests" / "fixtures" / "time.json"
rng = np.random.default_rng(20)


def hessian(n, springs):
    """sum_i s_i g_i g_i^T over (s_i, g_i), g_i the elongation's gradient in q."""
    k = np.zeros((n, n))
    for s, g in springs:
        g = np.asarray(g, float)
        k += s * np.outer(g, g)
    return k


def half_car():
    mb, j, a, b = 750.0, 360.0, 1.0, 1.4
    ks, cs, mu, kt, ct = 18250.0, 912.5, 30.0, 150000.0, 250.0
    n = 4
    def mat(s, t):
        return hessian(n, [(s, [1, a, -1, 0]), (s, [1, -b, 0, -1]), (t, [0, 0, 1, 0]), (t, [0, 0, 0, 1])])
    return dict(
        name="barbosa-2011 with c_t = 250 N s/m",
        m=np.diag([mb, j, mu, mu]), c=mat(cs, ct), k=mat(ks, kt),
        wheels=[dict(dof=2, k_t=kt, c_t=ct), dict(dof=3, k_t=kt, c_t=ct)],
        delays_m=[0.0, a + b], tyre_damping_n_s_m=ct,
    )


def three_axle():
    """A rigid truck in the vertical plane: T = 1/2 (m_b z_b'^2 + J_y theta'^2 + sum m_u z_u'^2),
    V = 1/2 sum_i [k_s (z_b + x_i theta - z_ui)^2 + k_t (z_ui - u_i)^2], R likewise (SPEC 1.13,
    one wheel per axle, no roll)."""
    mb, jy = 12000.0, 45000.0
    x = [2.6, -1.9, -3.2]
    ks = [300e3, 450e3, 450e3]
    cs = [12e3, 16e3, 16e3]
    mu = [600.0, 900.0, 900.0]
    kt = [1.6e6, 3.0e6, 3.0e6]
    ct = [1.5e3, 2.5e3, 2.5e3]
    n = 5
    def mat(s, t):
        springs = []
        for i in range(3):
            g = [1.0, x[i], 0, 0, 0]
            g[2 + i] = -1.0
            springs.append((s[i], g))
            h = [0, 0, 0, 0, 0]
            h[2 + i] = 1.0
            springs.append((t[i], h))
        return hessian(n, springs)
    return dict(
        name="3-axle rigid truck, 2D",
        m=np.diag([mb, jy] + mu), c=mat(cs, ct), k=mat(ks, kt),
        wheels=[dict(dof=2 + i, k_t=kt[i], c_t=ct[i]) for i in range(3)],
        delays_m=[x[0] - xi for xi in x], tyre_damping_n_s_m=ct[0],
    )


def road(n, dx):
    """A seeded rough road (m): a random walk (the ISO 8608 n^-2 slope) plus white noise."""
    z = np.cumsum(rng.normal(0.0, 2e-3, n)) + rng.normal(0.0, 1e-3, n)
    return 0.03 + z  # an offset: the simulation takes elevations relative to the first


def wheel_inputs(z, dx, delays):
    """Each wheel's elevation relative to the first, d_w behind the front axle; the first
    elevation before the profile starts (a level lead-in)."""
    s = np.arange(len(z)) * dx
    return np.array([np.interp(s - d, s, z, left=z[0]) - z[0] for d in delays])


def simulate(model, z, dx, speed):
    m, c, k = model["m"], model["c"], model["k"]
    n = m.shape[0]
    wheels = model["wheels"]
    nw = len(wheels)
    e = np.zeros((n, nw))
    for i, w in enumerate(wheels):
        e[w["dof"], i] = 1.0
    kt = np.diag([w["k_t"] for w in wheels])
    ct = np.diag([w["c_t"] for w in wheels])
    minv = np.linalg.inv(m)
    a = np.block([[np.zeros((n, n)), np.eye(n)], [-minv @ k, -minv @ c]])
    b0 = np.vstack([np.zeros((n, nw)), minv @ e @ kt])
    b1 = np.vstack([np.zeros((n, nw)), minv @ e @ ct])
    dt = dx / speed
    u = wheel_inputs(z, dx, model["delays_m"])  # (nw, N)
    t = np.arange(u.shape[1]) * dt
    sys = scipy.signal.StateSpace(a, a @ b1 + b0, np.eye(2 * n), np.zeros((2 * n, nw)))
    _, _, xs = scipy.signal.lsim(sys, u.T, t, interp=True)
    x = xs.T + b1 @ u  # x = x~ + B1 u
    q, v = x[:n], x[n:]
    # u' at each sample: the slope of the piecewise-linear input over the step that ends there
    # (0 at the start, at rest).
    du = np.zeros_like(u)
    du[:, 1:] = np.diff(u, axis=1) / dt
    acc = minv @ (-k @ q - c @ v + e @ (kt @ u + ct @ du))
    force = np.array([
        w["k_t"] * (u[i] - q[w["dof"]]) + w["c_t"] * (du[i] - v[w["dof"]])
        for i, w in enumerate(wheels)
    ])
    return dict(
        m=m.tolist(), c=c.tolist(), k=k.tolist(), wheels=wheels, delays_m=model["delays_m"],
        name=model["name"], tyre_damping_n_s_m=model["tyre_damping_n_s_m"],
        dx_m=dx, speed_m_s=speed, road_m=z.tolist(),
        displacement=q.tolist(), acceleration=acc.tolist(), tyre_force_n=force.tolist(),
    )


def expm_cases():
    cases = []
    hc = half_car()
    n = 4
    minv = np.linalg.inv(hc["m"])
    a = np.block([[np.zeros((n, n)), np.eye(n)], [-minv @ hc["k"], -minv @ hc["c"]]])
    for h in [1e-3, 0.0125, 0.1, 1.0]:
        cases.append(("half-car A dt, dt = %g s" % h, a * h))
    for size, scale in [(3, 0.01), (5, 0.5), (6, 3.0), (8, 12.0), (10, 40.0)]:
        cases.append(("random %dx%d, scale %g" % (size, size, scale), rng.normal(0, scale, (size, size))))
    cases.append(("nilpotent 4x4", np.triu(rng.normal(0, 5, (4, 4)), 1)))
    cases.append(("rotation-like 2x2", np.array([[0.0, 30.0], [-30.0, 0.0]])))
    return [dict(name=nm, a=mat.tolist(), expm=scipy.linalg.expm(mat).tolist()) for nm, mat in cases]


def main():
    dx, n = 0.25, 2400
    z = road(n, dx)
    out = dict(
        generator=f"scripts/gen_time_fixtures.py, numpy {np.__version__}, scipy {scipy.__version__}",
        expm=expm_cases(),
        half_car=simulate(half_car(), z, dx, 72.0 / 3.6),
        three_axle=simulate(three_axle(), z, dx, 54.0 / 3.6),
    )
    OUT.write_text(json.dumps(out))
    print(f"wrote {OUT} ({OUT.stat().st_size} bytes)")


if __name__ == "__main__":
    main()
